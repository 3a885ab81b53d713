/* The engine's state in a checkpoint: everything the future of a run depends on (vt_engine.h
 * marks it STATE), written as little-endian bytes and read back into an engine created from the
 * same parameters, so that a resumed run continues bit for bit. The neighbour list is saved
 * whole with the positions of its last build, so that the rebuild schedule, too, goes on as if
 * the run had never stopped. docs/formats.md gives the layout. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vt_engine.h"

/* Layout version of this section; a checkpoint of another layout is refused. */
#define STATE_VERSION 1u

static void put_hist(vt_le_writer *w, double ds, double fn, double ft, double vn)
{
    vt_le_put_f64(w, ds);
    vt_le_put_f64(w, fn);
    vt_le_put_f64(w, ft);
    vt_le_put_f64(w, vn);
}

vt_status vt_sim_state_save(const vt_sim *s, vt_le_writer *w, vt_err *err)
{
    const size_t n = (size_t)s->n;
    vt_le_put_u32(w, STATE_VERSION);
    vt_le_put_u32(w, (uint32_t)s->n);
    /* The radii identify the pile: a load checks them against the ones the seed draws. */
    vt_le_put_f64s(w, s->a, n);
    const double *arrays[] = {s->x,  s->y,  s->vx, s->vy, s->omega, s->th,
                              s->fx, s->fy, s->tq, s->xb, s->yb};
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
        vt_le_put_f64s(w, arrays[k], n);
    /* Per disk its plate contacts: which are on (bit 0 bottom, bit 1 top), then both histories
     * (zero when off). */
    for (size_t i = 0; i < n; i++) {
        vt_le_put_u32(w, s->wall_on[i]);
        const vt_sim_hist *lo = &s->wall_lo[i], *hi = &s->wall_hi[i];
        put_hist(w, lo->ds, lo->fn, lo->ft, lo->vn);
        put_hist(w, hi->ds, hi->fn, hi->ft, hi->vn);
    }
    /* The list (once built): its row starts, then each entry's partner, image shift, activity
     * and history. */
    int has_list = s->rebuilds > 0 && !s->nb_stale;
    int entries = has_list ? s->nb.start[s->n] : 0;
    vt_le_put_u32(w, (uint32_t)has_list);
    vt_le_put_u32(w, (uint32_t)entries);
    for (int i = 0; has_list && i <= s->n; i++)
        vt_le_put_u32(w, (uint32_t)s->nb.start[i]);
    for (int e = 0; e < entries; e++) {
        vt_le_put_u32(w, (uint32_t)s->nb.j[e]);
        vt_le_put_f64(w, s->nb.shift[e]);
        vt_le_put_u32(w, s->nb.active[e]);
        const vt_sim_hist *h = &s->nb.hist[e];
        put_hist(w, h->ds, h->fn, h->ft, h->vn);
    }
    /* The clock, the switches and the counters. */
    vt_le_put_f64(w, s->t);
    vt_le_put_u64(w, (uint64_t)s->step);
    uint32_t flags = (uint32_t)(s->drive_on | s->walls_on << 1 | s->forces_valid << 2 |
                                s->nb_stale << 3);
    vt_le_put_u32(w, flags);
    vt_le_put_u32(w, (uint32_t)s->contacts);
    vt_le_put_u64(w, (uint64_t)s->rebuilds);
    vt_le_put_u64(w, (uint64_t)s->candidates);
    vt_le_put_f64(w, s->max_sink);
    vt_le_put_f64(w, s->disp_diag2);
    vt_le_put_f64(w, s->bottom_f);
    vt_le_put_f64(w, s->bottom_impulse);
    vt_le_put_u32(w, (uint32_t)s->bottom_n);
    if (w->oom)
        return vt_err_set(err, VT_ENOMEM, "out of memory saving the engine state");
    return VT_OK;
}

static void get_hist(vt_le_reader *r, double *ds, double *fn, double *ft, double *vn)
{
    *ds = vt_le_get_f64(r);
    *fn = vt_le_get_f64(r);
    *ft = vt_le_get_f64(r);
    *vn = vt_le_get_f64(r);
}

static int all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

#define BAD(...) vt_err_set(err, VT_EFORMAT, __VA_ARGS__)

/* The disks and their plate contacts. */
static vt_status load_disks(vt_sim *s, vt_le_reader *r, vt_err *err)
{
    const size_t n = (size_t)s->n;
    for (size_t i = 0; i < n; i++) {
        double a = vt_le_get_f64(r);
        if (a != s->a[i])
            return BAD("engine state: disk %zu has radius %.17g, the parameters draw %.17g: the "
                       "checkpoint belongs to another run",
                       i, a, s->a[i]);
    }
    double *arrays[] = {s->x,  s->y,  s->vx, s->vy, s->omega, s->th,
                        s->fx, s->fy, s->tq, s->xb, s->yb};
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++) {
        vt_le_get_f64s(r, arrays[k], n);
        if (!r->short_read && !all_finite(arrays[k], n))
            return BAD("engine state: a non-finite position, velocity or force");
    }
    for (size_t i = 0; i < n; i++) {
        uint32_t on = vt_le_get_u32(r);
        vt_sim_hist *lo = &s->wall_lo[i], *hi = &s->wall_hi[i];
        get_hist(r, &lo->ds, &lo->fn, &lo->ft, &lo->vn);
        get_hist(r, &hi->ds, &hi->fn, &hi->ft, &hi->vn);
        if (on > 3 || !isfinite(lo->ds + lo->fn + lo->ft + lo->vn) ||
            !isfinite(hi->ds + hi->fn + hi->ft + hi->vn))
            return BAD("engine state: the plate contacts of disk %zu are corrupt", i);
        s->wall_on[i] = (unsigned char)on;
    }
    return VT_OK;
}

