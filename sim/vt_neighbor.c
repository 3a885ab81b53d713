/* Verlet neighbour list built from a cell grid, so the cost stays O(N) in wide boxes.
 *
 * A pair is listed when its gap is below the skin; the list is rebuilt before any unlisted pair
 * can touch (see vt_sim_neighbor_needs_rebuild). Each row (pairs i < j of disk i) is sorted by j,
 * which makes the force summation order, and with it every result, a pure function of the state.
 * Contact histories move from the old list to the new.
 *
 * Which pairs near the skin's edge get listed does not change any result (a listed pair that does
 * not overlap contributes nothing), so the candidate test works on x wrapped once per build; only
 * the image shift stored for the force loop is computed from the unwrapped positions. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vt_engine.h"
#include "vt_prof.h"

/* nearbyint(q) for the pairs of the list, without a libm call: |q| is far from 2^63, and a tie
 * (a pair exactly half a width apart) is never listed because every reach is below width / 2.
 * copysign keeps nearbyint's −0 for small negative q, so the shifts are bit for bit the same. */
static inline double nearest_int(double q)
{
    double t = (double)(long long)q;
    double d = q - t; /* exact */
    if (d > 0.5)
        t += 1.0;
    else if (d < -0.5)
        t -= 1.0;
    return copysign(t, q);
}

/* x wrapped into [0, w): any nearby value will do for the candidate test (see above). */
static inline double wrap(double x, double w, double inv_w)
{
    double k = (double)(long long)(x * inv_w);
    double r = x - w * k;
    if (r < 0)
        r += w;
    if (r >= w)
        r -= w;
    return r;
}

int vt_sim_neighbor_needs_rebuild(const vt_sim *s, double disp_diag2)
{
    /* A pair's separation changed by |d_i − d_j| since the build, which is at most the diagonal of
     * the box bounding all displacements d (tracked by the drift). Unlisted pairs were a skin
     * apart, so no contact can start before that diagonal reaches the skin; a pile moving as a
     * whole never triggers a build. */
    return s->nb_stale || s->rebuilds == 0 || disp_diag2 >= s->skin * s->skin;
}

/* Room for need ints in *p (contents kept), growing by doubling. */
static int grow_int(int **p, int need, int *cap)
{
    if (need <= *cap)
        return 0;
    int nc = *cap ? *cap : 64;
    while (nc < need)
        nc *= 2;
    int *q = vt_sim_alloc((size_t)nc, sizeof **p);
    if (!q)
        return -1;
    if (*p)
        memcpy(q, *p, (size_t)*cap * sizeof **p);
    free(*p);
    *p = q;
    *cap = nc;
    return 0;
}

/* A fresh aligned array for *p (contents not kept). */
static int renew(void **p, size_t n, size_t size)
{
    void *q = vt_sim_alloc(n, size);
    if (!q)
        return -1;
    free(*p);
    *p = q;
    return 0;
}

void vt_sim_list_free(vt_sim_list *l)
{
    free(l->start);
    free(l->i);
    free(l->j);
    free(l->active);
    double **d[] = {&l->shift, &l->sum2, &l->me};
    for (size_t k = 0; k < sizeof d / sizeof d[0]; k++)
        free(*d[k]);
    free(l->hist);
    memset(l, 0, sizeof *l);
}

/* Room for `need` entries (and the padding) in every array of the list (contents are not kept). */
int vt_sim_list_reserve(vt_sim_list *l, int need)
{
    if (l->j && need <= l->cap)
        return 0;
    int nc = l->cap ? l->cap : 64;
    while (nc < need)
        nc *= 2;
    size_t un = (size_t)nc + VT_SIM_LIST_PAD;
    if (renew((void **)&l->j, un, sizeof *l->j) || renew((void **)&l->i, un, sizeof *l->i) ||
        renew((void **)&l->active, un, 1) || renew((void **)&l->shift, un, sizeof(double)) ||
        renew((void **)&l->sum2, un, sizeof(double)) ||
        renew((void **)&l->me, un, sizeof(double)) || renew((void **)&l->hist, un, sizeof *l->hist))
        return -1;
    l->cap = nc;
    return 0;
}

