/* Verlet neighbour list built from a cell grid, so the cost stays O(N) in wide boxes.
 *
 * A pair is listed when its gap is below the skin; the list is rebuilt before any unlisted pair
 * can touch (see vt_sim_neighbor_needs_rebuild). Each
 * row (pairs i < j of disk i) is sorted by j, which makes the force summation order, and with it
 * every result, a pure function of the state. Contact histories move from the old list to the new. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vt_engine.h"

/* Nearest-image offset of a separation along the periodic x. */
static inline double image_shift(double dx, double w)
{
    return w * nearbyint(dx / w);
}

int vt_sim_neighbor_needs_rebuild(const vt_sim *s)
{
    /* A pair's separation changed by |d_i − d_j| since the build, which is at most the diagonal of
     * the box bounding all displacements d (tracked by the drift). Unlisted pairs were a skin
     * apart, so no contact can start before that diagonal reaches the skin; a pile moving as a
     * whole never triggers a build. */
    return s->nb_stale || s->rebuilds == 0 || s->disp_diag2 >= s->skin * s->skin;
}

static int grow_int(int **p, int need, int *cap)
{
    if (need <= *cap)
        return 0;
    int nc = *cap ? *cap : 64;
    while (nc < need)
        nc *= 2;
    int *q = realloc(*p, (size_t)nc * sizeof **p);
    if (!q)
        return -1;
    *p = q;
    *cap = nc;
    return 0;
}

static int add_candidate(vt_sim *s, int *count, int p, int q)
{
    s->candidates++;
    int i = p < q ? p : q, j = p < q ? q : p;
    double dx = s->x[i] - s->x[j], dy = s->y[i] - s->y[j];
    dx -= image_shift(dx, s->width);
    double reach = s->a[i] + s->a[j] + s->skin;
    if (dx * dx + dy * dy >= reach * reach)
        return 0;
    if (*count >= s->tmp_cap) {
        int cap_i = s->tmp_cap, cap_j = s->tmp_cap;
        if (grow_int(&s->tmp_i, *count + 1, &cap_i) || grow_int(&s->tmp_j, *count + 1, &cap_j))
            return -1;
        s->tmp_cap = cap_i < cap_j ? cap_i : cap_j;
    }
    s->tmp_i[*count] = i;
    s->tmp_j[*count] = j;
    (*count)++;
    return 0;
}

