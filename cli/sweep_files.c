/* File-system chores of a sweep: removing a directory tree, making directories, and clearing
 * the temporary run directories that an interrupted sweep left behind. */
#define _XOPEN_SOURCE 700
#include "sweep_files.h"

#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "vt_an_summary.h"

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path) == 0 || errno == ENOENT ? 0 : -1;
}

int vt_sweep_rmtree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return errno == ENOENT ? 0 : -1;
    return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

int vt_sweep_mkdir(const char *path)
{
    if (mkdir(path, 0777) == 0)
        return 0;
    struct stat st;
    if (errno == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return 0;
    return -1;
}

int vt_sweep_mkdir_p(const char *path)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return -1;
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (vt_sweep_mkdir(buf) != 0)
                return -1;
            *p = '/';
        }
    return vt_sweep_mkdir(buf);
}

int vt_sweep_clear_stale(const char *runs_dir)
{
    DIR *d = opendir(runs_dir);
    if (!d)
        return 0;
    int removed = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        /* .tmp-<pid>-<id>: its sweep process is gone when kill(pid, 0) says ESRCH. */
        if (strncmp(e->d_name, ".tmp-", 5) != 0)
            continue;
        long pid = strtol(e->d_name + 5, NULL, 10);
        if (pid > 0 && (kill((pid_t)pid, 0) == 0 || errno != ESRCH))
            continue;
        char path[4352];
        snprintf(path, sizeof path, "%s/%s", runs_dir, e->d_name);
        if (vt_sweep_rmtree(path) == 0)
            removed++;
    }
    closedir(d);
    return removed;
}

int vt_sweep_write_summaries(const char *dir, int quiet, size_t *rows)
{
    vt_err err;
    vt_cli_err_init(&err);
    vt_an_summary *sum;
    size_t incomplete = 0;
    if (vt_an_summary_collect(dir, &sum, &incomplete, &err) != VT_OK)
        return vt_cli_fail(&err);
    vt_status st = vt_an_summary_write(sum, dir, &err);
    size_t n = sum->n;
    vt_an_summary_point *pts = NULL;
    size_t np = 0;
    if (st == VT_OK)
        st = vt_an_summary_points(sum, &pts, &np, &err);
    free(pts);
    vt_an_summary_free(sum);
    if (st != VT_OK)
        return vt_cli_fail(&err);
    if (!quiet)
        printf("wrote %s/summary.csv (%zu runs) and %s/summary_points.csv (%zu grid points)%s\n",
               dir, n, dir, np, incomplete ? "; some run directories are incomplete" : "");
    if (rows)
        *rows = n;
    return 0;
}
