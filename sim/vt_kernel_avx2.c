/* The AVX2 force kernel: the disk–disk forces of one step in three passes over the neighbour
 * list, and the candidate test of the list build.
 *  select   the entries that overlap or were active, 4 entries at a time, into s->touch;
 *  ongoing  the law of the contacts that were and stay in contact, 4 at a time: the geometry
 *           of every touch first, then the law;
 *  sum      the force totals of every disk, with each disk's (fx, fy, tq) and (gx, gy, gt) as
 *           the lanes of a vector, in pair_forces_scalar's order (vt_engine.c); the contacts
 *           that begin or end go through the scalar law (vt_sim_pair_edge) on the way.
 * Bit for bit the scalar code: every lane performs the IEEE operations of pair_forces_scalar and
 * contact_ongoing (which call the law of vt_contact.h) in the same order, with no FMA (target
 * "avx2" only, -ffp-contract=off), so a lane's sqrt, division, products and sums are those of
 * the scalar code, and the totals are summed in the scalar loop's order. Only compiled into
 * functions marked for AVX2 and called when the CPU has it (vt_sim_kernel_avx2_supported). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "vt_engine.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define VT_HAVE_AVX2_KERNEL 1
#endif

static void touch_clear(vt_sim_touch *t)
{
    int **ip[] = {&t->k, &t->i, &t->j, &t->act};
    for (size_t q = 0; q < sizeof ip / sizeof ip[0]; q++) {
        free(*ip[q]);
        *ip[q] = NULL;
    }
    free(t->ongoing);
    free(t->out);
    free(t->edge);
    free(t->edge_on);
    free(t->cross);
    free(t->edges);
    free(t->xterm);
    free(t->xj);
    t->ongoing = t->edge_on = NULL;
    t->out = t->edge = t->xterm = NULL;
    t->cross = t->edges = t->xj = NULL;
    t->cap = 0;
}

void vt_sim_kernel_touch_free(vt_sim_touch *t)
{
    touch_clear(t);
}

int vt_sim_kernel_touch_reserve(vt_sim_touch *t, int entries)
{
    if (t->k && entries <= t->cap)
        return 0;
    int nc = t->cap ? t->cap : 64;
    while (nc < entries)
        nc *= 2;
    /* 4 lanes of slack: the selection stores 4 at a time, the law runs over whole groups. */
    size_t un = (size_t)nc + VT_SIM_LIST_PAD;
    touch_clear(t);
    int **ip[] = {&t->k, &t->i, &t->j, &t->act, &t->cross, &t->edges, &t->xj};
    for (size_t q = 0; q < sizeof ip / sizeof ip[0]; q++)
        if (!(*ip[q] = vt_sim_alloc(un, sizeof(int))))
            return -1;
    if (!(t->ongoing = vt_sim_alloc(un, 1)) || !(t->out = vt_sim_alloc(4 * un, sizeof(double))) ||
        !(t->edge = vt_sim_alloc(8 * un, sizeof(double))) || !(t->edge_on = vt_sim_alloc(un, 1)) ||
        !(t->xterm = vt_sim_alloc(8 * un, sizeof(double))))
        return -1;
    t->cap = nc;
    return 0;
}

#ifdef VT_HAVE_AVX2_KERNEL

int vt_sim_kernel_avx2_supported(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
}

/* Byte shuffles that pack the 32-bit lanes selected by a 4-bit mask to the front. */
static const signed char pack_lut[16][16] = {
    {-128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128},
    {0, 1, 2, 3, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128},
    {4, 5, 6, 7, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128},
    {0, 1, 2, 3, 4, 5, 6, 7, -128, -128, -128, -128, -128, -128, -128, -128},
    {8, 9, 10, 11, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128},
    {0, 1, 2, 3, 8, 9, 10, 11, -128, -128, -128, -128, -128, -128, -128, -128},
    {4, 5, 6, 7, 8, 9, 10, 11, -128, -128, -128, -128, -128, -128, -128, -128},
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, -128, -128, -128, -128},
    {12, 13, 14, 15, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128},
    {0, 1, 2, 3, 12, 13, 14, 15, -128, -128, -128, -128, -128, -128, -128, -128},
    {4, 5, 6, 7, 12, 13, 14, 15, -128, -128, -128, -128, -128, -128, -128, -128},
    {0, 1, 2, 3, 4, 5, 6, 7, 12, 13, 14, 15, -128, -128, -128, -128},
    {8, 9, 10, 11, 12, 13, 14, 15, -128, -128, -128, -128, -128, -128, -128, -128},
    {0, 1, 2, 3, 8, 9, 10, 11, 12, 13, 14, 15, -128, -128, -128, -128},
    {4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, -128, -128, -128, -128},
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}};

