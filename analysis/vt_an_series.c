/* Reading a run's input: series.csv (header row, columns found by name) and the two keys of
 * run.json the analysis needs, so series from other codes can be analysed too. */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vt_an.h"
#include "vt_an_internal.h"

/* A series must span this many drive cycles: f0/3 needs at least 3 to be resolved at all. */
#define VT_AN_MIN_CYCLES 4

void vt_an_series_free(vt_an_series *s)
{
    if (!s)
        return;
    free(s->t);
    free(s->plate_y);
    free(s->Y);
    free(s->R);
    free(s);
}

static vt_status series_alloc(size_t cap, int with_plate, vt_an_series **out, vt_err *err)
{
    vt_an_series *s = calloc(1, sizeof *s);
    if (!s)
        return vt_err_set(err, VT_ENOMEM, "out of memory");
    if (cap == 0)
        cap = 1;
    s->t = malloc(cap * sizeof(double));
    s->Y = malloc(cap * sizeof(double));
    s->R = malloc(cap * sizeof(double));
    if (with_plate)
        s->plate_y = malloc(cap * sizeof(double));
    if (!s->t || !s->Y || !s->R || (with_plate && !s->plate_y)) {
        vt_an_series_free(s);
        return vt_err_set(err, VT_ENOMEM, "out of memory for %zu samples", cap);
    }
    *out = s;
    return VT_OK;
}

/* The checks every series passes, wherever it came from. */
static vt_status series_check_rate(const vt_an_series *s, const char *what, size_t last_line,
                                   vt_err *err)
{
    size_t need = (size_t)VT_AN_MIN_CYCLES * (size_t)s->samples_per_cycle;
    if (s->n < need)
        return vt_err_set(err, VT_EFORMAT,
                          "%s: line %zu: the series ends after %zu samples; at least %zu (%d drive "
                          "cycles of %d samples) are needed",
                          what, last_line, s->n, need, VT_AN_MIN_CYCLES, s->samples_per_cycle);
    double dt_json = 1.0 / (s->freq * s->samples_per_cycle);
    double dt_mean = (s->t[s->n - 1] - s->t[0]) / (double)(s->n - 1);
    if (fabs(dt_mean - dt_json) > 0.01 * dt_json)
        return vt_err_set(err, VT_EFORMAT,
                          "%s: samples are %.6g s apart on average but freq * samples_per_cycle in "
                          "run.json implies %.6g s",
                          what, dt_mean, dt_json);
    if (fabs(dt_mean - dt_json) > 1e-6 * dt_json)
        vt_err_warn(err, "%s: samples are %.9g s apart on average, run.json implies %.9g s; the "
                         "analysis uses run.json's rate",
                    what, dt_mean, dt_json);
    return VT_OK;
}

vt_status vt_an_series_from_arrays(size_t n, const double *t, const double *Y, const double *R,
                                   double freq, int samples_per_cycle, vt_an_series **out,
                                   vt_err *err)
{
    if (!(isfinite(freq) && freq > 0) || samples_per_cycle < 2)
        return vt_err_set(err, VT_EINVAL, "freq %g must be > 0 and samples_per_cycle %d >= 2",
                          freq, samples_per_cycle);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(t[i]) || !isfinite(Y[i]) || !isfinite(R[i]))
            return vt_err_set(err, VT_EFORMAT, "sample %zu: a value is not finite", i);
        if (i > 0 && !(t[i] > t[i - 1]))
            return vt_err_set(err, VT_EFORMAT, "sample %zu: t = %.17g is not after %.17g", i,
                              t[i], t[i - 1]);
    }
    vt_an_series *s;
    vt_status st = series_alloc(n, 0, &s, err);
    if (st)
        return st;
    memcpy(s->t, t, n * sizeof(double));
    memcpy(s->Y, Y, n * sizeof(double));
    memcpy(s->R, R, n * sizeof(double));
    s->n = n;
    s->freq = freq;
    s->samples_per_cycle = samples_per_cycle;
    if ((st = series_check_rate(s, "series", n, err))) {
        vt_an_series_free(s);
        return st;
    }
    *out = s;
    return VT_OK;
}

/* ---- run.json ---- */

