/* What `vtube figure` reads from a sweep: the summary, the runs a figure needs (with the missing
 * ones named), and the CSV files of single runs. */
#ifndef VT_CLI_FIGURE_DATA_H
#define VT_CLI_FIGURE_DATA_H

#include <stddef.h>

#include "plot_toolkit.h"
#include "vt_an_summary.h"

typedef struct fig_ctx {
    const char *sweep;        /* sweep directory */
    const char *outdir;       /* output directory */
    unsigned formats;         /* VT_RENDER_PLOT_* */
    int partial;              /* draw with the runs there are, warn about the rest */
    vt_an_summary *sum;       /* SWEEP/summary.csv */
    vt_err *err;
    char missing[4096];       /* what the last selection lacked ("" = nothing) */
} fig_ctx;

/* The runs of one grid point chosen for a figure. */
typedef struct fig_point {
    int H, N;
    int n;                    /* seeds */
    const vt_an_summary_row *rows[64]; /* the runs, by seed */
    double mean[VT_AN_SUM_NFIELDS], sd[VT_AN_SUM_NFIELDS]; /* over seeds (sd NaN for one) */
    char dominant[8];         /* most frequent dominant mode */
} fig_point;

/* What a figure asks for: grid points at (gamma, freq) with the physics variant `physics` (the
 * run options beyond the defaults that change the physics, "" for the paper's, e.g. "e0.8");
 * H values (N = 0) or a particle count (n_H = 0, N > 0). extra = the run options to name in the
 * message (e.g. "--restitution 0.8"). */
typedef struct fig_need {
    double gamma, freq;
    const char *physics;
    const int *H;
    int n_H;
    int N;
    const char *extra;
    int needs_frames;         /* the run must have frames.vtf */
} fig_need;

/* Choose the runs; pts gets one entry per H found (in the order of need->H), *n_found their
 * number. Among runs that differ only in how they were recorded (cycles, transient, samples,
 * frames) the longest measurement wins. Missing points are described in ctx->missing with the
 * sweep command that makes them; returns 0 when nothing is missing. */
int fig_select(fig_ctx *ctx, const fig_need *need, fig_point *pts, int *n_found);

/* The run directory of a row: SWEEP/runs/<id>. */
void fig_run_dir(const fig_ctx *ctx, const vt_an_summary_row *row, char *buf, size_t size);

/* Read the named columns of a CSV file with a header row (values may be "nan"). cols[k] gets a
 * malloc'ed array of *n values. Errors name the file and line. */
vt_status fig_read_csv(const char *path, int ncols, const char *const *names, double **cols,
                       size_t *n, vt_err *err);

/* A number from a run's run.json at a dotted key ("radius_drawn.mean"). */
vt_status fig_run_json_num(const char *run_dir, const char *key, double *out, vt_err *err);

/* Write the figure to ctx->outdir/name.* and free it. */
vt_status fig_write(fig_ctx *ctx, vt_render_plot *p, const char *name);

/* Copy (x, y, e) into (X, Y, E) with a NaN point wherever x jumps by more than 1 (a missing H),
 * so that lines do not bridge it; e may be NULL (E gets NaN). Returns the length (<= 2n). */
size_t fig_with_gaps(const double *x, const double *y, const double *e, size_t n, double *X,
                     double *Y, double *E);

/* Common styles. */
vt_render_plot_style fig_ref_style(void);   /* thin grey dotted reference line */

#endif