/* 4×4 transpose: rows r0..r3 in, columns out (in place). */
__attribute__((target("avx2"))) static inline void transpose4(__m256d *r0, __m256d *r1,
                                                             __m256d *r2, __m256d *r3)
{
    const __m256d t0 = _mm256_unpacklo_pd(*r0, *r1), t1 = _mm256_unpackhi_pd(*r0, *r1);
    const __m256d t2 = _mm256_unpacklo_pd(*r2, *r3), t3 = _mm256_unpackhi_pd(*r2, *r3);
    *r0 = _mm256_permute2f128_pd(t0, t2, 0x20);
    *r1 = _mm256_permute2f128_pd(t1, t3, 0x20);
    *r2 = _mm256_permute2f128_pd(t0, t2, 0x31);
    *r3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

__attribute__((target("avx2"))) void vt_sim_kernel_avx2_pack(vt_sim *s, int d0, int d1)
{
    double *rec = s->rec;
    const double *cols[8] = {s->x, s->y, s->px, s->py, s->vx, s->vy, s->omega, s->a};
    int i = d0;
    for (; i + 4 <= d1; i += 4)
        for (int h = 0; h < 8; h += 4) {
            __m256d r0 = _mm256_loadu_pd(cols[h] + i), r1 = _mm256_loadu_pd(cols[h + 1] + i);
            __m256d r2 = _mm256_loadu_pd(cols[h + 2] + i), r3 = _mm256_loadu_pd(cols[h + 3] + i);
            transpose4(&r0, &r1, &r2, &r3);
            _mm256_storeu_pd(rec + 8 * i + h, r0);
            _mm256_storeu_pd(rec + 8 * (i + 1) + h, r1);
            _mm256_storeu_pd(rec + 8 * (i + 2) + h, r2);
            _mm256_storeu_pd(rec + 8 * (i + 3) + h, r3);
        }
    for (; i < d1; i++)
        for (int h = 0; h < 8; h++)
            rec[8 * i + h] = cols[h][i];
}

/* The two record values at offset off (0: x, y; 2: px, py; 4: vx, vy; 6: ω, a) of the disks
 * idx[0..3], as two vectors: the 128-bit pairs go from memory straight into vector halves, then
 * one in-lane unpack each (no lane-crossing shuffle, the scarce kind). */
__attribute__((target("avx2"))) static inline void load_pair(const double *rec, const int *idx,
                                                            int off, __m256d *u, __m256d *v)
{
    const __m256d a =
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(rec + 8 * idx[0] + off)),
                             _mm_loadu_pd(rec + 8 * idx[2] + off), 1);
    const __m256d b =
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(rec + 8 * idx[1] + off)),
                             _mm_loadu_pd(rec + 8 * idx[3] + off), 1);
    *u = _mm256_unpacklo_pd(a, b);
    *v = _mm256_unpackhi_pd(a, b);
}

/* load_pair(rec, idx, 0, ...) for the selection, with 64-bit offsets (8 (size_t) idx: fewer
 * instructions there; in the law's loop the 32-bit form compiles shorter). */
__attribute__((target("avx2"))) static inline void load_xy(const double *rec, const int *idx,
                                                          __m256d *xv, __m256d *yv)
{
    const __m256d a = _mm256_insertf128_pd(
        _mm256_castpd128_pd256(_mm_loadu_pd(rec + 8 * (size_t)idx[0])),
        _mm_loadu_pd(rec + 8 * (size_t)idx[2]), 1);
    const __m256d b = _mm256_insertf128_pd(
        _mm256_castpd128_pd256(_mm_loadu_pd(rec + 8 * (size_t)idx[1])),
        _mm_loadu_pd(rec + 8 * (size_t)idx[3]), 1);
    *xv = _mm256_unpacklo_pd(a, b);
    *yv = _mm256_unpackhi_pd(a, b);
}

/* (arr[k0], arr[k1], arr[k2], arr[k3]) from broadcasts and blends (no shuffle). */
__attribute__((target("avx2"))) static inline __m256d gather4(const double *arr, int k0, int k1,
                                                             int k2, int k3)
{
    const __m256d a01 = _mm256_blend_pd(_mm256_broadcast_sd(arr + k0), _mm256_broadcast_sd(arr + k1), 0xA);
    const __m256d a23 = _mm256_blend_pd(_mm256_broadcast_sd(arr + k2), _mm256_broadcast_sd(arr + k3), 0xA);
    return _mm256_blend_pd(a01, a23, 0xC);
}

/* Lanes l and l + 2 of the vector pair (u, v) interleaved, (u_l, v_l, u_{l+2}, v_{l+2}), stored
 * as two 128-bit halves at p (lane l) and q (lane l + 2). */
__attribute__((target("avx2"))) static inline void store_halves(double *p, double *q, __m256d uv)
{
    _mm_storeu_pd(p, _mm256_castpd256_pd128(uv));
    _mm_storeu_pd(q, _mm256_extractf128_pd(uv, 1));
}

/* What the selection reads and writes, as restrict locals: the vector stores may alias anything
 * (the intrinsics' types are may_alias), so pointers read through the engine's structs would be
 * reloaded after every store. */
typedef struct select_io {
    const int *restrict li, *restrict lj;
    const double *restrict rec, *restrict shift, *restrict sum2;
    int *restrict tk, *restrict ti, *restrict tj, *restrict tact;
} select_io;

/* The selection of entries k .. k+3 (the first `lanes` of them) into the touches from cnt on;
 * a4 holds their activity flags, one byte each. Returns how many were selected. */
