/* One step of the engine, run by one thread or by a team (vt_sim_pool.h).
 *
 * The disks are split into parts, contiguous index ranges about equal in neighbour-list entries;
 * thread t owns part t: the drift, the kick and the plate forces of its disks, the rows of the
 * list that start at its disks (their touches, the law of those contacts), and the force totals
 * of its disks. A step is three phases with a barrier between them:
 *   1. drift of the own disks (and the box of their displacements since the list build);
 *      thread 0 advances the clock; then, when a pair not listed might touch, the team rebuilds
 *      the list (vt_neighbor.c);
 *   2. the touches of the own rows: selection, the law of the ongoing contacts, the contacts
 *      that begin or end (scalar law), and which touches have a partner in a later part;
 *   3. the totals of the own disks, the plates, the second half-kick.
 * The results do not depend on the number of threads, bit for bit: every total is the sum of
 * the sequential code in its order. A disk's total is its weight, minus the pairs of the rows
 * before it in list order, plus its own row's sum (vt_kernel_avx2.c); phase 3 applies first the
 * pairs of earlier parts' rows (their cross touches, in part order and list order), then those
 * of the own rows, which is that order. What is not a sum of one disk (the contact count, the
 * deepest plate overlap, the first escaped disk) is combined after the step in part order. */
#define _GNU_SOURCE
#include <math.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "vt_engine.h"
#include "vt_prof.h"
#include "vt_sim_pool.h"

