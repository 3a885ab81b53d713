/* The engine: state, time stepping and forces.
 *
 * Integrator: velocity Verlet whose kicks are the step averages of the contact forces, with two
 * corrections that the strongly damped contacts of the paper need at dt = 1e-4:
 *  1. The dashpot uses the end-of-step velocity: predicted from the forces at the start of the
 *     step, with the contact's own contribution taken implicitly (exact trapezoidal rule for an
 *     isolated pair or a disk on a plate). Half-step velocities give e_pp 19% and e_pw 60% low.
 *  2. A contact that begins or ends inside a step contributes only for the part of the step in
 *     which its overlap is positive (overlap interpolated linearly, force trapezoid over that part),
 *     instead of a half-step either way: at contact edges the damping force jumps by γ m_e v, an
 *     error of up to γ dt / 2 = 5% of the velocity otherwise.
 * The first half-kick of each step uses the true forces of the current state (fx, fy, tq); the
 * second uses the step averages (gx, gy, gt), which equal the true end-of-step forces except for
 * contacts that began or ended during the step.
 *
 * Speed. The disk–disk forces have two implementations that give the same bits: the scalar loop
 * (pair_forces_scalar, the reference and the fallback) and, when the CPU has AVX2, the kernel of
 * vt_kernel_avx2.c (select the touching list entries, evaluate ongoing contacts 4 at a time, sum
 * 4 lanes at a time), with the contacts that begin or end going through the same scalar code.
 * Both keep every IEEE operation of a contact and the summation order of the scalar loop; no FMA
 * (-ffp-contract=off, target "avx2" only). The kicks and the drift are written once for every
 * vector width (vt_integrate.c). */
#include "vt_engine.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "vt_contact.h"
#include "vt_sim_pool.h"

/* The per-disk arrays of doubles, allocated and freed together. */
#define DISK_ARRAYS(s)                                                                     \
    {&(s)->x,  &(s)->y,  &(s)->vx, &(s)->vy, &(s)->omega, &(s)->th, &(s)->fx, &(s)->fy,    \
     &(s)->tq, &(s)->gx, &(s)->gy, &(s)->gt, &(s)->px,    &(s)->py, &(s)->a,  &(s)->m,     \
     &(s)->inv_m, &(s)->inv_i, &(s)->xb, &(s)->yb, &(s)->xw, &(s)->weight}

void *vt_sim_alloc(size_t n, size_t size)
{
    if (n == 0)
        n = 1;
    if (size && n > (SIZE_MAX - 63) / size)
        return NULL;
    const size_t bytes = (n * size + 63) / 64 * 64;
    void *p = aligned_alloc(64, bytes);
    if (p)
        memset(p, 0, bytes);
    return p;
}

static void *xcalloc(size_t n, size_t size, int *fail)
{
    void *p = vt_sim_alloc(n, size);
    if (!p)
        *fail = 1;
    return p;
}

void vt_sim_free(vt_sim *s)
{
    if (!s)
        return;
    double **arrays[] = DISK_ARRAYS(s);
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
        free(*arrays[k]);
    free(s->rec);
    free(s->plate_idx);
    free(s->plate_which);
    free(s->acc);
    free(s->rowsum);
    free(s->wall_lo);
    free(s->wall_hi);
    free(s->wall_on);
    vt_sim_list_free(&s->nb);
    vt_sim_list_free(&s->nb_old);
    vt_sim_pool_free(s->pool);
    vt_sim_parts_free(s);
    free(s->cell_start);
    free(s->cell_of);
    free(s->cell_disk);
    free(s->cell_xya);
    free(s);
}

static double shortest_contact_time(const vt_sim *s, const char **what)
{
    /* The two smallest disks collide fastest; a lone disk on a plate is slower (m_e = m). */
    double a1 = INFINITY, a2 = INFINITY;
    for (int i = 0; i < s->n; i++) {
        if (s->a[i] < a1) {
            a2 = a1;
            a1 = s->a[i];
        } else if (s->a[i] < a2)
            a2 = s->a[i];
    }
    double tc_pair = INFINITY, tc_wall = INFINITY;
    if (s->n >= 2)
        vt_sim_restitution_pair(s->kn, s->damp, s->p.density, a1, a2, &tc_pair);
    vt_sim_restitution_pair(s->kn, s->damp, s->p.density, a1, 0.0, &tc_wall);
    if (tc_pair <= tc_wall) {
        *what = "disk-disk";
        return tc_pair;
    }
    *what = "disk-plate";
    return tc_wall;
}

