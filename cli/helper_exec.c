/* Commands that live in a helper program: `vtube movie` is vtube-movie, the only program linked
 * with libav (its ~170 shared libraries took ~70 ms to load at every start of vtube). vtube
 * replaces itself with the helper, so the helper's output, exit status and signals are the
 * command's. The helper sits next to vtube in the build tree and in VT_HELPER_DIR (relative to
 * vtube's folder) once installed, as git finds its git-* programs. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#ifndef VT_HELPER_DIR
#define VT_HELPER_DIR "../libexec/vtube"
#endif

/* The folder of the running vtube (symbolic links resolved): 0, or −1 when unknown. */
static int own_folder(char *dir, size_t size)
{
    ssize_t n = readlink("/proc/self/exe", dir, size - 1);
    if (n <= 0 || (size_t)n >= size - 1)
        return -1;
    dir[n] = '\0';
    char *slash = strrchr(dir, '/');
    if (!slash)
        return -1;
    *slash = '\0';
    return 0;
}

/* The first of dir/name and dir/VT_HELPER_DIR/name that is executable, into path. */
static int find_helper(const char *name, const char *dir, char *path, size_t size, char *tried,
                       size_t tsize)
{
    const char *where[2] = {"", VT_HELPER_DIR "/"};
    tried[0] = '\0';
    for (int k = 0; k < 2; k++) {
        int len = snprintf(path, size, "%s/%s%s", dir, where[k], name);
        if (len < 0 || (size_t)len >= size)
            continue;
        if (access(path, X_OK) == 0)
            return 0;
        size_t used = strlen(tried);
        snprintf(tried + used, tsize - used, "%s%s", used ? " and " : "", path);
    }
    return -1;
}

/* Replace this process with the helper program name, given argv[0 .. argc) (argv[0] the
 * command's name). */
static int exec_helper(const char *name, int argc, char **argv)
{
    char dir[PATH_MAX], path[PATH_MAX + 64], tried[2 * PATH_MAX + 200];
    if (own_folder(dir, sizeof dir) != 0)
        return vt_cli_failf("cannot find the folder of vtube (/proc/self/exe), so not %s either",
                            name);
    if (find_helper(name, dir, path, sizeof path, tried, sizeof tried) != 0)
        return vt_cli_failf("'vtube %s' needs the program %s, which is not installed (looked "
                            "for %s); build it with vtube (scripts/setup.sh) or install both "
                            "(cmake --install)",
                            argv[0], name, tried);
    char **args = calloc((size_t)argc + 2, sizeof *args);
    if (!args)
        return vt_cli_failf("out of memory");
    args[0] = path;
    for (int k = 0; k < argc; k++)
        args[k + 1] = argv[k];
    fflush(NULL);
    execv(path, args);
    const int e = errno;
    free(args);
    return vt_cli_failf("cannot start %s: %s", path, strerror(e));
}

int vt_cmd_movie_helper(int argc, char **argv)
{
    return exec_helper("vtube-movie", argc, argv);
}
