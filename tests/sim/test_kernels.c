/* The AVX2 force kernel and the 4-wide integrator against the scalar code. The kernel does per
 * contact the IEEE operations of the scalar law in the same order and sums in the same order, so
 * both must give the same bytes. Two engines with the same seed, one on each kernel, run the
 * phases of vt_sim_step side by side, and after every phase of every step their states are
 * compared: a divergence is reported at the kernel (candidates, select, ongoing, sum, drift,
 * kick) and the step where it first appears.
 *
 * Cases: both shear laws, an odd number of disks (the tail loops), a width-4 box (the 3×3 cell
 * stencil), and a pile that hits a lid (top-plate contacts). Each case also checks that what it
 * is meant to cover happened: contacts that begin and end, sliding contacts, lid contacts.
 *
 * Skipped (exit 77) on a CPU without AVX2, where both engines would run the scalar code; with
 * VT_REQUIRE_AVX2=1 (CI sets it where the CPU has AVX2) that is a failure instead. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "vt_engine.h"

typedef struct kcase {
    const char *name;
    int H, particles;
    double width, gamma, box_height;
    vt_sim_shear shear;
    long steps;
    int want_lid; /* the pile must touch the top plate */
} kcase;

/* What a case saw, to check that it covered what it is meant to. */
typedef struct coverage {
    long edges;   /* touching entries that were not ongoing (contacts that begin or end) */
    long sliding; /* ongoing pair contacts at the Coulomb limit */
    long lid;     /* disk–lid contacts */
    long builds;  /* neighbour-list builds */
} coverage;

static int bytes_differ(const void *a, const void *b, size_t n)
{
    return memcmp(a, b, n) != 0;
}

/* The predicted velocities of disk i: in the records with the AVX2 kernel, else in px, py. */
static void predicted(const vt_sim *s, int i, double *vx, double *vy)
{
    *vx = s->use_avx2 ? s->rec[8 * i + 2] : s->px[i];
    *vy = s->use_avx2 ? s->rec[8 * i + 3] : s->py[i];
}

/* The per-disk state and the totals; returns the name of the first array that differs. */
static const char *disks_differ(const vt_sim *a, const vt_sim *b)
{
    const size_t bytes = (size_t)a->n * sizeof(double);
    for (int i = 0; i < a->n; i++) {
        double ax, ay, bx, by;
        predicted(a, i, &ax, &ay);
        predicted(b, i, &bx, &by);
        if (bytes_differ(&ax, &bx, sizeof ax) || bytes_differ(&ay, &by, sizeof ay))
            return "predicted velocity";
    }
    struct {
        const char *name;
        const double *pa, *pb;
    } arr[] = {{"x", a->x, b->x},    {"y", a->y, b->y},    {"vx", a->vx, b->vx},
               {"vy", a->vy, b->vy}, {"omega", a->omega, b->omega},
               {"th", a->th, b->th}, {"fx", a->fx, b->fx}, {"fy", a->fy, b->fy},
               {"tq", a->tq, b->tq}, {"gx", a->gx, b->gx}, {"gy", a->gy, b->gy},
               {"gt", a->gt, b->gt}};
    for (size_t k = 0; k < sizeof arr / sizeof arr[0]; k++)
        if (bytes_differ(arr[k].pa, arr[k].pb, bytes))
            return arr[k].name;
    if (bytes_differ(a->wall_lo, b->wall_lo, (size_t)a->n * sizeof *a->wall_lo))
        return "bottom plate histories";
    if (bytes_differ(a->wall_hi, b->wall_hi, (size_t)a->n * sizeof *a->wall_hi))
        return "top plate histories";
    if (bytes_differ(a->wall_on, b->wall_on, (size_t)a->n))
        return "plate contacts";
    if (a->contacts != b->contacts)
        return "contact count";
    return NULL;
}

