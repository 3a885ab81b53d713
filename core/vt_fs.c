/* File-system utilities (see vt_fs.h). */
#define _XOPEN_SOURCE 700
#include "vt_fs.h"

#include <errno.h>
#include <ftw.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

char *vt_fs_path_join(const char *dir, const char *name)
{
    size_t a = strlen(dir), b = strlen(name);
    char *p = malloc(a + b + 2);
    if (!p)
        return NULL;
    memcpy(p, dir, a);
    p[a] = '/';
    memcpy(p + a + 1, name, b + 1);
    return p;
}

vt_status vt_fs_path_join_buf(char *buf, size_t size, const char *dir, const char *name,
                              vt_err *err)
{
    int k = snprintf(buf, size, "%s/%s", dir, name);
    if (k < 0 || (size_t)k >= size)
        return vt_err_set(err, VT_EINVAL, "path too long (%zu bytes at most): %s/%s", size - 1,
                          dir, name);
    return VT_OK;
}

int vt_fs_exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

int vt_fs_is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

vt_status vt_fs_mkdir(const char *path, vt_err *err)
{
    if (mkdir(path, 0777) == 0)
        return VT_OK;
    int e = errno;
    if (e == EEXIST && vt_fs_is_dir(path))
        return VT_OK;
    if (e == EEXIST)
        return vt_err_set(err, VT_EIO, "cannot create the directory %s: a file of that name exists",
                          path);
    return vt_err_set(err, VT_EIO, "cannot create the directory %s: %s", path, strerror(e));
}

vt_status vt_fs_mkdir_p(const char *path, vt_err *err)
{
    char *buf = strdup(path);
    if (!buf)
        return vt_err_set(err, VT_ENOMEM, "out of memory");
    vt_status st = VT_OK;
    /* Each prefix ending before a '/' (the root and empty components need no mkdir). */
    for (char *p = buf + 1; *p && st == VT_OK; p++) {
        if (*p != '/' || p[-1] == '/')
            continue;
        *p = '\0';
        st = vt_fs_mkdir(buf, err);
        *p = '/';
    }
    if (st == VT_OK)
        st = vt_fs_mkdir(buf, err);
    free(buf);
    return st;
}

vt_status vt_fs_mkdir_parents(const char *file_path, vt_err *err)
{
    const char *slash = strrchr(file_path, '/');
    if (!slash || slash == file_path)
        return VT_OK;
    char *dir = strndup(file_path, (size_t)(slash - file_path));
    if (!dir)
        return vt_err_set(err, VT_ENOMEM, "out of memory");
    vt_status st = vt_fs_mkdir_p(dir, err);
    free(dir);
    return st;
}

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path) == 0 || errno == ENOENT ? 0 : -1;
}

vt_status vt_fs_rmtree(const char *path, vt_err *err)
{
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno == ENOENT)
            return VT_OK;
        return vt_err_set(err, VT_EIO, "cannot remove %s: %s", path, strerror(errno));
    }
    if (nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS) != 0)
        return vt_err_set(err, VT_EIO, "cannot remove %s: %s", path, strerror(errno));
    return VT_OK;
}

int vt_fs_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

vt_status vt_fs_read_all(const char *path, size_t max_bytes, char **out, size_t *len,
                         vt_err *err)
{
    *out = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return vt_err_set(err, VT_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = max_bytes < (1 << 16) ? max_bytes : (1 << 16), n = 0;
    /* A regular file's size as the first guess (one byte more, so that the read which finds its
     * end needs no room): growing by doubling from 64 KB copied a series.csv of 1.4 MB five
     * times. A file that grows meanwhile still grows the buffer. */
    struct stat sb;
    if (fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size > 0)
        cap = (uintmax_t)sb.st_size < max_bytes ? (size_t)sb.st_size + 1 : max_bytes;
    char *buf = malloc(cap + 1);
    vt_status st = buf ? VT_OK : vt_err_set(err, VT_ENOMEM, "%s: out of memory", path);
    while (st == VT_OK) {
        if (n == cap) {
            char probe;
            if (cap >= max_bytes) {
                /* Full: the file fits only if nothing follows. */
                if (fread(&probe, 1, 1, f) == 1)
                    st = vt_err_set(err, VT_EFORMAT, "%s: larger than %zu bytes, refused", path,
                                    max_bytes);
                break;
            }
            size_t nc = cap > max_bytes / 2 ? max_bytes : 2 * cap;
            char *nb = realloc(buf, nc + 1);
            if (!nb) {
                st = vt_err_set(err, VT_ENOMEM, "%s: out of memory", path);
                break;
            }
            buf = nb;
            cap = nc;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    if (st == VT_OK && ferror(f))
        st = vt_err_set(err, VT_EIO, "%s: read failed: %s", path, strerror(errno));
    fclose(f);
    if (st != VT_OK) {
        free(buf);
        return st;
    }
    buf[n] = '\0';
    *out = buf;
    *len = n;
    return VT_OK;
}

uint32_t vt_fs_crc32(const void *p, size_t len)
{
    const unsigned char *b = p;
    uLong c = crc32(0L, Z_NULL, 0);
    while (len > 0) {
        uInt chunk = len > 0x40000000u ? 0x40000000u : (uInt)len;
        c = crc32(c, b, chunk);
        b += chunk;
        len -= chunk;
    }
    return (uint32_t)c;
}
