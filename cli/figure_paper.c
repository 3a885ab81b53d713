/* The paper's figures and their direct relatives: fig1 (P(f) for five depths), fig2/fig3/gamma4/
 * gamma5 (Q and mean tau against H), shares (mode shares against H), dtau (D(tau) for five H). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figure_data.h"
#include "figure_list.h"

static const int fig1_H[] = {1, 8, 12, 16, 28};
enum { FIG1_N = 5 };

static int fail_missing(fig_ctx *ctx, const char *name)
{
    if (ctx->partial) {
        fprintf(stderr, "vtube: warning: %s: %s\n", name, ctx->missing);
        return 0;
    }
    vt_err_set(ctx->err, VT_EINVAL, "%s: %s", name, ctx->missing);
    return 2;
}

static void H_range(int *H, int n)
{
    for (int i = 0; i < n; i++)
        H[i] = i + 1;
}

/* ---- fig1 ---- */

/* The spectrum of a grid point, averaged over its seeds (those of the first seed's length). */
static vt_status point_spectrum(fig_ctx *ctx, const fig_point *pt, double **f, double **P,
                                size_t *n)
{
    static const char *const names[2] = {"f", "P"};
    *f = *P = NULL;
    *n = 0;
    int used = 0;
    for (int k = 0; k < pt->n; k++) {
        char dir[4300], path[4400];
        fig_run_dir(ctx, pt->rows[k], dir, sizeof dir);
        snprintf(path, sizeof path, "%s/spectrum.csv", dir);
        double *cols[2];
        size_t m;
        vt_status st = fig_read_csv(path, 2, names, cols, &m, ctx->err);
        if (st) {
            free(*f);
            free(*P);
            return st;
        }
        if (used == 0) {
            *f = cols[0];
            *P = cols[1];
            *n = m;
            used = 1;
            continue;
        }
        if (m == *n)
            for (size_t i = 0; i < m; i++)
                (*P)[i] += cols[1][i];
        used += m == *n;
        free(cols[0]);
        free(cols[1]);
    }
    for (size_t i = 0; i < *n; i++)
        (*P)[i] /= used;
    return VT_OK;
}

static int fig1(fig_ctx *ctx, const char *name)
{
    fig_need need = {2, 10, "", fig1_H, FIG1_N, 0, NULL, 0};
    fig_point pts[FIG1_N];
    int n;
    if (fig_select(ctx, &need, pts, &n) && fail_missing(ctx, name))
        return 2;
    if (n == 0)
        return vt_err_set(ctx->err, VT_EINVAL, "%s: no runs to draw", name), 1;
    vt_render_plot *p;
    if (vt_render_plot_create(&p, VT_RENDER_PLOT_WIDTH_SINGLE, 3.9, 1, ctx->err))
        return 1;
    vt_render_plot_panel *pa = vt_render_plot_panel_at(p, 0);
    vt_render_plot_right_margin(p, 36);
    const double f_hi = 25.0, offset_decades = 5.0;
    double ymin = INFINITY, ymax = -INFINITY;
    vt_status st = VT_OK;
    for (int k = 0; k < n && st == VT_OK; k++) {
        double *f, *P;
        size_t m;
        if ((st = point_spectrum(ctx, &pts[k], &f, &P, &m)))
            break;
        /* Normalise by the variance (sum P df) so the curves compare, then offset. */
        double var = 0, df = m > 1 ? f[1] - f[0] : 1;
        for (size_t i = 1; i < m; i++)
            if (isfinite(P[i]))
                var += P[i] * df;
        double scale = pow(10.0, offset_decades * k) / (var > 0 ? var : 1);
        size_t keep = 0;
        double tail[64];
        size_t nt = 0;
        for (size_t i = 1; i < m && f[i] <= f_hi; i++) {
            f[keep] = f[i];
            P[keep] = P[i] > 0 ? P[i] * scale : NAN;
            if (isfinite(P[keep])) {
                ymin = fmin(ymin, P[keep]);
                ymax = fmax(ymax, P[keep]);
                if (f[keep] > 0.85 * f_hi && nt < 64)
                    tail[nt++] = log10(P[keep]);
            }
            keep++;
        }
        vt_render_plot_style s = vt_render_plot_style_palette(k == 0 ? 0 : k);
        s.line_width = 0.55;
        st = vt_render_plot_line(pa, keep, f, P, s, NULL, ctx->err);
        char lab[64];
        snprintf(lab, sizeof lab, "<i>H</i> = %d", pts[k].H);
        /* The label beside the right end, at the mean level of the curve's last 15%. */
        double lt = 0;
        for (size_t i = 0; i < nt; i++)
            lt += tail[i] / (double)nt;
        if (st == VT_OK && nt)
            st = vt_render_plot_text(pa, f_hi + 0.5, pow(10.0, lt), 0.0, 0.5, lab, ctx->err);
        free(f);
        free(P);
    }
    if (st == VT_OK) {
        double lo = pow(10.0, floor(log10(ymin) + 0.5)), hi = pow(10.0, ceil(log10(ymax) + 0.3));
        if (lo < hi * 1e-30)
            lo = hi * 1e-30;
        st = vt_render_plot_xaxis(p, 0, f_hi, 0, "<i>f</i> (Hz)", ctx->err);
        if (st == VT_OK)
            st = vt_render_plot_yaxis(pa, lo, hi, 1,
                                      "<i>P</i>(<i>f</i>)/<i>σ</i><sup>2</sup> (offset)", ctx->err);
        vt_render_plot_yticklabels(pa, 0);
        vt_render_plot_style ref = fig_ref_style();
        const double f0 = 10;
        if (st == VT_OK)
            st = vt_render_plot_vline(pa, f0 / 3, ref, "<i>f</i><sub>0</sub>/3", 1.0, ctx->err);
        if (st == VT_OK)
            st = vt_render_plot_vline(pa, f0 / 2, ref, "<i>f</i><sub>0</sub>/2", 0.0, ctx->err);
        if (st == VT_OK)
            st = vt_render_plot_vline(pa, f0, ref, "<i>f</i><sub>0</sub>", 0.5, ctx->err);
        if (st == VT_OK)
            st = vt_render_plot_vline(pa, 2 * f0, ref, "2<i>f</i><sub>0</sub>", 0.5, ctx->err);
    }
    if (st) {
        vt_render_plot_free(p);
        return 1;
    }
    return fig_write(ctx, p, name) ? 1 : 0;
}