__attribute__((target("avx2"), always_inline)) static inline int select4(const select_io *io, int k, int lanes,
                                                         int a4, int cnt)
{
    const __m128i vk = _mm_add_epi32(_mm_set1_epi32(k), _mm_setr_epi32(0, 1, 2, 3));
    const __m128i vi = _mm_loadu_si128((const __m128i *)(io->li + k));
    const __m128i vj = _mm_loadu_si128((const __m128i *)(io->lj + k));
    /* Lanes from the packed records: a 4-lane gather costs more than these loads. */
    __m256d xi, yi, xj, yj;
    load_xy(io->rec, io->li + k, &xi, &yi);
    load_xy(io->rec, io->lj + k, &xj, &yj);
    const __m256d dx = _mm256_sub_pd(_mm256_sub_pd(xi, xj), _mm256_loadu_pd(io->shift + k));
    const __m256d dy = _mm256_sub_pd(yi, yj);
    const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    const __m256d near = _mm256_cmp_pd(r2, _mm256_loadu_pd(io->sum2 + k), _CMP_NGE_UQ);
    const __m128i act = _mm_cvtepu8_epi32(_mm_cvtsi32_si128(a4));
    const int amask = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(act, _mm_setzero_si128())));
    const int mask = (_mm256_movemask_pd(near) | amask) & ((1 << lanes) - 1);
    const __m128i sh = _mm_loadu_si128((const __m128i *)pack_lut[mask]);
    _mm_storeu_si128((__m128i *)(io->tk + cnt), _mm_shuffle_epi8(vk, sh));
    _mm_storeu_si128((__m128i *)(io->ti + cnt), _mm_shuffle_epi8(vi, sh));
    _mm_storeu_si128((__m128i *)(io->tj + cnt), _mm_shuffle_epi8(vj, sh));
    _mm_storeu_si128((__m128i *)(io->tact + cnt), _mm_shuffle_epi8(act, sh));
    return __builtin_popcount((unsigned)mask);
}

/* The test of pair_forces_scalar, without branches: an entry is kept when it was active or when
 * !(r² >= (a_i + a_j)²) (an unordered compare, so a NaN is kept as the scalar test keeps it). */
__attribute__((target("avx2"))) int vt_sim_kernel_avx2_select(vt_sim *s, vt_sim_part *P)
{
    const vt_sim_list *L = &s->nb;
    vt_sim_touch *t = &P->touch;
    const int e0 = L->start[P->d0], ne = L->start[P->d1];
    const unsigned char *restrict active = L->active;
    const select_io io = {.li = L->i, .lj = L->j, .rec = s->rec, .shift = L->shift,
                          .sum2 = L->sum2, .tk = t->k, .ti = t->i, .tj = t->j, .tact = t->act};
    int cnt = 0, k = e0;
    for (; k + 4 <= ne; k += 4) {
        int a4;
        memcpy(&a4, active + k, sizeof a4);
        cnt += select4(&io, k, 4, a4, cnt);
    }
    if (k < ne) {
        /* The last entries: past the part's end only what no other thread writes now (the
         * next part's activity flags change under its edges, vt_sim_part_edges). */
        int a4 = 0;
        for (int q = 0; q < ne - k; q++)
            a4 |= active[k + q] << (8 * q);
        cnt += select4(&io, k, ne - k, a4, cnt);
    }
    /* Whole groups of 4 for the law: pad with the list's padding entry (inactive, its results
     * never read, and no thread writes it). */
    for (int c = cnt; c < cnt + VT_SIM_LIST_PAD; c++) {
        t->k[c] = L->start[s->n];
        t->i[c] = t->j[c] = t->act[c] = 0;
    }
    P->m = cnt;
    return cnt;
}

__attribute__((target("avx2"))) static inline __m256d fabs4(__m256d v)
{
    return _mm256_andnot_pd(_mm256_set1_pd(-0.0), v);
}

/* What the law of the ongoing contacts reads, as restrict locals (the vector stores may alias
 * anything, so pointers read through the engine's structs would be reloaded after each). */
typedef struct law_io {
    __m256d kn, ks, ndamp, h, inv_1h, mu, dt, one, zero, sign, ks_pos;
    int truncate, m;
    const int *restrict tk, *restrict ti, *restrict tj, *restrict tact;
    const double *restrict rec, *restrict shift, *restrict me;
    vt_sim_hist *restrict hist;
    unsigned char *restrict ongoing;
    double *restrict out;
    vt_sim_touch *t;
} law_io;

/* The front of the law for the group of touches c .. c+3: what the normal force and the
 * shear need, up to the limit μ|f_n|. */
typedef struct law_front {
    __m256d fn, ds, lim, vn, ai, aj;
} law_front;

/* The geometry of every group (n̂ and overlap) into out, which the law overwrites group by
 * group after reading it. */
__attribute__((target("avx2"), always_inline)) static inline void law_geometry(const law_io *io)
{
    for (int c = 0; c < io->m; c += 4) {
        const int *ic = io->ti + c, *jc = io->tj + c, *kc = io->tk + c;
        __m256d xi, yi, xj, yj, wi, ai, wj, aj;
        load_pair(io->rec, ic, 0, &xi, &yi);
        load_pair(io->rec, jc, 0, &xj, &yj);
        load_pair(io->rec, ic, 6, &wi, &ai);
        load_pair(io->rec, jc, 6, &wj, &aj);
        /* dx = xi − x[j] − shift[k], dy = yi − y[j] */
        const __m256d sh = gather4(io->shift, kc[0], kc[1], kc[2], kc[3]);
        const __m256d dx = _mm256_sub_pd(_mm256_sub_pd(xi, xj), sh);
        const __m256d dy = _mm256_sub_pd(yi, yj);
        /* vt_sim_contact_pair_geom: r, 1/r, n̂, overlap */
        const __m256d r =
            _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)));
        const __m256d inv = _mm256_div_pd(io->one, r);
        double *g = io->out + 4 * c;
        _mm256_storeu_pd(g, _mm256_mul_pd(dx, inv));
        _mm256_storeu_pd(g + 4, _mm256_mul_pd(dy, inv));
        _mm256_storeu_pd(g + 8, _mm256_sub_pd(_mm256_add_pd(ai, aj), r));
    }
}