static vt_status read_run_json(const char *path, double *freq, int *spc, vt_err *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return vt_err_set(err, VT_EIO, "%s: cannot open: %s", path, strerror(errno));
    json_error_t je;
    json_t *root = json_loadf(f, 0, &je);
    fclose(f);
    if (!root)
        return vt_err_set(err, VT_EFORMAT, "%s: line %d: %s", path, je.line, je.text);
    vt_status st = VT_OK;
    if (!json_is_object(root)) {
        st = vt_err_set(err, VT_EFORMAT, "%s: line 1: the top level is not a JSON object", path);
        goto done;
    }
    json_t *jf = json_object_get(root, "freq");
    json_t *js = json_object_get(root, "samples_per_cycle");
    if (!jf || !js) {
        st = vt_err_set(err, VT_EFORMAT, "%s: missing key \"%s\" in the top-level object", path,
                        !jf ? "freq" : "samples_per_cycle");
        goto done;
    }
    if (!json_is_number(jf) || !(json_number_value(jf) > 0) || !isfinite(json_number_value(jf))) {
        st = vt_err_set(err, VT_EFORMAT, "%s: key \"freq\" must be a positive number", path);
        goto done;
    }
    double sv = json_is_number(js) ? json_number_value(js) : NAN;
    if (!(sv >= 2 && sv <= 1e7) || sv != floor(sv)) {
        st = vt_err_set(err, VT_EFORMAT, "%s: key \"samples_per_cycle\" must be a whole number >= 2",
                        path);
        goto done;
    }
    *freq = json_number_value(jf);
    *spc = (int)sv;
done:
    json_decref(root);
    return st;
}

/* ---- series.csv ---- */