/* ---- Q and mean tau against H ---- */

static const char *mode_names[4] = {"1/1", "1/2", "1/3", "none"};
static const char *mode_legend[4] = {"<i>f</i><sub>0</sub> dominant",
                                     "<i>f</i><sub>0</sub>/2 dominant",
                                     "<i>f</i><sub>0</sub>/3 dominant", "no dominant mode"};

static vt_render_plot_style mode_style(int m)
{
    static const int pal[4] = {0, 1, 2, 6};
    static const vt_render_plot_marker mk[4] = {
        VT_RENDER_PLOT_MARKER_CIRCLE, VT_RENDER_PLOT_MARKER_SQUARE, VT_RENDER_PLOT_MARKER_TRIANGLE,
        VT_RENDER_PLOT_MARKER_CIRCLE};
    vt_render_plot_style s = vt_render_plot_style_palette(pal[m]);
    s.dash = VT_RENDER_PLOT_NOLINE;
    s.marker = mk[m];
    s.marker_size = 3.8;
    if (m == 3) {
        s.r = s.g = s.b = 0.35;
        s.marker_open = 1;
    }
    return s;
}

/* Field f of pts against H: a grey line through all, markers by dominant mode, error bars. */
static vt_status plot_by_mode(vt_render_plot_panel *pa, const fig_point *pts, int n, int field,
                              double scale, int legend, vt_err *err)
{
    double x[256], y[256], e[256];
    for (int i = 0; i < n; i++) {
        x[i] = pts[i].H;
        y[i] = pts[i].mean[field] * scale;
        e[i] = pts[i].sd[field] * scale;
    }
    vt_render_plot_style line = vt_render_plot_style_default();
    line.r = line.g = line.b = 0.6;
    line.line_width = 0.6;
    double X[512], Y[512], E[512];
    size_t ng = fig_with_gaps(x, y, NULL, (size_t)n, X, Y, E);
    vt_status st = vt_render_plot_line(pa, ng, X, Y, line, NULL, err);
    for (int m = 0; m < 4 && st == VT_OK; m++) {
        double xm[256], ym[256], em[256];
        size_t k = 0;
        for (int i = 0; i < n; i++)
            if (!strcmp(pts[i].dominant, mode_names[m])) {
                xm[k] = x[i];
                ym[k] = y[i];
                em[k] = e[i];
                k++;
            }
        if (k)
            st = vt_render_plot_errorbars(pa, k, xm, ym, em, mode_style(m),
                                          legend ? mode_legend[m] : NULL, err);
    }
    return st;
}