__attribute__((target("avx2"), always_inline)) static inline law_front law_front_of(const law_io *io,
                                                                                 int c)
{
    /* Disk values from the packed records, entry values by broadcasts: no 4-lane gather
     * (it costs more than these loads) and few shuffles. */
    const int *ic = io->ti + c, *jc = io->tj + c;
    const int k0 = io->tk[c], k1 = io->tk[c + 1], k2 = io->tk[c + 2], k3 = io->tk[c + 3];
    const double *rec = io->rec;
    const vt_sim_hist *hist = io->hist;
    law_front F;
    __m256d pxi, pyi, pxj, pyj, vxi, vyi, vxj, vyj, wi, wj;
    load_pair(rec, ic, 2, &pxi, &pyi);
    load_pair(rec, jc, 2, &pxj, &pyj);
    load_pair(rec, ic, 4, &vxi, &vyi);
    load_pair(rec, jc, 4, &vxj, &vyj);
    load_pair(rec, ic, 6, &wi, &F.ai);
    load_pair(rec, jc, 6, &wj, &F.aj);
    const __m256d dvx = _mm256_sub_pd(pxi, pxj), dvy = _mm256_sub_pd(pyi, pyj);
    /* (ds, fn) of each entry's history, as two vectors */
    const __m256d h02 = _mm256_insertf128_pd(
        _mm256_castpd128_pd256(_mm_loadu_pd(&hist[k0].ds)), _mm_loadu_pd(&hist[k2].ds), 1);
    const __m256d h13 = _mm256_insertf128_pd(
        _mm256_castpd128_pd256(_mm_loadu_pd(&hist[k1].ds)), _mm_loadu_pd(&hist[k3].ds), 1);
    const __m256d ds_old = _mm256_unpacklo_pd(h02, h13), fn_old = _mm256_unpackhi_pd(h02, h13);
    const double *g = io->out + 4 * c;
    const __m256d nx = _mm256_loadu_pd(g), ny = _mm256_loadu_pd(g + 4);
    const __m256d ov = _mm256_loadu_pd(g + 8);
    F.vn = _mm256_add_pd(_mm256_mul_pd(dvx, nx), _mm256_mul_pd(dvy, ny));
    /* vt_half = (−hvx n_y + hvy n_x) − (a_i ω_i + a_j ω_j) */
    const __m256d hvx = _mm256_sub_pd(vxi, vxj), hvy = _mm256_sub_pd(vyi, vyj);
    const __m256d spin = _mm256_add_pd(_mm256_mul_pd(F.ai, wi), _mm256_mul_pd(F.aj, wj));
    const __m256d vt_half = _mm256_sub_pd(
        _mm256_add_pd(_mm256_mul_pd(_mm256_xor_pd(hvx, io->sign), ny), _mm256_mul_pd(hvy, nx)),
        spin);
    /* fn = (k_n δ + (−γ m_e) v_n + h fn_old) / (1 + h) */
    const __m256d me = gather4(io->me, k0, k1, k2, k3);
    const __m256d damping = _mm256_mul_pd(_mm256_mul_pd(io->ndamp, me), F.vn);
    F.fn = _mm256_mul_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(io->kn, ov), damping),
                      _mm256_mul_pd(io->h, fn_old)),
        io->inv_1h);
    /* ds = ds_old + vt_half dt; limit μ|fn| */
    F.ds = _mm256_add_pd(ds_old, _mm256_mul_pd(vt_half, io->dt));
    F.lim = _mm256_mul_pd(io->mu, fabs4(F.fn));
    return F;
}

/* The back of the law for group c: the shear's truncation and force, the forces, which touches
 * go on, and the stores. */
