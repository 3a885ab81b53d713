/* Initial state: radii from a truncated Gaussian, a column placed without overlap, settling. */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>

#include "vt_engine.h"

/* Radii: Gaussian(mean, sd) redrawn until inside the truncation bounds; sd = 0 gives the mean. */
static vt_status draw_radii(const vt_sim_params *p, gsl_rng *rng, int n, double *a, vt_err *err)
{
    double lo, hi;
    vt_sim_radius_bounds(p, &lo, &hi);
    for (int i = 0; i < n; i++) {
        if (p->radius_sd == 0) {
            a[i] = p->radius_mean;
            continue;
        }
        int tries = 0;
        double r;
        do {
            r = p->radius_mean + gsl_ran_gaussian(rng, p->radius_sd);
            if (++tries > 100000)
                return vt_err_set(err, VT_EINVAL, "cannot draw radii within [%g, %g]", lo, hi);
        } while (r < lo || r > hi);
        a[i] = r;
    }
    return VT_OK;
}

/* A box of width 8 or more is filled in strips about VT_SIM_STRIP_WIDTH wide (at least that),
 * each with an equal share of the disks in consecutive indices: the threads' parts, which are
 * index ranges (vt_step.c), are then side by side, and the pairs that cross from one part to
 * another (whose cache lines move between cores every step) lie along a strip's edge, some tens of
 * them, instead of along a row across the whole box. Narrower boxes, the paper's tube among them,
 * are one strip. */
#define VT_SIM_STRIP_WIDTH 4.0

/* Disks i0 .. i1 − 1 in rows from x0 to x0 + w, left to right with a small random gap; a row ends
 * when the next disk would pass the strip's right edge (for a whole-width strip: touch the
 * periodic image of the first). Rows stack with their tallest disk's diameter plus a gap. */
static void place_strip(vt_sim *s, gsl_rng *rng, int i0, int i1, double x0, double w)
{
    const double gap = 0.05 * s->p.radius_mean;
    double row_y = s->y_rest; /* bottom of the current row, above the resting plate */
    double cursor = 0.0, row_h = 0.0;
    int row_first = i0;
    for (int i = i0; i < i1; i++) {
        double d = 2.0 * s->a[i];
        if (i > row_first && cursor + d + gap > w) {
            row_y += row_h + gap;
            cursor = 0.0;
            row_h = 0.0;
            row_first = i;
        }
        double jitter = gap * gsl_rng_uniform(rng);
        double x = x0 + cursor + jitter + s->a[i];
        cursor += d + gap;
        if (d > row_h)
            row_h = d;
        vt_sim_set_disk(s, i, x, row_y + gap + s->a[i], 0.0, 0.0, 0.0);
    }
}

static void place_column(vt_sim *s, gsl_rng *rng)
{
    /* At most one strip a disk (a width read from a file may be anything the checks allow). */
    const double fit = floor(s->width / VT_SIM_STRIP_WIDTH);
    const int strips = !(fit > 1) ? 1 : (fit < s->n ? (int)fit : s->n);
    const double w = s->width / strips;
    for (int k = 0; k < strips; k++)
        place_strip(s, rng, (int)((long)s->n * k / strips), (int)((long)s->n * (k + 1) / strips),
                    k * w, w);
}

vt_status vt_sim_create(vt_sim **out, const vt_sim_params *p, vt_err *err)
{
    *out = NULL;
    vt_status st = vt_sim_params_check(p, err);
    if (st != VT_OK)
        return st;
    int n = vt_sim_particle_count(p);
    if (n < 1)
        return vt_err_set(err, VT_EINVAL, "--H: %d layers give no disk", p->H);
    double *a = malloc((size_t)n * sizeof *a);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!a || !rng) {
        free(a);
        if (rng)
            gsl_rng_free(rng);
        return vt_err_set(err, VT_ENOMEM, "out of memory for %d disks", n);
    }
    gsl_rng_set(rng, (unsigned long)p->seed);
    st = draw_radii(p, rng, n, a, err);
    if (st == VT_OK)
        st = vt_sim_create_with_radii(out, p, n, a, err);
    if (st == VT_OK)
        place_column(*out, rng);
    free(a);
    gsl_rng_free(rng);
    return st;
}

void vt_sim_set_cancel(vt_sim *s, const atomic_int *flag)
{
    s->cancel = flag;
}

vt_status vt_sim_settle(vt_sim *s, double *t_settle, int *settled, vt_err *err)
{
    /* The plate rests at y_rest; settled when every disk is slower than settle_speed, checked every
     * 10 ms after at least 0.2 s (so a disk placed at rest does not count as settled at once). */
    vt_sim_set_drive(s, 0);
    const long check = (long)ceil(0.01 / s->dt);
    const long min_steps = (long)ceil(0.2 / s->dt);
    const long max_steps = (long)ceil(s->p.settle_time_max / s->dt);
    const double v2 = s->p.settle_speed * s->p.settle_speed;
    long k = 0;
    *settled = 0;
    while (k < max_steps) {
        vt_status st = vt_sim_step(s, err);
        if (st != VT_OK) {
            vt_err_prefix(err, "while settling: ");
            return st;
        }
        k++;
        if (k % check == 0 && s->cancel && atomic_load_explicit(s->cancel, memory_order_relaxed))
            return vt_err_set(err, VT_ECANCEL, "interrupted while settling");
        if (k >= min_steps && k % check == 0) {
            double vmax2 = 0;
            for (int i = 0; i < s->n; i++) {
                double v = s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i];
                if (v > vmax2)
                    vmax2 = v;
            }
            if (vmax2 < v2) {
                *settled = 1;
                break;
            }
        }
    }
    *t_settle = (double)k * s->dt;
    s->step = 0;
    return VT_OK;
}