typedef vt_sim_grid grid;

/* Cells at least the largest reach (2 a_max + skin) on a side, so that a disk's partners are in
 * its own or the 8 neighbouring cells, and never more than 4n + 64 of them; the disks' heights
 * span ymin .. ymax. */
static grid grid_layout(const vt_sim *s, double ymin, double ymax)
{
    const int n = s->n;
    const double w = s->width, rc = 2.0 * s->a_max + s->skin;
    grid g;
    /* Fewer than three cells across would make the ±1 stencil visit a cell twice. */
    g.ncx = (int)floor(w / rc);
    if (g.ncx < 3)
        g.ncx = 1;
    g.cw = w / g.ncx;
    g.ymin = ymin;
    g.ch = rc;
    long ncy = (long)floor((ymax - ymin) / g.ch) + 1;
    long max_cells = 4L * n + 64;
    if ((long)g.ncx * ncy > max_cells) {
        /* A spread-out system: taller cells keep the grid O(N) in memory. */
        ncy = max_cells / g.ncx;
        if (ncy < 1)
            ncy = 1;
        g.ch = (ymax - ymin) / (double)ncy * (1.0 + 1e-12) + 1e-300;
        if (g.ch < rc)
            g.ch = rc;
        ncy = (long)floor((ymax - ymin) / g.ch) + 1;
    }
    g.ncy = (int)ncy;
    g.ncell = (int)(g.ncx * ncy);
    return g;
}

/* The disks sorted by cell (counting sort, stable in the disk index) into contiguous arrays, so
 * that a cell's candidates are an index range (tested 4 at a time with AVX2): cell c holds the
 * sorted disks cell_start[c] .. cell_start[c + 1] − 1, with wrapped x, y and radius in
 * cell_xya. A team sorts in three passes, each thread on the disks of its part (its cells are
 * mostly its own in a box of strips, so few lines move between the cores; one thread alone takes
 * all disks, whatever the parts): 1. each disk's cell and the part's count per cell; 2. (thread
 * 0) the cell starts, and in each cell the slots of part 0's disks, then part 1's, ...: the
 * order of the disk indices; 3. the part's disks into their slots. */
static void cell_count(vt_sim *s, const grid *g, vt_sim_part *P, int i0, int i1)
{
    const double *restrict x = s->x, *restrict y = s->y;
    int *restrict cof = s->cell_of, *restrict cnt = P->cellpos;
    memset(cnt, 0, (size_t)g->ncell * sizeof *cnt);
    const double w = s->width, inv_cw = 1.0 / g->cw, inv_ch = 1.0 / g->ch, inv_w = 1.0 / w;
    for (int i = i0; i < i1; i++) {
        int cx = (int)(wrap(x[i], w, inv_w) * inv_cw);
        if (cx >= g->ncx)
            cx = g->ncx - 1;
        int cy = (int)((y[i] - g->ymin) * inv_ch);
        if (cy >= g->ncy)
            cy = g->ncy - 1;
        cof[i] = cx * g->ncy + cy;
        cnt[cof[i]]++;
    }
}

static void cell_starts(vt_sim *s, const grid *g, int nt)
{
    int *restrict cstart = s->cell_start;
    int o = 0;
    for (int c = 0; c < g->ncell; c++) {
        cstart[c] = o;
        for (int t = 0; t < nt; t++) {
            int *pos = s->parts[t].cellpos;
            const int k = pos[c];
            pos[c] = o; /* the part's fill cursor in the cell */
            o += k;
        }
    }
    cstart[g->ncell] = cstart[g->ncell + 1] = o;
}

static void cell_fill(vt_sim *s, vt_sim_part *P, int i0, int i1)
{
    const int n = s->n, pad = VT_SIM_LIST_PAD;
    const double *restrict x = s->x, *restrict y = s->y, *restrict a = s->a;
    const int *restrict cof = s->cell_of;
    int *restrict cur = P->cellpos, *restrict cdisk = s->cell_disk;
    double *restrict sx = s->cell_xya, *restrict sy = sx + n + pad, *restrict sa = sy + n + pad;
    const double w = s->width, inv_w = 1.0 / w;
    for (int i = i0; i < i1; i++) {
        const int u = cur[cof[i]]++;
        cdisk[u] = i;
        sx[u] = wrap(x[i], w, inv_w);
        sy[u] = y[i];
        sa[u] = a[i];
    }
}