vt_status vt_sim_create_with_radii(vt_sim **out, const vt_sim_params *p, int n,
                                   const double *radius, vt_err *err)
{
    *out = NULL;
    vt_status st = vt_sim_params_check(p, err);
    if (st != VT_OK)
        return st;
    if (n < 1)
        return vt_err_set(err, VT_EINVAL, "--particles: need at least one disk (got %d)", n);
    vt_sim *s = calloc(1, sizeof *s);
    if (!s)
        return vt_err_set(err, VT_ENOMEM, "out of memory for the engine state");
    s->p = *p;
    s->n = n;
    s->n4 = (n + VT_SIM_LANES - 1) / VT_SIM_LANES * VT_SIM_LANES;
    int fail = 0;
    size_t un = (size_t)n, un4 = (size_t)s->n4;
    /* Zero-filled: the padding disks n .. n4 − 1 stay at rest with no mass inverse. */
    double **arrays[] = DISK_ARRAYS(s);
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
        *arrays[k] = xcalloc(un4, sizeof(double), &fail);
    s->wall_lo = xcalloc(un4, sizeof(vt_sim_hist), &fail);
    s->wall_hi = xcalloc(un4, sizeof(vt_sim_hist), &fail);
    s->wall_on = xcalloc(un4, 1, &fail);
    s->rec = xcalloc(8 * un4, sizeof(double), &fail);
    s->plate_idx = xcalloc(un, sizeof(int), &fail);
    s->plate_which = xcalloc(un, 1, &fail);
    s->acc = xcalloc(8 * un, sizeof(double), &fail);
    s->rowsum = xcalloc(8 * un, sizeof(double), &fail);
    s->cell_of = xcalloc(un, sizeof(int), &fail);
    s->cell_disk = xcalloc(un + VT_SIM_LIST_PAD, sizeof(int), &fail);
    s->cell_xya = xcalloc(3 * (un + VT_SIM_LIST_PAD), sizeof(double), &fail);
    /* Empty lists until the first build. */
    s->nb.start = xcalloc(un + 1, sizeof(int), &fail);
    s->nb_old.start = xcalloc(un + 1, sizeof(int), &fail);
    if (fail) {
        vt_sim_free(s);
        return vt_err_set(err, VT_ENOMEM, "out of memory for %d disks", n);
    }
    s->a_max = 0;
    for (int i = 0; i < n; i++) {
        if (!(radius[i] > 0) || !isfinite(radius[i])) {
            vt_sim_free(s);
            return vt_err_set(err, VT_EINVAL, "disk %d has an invalid radius %g", i, radius[i]);
        }
        s->a[i] = radius[i];
        s->m[i] = p->density * M_PI * radius[i] * radius[i];
        s->inv_m[i] = 1.0 / s->m[i];
        s->inv_i[i] = 2.0 / (s->m[i] * radius[i] * radius[i]); /* I = m a² / 2 */
        if (radius[i] > s->a_max)
            s->a_max = radius[i];
    }
    if (p->width <= 4.0 * s->a_max * 1.05) {
        vt_sim_free(s);
        return vt_err_set(err, VT_EINVAL,
                          "--width: %g is too narrow for the largest disk (radius %g)", p->width,
                          s->a_max);
    }
    for (int i = 0; i < n; i++)
        s->weight[i] = -s->m[i] * p->gravity;
    s->dt = vt_sim_effective_dt(p, NULL);
    s->damp = vt_sim_damping(p);
    s->kn = p->kn;
    s->ks = p->ks;
    s->mu = p->mu;
    s->g = p->gravity;
    s->width = p->width;
    s->A = vt_sim_amplitude(p);
    s->drive_omega = 2.0 * M_PI * p->freq;
    s->box_h = p->box_height;
    s->shear_truncate = p->shear == VT_SIM_SHEAR_TRUNCATE;
    s->walls_on = 1;
    s->use_avx2 = !p->scalar_kernel && vt_sim_kernel_avx2_supported();
    s->nparts = vt_sim_threads_for(p, n, s->use_avx2);
    s->parts = vt_sim_alloc((size_t)s->nparts, sizeof *s->parts);
    if (!s->parts) {
        vt_sim_free(s);
        return vt_err_set(err, VT_ENOMEM, "out of memory for %d threads", s->nparts);
    }
    for (int t = 0; t < s->nparts; t++)
        if (!(s->parts[t].sink = vt_sim_alloc(VT_SIM_SINK_FIELDS * un, sizeof(double)))) {
            vt_sim_free(s);
            return vt_err_set(err, VT_ENOMEM, "out of memory for %d threads", s->nparts);
        }
    if (vt_sim_partition(s)) {
        vt_sim_free(s);
        return vt_err_set(err, VT_ENOMEM, "out of memory for %d threads", s->nparts);
    }
    /* The drive starts a quarter cycle before t = 0, at the plate's lowest point where its
     * velocity is zero, so the resting pile is not kicked by a jump of the plate velocity. */
    long sps;
    vt_sim_effective_dt(p, &sps);
    s->step0 = -(long)llround(0.25 * (double)(sps * p->samples_per_cycle));
    s->y_rest = s->A * sin(s->drive_omega * (double)s->step0 * s->dt);
    s->plate_y = s->y_rest;
    s->half_gdt = 0.5 * s->dt * s->damp;
    s->inv_1h = 1.0 / (1.0 + s->half_gdt);
    /* Skin: the list holds pairs up to 0.6 largest radii apart. With the cheap build, 0.6 a_max
     * takes the fewest instructions per step for H = 12 and 28 (callgrind over 0.4 to 1 a_max;
     * the results do not depend on it: a listed pair that does not touch contributes nothing). */
    s->skin = 0.6 * s->a_max;
    if (s->width <= 2.0 * (2.0 * s->a_max + s->skin))
        s->skin = 0.5 * (0.5 * s->width - 2.0 * s->a_max);
    const char *what;
    double tc = shortest_contact_time(s, &what);
    if (s->dt > 0.1 * tc) {
        vt_sim_free(s);
        return vt_err_set(err, VT_EINVAL,
                          "--dt: %g s is above a tenth of the shortest contact time (%s contact of "
                          "the smallest disks: t_c = %.4g s); use --dt %.2g or less",
                          p->dt, what, tc, 0.1 * tc);
    }
    *out = s;
    return VT_OK;
}