/* The neighbour list, checked entry by entry (rows increasing, partners above their row). */
static vt_status load_list(vt_sim *s, vt_le_reader *r, int *has_list, vt_err *err)
{
    const int n = s->n;
    uint32_t has = vt_le_get_u32(r), entries = vt_le_get_u32(r);
    if (has > 1 || (!has && entries) || entries > r->len - r->pos)
        return BAD("engine state: a list of %u entries for %d disks is corrupt", entries, n);
    *has_list = (int)has;
    if (!has)
        return VT_OK;
    vt_sim_list *L = &s->nb;
    if ((!L->start && !(L->start = vt_sim_alloc((size_t)n + 1, sizeof *L->start))) ||
        vt_sim_list_reserve(L, (int)entries))
        return vt_err_set(err, VT_ENOMEM, "out of memory for the neighbour list");
    for (int i = 0; i <= n; i++) {
        uint32_t v = vt_le_get_u32(r);
        if (v > entries || (i > 0 && (int)v < L->start[i - 1]) || (i == 0 && v != 0) ||
            (i == n && v != entries))
            return BAD("engine state: list row %d is corrupt", i);
        L->start[i] = (int)v;
    }
    for (int i = 0; i < n; i++)
        for (int e = L->start[i]; e < L->start[i + 1]; e++) {
            uint32_t j = vt_le_get_u32(r);
            double shift = vt_le_get_f64(r);
            uint32_t act = vt_le_get_u32(r);
            vt_sim_hist *h = &L->hist[e];
            get_hist(r, &h->ds, &h->fn, &h->ft, &h->vn);
            if (r->short_read)
                return BAD("engine state: cut inside the neighbour list");
            if (j <= (uint32_t)i || j >= (uint32_t)n || act > 1 || !isfinite(shift) ||
                !isfinite(h->ds + h->fn + h->ft + h->vn) ||
                (e > L->start[i] && (int)j <= L->j[e - 1]))
                return BAD("engine state: list entry %d is corrupt", e);
            L->i[e] = i;
            L->j[e] = (int)j;
            L->shift[e] = shift;
            L->active[e] = (unsigned char)act;
            const double sum = s->a[i] + s->a[j];
            L->sum2[e] = sum * sum;
            L->me[e] = s->m[i] * s->m[j] / (s->m[i] + s->m[j]);
        }
    for (int e = (int)entries; e < (int)entries + VT_SIM_LIST_PAD; e++) {
        L->i[e] = L->j[e] = 0;
        L->active[e] = 0;
        L->shift[e] = L->sum2[e] = L->me[e] = 0;
        L->hist[e] = (vt_sim_hist){0};
    }
    /* The threads' shares follow the list (no result depends on them). */
    if (vt_sim_partition(s))
        return vt_err_set(err, VT_ENOMEM, "out of memory for the threads' touches");
    return VT_OK;
}

vt_status vt_sim_state_load(vt_sim *s, vt_le_reader *r, vt_err *err)
{
    uint32_t version = vt_le_get_u32(r), n = vt_le_get_u32(r);
    if (version != STATE_VERSION)
        return BAD("engine state layout %u; this vtube reads layout %u", version, STATE_VERSION);
    if (n != (uint32_t)s->n)
        return BAD("engine state of %u disks; the parameters make %d", n, s->n);
    int has_list = 0;
    vt_status st = load_disks(s, r, err);
    if (st == VT_OK)
        st = load_list(s, r, &has_list, err);
    if (st != VT_OK)
        return st;
    s->t = vt_le_get_f64(r);
    s->step = (long)vt_le_get_u64(r);
    uint32_t flags = vt_le_get_u32(r);
    s->drive_on = (int)(flags & 1u);
    s->walls_on = (int)(flags >> 1 & 1u);
    s->forces_valid = (int)(flags >> 2 & 1u);
    s->nb_stale = (int)(flags >> 3 & 1u);
    s->contacts = (int)vt_le_get_u32(r);
    s->rebuilds = (long)vt_le_get_u64(r);
    s->candidates = (long)vt_le_get_u64(r);
    s->max_sink = vt_le_get_f64(r);
    s->disp_diag2 = vt_le_get_f64(r);
    s->bottom_f = vt_le_get_f64(r);
    s->bottom_impulse = vt_le_get_f64(r);
    s->bottom_n = (int)vt_le_get_u32(r);
    if (r->short_read)
        return BAD("engine state: the section ends early");
    if (r->pos != r->len)
        return BAD("engine state: %zu unexpected bytes at its end", r->len - r->pos);
    if (!isfinite(s->t) || s->step < 0 || flags > 15u || s->rebuilds < 0 || s->candidates < 0 ||
        !isfinite(s->max_sink) || !isfinite(s->disp_diag2) || s->contacts < 0 ||
        !isfinite(s->bottom_f) || !isfinite(s->bottom_impulse) || s->bottom_n < 0 ||
        s->bottom_n > s->n ||
        (has_list && s->rebuilds == 0))
        return BAD("engine state: the clock or the counters are corrupt");
    if (!has_list)
        s->nb_stale = 1; /* no list saved: build one before the next forces */
    /* The first forces after a load read the plate (its velocity in the dashpot). */
    vt_sim_plate_from_clock(s);
    return VT_OK;
}