/* The index ranges of sorted disks that a disk of cell (cx, cy) is tested against, besides the
 * rest of its own cell: the cell above it and the three of the next column (a half stencil).
 * Cells are numbered column by column (c = cx ncy + cy), so the cell above continues the own
 * range and the next column's three are one range; and the threads' cells (equal counts of
 * disks, in cell order) are columns side by side, as their parts are in a box filled in strips
 * (vt_setup.c): the pairs a thread finds mostly belong to its own rows. *own_end: where the
 * own-cell range ends; next: the next column's range (empty in a grid one cell wide). */
static void stencil_ranges(const grid *g, const int *cstart, int cx, int cy, int *own_end,
                           int next[2])
{
    const int ncy = g->ncy, c = cx * ncy + cy;
    *own_end = cstart[c + (cy + 1 < ncy ? 2 : 1)];
    if (g->ncx == 1) {
        next[0] = next[1] = 0;
        return;
    }
    const int col = (cx + 1 == g->ncx ? 0 : cx + 1) * ncy;
    next[0] = cstart[col + (cy > 0 ? cy - 1 : 0)];
    next[1] = cstart[col + (cy + 1 < ncy ? cy + 2 : ncy)];
}

/* Candidates among the sorted disks v0 .. v1 − 1 for disk p at (xp, yp) with reach ap − a_v,
 * appended to ti, tj; returns how many. */
static int test_range(const vt_sim *s, const double *restrict sx, const double *restrict sy,
                      const double *restrict sa, const int *restrict cdisk, int v0, int v1,
                      double xp, double yp, double ap, int p, int *restrict ti, int *restrict tj)
{
    const double w = s->width;
    if (s->use_avx2)
        return vt_sim_kernel_avx2_candidates(sx, sy, sa, cdisk, v0, v1, xp, yp, ap, w, p, ti, tj);
    /* Branch-free: every candidate is written, and kept by advancing count (half of them are
     * rejected, in no predictable pattern). */
    int count = 0;
    for (int v = v0; v < v1; v++) {
        /* Both x in [0, w): the nearest image is |dx| or w − |dx|. */
        double dx = fabs(xp - sx[v]), dy = yp - sy[v];
        dx = dx < w - dx ? dx : w - dx;
        double reach = ap + sa[v];
        ti[count] = p;
        tj[count] = cdisk[v];
        count += dx * dx + dy * dy < reach * reach;
    }
    return count;
}

/* The pairs within reach (gap below the skin) of the disks of cells c0 .. c1 − 1 into the
 * part's candidates, in no particular order: each sorted disk against the rest of its cell,
 * then the cell above it and the three of the next column (a half stencil). Returns their
 * number, or −1 when out of memory. */
static int find_candidates(const vt_sim *s, const grid *g, vt_sim_part *P, int c0, int c1)
{
    const int n = s->n, pad = VT_SIM_LIST_PAD;
    const int *restrict cstart = s->cell_start, *restrict cdisk = s->cell_disk;
    const double *restrict sx = s->cell_xya, *restrict sy = sx + n + pad, *restrict sa = sy + n + pad;
    const double skin = s->skin;
    int count = 0;
    long tested = 0;
    for (int c = c0; c < c1; c++) {
        if (cstart[c + 1] == cstart[c])
            continue;
        const int cx = c / g->ncy, cy = c - cx * g->ncy;
        int next[2], own_end;
        stencil_ranges(g, cstart, cx, cy, &own_end, next);
        for (int u = cstart[c]; u < cstart[c + 1]; u++) {
            /* Room for u against every disk (and 4 lanes), so the tests need no branch. */
            if (count + n + pad > P->cand_cap) {
                int cap_i = P->cand_cap, cap_j = P->cand_cap;
                if (grow_int(&P->cand_i, count + n + pad, &cap_i) ||
                    grow_int(&P->cand_j, count + n + pad, &cap_j))
                    return -1;
                P->cand_cap = cap_i < cap_j ? cap_i : cap_j;
            }
            int *restrict ti = P->cand_i, *restrict tj = P->cand_j;
            const int p = cdisk[u];
            const double xp = sx[u], yp = sy[u], ap = sa[u] + skin;
            if (own_end > u + 1) {
                tested += own_end - (u + 1);
                count += test_range(s, sx, sy, sa, cdisk, u + 1, own_end, xp, yp, ap, p,
                                    ti + count, tj + count);
            }
            if (next[1] > next[0]) {
                tested += next[1] - next[0];
                count += test_range(s, sx, sy, sa, cdisk, next[0], next[1], xp, yp, ap, p,
                                    ti + count, tj + count);
            }
        }
    }
    P->tested = tested;
    P->ncand = count;
    return count;
}