/* The neighbour lists, entry by entry. */
static const char *lists_differ(const vt_sim *a, const vt_sim *b)
{
    const vt_sim_list *la = &a->nb, *lb = &b->nb;
    if (bytes_differ(la->start, lb->start, (size_t)(a->n + 1) * sizeof(int)))
        return "row starts";
    const size_t ne = (size_t)la->start[a->n];
    if (bytes_differ(la->j, lb->j, ne * sizeof(int)) || bytes_differ(la->i, lb->i, ne * sizeof(int)))
        return "partners";
    if (bytes_differ(la->shift, lb->shift, ne * sizeof(double)) ||
        bytes_differ(la->sum2, lb->sum2, ne * sizeof(double)) ||
        bytes_differ(la->me, lb->me, ne * sizeof(double)))
        return "pair constants";
    if (bytes_differ(la->active, lb->active, ne) ||
        bytes_differ(la->hist, lb->hist, ne * sizeof(vt_sim_hist)))
        return "histories";
    if (a->rebuilds != b->rebuilds || a->candidates != b->candidates)
        return "build counters";
    return NULL;
}

#define DIVERGED(kc, step, kernel, what)                                                   \
    do {                                                                                   \
        CHECK(0, "%s: %s differs at step %ld (%s)", (kc)->name, kernel, step, what);       \
        return 0;                                                                          \
    } while (0)

/* The touch selection rule of vt_sim_kernel_avx2_select, computed here from the list: entry k
 * is selected when it was active or !(r² >= (a_i + a_j)²). Compares s->touch's first m. */
static const char *selection_differs(const vt_sim *s, int m)
{
    const vt_sim_list *L = &s->nb;
    const vt_sim_touch *t = &s->parts[0].touch;
    int c = 0;
    for (int i = 0; i < s->n; i++)
        for (int k = L->start[i]; k < L->start[i + 1]; k++) {
            const int j = L->j[k];
            const double dx = s->x[i] - s->x[j] - L->shift[k], dy = s->y[i] - s->y[j];
            const double r2 = dx * dx + dy * dy;
            if (!L->active[k] && r2 >= L->sum2[k])
                continue;
            if (c >= m || t->k[c] != k || t->i[c] != i || t->j[c] != j ||
                t->act[c] != L->active[k])
                return "selected entries";
            c++;
        }
    return c == m ? NULL : "number selected";
}

