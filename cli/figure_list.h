/* The figures `vtube figure` knows: each a name, a one-line description and a maker. */
#ifndef VT_CLI_FIGURE_LIST_H
#define VT_CLI_FIGURE_LIST_H

#include "figure_data.h"

/* A maker returns 0 on success, 1 on failure (ctx->err says why), 2 when runs are missing
 * (ctx->err names them and the sweep that makes them). */
typedef struct fig_entry {
    const char *name;
    const char *summary;
    int (*make)(fig_ctx *ctx, const char *name);
} fig_entry;

/* NULL-terminated tables. */
extern const fig_entry vt_fig_paper[]; /* figure_paper.c */
extern const fig_entry vt_fig_more[];  /* figure_more.c */

#endif