/* The part's candidates as pairs i < j, counted by row i in P->rowpos. */
static void count_rows(const vt_sim *s, vt_sim_part *P)
{
    int *restrict ti = P->cand_i, *restrict tj = P->cand_j, *restrict cnt = P->rowpos;
    memset(cnt, 0, (size_t)(s->n + 1) * sizeof *cnt);
    for (int k = 0; k < P->ncand; k++) {
        const int p = ti[k], q = tj[k];
        ti[k] = p < q ? p : q;
        tj[k] = p < q ? q : p;
        cnt[ti[k]]++;
    }
}

/* The row starts of list L from every part's counts, and each part's fill cursor in each row
 * (rows take the parts' candidates in part order; the order within a row does not matter, it
 * is sorted afterwards). */
static void row_starts(vt_sim *s, vt_sim_list *L, int nt)
{
    const int n = s->n;
    L->start[0] = 0;
    for (int r = 0; r < n; r++) {
        int o = L->start[r];
        for (int t = 0; t < nt; t++) {
            const int c = s->parts[t].rowpos[r];
            s->parts[t].rowpos[r] = o;
            o += c;
        }
        L->start[r + 1] = o;
    }
}

/* The part's candidates into their rows. */
static void scatter_rows(vt_sim_part *P, vt_sim_list *L)
{
    const int *restrict ti = P->cand_i, *restrict tj = P->cand_j;
    int *restrict cur = P->rowpos, *restrict li = L->i, *restrict lj = L->j;
    for (int k = 0; k < P->ncand; k++) {
        const int e = cur[ti[k]]++;
        li[e] = ti[k];
        lj[e] = tj[k];
    }
}

/* Compare-exchange without a branch: v[a] ≤ v[b] afterwards. */
static inline void cswap(int *v, int a, int b)
{
    const int x = v[a], y = v[b];
    v[a] = x < y ? x : y;
    v[b] = x < y ? y : x;
}

/* A row of up to 8 entries sorted by a fixed network of compare-exchanges (Knuth, TAOCP 5.3.4;
 * each checked on all n^n inputs), longer ones by insertion: an insertion sort's branches
 * mispredict about once an entry, in no pattern. */