/* One step, phase by phase, of engine a (AVX2 kernel) and b (scalar), comparing after each. */
static int phased_step(const kcase *kc, vt_sim *a, vt_sim *b, long step, coverage *cov)
{
    vt_err err = {0};
    const char *what;
    vt_sim_drift(a);
    vt_sim_drift(b);
    if ((what = disks_differ(a, b)) || a->disp_diag2 != b->disp_diag2)
        DIVERGED(kc, step, "the drift (vt_integrate.c)", what ? what : "displacement box");
    vt_sim_advance_clock(a);
    vt_sim_advance_clock(b);
    const long builds = a->rebuilds;
    REQUIRE(vt_sim_neighbor_update(a, &err) == VT_OK, "%s", err.msg);
    REQUIRE(vt_sim_neighbor_update(b, &err) == VT_OK, "%s", err.msg);
    cov->builds += a->rebuilds - builds;
    if ((what = lists_differ(a, b)))
        DIVERGED(kc, step, "the neighbour build (candidates kernel)", what);

    vt_sim_part *P = &a->parts[0], *Pb = &b->parts[0];
    const vt_sim_touch *tc = &P->touch;
    const int m = vt_sim_kernel_avx2_select(a, P);
    if ((what = selection_differs(a, m)))
        DIVERGED(kc, step, "the select kernel", what);
    /* Which touches are ongoing: active and still overlapping (the scalar law's test). */
    unsigned char *want_on = malloc((size_t)m + 1);
    REQUIRE(want_on, "out of memory");
    for (int c = 0; c < m; c++) {
        const int k = tc->k[c], i = tc->i[c], j = tc->j[c];
        const double dx = a->x[i] - a->x[j] - a->nb.shift[k], dy = a->y[i] - a->y[j];
        want_on[c] = a->nb.active[k] && (a->a[i] + a->a[j]) - sqrt(dx * dx + dy * dy) > 0;
    }
    vt_sim_kernel_avx2_ongoing(a, P);
    const int cb = vt_sim_pair_forces_scalar(b);
    what = NULL;
    for (int c = 0; c < m && !what; c++) {
        const int k = tc->k[c];
        if (tc->ongoing[c] != want_on[c])
            what = "which contacts are ongoing";
        else if (want_on[c] && bytes_differ(&a->nb.hist[k], &b->nb.hist[k], sizeof(vt_sim_hist)))
            what = "an ongoing contact's new history";
        cov->edges += !want_on[c];
    }
    free(want_on);
    if (what)
        DIVERGED(kc, step, "the ongoing-contact kernel", what);
    /* One part: no touch has its partner in a later part. */
    P->contacts = 0;
    P->ncross = 0;
    vt_sim_part_edges(a, P);
    const int ca = P->contacts + vt_sim_kernel_avx2_sum(a, a->parts, 0);
    a->contacts = ca;
    b->contacts = cb;
    if ((what = disks_differ(a, b)) || (what = lists_differ(a, b)))
        DIVERGED(kc, step, "the sum kernel", what);

    P->nsink = Pb->nsink = 0;
    a->contacts += vt_sim_wall_forces(a, P);
    b->contacts += vt_sim_wall_forces(b, Pb);
    if ((what = disks_differ(a, b)) || P->nsink != Pb->nsink ||
        bytes_differ(P->sink, Pb->sink, 2 * (size_t)P->nsink * sizeof(double)))
        DIVERGED(kc, step, "the plate forces", what ? what : "plate overlaps");
    const int ea = vt_sim_kick(a), eb = vt_sim_kick(b);
    if ((what = disks_differ(a, b)) || ea != eb)
        DIVERGED(kc, step, "the second half-kick (vt_integrate.c)", what ? what : "escape test");
    REQUIRE(ea < 0, "%s: disk %d left the box at step %ld", kc->name, ea, step);

    for (int k = 0; k < a->nb.start[a->n]; k++)
        cov->sliding += a->nb.active[k] &&
                        fabs(a->nb.hist[k].ft) == a->mu * fabs(a->nb.hist[k].fn) &&
                        a->nb.hist[k].fn != 0;
    for (int i = 0; i < a->n; i++)
        cov->lid += (a->wall_on[i] & 2) != 0;
    return 1;
}