/* Bottom plate position and velocity: A sin(2πft) on the drive clock, at rest at y_rest before. */
static void plate_state(const vt_sim *s, double t, double *yp, double *vp)
{
    if (!s->drive_on) {
        *yp = s->y_rest;
        *vp = 0;
        return;
    }
    *yp = s->A * sin(s->drive_omega * t);
    *vp = s->A * s->drive_omega * cos(s->drive_omega * t);
}

void vt_sim_set_disk(vt_sim *s, int i, double x, double y, double vx, double vy, double omega)
{
    x = fmod(x, s->width);
    if (x < 0)
        x += s->width;
    s->x[i] = x;
    s->y[i] = y;
    s->vx[i] = vx;
    s->vy[i] = vy;
    s->omega[i] = omega;
    s->th[i] = 0;
    s->wall_lo[i] = s->wall_hi[i] = (vt_sim_hist){0};
    s->wall_on[i] = 0;
    s->forces_valid = 0;
    s->nb_stale = 1;
}

void vt_sim_set_drive(vt_sim *s, int on)
{
    s->drive_on = on;
    s->step = 0;
    s->t = on ? (double)s->step0 * s->dt : 0.0;
    plate_state(s, s->t, &s->plate_y, &s->plate_v);
    s->forces_valid = 0;
}

void vt_sim_set_walls(vt_sim *s, int on)
{
    s->walls_on = on;
    s->forces_valid = 0;
}

/* The scalar forces of one contact along n̂ and t̂: at the end of the step (fn, ft) and averaged
 * over the step (gn, gt). */
typedef struct contact_force {
    double fn, ft, gn, gt;
} contact_force;

/* The constants of the contact law and the step, copied out of the state so that the compiler
 * keeps them in registers across the stores of the force loop. */
typedef struct law_consts {
    double dt, damp, kn, ks, mu, h, inv_1h; /* h = γ dt / 2, inv_1h = 1 / (1 + h) */
    int truncate;
} law_consts;

static law_consts law_of(const vt_sim *s)
{
    return (law_consts){.dt = s->dt,
                        .damp = s->damp,
                        .kn = s->kn,
                        .ks = s->ks,
                        .mu = s->mu,
                        .h = s->half_gdt,
                        .inv_1h = s->inv_1h,
                        .truncate = s->shear_truncate};
}