static void sort_row(int *v, int len)
{
    switch (len) {
    case 0:
    case 1:
        return;
    case 2:
        cswap(v, 0, 1);
        return;
    case 3:
        cswap(v, 0, 1); cswap(v, 1, 2); cswap(v, 0, 1);
        return;
    case 4:
        cswap(v, 0, 1); cswap(v, 2, 3); cswap(v, 0, 2); cswap(v, 1, 3);
        cswap(v, 1, 2);
        return;
    case 5:
        cswap(v, 0, 1); cswap(v, 3, 4); cswap(v, 2, 4); cswap(v, 2, 3);
        cswap(v, 0, 3); cswap(v, 0, 2); cswap(v, 1, 4); cswap(v, 1, 3);
        cswap(v, 1, 2);
        return;
    case 6:
        cswap(v, 0, 5); cswap(v, 1, 3); cswap(v, 2, 4); cswap(v, 1, 2);
        cswap(v, 3, 4); cswap(v, 0, 3); cswap(v, 2, 5); cswap(v, 0, 1);
        cswap(v, 2, 3); cswap(v, 4, 5); cswap(v, 1, 2); cswap(v, 3, 4);
        return;
    case 7: /* Batcher's odd–even merge sort of 8 without the comparators of the 8th */
        cswap(v, 0, 1); cswap(v, 2, 3); cswap(v, 4, 5); cswap(v, 0, 2);
        cswap(v, 1, 3); cswap(v, 4, 6); cswap(v, 1, 2); cswap(v, 5, 6);
        cswap(v, 0, 4); cswap(v, 1, 5); cswap(v, 2, 6); cswap(v, 2, 4);
        cswap(v, 3, 5); cswap(v, 1, 2); cswap(v, 3, 4); cswap(v, 5, 6);
        return;
    case 8: /* Batcher's odd–even merge sort */
        cswap(v, 0, 1); cswap(v, 2, 3); cswap(v, 4, 5); cswap(v, 6, 7);
        cswap(v, 0, 2); cswap(v, 1, 3); cswap(v, 4, 6); cswap(v, 5, 7);
        cswap(v, 1, 2); cswap(v, 5, 6); cswap(v, 0, 4); cswap(v, 1, 5);
        cswap(v, 2, 6); cswap(v, 3, 7); cswap(v, 2, 4); cswap(v, 3, 5);
        cswap(v, 1, 2); cswap(v, 3, 4); cswap(v, 5, 6);
        return;
    }
    for (int e = 1; e < len; e++) {
        int x = v[e], b = e - 1;
        while (b >= 0 && v[b] > x) {
            v[b + 1] = v[b];
            b--;
        }
        v[b + 1] = x;
    }
}

/* Rows r0 .. r1 − 1 sorted by j. */
static void sort_rows(vt_sim_list *L, int r0, int r1)
{
    for (int i = r0; i < r1; i++)
        sort_row(L->j + L->start[i], L->start[i + 1] - L->start[i]);
}

/* A pair (i, j) of a list as one key, in the list's order (rows by i, each by j). */
static inline long long pair_key(int i, int j)
{
    return (long long)i << 32 | (unsigned)j;
}

/* Whether entries e .. e+3 of L are entries b .. b+3 of O: the same four pairs in a row. */
static inline int same_four(const int *restrict li, const int *restrict lj, const int *restrict oi,
                            const int *restrict oj, int e, int b)
{
    int same = 1;
    for (int k = 0; k < 4; k++)
        same &= (li[e + k] == oi[b + k]) & (lj[e + k] == oj[b + k]);
    return same;
}

/* The per-entry values of rows r0 .. r1 − 1 of list L (whose i and j are set): sums of radii
 * and, for a pair that the old list O held (when have_old), its effective mass, image shift,
 * state and history; new pairs start inactive. One merge of the two lists' entries in their
 * order, over the rows together (a loop per row mispredicts its end, rows being short); most
 * pairs stay listed from one build to the next, so four entries that continue the old list
 * are copied at once. */
