/* The options `vtube render` and `vtube movie` share: picture size, cycle window, colour mode,
 * strip chart and threads. */
#ifndef VT_CLI_PICTURE_OPTIONS_H
#define VT_CLI_PICTURE_OPTIONS_H

#include "vt_render.h"

typedef struct vt_cli_picture {
    vt_render_opts ro;  /* size, colour mode, chart */
    double ca, cb;      /* --cycles a:b (−∞, +∞ = all frames) */
    int jobs;           /* --jobs (all cores) */
} vt_cli_picture;

void vt_cli_picture_default(vt_cli_picture *p);

/* Apply getopt code c: 's' --size, 'c' --cycles, 'C' --color, 'n' --no-chart, 'j' --jobs.
 * Returns 0 when applied, VT_EXIT_USAGE after printing a bad value, −1 for another code. */
int vt_cli_picture_option(const char *cmd, const char *usage, int c, const char *arg,
                          vt_cli_picture *p);

#endif
