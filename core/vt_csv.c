/* The CSV reader (see vt_csv.h): the file is read once into one buffer, split in place into
 * NUL-terminated fields, and indexed by row and column. */
#include "vt_csv.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vt_fs.h"

struct vt_csv {
    char *name;     /* file name for messages */
    char *text;     /* the whole file, fields NUL-terminated in place */
    size_t ncols;
    size_t nrows;
    char **cell;    /* [(nrows + 1) * ncols]: row 0 is the header */
    size_t *line;   /* [nrows + 1] line of each row in the file */
};

void vt_csv_free(vt_csv *c)
{
    if (!c)
        return;
    free(c->name);
    free(c->text);
    free(c->cell);
    free(c->line);
    free(c);
}

static int is_blank(char ch)
{
    return ch == ' ' || ch == '\t';
}

/* Trim [b, e) of spaces, tabs and a CR, then terminate it; returns the field's start. */
static char *close_field(char *b, char *e)
{
    while (b < e && is_blank(*b))
        b++;
    while (e > b && (is_blank(e[-1]) || e[-1] == '\r'))
        e--;
    *e = '\0';
    return b;
}

/* Fields of one line [b, e) (e points at '\n' or the end) into cells; returns their count, or
 * (size_t)-1 when there are more than max. */
static size_t split_line(char *b, char *e, char **cells, size_t max)
{
    size_t n = 0;
    for (;;) {
        char *c = memchr(b, ',', (size_t)(e - b));
        char *fe = c ? c : e;
        if (n == max)
            return (size_t)-1;
        cells[n++] = close_field(b, fe);
        if (!c)
            return n;
        b = c + 1;
    }
}

static int line_is_blank(const char *b, const char *e)
{
    for (; b < e; b++)
        if (!is_blank(*b) && *b != '\r')
            return 0;
    return 1;
}

/* Count the lines (upper bound on rows) and check for NUL bytes. */
static vt_status scan(const vt_csv *c, size_t len, size_t *lines, vt_err *err)
{
    const char *nul = memchr(c->text, '\0', len);
    if (nul) {
        size_t line = 1;
        for (const char *q = c->text; q < nul; q++)
            line += *q == '\n';
        return vt_err_set(err, VT_EFORMAT, "%s: line %zu: a NUL byte (not a text table)", c->name,
                          line);
    }
    size_t n = 1;
    for (size_t i = 0; i < len; i++)
        n += c->text[i] == '\n';
    *lines = n;
    return VT_OK;
}

static vt_status split_header(vt_csv *c, char *eol, vt_err *err)
{
    size_t n = 1;
    for (const char *q = c->text; q < eol; q++)
        n += *q == ',';
    if (n > VT_CSV_MAX_COLUMNS)
        return vt_err_set(err, VT_EFORMAT, "%s: line 1: %zu columns, at most %d are read", c->name,
                          n, VT_CSV_MAX_COLUMNS);
    c->ncols = n;
    return VT_OK;
}

static vt_status split_rows(vt_csv *c, size_t len, size_t lines, vt_err *err)
{
    char *end = c->text + len, *p = c->text;
    char *eol = memchr(p, '\n', len);
    if (!eol)
        eol = end;
    vt_status st = split_header(c, eol, err);
    if (st)
        return st;
    c->cell = malloc(lines * c->ncols * sizeof *c->cell);
    c->line = malloc(lines * sizeof *c->line);
    if (!c->cell || !c->line)
        return vt_err_set(err, VT_ENOMEM, "%s: out of memory for %zu lines", c->name, lines);
    size_t row = 0, line = 0;
    for (;;) {
        line++;
        if (row == 0 || !line_is_blank(p, eol)) {
            size_t got = split_line(p, eol, c->cell + row * c->ncols, c->ncols);
            if (got != c->ncols) {
                size_t have = got == (size_t)-1 ? c->ncols + 1 : got;
                return vt_err_set(err, VT_EFORMAT, "%s: line %zu: %s%zu fields, the header has %zu",
                                  c->name, line, got == (size_t)-1 ? "more than " : "",
                                  got == (size_t)-1 ? c->ncols : have, c->ncols);
            }
            c->line[row++] = line;
        }
        if (eol >= end)
            break;
        p = eol + 1;
        eol = memchr(p, '\n', (size_t)(end - p));
        if (!eol)
            eol = end;
    }
    c->nrows = row - 1;
    return VT_OK;
}

/* vt_csv_parse on text, a malloc'd buffer of len + 1 bytes that the table takes over (freed on
 * failure too): a file read whole is not copied again. */
static vt_status parse_owned(const char *name, char *text, size_t len, vt_csv **out,
                             vt_err *err)
{
    *out = NULL;
    vt_csv *c = calloc(1, sizeof *c);
    if (!c) {
        free(text);
        return vt_err_set(err, VT_ENOMEM, "out of memory");
    }
    c->text = text;
    c->text[len] = '\0';
    c->name = strdup(name);
    if (!c->name) {
        vt_csv_free(c);
        return vt_err_set(err, VT_ENOMEM, "%s: out of memory", name);
    }
    vt_status st = VT_OK;
    size_t lines = 0;
    if (len == 0)
        st = vt_err_set(err, VT_EFORMAT, "%s: line 1: the file is empty (no header row)", name);
    if (st == VT_OK)
        st = scan(c, len, &lines, err);
    if (st == VT_OK)
        st = split_rows(c, len, lines, err);
    if (st != VT_OK) {
        vt_csv_free(c);
        return st;
    }
    *out = c;
    return VT_OK;
}