static void list_inherit(const vt_sim *s, vt_sim_list *L, const vt_sim_list *O, int have_old,
                         int r0, int r1)
{
    const double w = s->width;
    const double *restrict x = s->x, *restrict a = s->a, *restrict m = s->m;
    const int *restrict li = L->i, *restrict lj = L->j, *restrict oi = O->i, *restrict oj = O->j;
    /* Restrict locals: through L and O every store would reload the arrays' pointers. */
    double *restrict sum2 = L->sum2, *restrict me = L->me, *restrict shift = L->shift;
    unsigned char *restrict active = L->active;
    vt_sim_hist *restrict hist = L->hist;
    const double *restrict osum2 = O->sum2, *restrict ome = O->me, *restrict oshift = O->shift;
    const unsigned char *restrict oactive = O->active;
    const vt_sim_hist *restrict ohist = O->hist;
    int b = have_old ? O->start[r0] : 0; /* the old entries before b are passed */
    const int b1 = have_old ? O->start[r1] : 0;
    const int e1 = L->start[r1];
    int e = L->start[r0];
    while (e < e1) {
        if (e + 4 <= e1 && b + 4 <= b1 && same_four(li, lj, oi, oj, e, b)) {
            /* Listed before: the sums and m_e are the same functions of (i, j), and the image
             * is the same, since the pair stayed within reach < width / 2 of it (its
             * separation moved by less than a skin since the last build). No division. */
            memcpy(sum2 + e, osum2 + b, 4 * sizeof *sum2);
            memcpy(me + e, ome + b, 4 * sizeof *me);
            memcpy(shift + e, oshift + b, 4 * sizeof *shift);
            memcpy(active + e, oactive + b, 4 * sizeof *active);
            memcpy(hist + e, ohist + b, 4 * sizeof *hist);
            e += 4;
            b += 4;
            continue;
        }
        /* One entry: the old entries before it passed, then it is the next old one or new. */
        const int i = li[e], j = lj[e];
        const long long key = pair_key(i, j);
        while (b < b1 && pair_key(oi[b], oj[b]) < key)
            b++;
        if (b < b1 && pair_key(oi[b], oj[b]) == key) {
            sum2[e] = osum2[b];
            me[e] = ome[b];
            shift[e] = oshift[b];
            active[e] = oactive[b];
            hist[e] = ohist[b];
            b++;
        } else {
            const double sum = a[i] + a[j];
            sum2[e] = sum * sum;
            me[e] = m[i] * m[j] / (m[i] + m[j]);
            shift[e] = w * nearest_int((x[i] - x[j]) / w);
            active[e] = 0;
            hist[e] = (vt_sim_hist){0};
        }
        e++;
    }
}

/* Padding entries: disk 0 against itself at no distance, inactive, never selected. */
static void list_pad(vt_sim_list *L, int count)
{
    for (int e = count; e < count + VT_SIM_LIST_PAD; e++) {
        L->i[e] = L->j[e] = 0;
        L->active[e] = 0;
        L->shift[e] = L->sum2[e] = L->me[e] = 0;
        L->hist[e] = (vt_sim_hist){0};
    }
}

/* A failure in one thread of the build, reported once; every thread leaves at the next
 * check. */
static void build_fail(vt_sim *s, vt_err *err, const char *what)
{
    if (atomic_exchange(&s->build_fail, 1) == 0)
        vt_err_set(err, VT_ENOMEM, "out of memory for %s", what);
}

/* Between the phases: every thread has finished the last one. Returns 1 when one failed. */
static int build_sync(vt_sim *s, int t, int nt)
{
    if (nt > 1)
        vt_sim_sync(s, t);
    return atomic_load(&s->build_fail) != 0;
}

/* Phase 1 of the build, by thread t of nt: the cell grid for heights yr, the disks sorted into
 * cells (cell_count, cell_starts, cell_fill), and each thread's cells (about equal in disks).
 * Returns 1 when a thread ran out of memory. */
static int build_cells(vt_sim *s, int t, int nt, const double yr[2], vt_err *err)
{
    vt_sim_part *P = &s->parts[t];
    const int n = s->n;
    if (t == 0) {
        s->grid = grid_layout(s, yr[0], yr[1]);
        if (grow_int(&s->cell_start, s->grid.ncell + 2, &s->cell_cap))
            build_fail(s, err, "the cell grid");
    }
    if (build_sync(s, t, nt))
        return 1;
    /* The disks this thread sorts: its part's, or all when it builds alone. */
    const int i0 = nt > 1 ? P->d0 : 0, i1 = nt > 1 ? P->d1 : n;
    if (grow_int(&P->cellpos, s->grid.ncell + 2, &P->cellpos_cap))
        build_fail(s, err, "the cell grid");
    else
        cell_count(s, &s->grid, P, i0, i1);
    if (build_sync(s, t, nt))
        return 1;
    if (t == 0) {
        cell_starts(s, &s->grid, nt);
        int c = 0;
        for (int u = 0; u < nt; u++) {
            s->parts[u].c0 = c;
            const int want = (int)((long)n * (u + 1) / nt);
            while (c < s->grid.ncell && (u == nt - 1 || s->cell_start[c + 1] <= want))
                c++;
            s->parts[u].c1 = c;
        }
    }
    if (nt > 1)
        vt_sim_sync(s, t);
    cell_fill(s, P, i0, i1);
    return build_sync(s, t, nt);
}