__attribute__((target("avx2"), always_inline)) static inline void law_back(const law_io *io,
                                                                         const law_front *F, int c)
{
    const __m256d ks = io->ks, zero = io->zero, sign = io->sign, fn = F->fn, lim = F->lim;
    const int k0 = io->tk[c], k1 = io->tk[c + 1], k2 = io->tk[c + 2], k3 = io->tk[c + 3];
    __m256d ds = F->ds;
    if (io->truncate) {
        /* vt_sim_contact_truncate_shear: ±limit / k_s when k_s > 0 and k_s|ds| > limit */
        const __m256d over = _mm256_and_pd(
            io->ks_pos, _mm256_cmp_pd(_mm256_mul_pd(ks, fabs4(ds)), lim, _CMP_GT_OQ));
        /* (−limit) / k_s is −(limit / k_s) exactly (round to nearest is symmetric): one
         * division for both signs. */
        const __m256d q = _mm256_div_pd(lim, ks);
        const __m256d nq = _mm256_xor_pd(q, sign);
        const __m256d clip = _mm256_blendv_pd(nq, q, _mm256_cmp_pd(ds, zero, _CMP_GT_OQ));
        ds = _mm256_blendv_pd(ds, clip, over);
    }
    /* vt_sim_contact_tangential: mag = min(k_s|ds|, limit) as (spring < limit ? spring :
     * limit); F_s = ds > 0 ? −mag : (ds < 0 ? mag : 0) */
    const __m256d spring = _mm256_mul_pd(ks, fabs4(ds));
    const __m256d mag = _mm256_blendv_pd(lim, spring, _mm256_cmp_pd(spring, lim, _CMP_LT_OQ));
    __m256d ft = _mm256_blendv_pd(zero, mag, _mm256_cmp_pd(ds, zero, _CMP_LT_OQ));
    ft = _mm256_blendv_pd(ft, _mm256_xor_pd(mag, sign), _mm256_cmp_pd(ds, zero, _CMP_GT_OQ));
    /* force on i: fn n̂ + F_s t̂, t̂ = (−n_y, n_x) */
    double *out = io->out + 4 * c;
    const __m256d nx = _mm256_loadu_pd(out), ny = _mm256_loadu_pd(out + 4);
    const __m256d ov = _mm256_loadu_pd(out + 8);
    const __m256d fxv =
        _mm256_add_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(ft, _mm256_xor_pd(ny, sign)));
    const __m256d fyv = _mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(ft, nx));
    /* Ongoing lanes: active and still overlapping (the test of pair_force). */
    const __m128i act = _mm_loadu_si128((const __m128i *)(io->tact + c));
    const int on = _mm256_movemask_pd(_mm256_cmp_pd(ov, zero, _CMP_GT_OQ)) &
                   _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(act, _mm_setzero_si128())));
    /* The touches that begin or end, for vt_sim_part_edges (rare; lanes past m are padding). */
    if (__builtin_expect(on != 15, 0)) {
        vt_sim_touch *t = io->t;
        int edges = ~on & (io->m - c < 4 ? (1 << (io->m - c)) - 1 : 15);
        while (edges) {
            t->edges[t->nedge++] = c + __builtin_ctz((unsigned)edges);
            edges &= edges - 1;
        }
    }
    /* one byte per touch: bits of `on` spread out (bit l to byte l) */
    const uint32_t bytes = (uint32_t)(on & 1) | (uint32_t)(on & 2) << 7 |
                           (uint32_t)(on & 4) << 14 | (uint32_t)(on & 8) << 21;
    memcpy(io->ongoing + c, &bytes, sizeof bytes);
    /* Per touch: fxv, fyv, a_i F_s, a_j F_s; per ongoing entry: its new history (ds, fn, ft,
     * vn), each as interleaved halves. */
    const __m256d o2 = _mm256_mul_pd(F->ai, ft), o3 = _mm256_mul_pd(F->aj, ft);
    store_halves(out, out + 8, _mm256_unpacklo_pd(fxv, fyv));
    store_halves(out + 4, out + 12, _mm256_unpackhi_pd(fxv, fyv));
    store_halves(out + 2, out + 10, _mm256_unpacklo_pd(o2, o3));
    store_halves(out + 6, out + 14, _mm256_unpackhi_pd(o2, o3));
    const __m256d df0 = _mm256_unpacklo_pd(ds, fn), df1 = _mm256_unpackhi_pd(ds, fn);
    const __m256d tv0 = _mm256_unpacklo_pd(ft, F->vn), tv1 = _mm256_unpackhi_pd(ft, F->vn);
    vt_sim_hist *wh = io->hist;
    if (on & 1) {
        _mm_storeu_pd(&wh[k0].ds, _mm256_castpd256_pd128(df0));
        _mm_storeu_pd(&wh[k0].ft, _mm256_castpd256_pd128(tv0));
    }
    if (on & 2) {
        _mm_storeu_pd(&wh[k1].ds, _mm256_castpd256_pd128(df1));
        _mm_storeu_pd(&wh[k1].ft, _mm256_castpd256_pd128(tv1));
    }
    if (on & 4) {
        _mm_storeu_pd(&wh[k2].ds, _mm256_extractf128_pd(df0, 1));
        _mm_storeu_pd(&wh[k2].ft, _mm256_extractf128_pd(tv0, 1));
    }
    if (on & 8) {
        _mm_storeu_pd(&wh[k3].ds, _mm256_extractf128_pd(df1, 1));
        _mm_storeu_pd(&wh[k3].ft, _mm256_extractf128_pd(tv1, 1));
    }
}

/* contact_ongoing for 4 touches at a time, each line the scalar expression it mirrors: the
 * geometry of every group first, then the law. The square root and division of the geometry
 * and the law's division made one chain of ~100 cycles a group that the core's window could
 * not overlap with the next group's; split in passes, each overlaps its groups (the law ~20 %
 * faster at H = 28). (Putting the front of group c + 4 before the back of group c in the code
 * changed nothing.) */