static double max_finite(const fig_point *pts, int n, int field)
{
    double m = 0;
    for (int i = 0; i < n; i++) {
        double v = pts[i].mean[field] + (isfinite(pts[i].sd[field]) ? pts[i].sd[field] : 0);
        if (isfinite(v))
            m = fmax(m, v);
    }
    return m;
}

static int max_seeds(const fig_point *pts, int n)
{
    int s = 0;
    for (int i = 0; i < n; i++)
        s = pts[i].n > s ? pts[i].n : s;
    return s;
}

static int fig_qtau(fig_ctx *ctx, const char *name, double gamma, double freq)
{
    int H[30];
    H_range(H, 30);
    fig_need need = {gamma, freq, "", H, 30, 0, NULL, 0};
    fig_point pts[30];
    int n;
    if (fig_select(ctx, &need, pts, &n) && fail_missing(ctx, name))
        return 2;
    if (n == 0)
        return vt_err_set(ctx->err, VT_EINVAL, "%s: no runs to draw", name), 1;
    vt_render_plot *p;
    if (vt_render_plot_create(&p, VT_RENDER_PLOT_WIDTH_SINGLE, 4.3, 2, ctx->err))
        return 1;
    vt_render_plot_panel *top = vt_render_plot_panel_at(p, 0), *bot = vt_render_plot_panel_at(p, 1);
    vt_render_plot_panel_weight(bot, 1.2);
    vt_status st = vt_render_plot_xaxis(p, 0, 31, 0, "<i>H</i>", ctx->err);
    double qmax = max_finite(pts, n, VT_AN_SUM_Q);
    double tmax = max_finite(pts, n, VT_AN_SUM_TAU_MEAN);
    const double T = 1.0 / freq;
    double qhi = qmax > 0 ? qmax * 1.2 : 1, thi = fmax(3.5 * T, tmax * 1.12);
    if (st == VT_OK)
        st = vt_render_plot_yaxis(top, 0, qhi, 0, "<i>Q</i> (s<sup>\u22121</sup>)", ctx->err);
    if (st == VT_OK)
        st = vt_render_plot_yaxis(bot, 0, thi, 0, "<i>τ̄</i> (s)", ctx->err);
    vt_render_plot_style ref = fig_ref_style();
    if (st == VT_OK)
        st = vt_render_plot_hline(bot, T, ref, "<i>T</i>", ctx->err);
    if (st == VT_OK)
        st = vt_render_plot_hline(bot, 2 * T, ref, "2<i>T</i>", ctx->err);
    if (st == VT_OK)
        st = vt_render_plot_hline(bot, 3 * T, ref, "3<i>T</i>", ctx->err);
    if (st == VT_OK && thi > 4 * T)
        st = vt_render_plot_hline(bot, 4 * T, ref, "4<i>T</i>", ctx->err);
    /* The legend goes in the corner of panel (b) that hides the fewest points. */
    if (st == VT_OK)
        st = plot_by_mode(top, pts, n, VT_AN_SUM_Q, 1.0, 0, ctx->err);
    if (st == VT_OK)
        st = plot_by_mode(bot, pts, n, VT_AN_SUM_TAU_MEAN, 1.0, 1, ctx->err);
    char lab[128];
    int seeds = max_seeds(pts, n);
    snprintf(lab, sizeof lab, "(a)  <i>Γ</i> = %g, <i>f</i> = %g Hz, %d seed%s", gamma, freq,
             seeds, seeds == 1 ? "" : "s");
    if (st == VT_OK)
        st = vt_render_plot_corner_text(top, VT_RENDER_PLOT_UPPER_LEFT, lab, ctx->err);
    if (st == VT_OK)
        st = vt_render_plot_corner_text(bot, VT_RENDER_PLOT_UPPER_LEFT, "(b)", ctx->err);
    vt_render_plot_legend(bot, VT_RENDER_PLOT_AUTO);
    if (st) {
        vt_render_plot_free(p);
        return 1;
    }
    return fig_write(ctx, p, name) ? 1 : 0;
}

