/* Value parsing, error reporting, output directories and progress for every subcommand. */
#include <dirent.h>
#include <getopt.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

int vt_cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "vtube %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n\n%s", usage ? usage : "");
    return VT_EXIT_USAGE;
}

int vt_cli_bad_option(const char *cmd, const char *usage, int c, char **argv)
{
    const char *opt = argv[optind - 1];
    if (c == ':')
        return vt_cli_usage_error(cmd, usage, "option '%s' needs a value", opt);
    if (optopt && !(opt[0] == '-' && opt[1] == '-'))
        return vt_cli_usage_error(cmd, usage, "unknown option '-%c'", optopt);
    return vt_cli_usage_error(cmd, usage, "unknown option '%s'", opt);
}

int vt_cli_one_operand(const char *cmd, const char *usage, int argc, char **argv,
                       const char *name, const char **out)
{
    if (optind >= argc)
        return vt_cli_usage_error(cmd, usage, "missing %s", name);
    if (optind + 1 < argc)
        return vt_cli_usage_error(cmd, usage, "unexpected argument '%s'", argv[optind + 1]);
    *out = argv[optind];
    return 0;
}

int vt_cli_fail(const vt_err *err)
{
    fprintf(stderr, "vtube: error: %s\n", err && err->msg[0] ? err->msg : "unknown failure");
    return VT_EXIT_FAIL;
}

int vt_cli_failf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "vtube: error: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    return VT_EXIT_FAIL;
}

void vt_cli_warn(void *user, const char *message)
{
    (void)user;
    fprintf(stderr, "vtube: warning: %s\n", message);
}

void vt_cli_err_init(vt_err *err)
{
    memset(err, 0, sizeof *err);
    err->warn = vt_cli_warn;
}

int vt_cli_double(const char *cmd, const char *usage, const char *opt, const char *text, double lo,
                  double hi, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
        return vt_cli_usage_error(cmd, usage, "%s: '%s' is not a number", opt, text);
    if (v < lo || v > hi)
        return vt_cli_usage_error(cmd, usage, "%s: %s is out of range [%g, %g]", opt, text, lo, hi);
    *out = v;
    return 0;
}

int vt_cli_int(const char *cmd, const char *usage, const char *opt, const char *text, long lo,
               long hi, int *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE)
        return vt_cli_usage_error(cmd, usage, "%s: '%s' is not a whole number", opt, text);
    if (v < lo || v > hi)
        return vt_cli_usage_error(cmd, usage, "%s: %s is out of range [%ld, %ld]", opt, text, lo,
                                  hi);
    *out = (int)v;
    return 0;
}

int vt_cli_u64(const char *cmd, const char *usage, const char *opt, const char *text, uint64_t *out)
{
    char *end = NULL;
    errno = 0;
    if (text[0] == '-' || text[0] == '\0')
        return vt_cli_usage_error(cmd, usage, "%s: '%s' is not a non-negative whole number", opt,
                                  text);
    unsigned long long v = strtoull(text, &end, 10);
    if (*end != '\0' || errno == ERANGE)
        return vt_cli_usage_error(cmd, usage, "%s: '%s' is not a non-negative whole number", opt,
                                  text);
    *out = (uint64_t)v;
    return 0;
}

int vt_cli_finish(int code)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "vtube: error: writing to standard output failed: %s\n", strerror(errno));
        return VT_EXIT_FAIL;
    }
    return code;
}

static int dir_is_empty(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    struct dirent *e;
    int empty = 1;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            empty = 0;
            break;
        }
    closedir(d);
    return empty;
}

int vt_cli_prepare_outdir(const char *dir, int force)
{
    struct stat st;
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode))
            return vt_cli_failf("%s exists and is not a directory", dir);
        if (!force && !dir_is_empty(dir))
            return vt_cli_failf("%s exists and is not empty (use --force to write into it)", dir);
        if (access(dir, W_OK) != 0)
            return vt_cli_failf("cannot write into %s: %s", dir, strerror(errno));
        return 0;
    }
    if (mkdir(dir, 0777) != 0)
        return vt_cli_failf("cannot create %s: %s", dir, strerror(errno));
    return 0;
}

double vt_cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void vt_cli_progress_init(vt_cli_progress *p, const char *unit)
{
    p->enabled = isatty(STDERR_FILENO);
    p->t_start = vt_cli_now();
    p->t_last = -1.0;
    p->unit = unit;
}

void vt_cli_progress_update(vt_cli_progress *p, const char *label, double done, double total)
{
    if (!p->enabled)
        return;
    double now = vt_cli_now();
    if (p->t_last >= 0 && now - p->t_last < 0.1 && done < total)
        return;
    p->t_last = now;
    double el = now - p->t_start;
    /* A rate from the first fraction of a second is noise: show it after half a second. */
    double rate = el > 0.5 ? done / el : 0;
    double left = rate > 0 ? (total - done) / rate : 0;
    int pct = total > 0 ? (int)(100.0 * done / total) : 0;
    int width = 24, fill = total > 0 ? (int)(width * done / total) : 0;
    char bar[32];
    for (int i = 0; i < width; i++)
        bar[i] = i < fill ? '#' : '.';
    bar[width] = '\0';
    if (rate > 0)
        fprintf(stderr, "\r%-10s [%s] %3d%%  %.0f/%.0f %s  %.1f %s/s  left %d:%02d ", label, bar,
                pct, done, total, p->unit, rate, p->unit, (int)left / 60, (int)left % 60);
    else
        fprintf(stderr, "\r%-10s [%s] %3d%%  %.0f/%.0f %s%28s", label, bar, pct, done, total,
                p->unit, "");
    fflush(stderr);
}

void vt_cli_progress_done(vt_cli_progress *p)
{
    if (p->enabled && p->t_last >= 0)
        fprintf(stderr, "\n");
}
