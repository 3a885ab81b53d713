/* Shared pieces of the vtube command line: the subcommand entry points, strict value parsing,
 * error reporting with git-style exit codes, and the terminal progress line. */
#ifndef VT_CLI_H
#define VT_CLI_H

#include <stdint.h>
#include <stdio.h>

#include "vt_err.h"
#include "vt_sim.h"
#include "vt_frames.h"

/* Exit codes: 0 success, 1 failure at run time, 2 bad usage. */
enum { VT_EXIT_OK = 0, VT_EXIT_FAIL = 1, VT_EXIT_USAGE = 2 };

/* Subcommands: argv[0] is the subcommand name. Each returns an exit code. */
int vt_cmd_run(int argc, char **argv);
int vt_cmd_analyze(int argc, char **argv);
int vt_cmd_render(int argc, char **argv);
int vt_cmd_movie(int argc, char **argv);
int vt_cmd_sweep(int argc, char **argv);
int vt_cmd_figure(int argc, char **argv);
int vt_cmd_imgdiff(int argc, char **argv);
int vt_cmd_validate(int argc, char **argv);
int vt_cmd_export(int argc, char **argv);
int vt_cmd_resume(int argc, char **argv);
int vt_cmd_extend(int argc, char **argv);
/* `vtube movie` in vtube: replaces this process with vtube-movie, whose vt_cmd_movie does the
 * work (helper_exec.c); returns VT_EXIT_FAIL, with the reason printed, only when it cannot. */
int vt_cmd_movie_helper(int argc, char **argv);

/* Print "vtube CMD: <message>" and the usage text to stderr; returns VT_EXIT_USAGE. */
int vt_cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* After getopt_long returned '?' or ':' (with opterr = 0 and a leading ':' in the short
 * options): name the unknown option or the option missing its value; returns VT_EXIT_USAGE. */
int vt_cli_bad_option(const char *cmd, const char *usage, int c, char **argv);
/* The one operand NAME (e.g. RUN) left after the options: a usage error when it is missing or
 * followed by another; returns 0 and sets *out otherwise. */
int vt_cli_one_operand(const char *cmd, const char *usage, int argc, char **argv,
                       const char *name, const char **out);
/* Print "vtube: error: <err->msg>" to stderr; returns VT_EXIT_FAIL. */
int vt_cli_fail(const vt_err *err);
/* Print "vtube: error: <message>"; returns VT_EXIT_FAIL. */
int vt_cli_failf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* vt_warn_fn that prints "vtube: warning: <message>" to stderr. */
void vt_cli_warn(void *user, const char *message);
/* An error record whose warnings go to stderr. */
void vt_cli_err_init(vt_err *err);

/* Strict parsers: the whole text must be a finite number within [lo, hi]. On failure they print
 * the option, the value and the reason with the usage, and return VT_EXIT_USAGE; 0 on success. */
int vt_cli_double(const char *cmd, const char *usage, const char *opt, const char *text, double lo,
                  double hi, double *out);
int vt_cli_int(const char *cmd, const char *usage, const char *opt, const char *text, long lo,
               long hi, int *out);
int vt_cli_u64(const char *cmd, const char *usage, const char *opt, const char *text,
               uint64_t *out);

/* Flush stdout and report a failed write (e.g. a full disk or closed pipe); returns the exit code
 * to use: code when stdout is fine, VT_EXIT_FAIL otherwise. */
int vt_cli_finish(int code);

/* Make dir for output: create it, or accept it when empty, or when force is set. Prints the
 * reason and returns VT_EXIT_FAIL on failure, 0 on success. */
int vt_cli_prepare_outdir(const char *dir, int force);

/* Open the frames of RUN, a run directory (RUN/frames.vtf) or a .vtf file; path (size bytes)
 * receives the file opened. When the run has no frames the message says how to record them; a
 * truncated file opens with a warning through err naming the count of complete frames. */
vt_status vt_cli_open_frames(vt_frames_reader **r, const char *run, char *path, size_t size,
                             vt_err *err);
/* The same without the path. */
vt_status vt_cli_open_run_frames(vt_frames_reader **r, const char *run, vt_err *err);

/* Progress on stderr. On a terminal, one line redrawn in place: "label [###...] 37%  1234/5000
 * cycles  55.2 cycles/s  left 1:08". Elsewhere (a log, a Slurm output file, reproduce.log), a
 * plain line of the same content every VT_PROGRESS_INTERVAL seconds (10 by default), so that a
 * long job is never silent for minutes. Off with -q. */
typedef enum vt_cli_progress_mode {
    VT_CLI_PROGRESS_OFF,
    VT_CLI_PROGRESS_TERMINAL,
    VT_CLI_PROGRESS_LINES
} vt_cli_progress_mode;

typedef struct vt_cli_progress {
    vt_cli_progress_mode mode;
    double t_start;     /* monotonic seconds at start */
    double t_last;      /* last line drawn or printed (< 0: none yet) */
    double interval;    /* seconds between lines */
    const char *unit;   /* what the rate counts, e.g. "cycles" */
    int open;           /* a terminal line is drawn and not ended */
} vt_cli_progress;

void vt_cli_progress_init(vt_cli_progress *p, const char *unit);
void vt_cli_progress_off(vt_cli_progress *p);
/* done of total units: the rate and the time left come from the units. */
void vt_cli_progress_update(vt_cli_progress *p, const char *label, double done, double total);
/* A fraction of weighted work (a sweep: disks x steps): the time left comes from the fraction,
 * count is shown as it is ("12/40 runs"). */
void vt_cli_progress_work(vt_cli_progress *p, const char *label, double fraction,
                          const char *count);
/* A phase without a measure of its progress (settling): shown at once on a terminal. */
void vt_cli_progress_note(vt_cli_progress *p, const char *label, const char *text);
void vt_cli_progress_done(vt_cli_progress *p);
double vt_cli_now(void); /* monotonic seconds */

/* ---- a run on the engine (run_session.c) ---- */

/* The progress line and SIGINT/SIGTERM of one run; hooks go to vt_sim_run_*. */
typedef struct vt_cli_run_session {
    vt_cli_progress bar;
    double cycles_total, settle_max;
    vt_sim_run_hooks hooks;
} vt_cli_run_session;

void vt_cli_run_session_begin(vt_cli_run_session *rs, double cycles_total, double settle_max,
                              int quiet);
void vt_cli_run_session_end(vt_cli_run_session *rs);
/* End the session after a failure and say what happened and how to go on (resume when the run
 * has a checkpoint); returns the exit code. */
int vt_cli_run_session_fail(vt_cli_run_session *rs, const char *dir, const vt_err *err);

#endif