static int fig2(fig_ctx *c, const char *n) { return fig_qtau(c, n, 2, 10); }
static int fig3(fig_ctx *c, const char *n) { return fig_qtau(c, n, 3, 10); }
static int gamma4(fig_ctx *c, const char *n) { return fig_qtau(c, n, 4, 10); }
static int gamma5(fig_ctx *c, const char *n) { return fig_qtau(c, n, 5, 10); }
static int freq20(fig_ctx *c, const char *n) { return fig_qtau(c, n, 2, 20); }

/* ---- band shares ---- */

static int shares(fig_ctx *ctx, const char *name)
{
    int H[30];
    H_range(H, 30);
    const double gammas[2] = {2, 3};
    fig_point pts[2][30];
    int n[2];
    for (int g = 0; g < 2; g++) {
        fig_need need = {gammas[g], 10, "", H, 30, 0, NULL, 0};
        if (fig_select(ctx, &need, pts[g], &n[g]) && fail_missing(ctx, name))
            return 2;
    }
    vt_render_plot *p;
    if (vt_render_plot_create(&p, VT_RENDER_PLOT_WIDTH_SINGLE, 4.0, 2, ctx->err))
        return 1;
    vt_status st = vt_render_plot_xaxis(p, 0, 31, 0, "<i>H</i>", ctx->err);
    static const int fields[3] = {VT_AN_SUM_SHARE_F0, VT_AN_SUM_SHARE_F0_2, VT_AN_SUM_SHARE_F0_3};
    static const char *leg[3] = {"<i>f</i><sub>0</sub>", "<i>f</i><sub>0</sub>/2",
                                 "<i>f</i><sub>0</sub>/3"};
    for (int g = 0; g < 2 && st == VT_OK; g++) {
        vt_render_plot_panel *pa = vt_render_plot_panel_at(p, g);
        st = vt_render_plot_yaxis(pa, 0, 1.2, 0, "band share", ctx->err);
        for (int k = 0; k < 3 && st == VT_OK; k++) {
            double x[30], y[30], e[30];
            for (int i = 0; i < n[g]; i++) {
                x[i] = pts[g][i].H;
                y[i] = pts[g][i].mean[fields[k]];
                e[i] = pts[g][i].sd[fields[k]];
            }
            vt_render_plot_style s = mode_style(k);
            s.dash = VT_RENDER_PLOT_SOLID;
            s.line_width = 0.7;
            s.marker_size = 3.2;
            double X[64], Y[64], E[64];
            size_t ng = fig_with_gaps(x, y, e, (size_t)n[g], X, Y, E);
            st = vt_render_plot_errorbars(pa, ng, X, Y, E, s, g == 1 ? leg[k] : NULL, ctx->err);
        }
        char lab[64];
        snprintf(lab, sizeof lab, "(%c)  <i>Γ</i> = %g", 'a' + g, gammas[g]);
        if (st == VT_OK)
            st = vt_render_plot_corner_text(pa, VT_RENDER_PLOT_UPPER_LEFT, lab, ctx->err);
    }
    vt_render_plot_legend(vt_render_plot_panel_at(p, 1), VT_RENDER_PLOT_UPPER_RIGHT);
    if (st) {
        vt_render_plot_free(p);
        return 1;
    }
    return fig_write(ctx, p, name) ? 1 : 0;
}

/* ---- D(tau) ---- */