/* A contact that was active and still overlaps: the common case, kept lean. The end-of-step
 * normal velocity is v_pred + (dt/2)(fn − fn_old)/m_e with this contact's own force implicit:
 * fn (1 + h) = k δ − γ m_e v_pred + h fn_old, h = γ dt / 2. */
static inline void contact_ongoing(const law_consts *L, vt_sim_hist *c,
                                   const vt_sim_contact_geom *g, double vt_half,
                                   contact_force *out)
{
    double fn = (vt_sim_contact_normal_elastic(L->kn, g->overlap) +
                 vt_sim_contact_normal_damping(L->damp, g->me, g->vn) + L->h * c->fn) *
                L->inv_1h;
    double ds = c->ds + vt_half * L->dt;
    double lim = vt_sim_contact_coulomb_limit(L->mu, fn);
    if (L->truncate)
        ds = vt_sim_contact_truncate_shear(L->ks, ds, lim);
    double ft = vt_sim_contact_tangential(L->ks, ds, lim);
    c->ds = ds;
    c->fn = fn;
    c->ft = ft;
    c->vn = g->vn;
    out->fn = out->gn = fn;
    out->ft = out->gt = ft;
}

/* A contact that began or ended inside the step (ov_prev: overlap at the step's start; *active:
 * whether it was in contact at the step's start, updated). Returns 0 when it contributes
 * nothing. */
static __attribute__((noinline)) int contact_edge(const law_consts *L, vt_sim_hist *c,
                                                  int *active, const vt_sim_contact_geom *g,
                                                  double vt_half, double ov_prev,
                                                  contact_force *out)
{
    const double dt = L->dt, gam = L->damp, kn = L->kn, ks = L->ks, mu = L->mu;
    const double h = L->h;
    if (g->overlap > 0) {
        /* Touched a fraction sfr into the step: average over [touch, t+dt], trapezoid from
         * f(touch) = −γ m_e v (zero overlap) to f(t+dt). */
        double sfr = ov_prev < 0 ? -ov_prev / (g->overlap - ov_prev) : 0.0;
        double q = 1.0 - sfr;
        double fc = vt_sim_contact_normal_damping(gam, g->me, g->vn);
        double fend = vt_sim_contact_normal_elastic(kn, g->overlap) + fc;
        double gn = q * (fc + fend) / (1.0 + q * h);
        double fn = fend - h * gn; /* dashpot at v_pred + (dt/2) gn / m_e */
        double ds = vt_half * q * dt;
        double lim = vt_sim_contact_coulomb_limit(mu, fn);
        if (L->truncate)
            ds = vt_sim_contact_truncate_shear(ks, ds, lim);
        double ft = vt_sim_contact_tangential(ks, ds, lim);
        *active = 1;
        c->ds = ds;
        c->fn = fn;
        c->ft = ft;
        c->vn = g->vn;
        out->fn = fn;
        out->ft = ft;
        out->gn = gn;
        out->gt = q * ft; /* trapezoid from F_s = 0 at the touch (δs = 0) */
        return 1;
    }
    if (!*active)
        return 0;
    /* Separated a fraction sfr into the step: the first half-kick gave (dt/2) fn_old; the whole
     * step should give (dt/2) sfr (fn_old + f(separation)). */
    double sfr = ov_prev > 0 ? ov_prev / (ov_prev - g->overlap) : 0.0;
    double vc = c->vn + sfr * (g->vn - c->vn);
    double fc = vt_sim_contact_normal_damping(gam, g->me, vc);
    double dsc = c->ds + vt_half * sfr * dt;
    double lim = vt_sim_contact_coulomb_limit(mu, fc);
    if (L->truncate)
        dsc = vt_sim_contact_truncate_shear(ks, dsc, lim);
    double ftc = vt_sim_contact_tangential(ks, dsc, lim);
    out->fn = 0;
    out->ft = 0;
    out->gn = sfr * (c->fn + fc) - c->fn;
    out->gt = sfr * (c->ft + ftc) - c->ft;
    *active = 0;
    *c = (vt_sim_hist){0};
    return 1;
}

/* The predicted end-of-step velocity of disk i: in the AVX2 kernel's records when it is on (the
 * drift writes only those), else in px, py. */
