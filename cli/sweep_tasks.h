/* Sweeps on a cluster: the grid of `vtube sweep` as a task list (one self-contained run per
 * line), running one task of it (a Slurm array element, a GNU parallel job), and collecting the
 * summaries of whatever finished while naming what is missing or failed.
 *
 * Task list: line I (1-based, as SLURM_ARRAY_TASK_ID with --array=1-N) is task I:
 *     <run id> <vtube run options>
 * e.g. "H3_G2_f10_s1_c20_tr5 --cycles 20 --transient 5 --H 3 --gamma 2 --freq 10 --seed 1":
 * the run options given to the sweep, as given and in their order (less --seed), then the grid
 * point and its seed, exactly (shortest text that reads back to the same double). A task applies
 * them to the defaults as `vtube run` and `vtube sweep` do and checks that they give its id, so a
 * list made by a vtube with other defaults is refused instead of giving other runs under the same
 * names. Fields are separated by single spaces; no line is a comment.
 *
 * Files of a task (id X) under SWEEP: runs/.task-X@HOST-PID while running, renamed to runs/X
 * once analysed (complete = runs/X/analysis.json exists); failed/X.txt records a failure (written
 * through a temporary name and renamed; removed when task X starts again). No two tasks share a
 * file; the summaries are written by --collect only. */
#ifndef VT_CLI_SWEEP_TASKS_H
#define VT_CLI_SWEEP_TASKS_H

#include <stddef.h>

#include "vt_sim.h"

/* The run options of a sweep's command line, as given (getopt code and argument). */
typedef struct vt_sweep_given {
    size_t n;
    int overflow;         /* more than fit in the table */
    int code[256];
    const char *arg[256]; /* NULL for options without a value */
} vt_sweep_given;

/* Record run option `code` (a vt_cli_run_longopts value) with its argument. */
void vt_sweep_given_note(vt_sweep_given *g, int code, const char *arg);

/* Write the task list of n grid points to path (through a temporary name, renamed): the
 * parameters of point i are at (const char *)first + i * stride. Returns an exit code; prints
 * the count unless quiet. */
int vt_sweep_tasks_emit(const char *path, const vt_sweep_given *g, const vt_sim_params *first,
                        size_t stride, size_t n, int quiet);

/* Run task `index` (1-based) of tasks_path (NULL: SWEEP/tasks.txt) into sweep_dir/runs/, unless
 * it is already complete. SIGINT/SIGTERM stop the run; nothing incomplete is left under its id.
 * Returns an exit code (0 done or already complete, 1 failed, 2 bad task list or index). */
int vt_sweep_task_run(const char *sweep_dir, const char *tasks_path, int index, int quiet);

/* Write SWEEP/summary.csv and summary_points.csv from every complete run, then name every task
 * of the list (NULL: SWEEP/tasks.txt) that is not complete, failed (with its message) or
 * missing. Returns 0 when all tasks are complete, 1 otherwise (the summaries are still written). */
int vt_sweep_collect(const char *sweep_dir, const char *tasks_path, int quiet);

#endif