__attribute__((target("avx2"))) void vt_sim_kernel_avx2_ongoing(vt_sim *s, vt_sim_part *P)
{
    const vt_sim_list *L = &s->nb;
    vt_sim_touch *t = &P->touch;
    const __m256d zero = _mm256_setzero_pd(), ks = _mm256_set1_pd(s->ks);
    const law_io io = {
        .kn = _mm256_set1_pd(s->kn), .ks = ks,
        .ndamp = _mm256_set1_pd(-s->damp), /* −γ, as the unary minus of the law */
        .h = _mm256_set1_pd(s->half_gdt), .inv_1h = _mm256_set1_pd(s->inv_1h),
        .mu = _mm256_set1_pd(s->mu), .dt = _mm256_set1_pd(s->dt), .one = _mm256_set1_pd(1.0),
        .zero = zero, .sign = _mm256_set1_pd(-0.0),
        .ks_pos = _mm256_cmp_pd(ks, zero, _CMP_GT_OQ), .truncate = s->shear_truncate,
        .m = P->m, .tk = t->k, .ti = t->i, .tj = t->j, .tact = t->act, .rec = s->rec,
        .shift = L->shift, .me = L->me, .hist = L->hist, .ongoing = t->ongoing, .out = t->out,
        .t = t};
    t->nedge = 0;
    law_geometry(&io);
    for (int c = 0; c < P->m; c += 4) {
        const law_front F = law_front_of(&io, c);
        law_back(&io, &F, c);
    }
}

/* The totals of disks d0 .. d1 − 1 start at (0, −m g, 0) for (fx, fy, tq) and (gx, gy, gt): rows
 * from columns, 4 disks at a time (d0 a multiple of 4); their row sums at −0, the identity. */
__attribute__((target("avx2"))) static void acc_start(const vt_sim *s, double *acc, int d0, int d1)
{
    int i0 = d0;
    for (; i0 + 4 <= d1; i0 += 4) {
        __m256d r0 = _mm256_setzero_pd(), r1 = _mm256_loadu_pd(s->weight + i0), r2 = r0, r3 = r0;
        transpose4(&r0, &r1, &r2, &r3);
        const __m256d r[4] = {r0, r1, r2, r3};
        for (int l = 0; l < 4; l++) {
            _mm256_storeu_pd(acc + 8 * (i0 + l), r[l]);
            _mm256_storeu_pd(acc + 8 * (i0 + l) + 4, r[l]);
        }
    }
    for (int i = i0; i < d1; i++) {
        const __m256d f0 = _mm256_setr_pd(0.0, s->weight[i], 0.0, 0.0);
        _mm256_storeu_pd(acc + 8 * i, f0);
        _mm256_storeu_pd(acc + 8 * i + 4, f0);
    }
    /* −0 is the identity of IEEE addition (x + −0 = x for every x, +0 and −0 included). */
    const __m256d mzero = _mm256_set1_pd(-0.0);
    for (int i = d0; i < d1; i++) {
        _mm256_storeu_pd(s->rowsum + 8 * i, mzero);
        _mm256_storeu_pd(s->rowsum + 8 * i + 4, mzero);
    }
}

/* Back to the per-disk arrays fx .. gt, each the partners' total plus the own row's sum: columns
 * from rows, 4 disks at a time. */
__attribute__((target("avx2"))) static void acc_finish(vt_sim *s, const double *acc, int d0,
                                                      int d1)
{
    int i0 = d0;
    for (; i0 + 4 <= d1; i0 += 4) {
        const double *ac = acc + 8 * i0, *rs = s->rowsum + 8 * i0;
#define ACC_ROW(o) _mm256_add_pd(_mm256_loadu_pd(ac + (o)), _mm256_loadu_pd(rs + (o)))
        __m256d f0 = ACC_ROW(0), f1 = ACC_ROW(8), f2 = ACC_ROW(16), f3 = ACC_ROW(24);
        __m256d g0 = ACC_ROW(4), g1 = ACC_ROW(12), g2 = ACC_ROW(20), g3 = ACC_ROW(28);
#undef ACC_ROW
        transpose4(&f0, &f1, &f2, &f3);
        transpose4(&g0, &g1, &g2, &g3);
        _mm256_storeu_pd(s->fx + i0, f0);
        _mm256_storeu_pd(s->fy + i0, f1);
        _mm256_storeu_pd(s->tq + i0, f2);
        _mm256_storeu_pd(s->gx + i0, g0);
        _mm256_storeu_pd(s->gy + i0, g1);
        _mm256_storeu_pd(s->gt + i0, g2);
    }
    for (int i = i0; i < d1; i++) {
        const double *ac = acc + 8 * i, *rs = s->rowsum + 8 * i;
        s->fx[i] = ac[0] + rs[0];
        s->fy[i] = ac[1] + rs[1];
        s->tq[i] = ac[2] + rs[2];
        s->gx[i] = ac[4] + rs[4];
        s->gy[i] = ac[5] + rs[5];
        s->gt[i] = ac[6] + rs[6];
    }
}

/* What touch c of t takes from its partner j's totals (force, step average): (vf_j, vg_j). For
 * an ongoing contact out = (fxv, fyv, a_i F_s, a_j F_s) and gx = fx; an edge (a contact that
 * begins or ends) has (fxv, fyv, F_s, 0) and (gxv, gyv, G_s, 0) in edge, lane 2 times a_j. */