static inline void predicted_velocity(const vt_sim *s, int i, double *vx, double *vy)
{
    if (s->use_avx2) {
        *vx = s->rec[8 * i + 2];
        *vy = s->rec[8 * i + 3];
    } else {
        *vx = s->px[i];
        *vy = s->py[i];
    }
}

/* Disk i against the plate on `side` (+1 bottom, −1 top) at height yp moving with vp. Returns 1
 * when the disk overlaps the plate at the end of the step. */
static int wall_contact(vt_sim *s, vt_sim_part *P, int i, int side, double yp, double vp)
{
    const double ai = s->a[i], dt = s->dt;
    vt_sim_hist *c = side > 0 ? &s->wall_lo[i] : &s->wall_hi[i];
    const int bit = side > 0 ? 1 : 2;
    int active = (s->wall_on[i] & bit) != 0;
    vt_sim_contact_geom g;
    double pvx, pvy;
    predicted_velocity(s, i, &pvx, &pvy);
    /* (The geometry's contact-point velocity g.vt is not used: the shear displacement grows with
     * the half-step velocities, vt_half.) */
    vt_sim_contact_wall_geom(&g, side, s->y[i], yp, ai, pvx, pvy, vp, s->omega[i], s->m[i]);
    double vt_half = -side * s->vx[i] - ai * s->omega[i];
    contact_force cf;
    const law_consts L = law_of(s);
    if (g.overlap > 0 && active) {
        contact_ongoing(&L, c, &g, vt_half, &cf);
    } else {
        /* Overlap at the start of the step: undo the disk's and the plate's drift. */
        double yp0, vp0;
        plate_state(s, s->t - dt, &yp0, &vp0);
        if (side < 0)
            yp0 += s->box_h;
        double ov_prev = ai - side * ((s->y[i] - dt * s->vy[i]) - yp0);
        const int touched = contact_edge(&L, c, &active, &g, vt_half, ov_prev, &cf);
        s->wall_on[i] = (unsigned char)(active ? s->wall_on[i] | bit : s->wall_on[i] & ~bit);
        if (!touched)
            return 0;
    }
    /* For run.json's deepest overlap and the bottom plate's force (vt_step.c sums them in disk
     * order, whatever the threads): overlap, radius, and for the bottom plate the upward force
     * on the disk at the end of the step and averaged over it. */
    double *rec = P->sink + VT_SIM_SINK_FIELDS * P->nsink;
    rec[0] = g.overlap;
    rec[1] = ai;
    rec[2] = side;
    rec[3] = side > 0 ? cf.fn : 0.0;
    rec[4] = side > 0 ? cf.gn : 0.0;
    P->nsink++;
    /* n̂ = (0, side), t̂ = (−side, 0). */
    s->fx[i] += -side * cf.ft;
    s->fy[i] += side * cf.fn;
    s->tq[i] -= ai * cf.ft;
    s->gx[i] += -side * cf.gt;
    s->gy[i] += side * cf.gn;
    s->gt[i] -= ai * cf.gt;
    return g.overlap > 0;
}

/* What one touching pair adds to the sums of its two disks: force on i at the end of the step
 * and averaged over it, and the shear force whose torques are −a F_s. */
typedef struct pair_out {
    double fxv, fyv, ftv, gxv, gyv, gtv;
} pair_out;

/* List entry k (row i, separation dx, dy) that overlaps or was active, through the scalar law.
 * Returns 0 when it contributes nothing; counts it in *contacts when it overlaps. */
