/* The options of `vtube run`, shared with `vtube sweep` so both accept the same run options. */
#ifndef VT_RUN_OPTIONS_H
#define VT_RUN_OPTIONS_H

#include <getopt.h>

#include "vt_sim.h"

/* getopt_long codes of run options start here (above any character). */
#define VT_CLI_RUNOPT_BASE 1000

/* Terminated by a zero entry; a command appends its own options after copying these. */
extern const struct option vt_cli_run_longopts[];
extern const int vt_cli_run_longopts_count;

/* Text describing every run option, for --help. */
extern const char vt_cli_run_options_help[];

/* Which options were given, to catch conflicts (--H with --particles). */
typedef struct vt_cli_run_seen {
    int H, particles, damping, restitution;
} vt_cli_run_seen;

/* Apply run option `code` with argument arg to p. Returns 0, or VT_EXIT_USAGE after printing the
 * option, the value and the reason with the usage. Codes that are not run options return -1. */
int vt_cli_run_option_apply(const char *cmd, const char *usage, int code, const char *arg,
                            vt_sim_params *p, vt_cli_run_seen *seen);

/* Checks after parsing: conflicts, vt_sim_params_check, and the time step against the shortest
 * contact time of the radii this seed draws. Returns 0 or VT_EXIT_USAGE. */
int vt_cli_run_options_finish(const char *cmd, const char *usage, const vt_sim_params *p,
                              const vt_cli_run_seen *seen);

#endif