__attribute__((target("avx2"))) static inline void partner_terms(const vt_sim *s,
                                                                const vt_sim_touch *t, int c,
                                                                __m256d *vf, __m256d *vg)
{
    const __m256d keep3 = _mm256_castsi256_pd(_mm256_setr_epi64x(-1, -1, -1, 0));
    if (t->ongoing[c]) {
        const __m256d o = _mm256_loadu_pd(t->out + 4 * c);
        *vf = *vg = _mm256_and_pd(_mm256_permute4x64_pd(o, 0xF4), keep3); /* 0, 1, 3 */
    } else {
        const __m256d aj = _mm256_set1_pd(s->a[t->j[c]]);
        const __m256d f = _mm256_loadu_pd(t->edge + 8 * c), g = _mm256_loadu_pd(t->edge + 8 * c + 4);
        *vf = _mm256_blend_pd(f, _mm256_mul_pd(aj, f), 4);
        *vg = _mm256_blend_pd(g, _mm256_mul_pd(aj, g), 4);
    }
}

/* Run by the part's own thread at the end of its touches, while their results are in its
 * cache: the partner's thread then reads 72 contiguous bytes a term, where it read the touch
 * arrays at scattered places (on a VM whose cores are far apart each line costs ~0.2 µs). */
__attribute__((target("avx2"))) void vt_sim_kernel_avx2_cross_terms(const vt_sim *s,
                                                                    vt_sim_part *P)
{
    vt_sim_touch *t = &P->touch;
    int nx = 0;
    for (int q = 0; q < P->ncross; q++) {
        const int c = t->cross[q];
        if (!t->ongoing[c] && !t->edge_on[c])
            continue;
        __m256d vf, vg;
        partner_terms(s, t, c, &vf, &vg);
        _mm256_storeu_pd(t->xterm + 8 * (size_t)nx, vf);
        _mm256_storeu_pd(t->xterm + 8 * (size_t)nx + 4, vg);
        t->xj[nx++] = t->j[c];
    }
    t->nxterm = nx;
}

/* pair_forces_scalar's sums for the disks of part t (parts[t].d0 .. d1 − 1), with each disk's
 * (fx, fy, tq) and (gx, gy, gt) as the first three lanes of a vector: lane by lane the same
 * additions in the same order (x − y is x + (−y) in IEEE arithmetic, so the torque lane may add
 * −a_i F_s). The sequential order is kept across parts: a disk first takes the pairs of the rows
 * of earlier parts (their cross touches, in part order, each in list order), then those of its
 * own part's rows, then its own row's sum. The partners' terms go into s->acc while summing, each
 * row's sum into s->rowsum (its last value stored is the row's total), and the two are added as
 * they are copied to fx .. gt at the end: the order of the scalar loop, which adds a row's sum
 * once every earlier row has given its partner terms. Returns the overlapping pairs of the
 * part's ongoing touches. */
__attribute__((target("avx2"))) int vt_sim_kernel_avx2_sum(vt_sim *s, const vt_sim_part *parts,
                                                          int part)
{
    const vt_sim_part *P = &parts[part];
    const int d0 = P->d0, d1 = P->d1, m = P->m;
    const vt_sim_touch *t = &P->touch;
    double *acc = s->acc;
    const double *a = s->a;
    acc_start(s, acc, d0, d1);
    /* The pairs of earlier parts' rows with a partner here, from their packed terms. */
    for (int u = 0; u < part; u++) {
        const vt_sim_touch *tu = &parts[u].touch;
        for (int q = 0; q < tu->nxterm; q++) {
            const int j = tu->xj[q];
            if (j < d0 || j >= d1)
                continue;
            const double *x = tu->xterm + 8 * (size_t)q;
            double *aj_ = acc + 8 * (size_t)j;
            const __m256d vf = _mm256_loadu_pd(x), vg = _mm256_loadu_pd(x + 4);
            _mm256_storeu_pd(aj_, _mm256_sub_pd(_mm256_loadu_pd(aj_), vf));
            _mm256_storeu_pd(aj_ + 4, _mm256_sub_pd(_mm256_loadu_pd(aj_ + 4), vg));
        }
    }
    const __m256d neg2 = _mm256_setr_pd(0.0, 0.0, -0.0, 0.0); /* negates lane 2 */
    const __m256d keep3 = _mm256_castsi256_pd(_mm256_setr_epi64x(-1, -1, -1, 0));
    /* Locals, so that the loop keeps them in registers across its stores. */
    const int *restrict ti = t->i, *restrict tj = t->j;
    const unsigned char *restrict ongoing = t->ongoing, *restrict edge_on = t->edge_on;
    const double *restrict out = t->out, *restrict edge = t->edge;
    double *restrict rowsum = s->rowsum;
    int contacts = 0, prev = -1;
    __m256d fi = _mm256_setzero_pd(), gi = fi;
    for (int c = 0; c < m; c++) {
        const int i = ti[c], j = tj[c];
        __m256d vf_i, vf_j, vg_i, vg_j;
        if (ongoing[c]) {
            /* out = (fxv, fyv, a_i F_s, a_j F_s); gx = fx for an ongoing contact */
            const __m256d o = _mm256_loadu_pd(out + 4 * c);
            vf_i = vg_i = _mm256_and_pd(_mm256_xor_pd(o, neg2), keep3);
            vf_j = vg_j = _mm256_and_pd(_mm256_permute4x64_pd(o, 0xF4), keep3); /* 0, 1, 3 */
            contacts++;
        } else {
            if (!edge_on[c])
                continue;
            /* A contact that begins or ends: edge = (fxv, fyv, F_s, 0), (gxv, gyv, G_s, 0);
             * lane 2: a_i F_s (negated for i) and a_j F_s */
            const __m256d ai = _mm256_set1_pd(a[i]), aj = _mm256_set1_pd(a[j]);
            const __m256d f = _mm256_loadu_pd(edge + 8 * c), g = _mm256_loadu_pd(edge + 8 * c + 4);
            vf_i = _mm256_xor_pd(_mm256_blend_pd(f, _mm256_mul_pd(ai, f), 4), neg2);
            vg_i = _mm256_xor_pd(_mm256_blend_pd(g, _mm256_mul_pd(ai, g), 4), neg2);
            vf_j = _mm256_blend_pd(f, _mm256_mul_pd(aj, f), 4);
            vg_j = _mm256_blend_pd(g, _mm256_mul_pd(aj, g), 4);
        }
        /* The row's sum from +0 at its first contribution (no branch on the row's end, which
         * no predictor learns): the last value stored is the row's total. */
        const __m256d fresh = _mm256_castsi256_pd(_mm256_set1_epi64x(-(long long)(i != prev)));
        prev = i;
        fi = _mm256_add_pd(_mm256_andnot_pd(fresh, fi), vf_i);
        gi = _mm256_add_pd(_mm256_andnot_pd(fresh, gi), vg_i);
        _mm256_storeu_pd(rowsum + 8 * (size_t)i, fi);
        _mm256_storeu_pd(rowsum + 8 * (size_t)i + 4, gi);
        if (j < d1) { /* a partner in a later part takes this pair there */
            double *aj_ = acc + 8 * (size_t)j;
            _mm256_storeu_pd(aj_, _mm256_sub_pd(_mm256_loadu_pd(aj_), vf_j));
            _mm256_storeu_pd(aj_ + 4, _mm256_sub_pd(_mm256_loadu_pd(aj_ + 4), vg_j));
        }
    }
    acc_finish(s, acc, d0, d1);
    return contacts;
}