vt_status vt_sim_neighbor_build(vt_sim *s, vt_err *err)
{
    const int n = s->n;
    const double w = s->width;
    const double rc = 2.0 * s->a_max + s->skin;
    /* Fewer than three cells across would make the ±1 stencil visit a cell twice. */
    int ncx = (int)floor(w / rc);
    if (ncx < 3)
        ncx = 1;
    double cw = w / ncx;
    double ymin = INFINITY, ymax = -INFINITY;
    for (int i = 0; i < n; i++) {
        if (s->y[i] < ymin)
            ymin = s->y[i];
        if (s->y[i] > ymax)
            ymax = s->y[i];
    }
    double ch = rc;
    long ncy = (long)floor((ymax - ymin) / ch) + 1;
    long max_cells = 4L * n + 64;
    if ((long)ncx * ncy > max_cells) {
        /* A spread-out system: taller cells keep the grid O(N) in memory. */
        ncy = max_cells / ncx;
        if (ncy < 1)
            ncy = 1;
        ch = (ymax - ymin) / (double)ncy * (1.0 + 1e-12) + 1e-300;
        if (ch < rc)
            ch = rc;
        ncy = (long)floor((ymax - ymin) / ch) + 1;
    }
    int ncell = (int)(ncx * ncy);
    if (grow_int(&s->cell_head, ncell, &s->cell_cap))
        return vt_err_set(err, VT_ENOMEM, "out of memory for the cell grid (%d cells)", ncell);
    if (!s->cell_next && !(s->cell_next = malloc((size_t)n * sizeof *s->cell_next)))
        return vt_err_set(err, VT_ENOMEM, "out of memory for the cell grid");
    for (int c = 0; c < ncell; c++)
        s->cell_head[c] = -1;
    for (int i = n - 1; i >= 0; i--) {
        double xm = fmod(s->x[i], w);
        int cx = (int)((xm < 0 ? xm + w : xm) / cw);
        if (cx >= ncx)
            cx = ncx - 1;
        int cy = (int)((s->y[i] - ymin) / ch);
        if (cy >= ncy)
            cy = (int)ncy - 1;
        int c = cy * ncx + cx;
        s->cell_next[i] = s->cell_head[c];
        s->cell_head[c] = i;
    }
    /* Half stencil: own cell, then right, and the three cells of the next row. */
    static const int stencil3[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    static const int stencil1[1][2] = {{0, 1}};
    const int (*st)[2] = ncx >= 3 ? stencil3 : stencil1;
    int nst = ncx >= 3 ? 4 : 1;
    int count = 0;
    for (int cy = 0; cy < ncy; cy++)
        for (int cx = 0; cx < ncx; cx++) {
            int c = cy * ncx + cx;
            for (int p = s->cell_head[c]; p >= 0; p = s->cell_next[p]) {
                for (int q = s->cell_next[p]; q >= 0; q = s->cell_next[q])
                    if (add_candidate(s, &count, p, q))
                        goto oom;
                for (int k = 0; k < nst; k++) {
                    int nx = cx + st[k][0], ny = cy + st[k][1];
                    if (ny >= ncy)
                        continue;
                    nx = (nx + ncx) % ncx;
                    for (int q = s->cell_head[ny * ncx + nx]; q >= 0; q = s->cell_next[q])
                        if (add_candidate(s, &count, p, q))
                            goto oom;
                }
            }
        }
    {
        /* The current list becomes the old one, whose histories the new entries inherit. */
        vt_sim_pair *tp = s->nb_old;
        s->nb_old = s->nb;
        s->nb = tp;
        int tc = s->nb_old_cap;
        s->nb_old_cap = s->nb_cap;
        s->nb_cap = tc;
        int *ts = s->nb_start_old;
        s->nb_start_old = s->nb_start;
        s->nb_start = ts;
        int have_old = s->rebuilds > 0 && !s->nb_stale;
        if (count > s->nb_cap) {
            int nc = s->nb_cap ? s->nb_cap : 64;
            while (nc < count)
                nc *= 2;
            vt_sim_pair *q = realloc(s->nb, (size_t)nc * sizeof *q);
            if (!q)
                goto oom;
            s->nb = q;
            s->nb_cap = nc;
        }
        memset(s->nb_start, 0, (size_t)(n + 1) * sizeof *s->nb_start);
        for (int k = 0; k < count; k++)
            s->nb_start[s->tmp_i[k] + 1]++;
        for (int i = 0; i < n; i++)
            s->nb_start[i + 1] += s->nb_start[i];
        /* Scatter with the row starts as fill cursors, then shift them back. */
        for (int k = 0; k < count; k++) {
            int i = s->tmp_i[k];
            int pos = s->nb_start[i]++;
            int j = s->tmp_j[k];
            s->nb[pos] = (vt_sim_pair){.j = j,
                                       .sum = s->a[i] + s->a[j],
                                       .me = s->m[i] * s->m[j] / (s->m[i] + s->m[j]),
                                       .shift = image_shift(s->x[i] - s->x[j], w)};
        }
        for (int i = n; i > 0; i--)
            s->nb_start[i] = s->nb_start[i - 1];
        s->nb_start[0] = 0;
        for (int i = 0; i < n; i++) {
            vt_sim_pair *row = s->nb + s->nb_start[i];
            int len = s->nb_start[i + 1] - s->nb_start[i];
            for (int a = 1; a < len; a++) {
                vt_sim_pair v = row[a];
                int b = a - 1;
                while (b >= 0 && row[b].j > v.j) {
                    row[b + 1] = row[b];
                    b--;
                }
                row[b + 1] = v;
            }
            if (!have_old)
                continue;
            const vt_sim_pair *old = s->nb_old + s->nb_start_old[i];
            int olen = s->nb_start_old[i + 1] - s->nb_start_old[i];
            for (int a = 0, b = 0; a < len && b < olen;) {
                if (row[a].j == old[b].j) {
                    double shift = row[a].shift;
                    row[a] = old[b];
                    row[a].shift = shift;
                    a++;
                    b++;
                } else if (row[a].j < old[b].j)
                    a++;
                else
                    b++;
            }
        }
    }
    memcpy(s->xb, s->x, (size_t)n * sizeof *s->x);
    memcpy(s->yb, s->y, (size_t)n * sizeof *s->y);
    s->disp_diag2 = 0;
    s->nb_stale = 0;
    s->rebuilds++;
    return VT_OK;
oom:
    return vt_err_set(err, VT_ENOMEM, "out of memory for the neighbour list");
}