vt_status vt_csv_parse(const char *name, const char *text, size_t len, vt_csv **out,
                       vt_err *err)
{
    *out = NULL;
    char *copy = malloc(len + 1);
    if (!copy)
        return vt_err_set(err, VT_ENOMEM, "%s: out of memory", name);
    memcpy(copy, text, len);
    return parse_owned(name, copy, len, out, err);
}

vt_status vt_csv_read(const char *path, vt_csv **out, vt_err *err)
{
    *out = NULL;
    char *buf;
    size_t len;
    vt_status st = vt_fs_read_all(path, VT_CSV_MAX_BYTES, &buf, &len, err);
    if (st)
        return st;
    return parse_owned(path, buf, len, out, err); /* buf: len + 1 bytes (vt_fs_read_all) */
}

size_t vt_csv_rows(const vt_csv *c)
{
    return c->nrows;
}

size_t vt_csv_cols(const vt_csv *c)
{
    return c->ncols;
}

const char *vt_csv_name(const vt_csv *c)
{
    return c->name;
}

const char *vt_csv_header(const vt_csv *c, size_t col)
{
    return col < c->ncols ? c->cell[col] : NULL;
}

size_t vt_csv_line(const vt_csv *c, size_t row)
{
    return row < c->nrows ? c->line[row + 1] : 0;
}

long vt_csv_find(const vt_csv *c, const char *name)
{
    for (size_t k = 0; k < c->ncols; k++)
        if (!strcmp(c->cell[k], name))
            return (long)k;
    return -1;
}

vt_status vt_csv_require(const vt_csv *c, const char *name, size_t *col, vt_err *err)
{
    long k = vt_csv_find(c, name);
    if (k < 0)
        return vt_err_set(err, VT_EFORMAT, "%s: line 1: the header has no column \"%s\"", c->name,
                          name);
    *col = (size_t)k;
    return VT_OK;
}

const char *vt_csv_cell(const vt_csv *c, size_t row, size_t col)
{
    if (row >= c->nrows || col >= c->ncols)
        return NULL;
    return c->cell[(row + 1) * c->ncols + col];
}

/* "line N: column "X"" of a cell, for messages. */
#define CELL_WHERE "%s: line %zu: column \"%s\""
#define CELL_ARGS(c, row, col) (c)->name, vt_csv_line(c, row), vt_csv_header(c, col)

vt_status vt_csv_double(const vt_csv *c, size_t row, size_t col, unsigned flags, double *out,
                        vt_err *err)
{
    const char *t = vt_csv_cell(c, row, col);
    if (!t)
        return vt_err_set(err, VT_EINVAL, "%s: no cell at row %zu, column %zu", c->name, row, col);
    char *end;
    errno = 0;
    double v = *t ? strtod(t, &end) : 0.0;
    if (!*t || *end)
        return vt_err_set(err, VT_EFORMAT, CELL_WHERE ": '%.40s' is not a number",
                          CELL_ARGS(c, row, col), t);
    if (!isfinite(v) && !((flags & VT_CSV_NAN_OK) && isnan(v)))
        return vt_err_set(err, VT_EFORMAT, CELL_WHERE " is %.40s (not finite)", CELL_ARGS(c, row, col),
                          t);
    *out = v;
    return VT_OK;
}

vt_status vt_csv_long(const vt_csv *c, size_t row, size_t col, long lo, long hi, long *out,
                      vt_err *err)
{
    const char *t = vt_csv_cell(c, row, col);
    if (!t)
        return vt_err_set(err, VT_EINVAL, "%s: no cell at row %zu, column %zu", c->name, row, col);
    char *end;
    errno = 0;
    long v = *t ? strtol(t, &end, 10) : 0;
    if (!*t || *end || errno == ERANGE)
        return vt_err_set(err, VT_EFORMAT, CELL_WHERE ": '%.40s' is not a whole number",
                          CELL_ARGS(c, row, col), t);
    if (v < lo || v > hi)
        return vt_err_set(err, VT_EFORMAT, CELL_WHERE ": %ld is outside [%ld, %ld]",
                          CELL_ARGS(c, row, col), v, lo, hi);
    *out = v;
    return VT_OK;
}

vt_status vt_csv_u64(const vt_csv *c, size_t row, size_t col, uint64_t *out, vt_err *err)
{
    const char *t = vt_csv_cell(c, row, col);
    if (!t)
        return vt_err_set(err, VT_EINVAL, "%s: no cell at row %zu, column %zu", c->name, row, col);
    uint64_t v = 0;
    int ok = *t != '\0';
    for (const char *q = t; ok && *q; q++) {
        unsigned d = (unsigned)(*q - '0');
        if (d > 9 || v > (UINT64_MAX - d) / 10)
            ok = 0;
        else
            v = v * 10 + d;
    }
    if (!ok)
        return vt_err_set(err, VT_EFORMAT,
                          CELL_WHERE ": '%.40s' is not an unsigned 64-bit whole number",
                          CELL_ARGS(c, row, col), t);
    *out = v;
    return VT_OK;
}