static inline int pair_force(vt_sim *s, const law_consts *L, int i, int k, double dx, double dy,
                             int *contacts, pair_out *o)
{
    const vt_sim_list *nb = &s->nb;
    const int j = nb->j[k], was_active = nb->active[k];
    const double ai = s->a[i], aj = s->a[j];
    vt_sim_contact_geom g;
    double pxi, pyi, pxj, pyj;
    predicted_velocity(s, i, &pxi, &pyi);
    predicted_velocity(s, j, &pxj, &pyj);
    /* (g.vt is not used, see wall_contact.) */
    vt_sim_contact_pair_geom(&g, dx, dy, ai, aj, pxi - pxj, pyi - pyj, s->omega[i], s->omega[j],
                             nb->me[k]);
    /* Over the step the disks moved with their half-step velocities. */
    double hvx = s->vx[i] - s->vx[j], hvy = s->vy[i] - s->vy[j];
    double vt_half = (-hvx * g.ny + hvy * g.nx) - (ai * s->omega[i] + aj * s->omega[j]);
    const double tx = -g.ny, ty = g.nx;
    if (g.overlap > 0 && was_active) {
        /* Ongoing: the step average is the end-of-step force (gn = fn, gt = ft). */
        vt_sim_hist *hk = &nb->hist[k];
        vt_sim_hist c = {.ds = hk->ds, .fn = hk->fn};
        contact_force cf;
        contact_ongoing(L, &c, &g, vt_half, &cf);
        *hk = c;
        (*contacts)++;
        o->fxv = o->gxv = cf.fn * g.nx + cf.ft * tx;
        o->fyv = o->gyv = cf.fn * g.ny + cf.ft * ty;
        o->ftv = o->gtv = cf.ft;
        return 1;
    }
    double ox = dx - L->dt * hvx, oy = dy - L->dt * hvy;
    double ov_prev = (ai + aj) - sqrt(ox * ox + oy * oy);
    /* Copies, so that g and the history stay in registers on the common path. */
    const vt_sim_contact_geom ge = {.overlap = g.overlap, .vn = g.vn, .me = g.me};
    vt_sim_hist *hk = &nb->hist[k];
    vt_sim_hist c = *hk;
    int active = was_active;
    contact_force cf;
    int touched = contact_edge(L, &c, &active, &ge, vt_half, ov_prev, &cf);
    nb->active[k] = (unsigned char)active;
    *hk = c;
    if (!touched)
        return 0;
    *contacts += g.overlap > 0;
    o->fxv = cf.fn * g.nx + cf.ft * tx;
    o->fyv = cf.fn * g.ny + cf.ft * ty;
    o->gxv = cf.gn * g.nx + cf.gt * tx;
    o->gyv = cf.gn * g.ny + cf.gt * ty;
    o->ftv = cf.ft;
    o->gtv = cf.gt;
    return 1;
}

/* The disk–disk forces, row by row in list order: disk i's sums stay in registers over its row
 * and are added to its totals at the row's end, j's totals take each pair at once. Returns the
 * number of overlapping pairs. */
static int pair_forces_scalar(vt_sim *s, const law_consts *L)
{
    const int n = s->n;
    int contacts = 0;
    double *restrict fx = s->fx, *restrict fy = s->fy, *restrict tq = s->tq;
    double *restrict gx = s->gx, *restrict gy = s->gy, *restrict gt = s->gt;
    const double *restrict x = s->x, *restrict y = s->y, *restrict a = s->a;
    const vt_sim_list *nb = &s->nb;
    const int *restrict nbj = nb->j, *restrict start = nb->start;
    const double *restrict shift = nb->shift, *restrict sum2 = nb->sum2;
    const unsigned char *restrict active = nb->active;
    for (int i = 0; i < n; i++) {
        const double xi = x[i], yi = y[i], ai = a[i];
        double fxi = 0, fyi = 0, tqi = 0, gxi = 0, gyi = 0, gti = 0;
        const int end = start[i + 1];
        for (int k = start[i]; k < end; k++) {
            const int j = nbj[k];
            const double dx = xi - x[j] - shift[k], dy = yi - y[j];
            const double r2 = dx * dx + dy * dy;
            if (!active[k] && r2 >= sum2[k])
                continue;
            pair_out o;
            if (!pair_force(s, L, i, k, dx, dy, &contacts, &o))
                continue;
            const double aj = a[j];
            fxi += o.fxv;
            fyi += o.fyv;
            tqi -= ai * o.ftv;
            gxi += o.gxv;
            gyi += o.gyv;
            gti -= ai * o.gtv;
            fx[j] -= o.fxv;
            fy[j] -= o.fyv;
            tq[j] -= aj * o.ftv;
            gx[j] -= o.gxv;
            gy[j] -= o.gyv;
            gt[j] -= aj * o.gtv;
        }
        fx[i] += fxi;
        fy[i] += fyi;
        tq[i] += tqi;
        gx[i] += gxi;
        gy[i] += gyi;
        gt[i] += gti;
    }
    return contacts;
}

/* A touching entry that is not an ongoing contact (it begins or ends), for the AVX2 kernel's
 * sums: pair_force's contributions in o = fxv, fyv, ftv, gxv, gyv, gtv. */