static void run_case(const kcase *kc)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.H = kc->H;
    p.n_particles = kc->particles;
    p.width = kc->width;
    p.gamma = kc->gamma;
    p.box_height = kc->box_height;
    p.shear = kc->shear;
    p.threads = 1;
    vt_sim *a, *b;
    vt_err err = {0};
    REQUIRE(vt_sim_create(&a, &p, &err) == VT_OK, "%s: %s", kc->name, err.msg);
    p.scalar_kernel = 1;
    REQUIRE(vt_sim_create(&b, &p, &err) == VT_OK, "%s: %s", kc->name, err.msg);
    REQUIRE(a->use_avx2 && !b->use_avx2, "%s: kernels %d and %d, expected AVX2 and scalar",
            kc->name, a->use_avx2, b->use_avx2);

    /* The first steps of settling phase by phase (the plate at rest), then vt_sim_settle. */
    coverage cov = {0};
    const char *what;
    long step = 0;
    REQUIRE(vt_sim_step(a, &err) == VT_OK && vt_sim_step(b, &err) == VT_OK, "%s: %s", kc->name,
            err.msg);
    CHECK(!(what = disks_differ(a, b)), "%s: the first step differs (%s)", kc->name, what);
    while (!what && ++step < 3000)
        if (!phased_step(kc, a, b, step, &cov))
            what = "a kernel";
    double ta = 0, tb = 0;
    int sa = 0, sb = 0;
    if (!what) {
        REQUIRE(vt_sim_settle(a, &ta, &sa, &err) == VT_OK, "%s: %s", kc->name, err.msg);
        REQUIRE(vt_sim_settle(b, &tb, &sb, &err) == VT_OK, "%s: %s", kc->name, err.msg);
        CHECK(sa && sb, "%s: the pile did not settle (%d, %d)", kc->name, sa, sb);
        CHECK(ta == tb, "%s: settling took %g s and %g s", kc->name, ta, tb);
        CHECK(!(what = disks_differ(a, b)), "%s: settled states differ (%s)", kc->name, what);
    }
    /* The drive, phase by phase. */
    if (!what) {
        vt_sim_set_drive(a, 1);
        vt_sim_set_drive(b, 1);
        REQUIRE(vt_sim_step(a, &err) == VT_OK && vt_sim_step(b, &err) == VT_OK, "%s: %s",
                kc->name, err.msg);
        CHECK(!(what = disks_differ(a, b)), "%s: the first driven step differs (%s)", kc->name,
              what);
    }
    for (step = 1; !what && step < kc->steps; step++)
        if (!phased_step(kc, a, b, step, &cov))
            what = "a kernel";
    /* And the whole step as vt_sim_step runs it. */
    for (int k = 0; k < 500 && !what; k++) {
        REQUIRE(vt_sim_step(a, &err) == VT_OK && vt_sim_step(b, &err) == VT_OK, "%s: %s",
                kc->name, err.msg);
        if ((what = disks_differ(a, b)) || (what = lists_differ(a, b)))
            CHECK(0, "%s: vt_sim_step differs at step %ld (%s)", kc->name, step + k, what);
    }
    printf("  %s: %d disks, settled in %g s, %ld driven steps, %ld builds, %ld contact edges, "
           "%ld sliding, %ld lid\n",
           kc->name, a->n, ta, step, cov.builds, cov.edges, cov.sliding, cov.lid);
    CHECK(what || (cov.edges > 0 && cov.sliding > 0 && cov.builds > 1),
          "%s: covered too little (edges %ld, sliding %ld, builds %ld)", kc->name, cov.edges,
          cov.sliding, cov.builds);
    CHECK(what || !kc->want_lid || cov.lid > 0, "%s: the pile never touched the lid", kc->name);
    CHECK(kc->want_lid || cov.lid == 0, "%s: touched a lid 10^4 cm away", kc->name);
    vt_sim_free(a);
    vt_sim_free(b);
}

int main(void)
{
    if (!vt_sim_kernel_avx2_supported()) {
        const char *req = getenv("VT_REQUIRE_AVX2");
        if (req && strcmp(req, "1") == 0) {
            fprintf(stderr, "test_kernels: VT_REQUIRE_AVX2=1 but this CPU has no AVX2\n");
            return 1;
        }
        printf("test_kernels: skipped (no AVX2 here: both kernels would be the scalar code)\n");
        return 77;
    }
    static const kcase cases[] = {
        {"H = 12, literal", 12, 0, 1.0, 2.0, 1e4, VT_SIM_SHEAR_LITERAL, 20000, 0},
        {"62 disks, truncate", 0, 62, 1.0, 2.0, 1e4, VT_SIM_SHEAR_TRUNCATE, 20000, 0},
        {"97 disks, width 4, truncate", 0, 97, 4.0, 2.5, 1e4, VT_SIM_SHEAR_TRUNCATE, 8000, 0},
        {"41 disks under a lid, literal", 0, 41, 1.0, 3.0, 3.2, VT_SIM_SHEAR_LITERAL, 10000, 1},
        {"43 disks under a lid, truncate", 0, 43, 1.0, 3.0, 3.2, VT_SIM_SHEAR_TRUNCATE, 10000, 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        run_case(&cases[k]);
    return check_done("test_kernels");
}