int vt_sim_cores(void)
{
#ifdef CPU_COUNT
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        return CPU_COUNT(&set);
#endif
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

int vt_sim_threads_for(const vt_sim_params *p, int n, int use_avx2)
{
    int t = p->threads;
    if (t == 0 && n < VT_SIM_THREADS_AUTO_N) {
        t = 1;
    } else if (t == 0) {
        /* Every core: whether the team pays on this machine now (cores far apart, or busy with
         * other work, where a partner waits for a core) the team finds out by timing itself
         * against one thread (team_step). The load average cannot tell: it counts this
         * program's own last run as load for a minute after it ended. */
        t = vt_sim_cores();
    }
    /* At least VT_SIM_PART_MIN disks a part; the scalar kernel runs on one thread. */
    const int most = n / VT_SIM_PART_MIN > 1 ? n / VT_SIM_PART_MIN : 1;
    if (t > most)
        t = most;
    return use_avx2 ? t : 1;
}

void vt_sim_parts_free(vt_sim *s)
{
    if (!s->parts)
        return;
    for (int t = 0; t < s->nparts; t++) {
        vt_sim_part *P = &s->parts[t];
        vt_sim_kernel_touch_free(&P->touch);
        free(P->sink);
        free(P->cand_i);
        free(P->cand_j);
        free(P->rowpos);
        free(P->cellpos);
    }
    free(s->parts);
    s->parts = NULL;
}

/* The work of a step in list-entry units: the entries of a disk's row (selection, law, sums),
 * VT_SIM_DISK_WEIGHT for the disk itself (totals, kick) and VT_SIM_PLATE_WEIGHT more for a disk
 * on a plate (wall_contact). The units' cost varies with the pile (dense rows at the bottom,
 * loose ones at the top, the pairs across a boundary that the later part takes), so each part's
 * share of the units follows the time its thread took for its touches and totals since the
 * last partition (vt_sim_part.busy_us, waits not included): a part that took longer than the
 * mean gets fewer units. (Counting a part's wait at the barrier for the others as its own time
 * feeds back: the shares run away.)
 * No result depends on the shares. */
#define VT_SIM_DISK_WEIGHT 1
#define VT_SIM_PLATE_WEIGHT 2

/* The parts' shares of the work units from the time they took (half way to the shares that
 * would have equalised those times, so that a noisy interval moves them little). */
static void adapt_shares(vt_sim *s)
{
    const int T = s->nparts;
    double sum = 0, busy = 0;
    for (int t = 0; t < T; t++) {
        if (!(s->parts[t].busy_us > 0) || !(s->parts[t].frac > 0)) {
            for (int u = 0; u < T; u++) { /* no times yet: equal shares */
                s->parts[u].frac = s->parts[u].frac > 0 ? s->parts[u].frac : 1.0 / T;
                s->parts[u].busy_us = 0;
            }
            return;
        }
        busy += s->parts[t].busy_us;
    }
    /* The shares that would have equalised the times, f_t (mean time / time_t), normalised by
     * their sum. */
    for (int t = 0; t < T; t++)
        sum += s->parts[t].frac * (busy / T) / s->parts[t].busy_us;
    double total = 0;
    for (int t = 0; t < T; t++) {
        const double want = s->parts[t].frac * (busy / T) / s->parts[t].busy_us / sum;
        double f = 0.5 * s->parts[t].frac + 0.5 * want;
        f = f < 0.1 / T ? 0.1 / T : f; /* never starve a part */
        s->parts[t].frac = f;
        s->parts[t].busy_us = 0;
        total += f;
    }
    for (int t = 0; t < T; t++)
        s->parts[t].frac /= total;
}

int vt_sim_partition(vt_sim *s)
{
    const int n = s->n, T = s->nparts;
    const int *start = s->nb.start; /* all zero before the first build */
    long total = start[n];
    for (int i = 0; i < n; i++)
        total += VT_SIM_PLATE_WEIGHT * (s->wall_on[i] != 0) + VT_SIM_DISK_WEIGHT;
    /* Before the first build, by disks. */
    const int by_disks = start[n] == 0;
    if (by_disks)
        total = n;
    adapt_shares(s);
    int d = 0;
    long work = 0; /* of the disks before r */
    double share = 0; /* of parts 0 .. t */
    for (int t = 0; t < T; t++) {
        vt_sim_part *P = &s->parts[t];
        int r = n;
        if (t < T - 1) {
            /* The first disk where the work reaches the share of parts 0 .. t, rounded up to 8
             * disks: 64-byte boundaries, no false sharing. */
            share += P->frac;
            const long want = (long)(share * (double)total);
            r = d;
            while (r < n && work < want) {
                work += by_disks ? 1
                                 : start[r + 1] - start[r] + VT_SIM_PLATE_WEIGHT * (s->wall_on[r] != 0) + VT_SIM_DISK_WEIGHT;
                r++;
            }
            while (r % 8 && r < n) {
                work += by_disks ? 1
                                 : start[r + 1] - start[r] + VT_SIM_PLATE_WEIGHT * (s->wall_on[r] != 0) + VT_SIM_DISK_WEIGHT;
                r++;
            }
        }
        P->d0 = d;
        P->d1 = r;
        d = r;
        if (vt_sim_kernel_touch_reserve(&P->touch, start[P->d1] - start[P->d0]))
            return -1;
    }
    return 0;
}

typedef struct step_job {
    vt_sim *s;
    int initial;    /* forces of a state set by hand: no drift, clock or kick */
    vt_status st;   /* of a list build (thread 0) */
    vt_err *err;
} step_job;

void vt_sim_sync(const vt_sim *s, int t)
{
    if (s->pool)
        vt_sim_pool_barrier(s->pool, t);
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e6 * (double)ts.tv_sec + 1e-3 * (double)ts.tv_nsec;
}

/* 1. The drift of the part's disks (or, for forces without a step, the predicted velocities and
 * records of those disks); thread 0 advances the clock. The thread that kicks a disk drifts it
 * too, so that a disk's lines stay in one core's cache: on a machine whose cores are far apart
 * (0.4 µs for a line to go there and back between the two cores of a cloud VM), equal shares of
 * the drift moved the lines of the disks between the two splits every step. */
static void phase_drift(step_job *J, int t)
{
    vt_sim *s = J->s;
    vt_sim_part *P = &s->parts[t];
    P->contacts = 0;
    P->nsink = 0;
    P->escaped = -1;
    if (J->initial) {
        P->box[4] = INFINITY;
        P->box[5] = -INFINITY;
        for (int i = P->d0; i < P->d1; i++) {
            s->px[i] = s->vx[i];
            s->py[i] = s->vy[i];
            P->box[4] = s->y[i] < P->box[4] ? s->y[i] : P->box[4];
            P->box[5] = s->y[i] > P->box[5] ? s->y[i] : P->box[5];
        }
        if (s->use_avx2)
            vt_sim_kernel_avx2_pack(s, P->d0, P->d1);
    } else {
        vt_sim_drift_range(s, P->d0, P->d1, P->box);
        if (t == 0)
            vt_sim_advance_clock(s);
    }
}

/* The squared diagonal of the box bounding all parts' displacement boxes, once every part has
 * drifted (the same value in every thread: min and max are exact). */
static double step_diag2(const step_job *J)
{
    const vt_sim *s = J->s;
    if (J->initial)
        return s->disp_diag2;
    double lx = INFINITY, hx = -INFINITY, ly = INFINITY, hy = -INFINITY;
    for (int t = 0; t < s->nparts; t++) {
        const double *b = s->parts[t].box;
        lx = b[0] < lx ? b[0] : lx;
        hx = b[1] > hx ? b[1] : hx;
        ly = b[2] < ly ? b[2] : ly;
        hy = b[3] > hy ? b[3] : hy;
    }
    return (hx - lx) * (hx - lx) + (hy - ly) * (hy - ly);
}

/* The touches of the part whose partner belongs to a later part, in order (branch-free: the
 * test is true in no pattern a predictor learns). */
static void cross_touches(const vt_sim *s, vt_sim_part *P)
{
    const int *restrict tj = P->touch.j;
    int *restrict cross = P->touch.cross;
    const int m = P->m, d1 = P->d1;
    int nc = 0;
    if (s->nparts > 1)
        for (int c = 0; c < m; c++) {
            cross[nc] = c;
            nc += tj[c] >= d1;
        }
    P->ncross = nc;
}

/* 2. The touches of the part's rows. */
static void phase_touches(step_job *J, int t)
{
    vt_sim *s = J->s;
    vt_sim_part *P = &s->parts[t];
    if (!s->use_avx2)
        return;
    VT_PROF_PHASE(VT_PROF_SELECT);
    vt_sim_kernel_avx2_select(s, P);
    VT_PROF_PHASE(VT_PROF_ONGOING);
    vt_sim_kernel_avx2_ongoing(s, P);
    VT_PROF_PHASE(VT_PROF_EDGES);
    vt_sim_part_edges(s, P);
    cross_touches(s, P);
    vt_sim_kernel_avx2_cross_terms(s, P);
}

/* 3. The totals of the part's disks, the plates, the second half-kick. */
static void phase_totals(step_job *J, int t)
{
    vt_sim *s = J->s;
    vt_sim_part *P = &s->parts[t];
    VT_PROF_PHASE(VT_PROF_TOTALS);
    if (s->use_avx2)
        P->contacts += vt_sim_kernel_avx2_sum(s, s->parts, t);
    else
        P->contacts += vt_sim_pair_forces_scalar(s); /* one part */
    P->contacts += vt_sim_wall_forces(s, P);
    if (!J->initial)
        P->escaped = vt_sim_kick_range(s, P->d0, P->d1, s->plate_y, s->plate_y + s->box_h);
    VT_PROF_WORK(t, P->d1 - P->d0, s->nb.start[P->d1] - s->nb.start[P->d0], P->m, P->ncross);
}

/* The list, when a pair not listed might touch: built by the team (every thread has read what
 * the decision reads before the build's last phase changes it). */
static int step_list(step_job *J, int t, int nt)
{
    vt_sim *s = J->s;
    const double diag2 = step_diag2(J);
    if (vt_sim_neighbor_needs_rebuild(s, diag2)) {
        double yr[2] = {INFINITY, -INFINITY}; /* the heights of all disks, from the drift */
        for (int u = 0; u < s->nparts; u++) {
            yr[0] = s->parts[u].box[4] < yr[0] ? s->parts[u].box[4] : yr[0];
            yr[1] = s->parts[u].box[5] > yr[1] ? s->parts[u].box[5] : yr[1];
        }
        const vt_status st = vt_sim_neighbor_build_team(s, t, nt, yr, J->err);
        if (t == 0)
            J->st = st;
        return st == VT_OK;
    }
    if (t == 0 && !J->initial)
        s->disp_diag2 = diag2;
    return 1;
}

/* The phases on a team, part t on thread t. */
static void step_phases(void *arg, int t, int nt)
{
    step_job *J = arg;
    vt_sim *s = J->s;
    VT_PROF_PHASE(VT_PROF_DRIFT);
    phase_drift(J, t);
    vt_sim_sync(s, t);
    if (!step_list(J, t, nt))
        return;
    /* A team times the phases that its parts share out (vt_sim_partition). */
    const int timed = nt > 1 && !J->initial;
    const double t0 = timed ? now_us() : 0;
    phase_touches(J, t);
    const double t1 = timed ? now_us() : 0;
    vt_sim_sync(s, t);
    const double t2 = timed ? now_us() : 0;
    phase_totals(J, t);
    if (timed)
        s->parts[t].busy_us += (t1 - t0) + (now_us() - t2);
}

/* The same phases, every part in turn on the calling thread (the same bytes: no result depends
 * on which thread does a part). */
static void step_serial(step_job *J)
{
    vt_sim *s = J->s;
    VT_PROF_PHASE(VT_PROF_DRIFT);
    for (int t = 0; t < s->nparts; t++)
        phase_drift(J, t);
    if (!step_list(J, 0, 1))
        return;
    for (int t = 0; t < s->nparts; t++)
        phase_touches(J, t);
    for (int t = 0; t < s->nparts; t++)
        phase_totals(J, t);
    VT_PROF_PHASE(VT_PROF_OUTSIDE);
}

/* A team does not always pay: on a virtual machine whose cores are far apart (0.4 µs for a
 * cache line to go to the other core and back) the lines that cross between the parts every
 * step can cost more than the second core gives, and on a busy machine a partner waits for a
 * core. So the team times itself against thread 0 alone (the parts in turn, the same bytes):
 * VT_SIM_PROBE_BLOCKS blocks of VT_SIM_PROBE_BLOCK steps, alternately on the threads and in
 * turn (two drive cycles at the defaults, so that both see every phase of the cycle), then the
 * faster runs the next VT_SIM_CHOICE_STEPS steps, and the team probes again. A step that had to
 * wake a sleeping thread is not timed (the wake-up belongs to the probe, not to either way).
 * The constants are in vt_engine.h.
 *
 * While on the threads, thread 0 also watches its waits over windows of VT_SIM_TEAM_WINDOW_US:
 * when it waited at the barriers more than half as long as it worked (its partners wait for
 * cores: the machine became busy), the team probes again at once. The window is long enough that
 * the few stalls of an idle machine (a thread preempted for up to ~10 ms) do not count. */
void vt_sim_team_probe_start(vt_sim_team_choice *c)
{
    *c = (vt_sim_team_choice){.mode = VT_SIM_TEAM_PROBE, .left = VT_SIM_PROBE_BLOCK};
}

int vt_sim_team_serial_next(const vt_sim_team_choice *c)
{
    return c->mode == VT_SIM_TEAM_SERIAL || (c->mode == VT_SIM_TEAM_PROBE && (c->block & 1));
}

void vt_sim_team_account(vt_sim_team_choice *c, int serial, double us, int woke, double waited)
{
    if (c->mode == VT_SIM_TEAM_PROBE) {
        if (!woke) {
            c->us[serial] += us;
            c->steps[serial]++;
        }
        if (--c->left > 0)
            return;
        c->left = VT_SIM_PROBE_BLOCK;
        if (++c->block < VT_SIM_PROBE_BLOCKS)
            return;
        const int timed = c->steps[0] > 0 && c->steps[1] > 0;
        const double on_threads = timed ? c->us[0] / (double)c->steps[0] : 0;
        const double in_turn = timed ? c->us[1] / (double)c->steps[1] : 0;
        c->mode = !timed || on_threads < VT_SIM_TEAM_GAIN * in_turn ? VT_SIM_TEAM_THREADS
                                                                      : VT_SIM_TEAM_SERIAL;
        c->left = VT_SIM_CHOICE_STEPS;
        c->wait_us = c->busy_us = 0;
        return;
    }
    if (c->mode == VT_SIM_TEAM_THREADS && !woke) {
        c->wait_us += waited;
        c->busy_us += us - waited;
        if (c->wait_us + c->busy_us >= VT_SIM_TEAM_WINDOW_US) {
            const int busy_machine = c->wait_us > 0.5 * c->busy_us;
            c->wait_us = c->busy_us = 0;
            if (busy_machine) {
                vt_sim_team_probe_start(c);
                return;
            }
        }
    }
    if (--c->left <= 0)
        vt_sim_team_probe_start(c);
}

/* One step on a team: on its threads or in turn on thread 0, as chosen. */
static void team_step(vt_sim *s, step_job *J)
{
    vt_sim_team_choice *c = &s->team;
    if (c->left <= 0) /* the first step of this team */
        vt_sim_team_probe_start(c);
    const int serial = vt_sim_team_serial_next(c);
    const double t0 = now_us();
    int woke = 0;
    double waited = 0;
    if (serial) {
        VT_PROF_COUNT(VT_PROF_SERIAL_STEPS);
        step_serial(J);
    } else {
        waited = vt_sim_pool_run(s->pool, step_phases, J, &woke);
    }
    vt_sim_team_account(c, serial, now_us() - t0, woke, waited);
}

/* Run the phases on every part; then what is not a sum of one disk, in part order. */
static vt_status run_step(vt_sim *s, int initial, vt_err *err)
{
    if (s->nparts > 1 && !s->pool) {
        vt_status st = vt_sim_pool_create(&s->pool, s->nparts, err);
        if (st != VT_OK)
            return st;
    }
    step_job J = {.s = s, .initial = initial, .st = VT_OK, .err = err};
    VT_PROF_COUNT(VT_PROF_STEPS);
    atomic_store(&s->build_fail, 0);
    if (s->pool) {
        team_step(s, &J);
    } else {
        step_phases(&J, 0, 1);
        VT_PROF_PHASE(VT_PROF_OUTSIDE);
    }
    if (J.st != VT_OK)
        return J.st;
    int contacts = 0, bottom_n = 0;
    double f_end = 0, g_avg = 0;
    for (int t = 0; t < s->nparts; t++) {
        const vt_sim_part *P = &s->parts[t];
        contacts += P->contacts;
        for (int k = 0; k < P->nsink; k++) {
            const double *rec = P->sink + VT_SIM_SINK_FIELDS * k, ov = rec[0], a = rec[1];
            if (ov > s->max_sink * a)
                s->max_sink = ov / a;
            if (rec[2] > 0) {
                f_end += rec[3];
                g_avg += rec[4];
                bottom_n += ov > 0;
            }
        }
    }
    s->contacts = contacts;
    /* The bottom plate's impulse over the step, as the two half-kicks gave it to the disks:
     * dt/2 (force at the step's start + force averaged over it), so that momentum balances
     * exactly. */
    if (!initial)
        s->bottom_impulse += 0.5 * s->dt * (s->bottom_f + g_avg);
    s->bottom_f = f_end;
    s->bottom_n = bottom_n;
    return VT_OK;
}

vt_status vt_sim_forces(vt_sim *s, vt_err *err)
{
    vt_status st = run_step(s, 1, err);
    if (st == VT_OK)
        s->forces_valid = 1;
    return st;
}

/* The plates are solid half-spaces that push back a disk at any depth, so a disk has only left
 * the box when it is absurdly deep: its centre more than two diameters beyond a plate surface
 * (overlap > 5 a). Tall piles do push small disks below the surface (overlap up to ~2 a at
 * Γ = 2–3, ~3 a at Γ = 5, H ≤ 30); run.json reports the deepest overlap. */
static vt_status escape_error(const vt_sim *s, int i, double ylo, vt_err *err)
{
    if (!isfinite(s->y[i]) || !isfinite(s->x[i]))
        return vt_err_set(err, VT_EPHYSICS, "disk %d has a non-finite state at t = %.6f s", i,
                          s->t);
    /* Through the bottom plate or the lid: whichever surface the centre is beyond. */
    const double yhi = ylo + s->box_h;
    const int lid = s->y[i] > yhi;
    return vt_err_set(err, VT_EPHYSICS,
                      "disk %d (radius %.4g) left the box at t = %.6f s: its centre is at y = "
                      "%.6g cm, more than two diameters %s the %s at %.6g cm",
                      i, s->a[i], s->t, s->y[i], lid ? "above" : "below",
                      lid ? "top plate (lid)" : "bottom plate", lid ? yhi : ylo);
}

vt_status vt_sim_step(vt_sim *s, vt_err *err)
{
    vt_status st;
    if (!s->forces_valid && (st = vt_sim_forces(s, err)) != VT_OK)
        return st;
    if ((st = run_step(s, 0, err)) != VT_OK)
        return st;
    int escaped = -1;
    for (int t = 0; t < s->nparts && escaped < 0; t++)
        escaped = s->parts[t].escaped;
    if (escaped >= 0 && (s->walls_on || !isfinite(s->y[escaped])))
        return escape_error(s, escaped, s->plate_y, err);
    return VT_OK;
}

/* The single-part phases, for the kernel tests. */
void vt_sim_drift(vt_sim *s)
{
    double box[VT_SIM_BOX];
    vt_sim_drift_range(s, 0, s->n, box);
    s->disp_diag2 = (box[1] - box[0]) * (box[1] - box[0]) + (box[3] - box[2]) * (box[3] - box[2]);
}

int vt_sim_kick(vt_sim *s)
{
    return vt_sim_kick_range(s, 0, s->n, s->plate_y, s->plate_y + s->box_h);
}

vt_status vt_sim_neighbor_update(vt_sim *s, vt_err *err)
{
    return vt_sim_neighbor_needs_rebuild(s, s->disp_diag2) ? vt_sim_neighbor_build(s, err) : VT_OK;
}