vt_status vt_sim_neighbor_build_team(vt_sim *s, int t, int nt, const double yr[2], vt_err *err)
{
    vt_sim_part *P = &s->parts[t];
    const int n = s->n;
    /* 1. The cell grid, the disks sorted into cells, the cells of each thread. */
    VT_PROF_PHASE(VT_PROF_BUILD_GRID);
    if (build_cells(s, t, nt, yr, err))
        return VT_ENOMEM;
    /* 2. Candidates of the own cells, as pairs counted by row. */
    VT_PROF_PHASE(VT_PROF_BUILD_CAND);
    if (!P->rowpos && !(P->rowpos = vt_sim_alloc((size_t)n + 1, sizeof *P->rowpos)))
        build_fail(s, err, "the neighbour rows");
    else if (find_candidates(s, &s->grid, P, P->c0, P->c1) < 0)
        build_fail(s, err, "the neighbour candidates");
    else
        count_rows(s, P);
    if (build_sync(s, t, nt))
        return VT_ENOMEM;
    /* 3. The current list becomes the old one, whose histories the new entries inherit; the row
     * starts; the threads' new parts. */
    vt_sim_list *L = &s->nb;
    VT_PROF_PHASE(VT_PROF_BUILD_STARTS);
    if (t == 0) {
        const vt_sim_list tl = s->nb_old;
        s->nb_old = s->nb;
        s->nb = tl;
        int count = 0;
        for (int u = 0; u < nt; u++) {
            count += s->parts[u].ncand;
            s->candidates += s->parts[u].tested;
        }
        if ((!L->start && !(L->start = vt_sim_alloc((size_t)n + 1, sizeof *L->start))) ||
            vt_sim_list_reserve(L, count)) {
            build_fail(s, err, "the neighbour list");
        } else {
            row_starts(s, L, nt);
            if (vt_sim_partition(s))
                build_fail(s, err, "the threads' touches");
        }
    }
    if (build_sync(s, t, nt))
        return VT_ENOMEM;
    /* 4. Each thread's candidates into their rows. */
    VT_PROF_PHASE(VT_PROF_BUILD_ROWS);
    scatter_rows(P, L);
    if (build_sync(s, t, nt))
        return VT_ENOMEM;
    /* 5. The rows of the own (new) part sorted and filled, and its disks' build positions (all
     * rows when one thread builds). */
    const int have_old = s->rebuilds > 0 && !s->nb_stale;
    const int r0 = nt > 1 ? P->d0 : 0, r1 = nt > 1 ? P->d1 : n;
    sort_rows(L, r0, r1);
    list_inherit(s, L, &s->nb_old, have_old, r0, r1);
    if (t == nt - 1)
        list_pad(L, L->start[n]);
    memcpy(s->xb + r0, s->x + r0, (size_t)(r1 - r0) * sizeof *s->x);
    memcpy(s->yb + r0, s->y + r0, (size_t)(r1 - r0) * sizeof *s->y);
    if (build_sync(s, t, nt))
        return VT_ENOMEM;
    if (t == 0) {
        VT_PROF_COUNT(VT_PROF_BUILDS);
        s->disp_diag2 = 0;
        s->nb_stale = 0;
        s->rebuilds++;
    }
    return VT_OK;
}

vt_status vt_sim_neighbor_build(vt_sim *s, vt_err *err)
{
    double yr[2] = {INFINITY, -INFINITY};
    for (int i = 0; i < s->n; i++) {
        yr[0] = s->y[i] < yr[0] ? s->y[i] : yr[0];
        yr[1] = s->y[i] > yr[1] ? s->y[i] : yr[1];
    }
    atomic_store(&s->build_fail, 0);
    return vt_sim_neighbor_build_team(s, 0, 1, yr, err);
}