static char *slurp(const char *path, size_t *len, vt_err *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        vt_err_set(err, VT_EIO, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        if (n == cap) {
            char *nb = realloc(buf, 2 * cap + 1);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    int e = errno;
    fclose(f);
    if (!buf) {
        vt_err_set(err, VT_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    if (bad) {
        free(buf);
        vt_err_set(err, VT_EIO, "%s: read failed: %s", path, strerror(e));
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

/* Trim spaces and a CR around [*b, *e). */
static void trim(const char **b, const char **e)
{
    while (*b < *e && (**b == ' ' || **b == '\t'))
        (*b)++;
    while (*e > *b && ((*e)[-1] == ' ' || (*e)[-1] == '\t' || (*e)[-1] == '\r'))
        (*e)--;
}

enum { COL_T, COL_PLATE, COL_Y, COL_R, NCOL };
static const char *const col_names[NCOL] = {"t", "plate_y", "Y", "R"};

vt_status vt_an_series_read(const char *series_csv, const char *run_json, vt_an_series **out,
                            vt_err *err)
{
    double freq = 0;
    int spc = 0;
    vt_status st = read_run_json(run_json, &freq, &spc, err);
    if (st)
        return st;
    size_t len;
    char *buf = slurp(series_csv, &len, err);
    if (!buf)
        return err ? err->code : VT_EIO;

    if (len == 0) {
        free(buf);
        return vt_err_set(err, VT_EFORMAT, "%s: line 1: the file is empty (no header row)",
                          series_csv);
    }
    const char *p = buf, *end = buf + len;
    const char *eol = memchr(p, '\n', (size_t)(end - p));
    if (!eol)
        eol = end;
    /* header: find the columns by name */
    int col_of[NCOL] = {-1, -1, -1, -1};
    int ncols = 0;
    {
        const char *q = p;
        for (;;) {
            const char *c = memchr(q, ',', (size_t)(eol - q));
            const char *fe = c ? c : eol;
            const char *fb = q;
            trim(&fb, &fe);
            for (int k = 0; k < NCOL; k++)
                if ((size_t)(fe - fb) == strlen(col_names[k]) &&
                    !memcmp(fb, col_names[k], (size_t)(fe - fb)) && col_of[k] < 0)
                    col_of[k] = ncols;
            ncols++;
            if (!c)
                break;
            q = c + 1;
        }
    }
    for (int k = 0; k < NCOL; k++)
        if (col_of[k] < 0 && k != COL_PLATE) {
            free(buf);
            return vt_err_set(err, VT_EFORMAT, "%s: line 1: the header has no column \"%s\"",
                              series_csv, col_names[k]);
        }
    size_t cap = 1;
    for (const char *q = eol; q < end; q++)
        cap += *q == '\n';
    vt_an_series *s;
    if ((st = series_alloc(cap, col_of[COL_PLATE] >= 0, &s, err))) {
        free(buf);
        return st;
    }
    s->freq = freq;
    s->samples_per_cycle = spc;
    /* which of t, plate_y, Y, R each column feeds (-1: not used) */
    int *kind_of_col = malloc((size_t)ncols * sizeof(int));
    if (!kind_of_col) {
        free(buf);
        vt_an_series_free(s);
        return vt_err_set(err, VT_ENOMEM, "out of memory");
    }
    for (int c = 0; c < ncols; c++)
        kind_of_col[c] = -1;
    for (int k = 0; k < NCOL; k++)
        if (col_of[k] >= 0)
            kind_of_col[col_of[k]] = k;
    size_t line = 1;
    size_t n = 0;
    p = eol < end ? eol + 1 : end;
    while (p < end) {
        line++;
        eol = memchr(p, '\n', (size_t)(end - p));
        if (!eol)
            eol = end;
        const char *lb = p, *le = eol;
        trim(&lb, &le);
        if (lb == le) { /* blank line (e.g. a trailing newline) */
            p = eol + (eol < end);
            continue;
        }
        double v[NCOL] = {0, 0, 0, 0};
        int col = 0;
        const char *q = p;
        for (;;) {
            const char *c = memchr(q, ',', (size_t)(eol - q));
            const char *fe = c ? c : eol;
            int k = col < ncols ? kind_of_col[col] : -1;
            if (k >= 0) {
                const char *fb = q;
                trim(&fb, &fe);
                char *numend;
                errno = 0;
                double x = fb < fe ? strtod(fb, &numend) : 0.0;
                if (fb == fe || numend != fe) {
                    st = vt_err_set(err, VT_EFORMAT, "%s: line %zu: column \"%s\": '%.*s' is not a number",
                                    series_csv, line, col_names[k], (int)(fe - fb > 40 ? 40 : fe - fb), fb);
                    goto fail;
                }
                if (!isfinite(x)) {
                    st = vt_err_set(err, VT_EFORMAT, "%s: line %zu: column \"%s\" is %.*s (not finite)",
                                    series_csv, line, col_names[k], (int)(fe - fb > 40 ? 40 : fe - fb), fb);
                    goto fail;
                }
                v[k] = x;
            }
            col++;
            if (!c)
                break;
            q = c + 1;
        }
        if (col != ncols) {
            st = vt_err_set(err, VT_EFORMAT, "%s: line %zu: %d fields, the header has %d",
                            series_csv, line, col, ncols);
            goto fail;
        }
        if (n > 0 && !(v[COL_T] > s->t[n - 1])) {
            st = vt_err_set(err, VT_EFORMAT,
                            "%s: line %zu: t = %.17g does not increase (previous row t = %.17g)",
                            series_csv, line, v[COL_T], s->t[n - 1]);
            goto fail;
        }
        if (v[COL_R] < 0) {
            st = vt_err_set(err, VT_EFORMAT, "%s: line %zu: R = %.17g is negative", series_csv,
                            line, v[COL_R]);
            goto fail;
        }
        s->t[n] = v[COL_T];
        s->Y[n] = v[COL_Y];
        s->R[n] = v[COL_R];
        if (s->plate_y)
            s->plate_y[n] = v[COL_PLATE];
        n++;
        p = eol + (eol < end);
    }
    s->n = n;
    if ((st = series_check_rate(s, series_csv, line, err)))
        goto fail;
    free(kind_of_col);
    free(buf);
    *out = s;
    return VT_OK;
fail:
    free(kind_of_col);
    free(buf);
    vt_an_series_free(s);
    return st;
}

vt_status vt_an_series_read_dir(const char *dir, vt_an_series **out, vt_err *err)
{
    char *csv = vt_an_path_join(dir, "series.csv");
    char *js = vt_an_path_join(dir, "run.json");
    vt_status st;
    if (!csv || !js)
        st = vt_err_set(err, VT_ENOMEM, "out of memory");
    else
        st = vt_an_series_read(csv, js, out, err);
    free(csv);
    free(js);
    return st;
}
