/* Grid lists, seeds and run ids of `vtube sweep`. */
#include "sweep_grid.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int parse_num(const char *t, size_t len, double *v)
{
    char buf[64];
    if (len == 0 || len >= sizeof buf)
        return -1;
    memcpy(buf, t, len);
    buf[len] = '\0';
    char *end;
    errno = 0;
    *v = strtod(buf, &end);
    return (*end || errno == ERANGE || !isfinite(*v)) ? -1 : 0;
}

static int add_value(vt_sweep_list *l, double v)
{
    for (size_t i = 0; i < l->n; i++)
        if (l->v[i] == v)
            return 0;
    if (l->n >= sizeof l->v / sizeof l->v[0])
        return -1;
    l->v[l->n++] = v;
    return 0;
}

int vt_sweep_parse_list(const char *text, int integer, double lo, double hi, vt_sweep_list *l,
                        char *why, size_t why_size)
{
    l->n = 0;
    const char *p = text;
    if (!*p) {
        snprintf(why, why_size, "empty list");
        return -1;
    }
    while (1) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        double part[3];
        int np = 0;
        const char *q = p, *stop = p + len;
        while (np < 3) {
            const char *c = memchr(q, ':', (size_t)(stop - q));
            size_t l2 = c ? (size_t)(c - q) : (size_t)(stop - q);
            if (parse_num(q, l2, &part[np])) {
                snprintf(why, why_size, "'%.*s' is not a number", (int)l2, q);
                return -1;
            }
            np++;
            if (!c)
                break;
            q = c + 1;
            if (np == 3) {
                snprintf(why, why_size, "'%.*s': a range is a:b or a:b:step", (int)len, p);
                return -1;
            }
        }
        double a = part[0], b = np > 1 ? part[1] : part[0], step = np > 2 ? part[2] : 1.0;
        for (int i = 0; i < np; i++)
            if (integer && part[i] != floor(part[i])) {
                snprintf(why, why_size, "'%.*s': whole numbers only", (int)len, p);
                return -1;
            }
        if (!(step > 0) || b < a) {
            snprintf(why, why_size, "'%.*s': a range a:b:step needs a <= b and step > 0", (int)len,
                     p);
            return -1;
        }
        if ((b - a) / step > 4095) {
            snprintf(why, why_size, "'%.*s' has too many values", (int)len, p);
            return -1;
        }
        /* Count steps with a tolerance so that 2:3:0.1 ends at 3. */
        long nsteps = (long)floor((b - a) / step + 1e-9);
        for (long k = 0; k <= nsteps; k++) {
            double v = a + (double)k * step;
            if (!integer)
                v = round(v * 1e9) / 1e9; /* 0.1 steps print as 2.3, not 2.3000000000000003 */
            if (v < lo || v > hi) {
                snprintf(why, why_size, "%g is out of range [%g, %g]", v, lo, hi);
                return -1;
            }
            if (add_value(l, v)) {
                snprintf(why, why_size, "too many values");
                return -1;
            }
        }
        if (!end)
            break;
        p = end + 1;
    }
    return 0;
}

uint64_t vt_sweep_seed(uint64_t base, int k)
{
    return base + (uint64_t)(k - 1);
}

static void add_token(char *buf, size_t size, const char *fmt, double v)
{
    size_t n = strlen(buf);
    if (n + 1 >= size)
        return;
    buf[n] = '_';
    snprintf(buf + n + 1, size - n - 1, fmt, v);
}

static void add_flag(char *buf, size_t size, const char *flag)
{
    size_t n = strlen(buf);
    if (n + 1 < size)
        snprintf(buf + n, size - n, "_%s", flag);
}

void vt_sweep_run_id(const vt_sim_params *p, const vt_sim_params *d, char *buf, size_t size)
{
    if (p->n_particles > 0)
        snprintf(buf, size, "N%d_G%g_f%g_s%llu", p->n_particles, p->gamma, p->freq,
                 (unsigned long long)p->seed);
    else
        snprintf(buf, size, "H%d_G%g_f%g_s%llu", p->H, p->gamma, p->freq,
                 (unsigned long long)p->seed);
    /* Fixed order; %g keeps ids short and free of '/'. */
    if (p->cycles != d->cycles)
        add_token(buf, size, "c%g", p->cycles);
    if (p->transient != d->transient)
        add_token(buf, size, "tr%g", p->transient);
    if (p->samples_per_cycle != d->samples_per_cycle)
        add_token(buf, size, "spc%g", p->samples_per_cycle);
    if (p->frames_per_cycle != d->frames_per_cycle)
        add_token(buf, size, "fr%g", p->frames_per_cycle);
    if (p->frames_all != d->frames_all)
        add_flag(buf, size, "frall");
    if (p->dt != d->dt)
        add_token(buf, size, "dt%g", p->dt);
    if (p->width != d->width)
        add_token(buf, size, "w%g", p->width);
    if (p->kn != d->kn)
        add_token(buf, size, "kn%g", p->kn);
    if (p->ks != d->ks)
        add_token(buf, size, "ks%g", p->ks);
    if (p->restitution > 0 && p->restitution != d->restitution)
        add_token(buf, size, "e%g", p->restitution);
    else if (p->damping != d->damping)
        add_token(buf, size, "damp%g", p->damping);
    if (p->mu != d->mu)
        add_token(buf, size, "mu%g", p->mu);
    if (p->radius_mean != d->radius_mean)
        add_token(buf, size, "a%g", p->radius_mean);
    if (p->radius_sd != d->radius_sd)
        add_token(buf, size, "sd%g", p->radius_sd);
    if (p->radius_min != d->radius_min)
        add_token(buf, size, "amin%g", p->radius_min);
    if (p->radius_max != d->radius_max)
        add_token(buf, size, "amax%g", p->radius_max);
    if (p->density != d->density)
        add_token(buf, size, "rho%g", p->density);
    if (p->shear != d->shear)
        add_flag(buf, size, "trunc");
    if (p->settle_time_max != d->settle_time_max)
        add_token(buf, size, "st%g", p->settle_time_max);
    if (p->settle_speed != d->settle_speed)
        add_token(buf, size, "ss%g", p->settle_speed);
}

int vt_sweep_token_is_measurement(const char *t)
{
    static const char *const pre[] = {"c", "tr", "spc", "fr", "frall"};
    for (size_t i = 0; i < sizeof pre / sizeof pre[0]; i++) {
        size_t n = strlen(pre[i]);
        if (!strncmp(t, pre[i], n) && (t[n] == '\0' || (t[n] >= '0' && t[n] <= '9')))
            return 1;
    }
    return 0;
}