int vt_sim_pair_edge(vt_sim *s, int i, int k, int *contacts, double o[6])
{
    const law_consts L = law_of(s);
    const int j = s->nb.j[k];
    const double dx = s->x[i] - s->x[j] - s->nb.shift[k], dy = s->y[i] - s->y[j];
    pair_out po;
    if (!pair_force(s, &L, i, k, dx, dy, contacts, &po))
        return 0;
    o[0] = po.fxv;
    o[1] = po.fyv;
    o[2] = po.ftv;
    o[3] = po.gxv;
    o[4] = po.gyv;
    o[5] = po.gtv;
    return 1;
}

int vt_sim_pair_forces_scalar(vt_sim *s)
{
    const size_t bytes = (size_t)s->n * sizeof *s->fx;
    memset(s->fx, 0, bytes);
    memset(s->gx, 0, bytes);
    memset(s->tq, 0, bytes);
    memset(s->gt, 0, bytes);
    memcpy(s->fy, s->weight, bytes);
    memcpy(s->gy, s->weight, bytes);
    const law_consts L = law_of(s);
    return pair_forces_scalar(s, &L);
}

void vt_sim_part_edges(vt_sim *s, vt_sim_part *P)
{
    vt_sim_touch *t = &P->touch;
    for (int q = 0; q < t->nedge; q++) {
        const int c = t->edges[q];
        double o[6];
        t->edge_on[c] = (unsigned char)vt_sim_pair_edge(s, t->i[c], t->k[c], &P->contacts, o);
        if (t->edge_on[c]) {
            double *e = t->edge + 8 * c;
            e[0] = o[0];
            e[1] = o[1];
            e[2] = o[2];
            e[3] = 0.0;
            e[4] = o[3];
            e[5] = o[4];
            e[6] = o[5];
            e[7] = 0.0;
        }
    }
}

int vt_sim_wall_forces(vt_sim *s, vt_sim_part *P)
{
    if (!s->walls_on)
        return 0;
    const double ylo = s->plate_y, vlo = s->plate_v, yhi = ylo + s->box_h;
    int *idx = s->plate_idx + P->d0;
    unsigned char *which = s->plate_which + P->d0;
    const int m = vt_sim_plate_scan(s, P->d0, P->d1, idx, which);
    int contacts = 0;
    for (int k = 0; k < m; k++) {
        if (which[k] & 1)
            contacts += wall_contact(s, P, idx[k], +1, ylo, vlo);
        if (which[k] & 2)
            contacts += wall_contact(s, P, idx[k], -1, yhi, vlo);
    }
    return contacts;
}

void vt_sim_advance_clock(vt_sim *s)
{
    s->step++;
    /* A product, not a running sum, so sample times stay exact over 10⁶ steps. */
    s->t = s->drive_on ? (double)(s->step + s->step0) * s->dt : 0.0;
    plate_state(s, s->t, &s->plate_y, &s->plate_v);
}

void vt_sim_plate_from_clock(vt_sim *s)
{
    plate_state(s, s->t, &s->plate_y, &s->plate_v);
}

void vt_sim_get_clock(const vt_sim *s, double *t, double *plate_y, int *contacts)
{
    double vp;
    *t = s->t;
    plate_state(s, s->t, plate_y, &vp);
    *contacts = s->contacts;
}

void vt_sim_get_view(vt_sim *s, vt_sim_view *v)
{
    for (int i = 0; i < s->n; i++) {
        double x = s->x[i];
        /* fmod(x, w) is x itself on [0, w), the common case: skip the call. */
        if (!(x >= 0 && x < s->width)) {
            x = fmod(x, s->width);
            x = x < 0 ? x + s->width : x;
        }
        s->xw[i] = x;
    }
    v->n = s->n;
    v->x = s->xw;
    v->y = s->y;
    v->vx = s->vx;
    v->vy = s->vy;
    v->theta = s->th;
    v->omega = s->omega;
    v->radius = s->a;
    v->mass = s->m;
    v->t = s->t;
    v->step = s->step;
    v->clock_step = s->step + s->step0;
    plate_state(s, s->t, &v->plate_y, &v->plate_v);
    v->dt = s->dt;
    v->contacts = s->contacts;
    v->max_sink = s->max_sink;
    v->neighbor_builds = s->rebuilds;
    v->neighbor_candidates = s->candidates;
}
