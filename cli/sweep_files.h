/* File-system helpers of `vtube sweep`. */
#ifndef VT_CLI_SWEEP_FILES_H
#define VT_CLI_SWEEP_FILES_H

#include <stddef.h>

/* Remove path and everything below it (no error when it does not exist); 0 or -1 (errno). */
int vt_sweep_rmtree(const char *path);
/* mkdir that accepts an existing directory; 0 or -1 (errno). */
int vt_sweep_mkdir(const char *path);
/* mkdir -p. */
int vt_sweep_mkdir_p(const char *path);
/* Remove runs_dir/.tmp-<pid>-* directories whose process no longer exists; returns how many. */
int vt_sweep_clear_stale(const char *runs_dir);

/* Collect the complete runs of dir into dir/summary.csv and dir/summary_points.csv; prints what it
 * wrote unless quiet. Returns 0, or VT_EXIT_FAIL after printing the error; *rows (may be NULL)
 * gets the number of runs summarised. */
int vt_sweep_write_summaries(const char *dir, int quiet, size_t *rows);

#endif