static int dtau(fig_ctx *ctx, const char *name)
{
    fig_need need = {2, 10, "", fig1_H, FIG1_N, 0, NULL, 0};
    fig_point pts[FIG1_N];
    int n;
    if (fig_select(ctx, &need, pts, &n) && fail_missing(ctx, name))
        return 2;
    if (n == 0)
        return vt_err_set(ctx->err, VT_EINVAL, "%s: no runs to draw", name), 1;
    vt_render_plot *p;
    if (vt_render_plot_create(&p, VT_RENDER_PLOT_WIDTH_SINGLE, 4.6, n, ctx->err))
        return 1;
    const double T = 0.1, xmax = 4.0;
    vt_status st = vt_render_plot_xaxis(p, 0, xmax, 0, "<i>τ</i>/<i>T</i>", ctx->err);
    static const char *const names[2] = {"tau", "D"};
    for (int k = 0; k < n && st == VT_OK; k++) {
        vt_render_plot_panel *pa = vt_render_plot_panel_at(p, k);
        char dir[4300], path[4400];
        fig_run_dir(ctx, pts[k].rows[0], dir, sizeof dir);
        snprintf(path, sizeof path, "%s/dtau.csv", dir);
        double *cols[2];
        size_t m;
        if ((st = fig_read_csv(path, 2, names, cols, &m, ctx->err)))
            break;
        /* Steps: each bin drawn flat over its width (the spacing of the centres). */
        double w = m > 1 ? cols[0][1] - cols[0][0] : 0.05 * T;
        double *x = malloc((2 * m + 2) * sizeof *x), *y = malloc((2 * m + 2) * sizeof *y);
        double dmax = 0;
        if (!x || !y) {
            st = vt_err_set(ctx->err, VT_ENOMEM, "out of memory");
        } else {
            size_t q = 0;
            for (size_t i = 0; i < m; i++) {
                double a = (cols[0][i] - w / 2) / T, b = (cols[0][i] + w / 2) / T;
                if (i == 0) {
                    x[q] = a;
                    y[q++] = 0;
                }
                x[q] = a;
                y[q++] = cols[1][i];
                x[q] = b;
                y[q++] = cols[1][i];
                dmax = fmax(dmax, cols[1][i]);
            }
            if (m) {
                x[q] = x[q - 1];
                y[q++] = 0;
            }
            vt_render_plot_style s = vt_render_plot_style_palette(k == 0 ? 0 : k);
            s.line_width = 0.7;
            st = vt_render_plot_line(pa, q, x, y, s, NULL, ctx->err);
        }
        free(x);
        free(y);
        free(cols[0]);
        free(cols[1]);
        if (st)
            break;
        st = vt_render_plot_yaxis(pa, 0, dmax > 0 ? dmax * 1.3 : 1, 0,
                                  k == n / 2 ? "<i>D</i>(<i>τ</i>) (s<sup>\u22121</sup>)" : NULL,
                                  ctx->err);
        vt_render_plot_yticks_target(pa, 2);
        vt_render_plot_style ref = fig_ref_style();
        for (int j = 1; j <= 3 && st == VT_OK; j++)
            st = vt_render_plot_vline(pa, j, ref, NULL, 0.5, ctx->err);
        vt_render_plot_style mean = vt_render_plot_style_palette(k == 0 ? 0 : k);
        mean.dash = VT_RENDER_PLOT_DASHED;
        mean.line_width = 0.6;
        if (st == VT_OK && isfinite(pts[k].rows[0]->v[VT_AN_SUM_TAU_MEAN_OVER_T]))
            st = vt_render_plot_vline(pa, pts[k].rows[0]->v[VT_AN_SUM_TAU_MEAN_OVER_T], mean,
                                      NULL, 0.5, ctx->err);
        char lab[96];
        snprintf(lab, sizeof lab, "<i>H</i> = %d", pts[k].H);
        if (st == VT_OK)
            st = vt_render_plot_corner_text(pa, VT_RENDER_PLOT_UPPER_RIGHT, lab, ctx->err);
    }
    if (st == VT_OK)
        st = vt_render_plot_corner_text(vt_render_plot_panel_at(p, 0), VT_RENDER_PLOT_UPPER_LEFT,
                                        "<i>Γ</i> = 2", ctx->err);
    if (st) {
        vt_render_plot_free(p);
        return 1;
    }
    return fig_write(ctx, p, name) ? 1 : 0;
}

const fig_entry vt_fig_paper[] = {
    {"fig1", "P(f) for H = 1, 8, 12, 16, 28 at Gamma = 2 (paper Fig. 1)", fig1},
    {"fig2", "Q and mean tau against H at Gamma = 2 (paper Fig. 2)", fig2},
    {"fig3", "Q and mean tau against H at Gamma = 3 (paper Fig. 3)", fig3},
    {"gamma4", "Q and mean tau against H at Gamma = 4", gamma4},
    {"gamma5", "Q and mean tau against H at Gamma = 5", gamma5},
    {"freq20", "Q and mean tau against H at Gamma = 2, f = 20 Hz", freq20},
    {"shares", "band shares of f0, f0/2, f0/3 against H at Gamma = 2 and 3", shares},
    {"dtau", "D(tau) for H = 1, 8, 12, 16, 28 at Gamma = 2", dtau},
    {NULL, NULL, NULL},
};