/* The scalar candidate test of vt_sim_neighbor_build, 4 candidates at a time. Which pairs at
 * the skin's edge are listed changes no result, but the lanes mirror the scalar test anyway. */
__attribute__((target("avx2"))) int vt_sim_kernel_avx2_candidates(
    const double *sx, const double *sy, const double *sa, const int *cdisk, int v0, int v1,
    double xp_, double yp_, double ap_, double w_, int p, int *ti, int *tj)
{
    const __m256d xp = _mm256_set1_pd(xp_), yp = _mm256_set1_pd(yp_), ap = _mm256_set1_pd(ap_);
    const __m256d w = _mm256_set1_pd(w_), sign = _mm256_set1_pd(-0.0);
    const __m128i vp = _mm_set1_epi32(p);
    int cnt = 0;
    for (int v = v0; v < v1; v += 4) {
        /* dx = |xp − x_v|, then min(dx, w − dx); dy = yp − y_v */
        __m256d dx = _mm256_andnot_pd(sign, _mm256_sub_pd(xp, _mm256_loadu_pd(sx + v)));
        const __m256d wdx = _mm256_sub_pd(w, dx);
        dx = _mm256_blendv_pd(wdx, dx, _mm256_cmp_pd(dx, wdx, _CMP_LT_OQ));
        const __m256d dy = _mm256_sub_pd(yp, _mm256_loadu_pd(sy + v));
        const __m256d reach = _mm256_add_pd(ap, _mm256_loadu_pd(sa + v));
        const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
        int mask = _mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ));
        if (v1 - v < 4)
            mask &= (1 << (v1 - v)) - 1;
        const __m128i sh = _mm_loadu_si128((const __m128i *)pack_lut[mask]);
        const __m128i vq = _mm_loadu_si128((const __m128i *)(cdisk + v));
        _mm_storeu_si128((__m128i *)(tj + cnt), _mm_shuffle_epi8(vq, sh));
        _mm_storeu_si128((__m128i *)(ti + cnt), vp);
        cnt += __builtin_popcount((unsigned)mask);
    }
    return cnt;
}

#else /* no x86: the scalar loop only */

int vt_sim_kernel_avx2_supported(void)
{
    return 0;
}

int vt_sim_kernel_avx2_select(vt_sim *s, vt_sim_part *P)
{
    (void)s;
    (void)P;
    return 0;
}

void vt_sim_kernel_avx2_ongoing(vt_sim *s, vt_sim_part *P)
{
    (void)s;
    (void)P;
}

void vt_sim_kernel_avx2_pack(vt_sim *s, int d0, int d1)
{
    (void)s;
    (void)d0;
    (void)d1;
}

void vt_sim_kernel_avx2_cross_terms(const vt_sim *s, vt_sim_part *P)
{
    (void)s;
    (void)P;
}

int vt_sim_kernel_avx2_sum(vt_sim *s, const vt_sim_part *parts, int part)
{
    (void)s;
    (void)parts;
    (void)part;
    return 0;
}

int vt_sim_kernel_avx2_candidates(const double *sx, const double *sy, const double *sa,
                                  const int *cdisk, int v0, int v1, double xp, double yp,
                                  double ap, double w, int p, int *ti, int *tj)
{
    (void)sx, (void)sy, (void)sa, (void)cdisk, (void)v0, (void)v1, (void)xp, (void)yp;
    (void)ap, (void)w, (void)p, (void)ti, (void)tj;
    return 0;
}

#endif
