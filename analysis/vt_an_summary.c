/* Sweep summaries: collecting complete runs, grouping over seeds, writing and reading CSV. */
#include "vt_an_summary.h"

#include <dirent.h>
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *field_names[VT_AN_SUM_NFIELDS] = {
    "peak_freq", "share_f0",        "share_f0_2", "share_f0_3",
    "tau_mean",  "tau_mean_over_T", "tau_count",  "Q",
};

const char *vt_an_summary_field_name(vt_an_summary_field f)
{
    return f >= 0 && f < VT_AN_SUM_NFIELDS ? field_names[f] : "?";
}

/* summary.csv columns, in order. */
static const char *const columns[] = {
    "id",       "variant",    "H",          "N",          "gamma",    "freq",
    "seed",     "cycles",     "transient",  "restitution", "e_pp",    "e_pw",
    "peak_freq", "share_f0",  "share_f0_2", "share_f0_3", "dominant", "tau_mean",
    "tau_mean_over_T", "tau_count", "Q",    "cutoff",
};
enum { NCOLS = sizeof columns / sizeof columns[0] };

vt_status vt_an_summary_create(vt_an_summary **s, vt_err *err)
{
    *s = calloc(1, sizeof **s);
    return *s ? VT_OK : vt_err_set(err, VT_ENOMEM, "out of memory for a summary");
}

void vt_an_summary_free(vt_an_summary *s)
{
    if (s) {
        free(s->rows);
        free(s);
    }
}

vt_status vt_an_summary_append(vt_an_summary *s, const vt_an_summary_row *row, vt_err *err)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 64;
        vt_an_summary_row *r = realloc(s->rows, cap * sizeof *r);
        if (!r)
            return vt_err_set(err, VT_ENOMEM, "out of memory for %zu summary rows", cap);
        s->rows = r;
        s->cap = cap;
    }
    s->rows[s->n++] = *row;
    return VT_OK;
}

int vt_an_summary_id_variant(const char *id, char *variant, size_t size)
{
    /* <H..|N..>_G.._f.._s<digits>[_variant] */
    const char *p = id;
    if (*p != 'H' && *p != 'N')
        return -1;
    for (int tok = 0; tok < 3; tok++) {
        p = strchr(p, '_');
        if (!p)
            return -1;
        p++;
    }
    if (*p != 's' || p[1] < '0' || p[1] > '9')
        return -1;
    p++;
    while (*p >= '0' && *p <= '9')
        p++;
    if (*p == '\0') {
        snprintf(variant, size, "%s", "");
        return 0;
    }
    if (*p != '_' || p[1] == '\0')
        return -1;
    snprintf(variant, size, "%s", p + 1);
    return 0;
}

/* ---- reading a run ---- */

static json_t *load_json(const char *path, vt_err *err)
{
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    if (!j)
        vt_err_set(err, VT_EFORMAT, "%s:%d: %s", path, je.line, je.text);
    else if (!json_is_object(j)) {
        json_decref(j);
        j = NULL;
        vt_err_set(err, VT_EFORMAT, "%s: not a JSON object", path);
    }
    return j;
}

/* A number at a dotted path ("tau.Q"); null gives NaN; missing is an error when required. */
static int get_num(json_t *root, const char *key, int required, double *out, const char *path,
                   vt_err *err)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%s", key);
    json_t *j = root;
    /* strtok_r: strtok's hidden state would be shared by threads collecting at once. */
    char *save = NULL;
    for (char *tok = strtok_r(buf, ".", &save); tok && j; tok = strtok_r(NULL, ".", &save))
        j = json_object_get(j, tok);
    if (!j || json_is_null(j)) {
        *out = NAN;
        if (!j && required) {
            vt_err_set(err, VT_EFORMAT, "%s: no key '%s'", path, key);
            return -1;
        }
        return 0;
    }
    if (!json_is_number(j)) {
        vt_err_set(err, VT_EFORMAT, "%s: '%s' is not a number", path, key);
        return -1;
    }
    *out = json_number_value(j);
    return 0;
}

vt_status vt_an_summary_row_from_run(const char *run_dir, const char *id, vt_an_summary_row *row,
                                     vt_err *err)
{
    memset(row, 0, sizeof *row);
    snprintf(row->id, sizeof row->id, "%s", id);
    if (vt_an_summary_id_variant(id, row->variant, sizeof row->variant) != 0)
        row->variant[0] = '\0';
    char rp[4096], ap[4096];
    snprintf(rp, sizeof rp, "%s/run.json", run_dir);
    snprintf(ap, sizeof ap, "%s/analysis.json", run_dir);
    json_t *run = load_json(rp, err);
    if (!run)
        return VT_EFORMAT;
    json_t *an = load_json(ap, err);
    if (!an) {
        json_decref(run);
        return VT_EFORMAT;
    }
    double H, N, seed, cycles, transient, dom_dummy;
    (void)dom_dummy;
    int bad = 0;
    bad |= get_num(run, "H", 1, &H, rp, err);
    bad |= !bad && get_num(run, "N", 1, &N, rp, err);
    bad |= !bad && get_num(run, "gamma", 1, &row->gamma, rp, err);
    bad |= !bad && get_num(run, "freq", 1, &row->freq, rp, err);
    bad |= !bad && get_num(run, "seed", 1, &seed, rp, err);
    bad |= !bad && get_num(run, "cycles", 1, &cycles, rp, err);
    bad |= !bad && get_num(run, "transient", 1, &transient, rp, err);
    bad |= !bad && get_num(run, "restitution_requested", 0, &row->restitution, rp, err);
    bad |= !bad && get_num(run, "e_pp", 0, &row->e_pp, rp, err);
    bad |= !bad && get_num(run, "e_pw", 0, &row->e_pw, rp, err);
    static const char *akeys[VT_AN_SUM_NFIELDS] = {
        "spectrum.peak_freq", "spectrum.share_f0", "spectrum.share_f0_2", "spectrum.share_f0_3",
        "tau.mean",           "tau.mean_over_T",   "tau.count",           "tau.Q"};
    for (int k = 0; k < VT_AN_SUM_NFIELDS && !bad; k++)
        bad |= get_num(an, akeys[k], k != VT_AN_SUM_Q && k != VT_AN_SUM_TAU_MEAN &&
                                         k != VT_AN_SUM_TAU_MEAN_OVER_T,
                       &row->v[k], ap, err);
    bad |= !bad && get_num(an, "tau.cutoff", 1, &row->cutoff, ap, err);
    if (!bad) {
        json_t *sp = json_object_get(an, "spectrum");
        json_t *d = sp ? json_object_get(sp, "dominant") : NULL;
        if (!json_is_string(d)) {
            vt_err_set(err, VT_EFORMAT, "%s: no string 'spectrum.dominant'", ap);
            bad = 1;
        } else {
            snprintf(row->dominant, sizeof row->dominant, "%s", json_string_value(d));
        }
    }
    json_decref(run);
    json_decref(an);
    if (bad)
        return VT_EFORMAT;
    row->H = (int)H;
    row->N = (int)N;
    row->seed = (uint64_t)seed;
    row->cycles = (int)cycles;
    row->transient = (int)transient;
    return VT_OK;
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

vt_status vt_an_summary_collect(const char *sweep_dir, vt_an_summary **out, size_t *incomplete,
                                vt_err *err)
{
    *out = NULL;
    if (incomplete)
        *incomplete = 0;
    char runs[4096];
    snprintf(runs, sizeof runs, "%s/runs", sweep_dir);
    vt_an_summary *s;
    vt_status st = vt_an_summary_create(&s, err);
    if (st)
        return st;
    DIR *d = opendir(runs);
    if (!d) {
        if (errno == ENOENT) {
            *out = s;
            return VT_OK;
        }
        vt_an_summary_free(s);
        return vt_err_set(err, VT_EIO, "cannot read %s: %s", runs, strerror(errno));
    }
    struct dirent *e;
    while ((e = readdir(d)) && st == VT_OK) {
        if (e->d_name[0] == '.')
            continue;
        char dir[4352], aj[4400];
        snprintf(dir, sizeof dir, "%s/%s", runs, e->d_name);
        if (!is_dir(dir))
            continue;
        snprintf(aj, sizeof aj, "%s/analysis.json", dir);
        if (access(aj, F_OK) != 0) {
            if (incomplete)
                (*incomplete)++;
            continue;
        }
        vt_an_summary_row row;
        st = vt_an_summary_row_from_run(dir, e->d_name, &row, err);
        if (st == VT_OK)
            st = vt_an_summary_append(s, &row, err);
    }
    closedir(d);
    if (st) {
        vt_an_summary_free(s);
        return st;
    }
    vt_an_summary_sort(s);
    *out = s;
    return VT_OK;
}

static int cmp_num(double a, double b)
{
    return a < b ? -1 : a > b ? 1 : 0;
}

static int cmp_rows(const void *pa, const void *pb)
{
    const vt_an_summary_row *a = pa, *b = pb;
    int c = strcmp(a->variant, b->variant);
    if (!c)
        c = cmp_num(a->gamma, b->gamma);
    if (!c)
        c = cmp_num(a->freq, b->freq);
    if (!c)
        c = (a->H > b->H) - (a->H < b->H);
    if (!c)
        c = (a->N > b->N) - (a->N < b->N);
    if (!c)
        c = (a->seed > b->seed) - (a->seed < b->seed);
    if (!c)
        c = strcmp(a->id, b->id);
    return c;
}

void vt_an_summary_sort(vt_an_summary *s)
{
    if (s->n > 1)
        qsort(s->rows, s->n, sizeof s->rows[0], cmp_rows);
}

static int same_point(const vt_an_summary_row *a, const vt_an_summary_row *b)
{
    return !strcmp(a->variant, b->variant) && a->gamma == b->gamma && a->freq == b->freq &&
           a->H == b->H && a->N == b->N;
}

vt_status vt_an_summary_points(const vt_an_summary *s, vt_an_summary_point **pts, size_t *n,
                               vt_err *err)
{
    *pts = NULL;
    *n = 0;
    vt_an_summary_point *p = malloc((s->n ? s->n : 1) * sizeof *p);
    if (!p)
        return vt_err_set(err, VT_ENOMEM, "out of memory for summary points");
    size_t np = 0;
    static const char *modes[4] = {"1/1", "1/2", "1/3", "none"};
    for (size_t i = 0; i < s->n;) {
        size_t j = i;
        while (j < s->n && same_point(&s->rows[i], &s->rows[j]))
            j++;
        vt_an_summary_point *q = &p[np++];
        memset(q, 0, sizeof *q);
        const vt_an_summary_row *r0 = &s->rows[i];
        snprintf(q->variant, sizeof q->variant, "%s", r0->variant);
        q->H = r0->H;
        q->N = r0->N;
        q->gamma = r0->gamma;
        q->freq = r0->freq;
        q->n = (int)(j - i);
        for (int f = 0; f < VT_AN_SUM_NFIELDS; f++) {
            double sum = 0;
            int m = 0;
            for (size_t k = i; k < j; k++)
                if (isfinite(s->rows[k].v[f])) {
                    sum += s->rows[k].v[f];
                    m++;
                }
            double mean = m ? sum / m : NAN, ss = 0;
            for (size_t k = i; k < j; k++)
                if (isfinite(s->rows[k].v[f]))
                    ss += (s->rows[k].v[f] - mean) * (s->rows[k].v[f] - mean);
            q->n_def[f] = m;
            q->mean[f] = mean;
            q->sd[f] = m >= 2 ? sqrt(ss / (m - 1)) : NAN;
        }
        int best = 3, best_count = -1;
        for (int mi = 0; mi < 4; mi++) {
            int c = 0;
            for (size_t k = i; k < j; k++)
                c += !strcmp(s->rows[k].dominant, modes[mi]);
            if (c > best_count) { /* ties go to the earlier of 1/1, 1/2, 1/3, none */
                best_count = c;
                best = mi;
            }
        }
        snprintf(q->dominant, sizeof q->dominant, "%s", modes[best]);
        q->dominant_count = best_count;
        i = j;
    }
    *pts = p;
    *n = np;
    return VT_OK;
}

/* ---- writing ---- */

static void put_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.10g", v);
    else
        fputs("nan", f);
}

static vt_status close_rename(FILE *f, const char *tmp, const char *path, vt_err *err)
{
    int bad = ferror(f);
    if (fclose(f) != 0)
        bad = 1;
    if (bad) {
        unlink(tmp);
        return vt_err_set(err, VT_EIO, "writing %s failed", tmp);
    }
    if (rename(tmp, path) != 0) {
        unlink(tmp);
        return vt_err_set(err, VT_EIO, "cannot rename %s to %s: %s", tmp, path, strerror(errno));
    }
    return VT_OK;
}

static FILE *open_tmp(const char *dir, const char *name, char *tmp, size_t tsz, char *path,
                      size_t psz, vt_err *err)
{
    snprintf(path, psz, "%s/%s", dir, name);
    snprintf(tmp, tsz, "%s/.%s.tmp-%ld", dir, name, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f)
        vt_err_set(err, VT_EIO, "cannot create %s: %s", tmp, strerror(errno));
    return f;
}

vt_status vt_an_summary_write(const vt_an_summary *s, const char *sweep_dir, vt_err *err)
{
    char tmp[4200], path[4200];
    FILE *f = open_tmp(sweep_dir, "summary.csv", tmp, sizeof tmp, path, sizeof path, err);
    if (!f)
        return VT_EIO;
    for (int c = 0; c < NCOLS; c++)
        fprintf(f, "%s%s", c ? "," : "", columns[c]);
    fputc('\n', f);
    for (size_t i = 0; i < s->n; i++) {
        const vt_an_summary_row *r = &s->rows[i];
        fprintf(f, "%s,%s,%d,%d,", r->id, r->variant, r->H, r->N);
        put_num(f, r->gamma);
        fputc(',', f);
        put_num(f, r->freq);
        fprintf(f, ",%llu,%d,%d,", (unsigned long long)r->seed, r->cycles, r->transient);
        put_num(f, r->restitution);
        fputc(',', f);
        put_num(f, r->e_pp);
        fputc(',', f);
        put_num(f, r->e_pw);
        for (int k = 0; k <= VT_AN_SUM_SHARE_F0_3; k++) {
            fputc(',', f);
            put_num(f, r->v[k]);
        }
        fprintf(f, ",%s", r->dominant);
        for (int k = VT_AN_SUM_TAU_MEAN; k < VT_AN_SUM_NFIELDS; k++) {
            fputc(',', f);
            put_num(f, r->v[k]);
        }
        fputc(',', f);
        put_num(f, r->cutoff);
        fputc('\n', f);
    }
    vt_status st = close_rename(f, tmp, path, err);
    if (st)
        return st;

    vt_an_summary_point *p;
    size_t np;
    if ((st = vt_an_summary_points(s, &p, &np, err)))
        return st;
    f = open_tmp(sweep_dir, "summary_points.csv", tmp, sizeof tmp, path, sizeof path, err);
    if (!f) {
        free(p);
        return VT_EIO;
    }
    fputs("variant,H,N,gamma,freq,n_seeds", f);
    for (int k = 0; k < VT_AN_SUM_NFIELDS; k++)
        fprintf(f, ",%s_mean,%s_sd", field_names[k], field_names[k]);
    fputs(",dominant,dominant_count\n", f);
    for (size_t i = 0; i < np; i++) {
        fprintf(f, "%s,%d,%d,", p[i].variant, p[i].H, p[i].N);
        put_num(f, p[i].gamma);
        fputc(',', f);
        put_num(f, p[i].freq);
        fprintf(f, ",%d", p[i].n);
        for (int k = 0; k < VT_AN_SUM_NFIELDS; k++) {
            fputc(',', f);
            put_num(f, p[i].mean[k]);
            fputc(',', f);
            put_num(f, p[i].sd[k]);
        }
        fprintf(f, ",%s,%d\n", p[i].dominant, p[i].dominant_count);
    }
    free(p);
    return close_rename(f, tmp, path, err);
}

/* ---- reading ---- */

static int parse_double(const char *t, double *v)
{
    if (!strcmp(t, "nan")) {
        *v = NAN;
        return 0;
    }
    char *end;
    errno = 0;
    *v = strtod(t, &end);
    return (end == t || *end || errno == ERANGE) ? -1 : 0;
}

static int parse_int(const char *t, long lo, long hi, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(t, &end, 10);
    return (end == t || *end || errno == ERANGE || *v < lo || *v > hi) ? -1 : 0;
}

vt_status vt_an_summary_read(const char *path, vt_an_summary **out, vt_err *err)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    if (!f)
        return vt_err_set(err, VT_EIO, "cannot open %s: %s", path, strerror(errno));
    vt_an_summary *s;
    vt_status st = vt_an_summary_create(&s, err);
    if (st) {
        fclose(f);
        return st;
    }
    char line[8192];
    long lineno = 0;
    while (st == VT_OK && fgets(line, sizeof line, f)) {
        lineno++;
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            st = vt_err_set(err, VT_EFORMAT, "%s:%ld: line too long", path, lineno);
            break;
        }
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
            line[--len] = '\0';
        char *field[NCOLS + 1];
        int nf = 0;
        for (char *p = line;; ) {
            if (nf <= NCOLS)
                field[nf] = p;
            nf++;
            char *c = strchr(p, ',');
            if (!c)
                break;
            *c = '\0';
            p = c + 1;
        }
        if (lineno == 1) {
            for (int c = 0; c < NCOLS && st == VT_OK; c++)
                if (nf != NCOLS || strcmp(field[c], columns[c]))
                    st = vt_err_set(err, VT_EFORMAT,
                                    "%s:1: header is not the summary header (column %d should "
                                    "be '%s')",
                                    path, c + 1, columns[c]);
            continue;
        }
        if (nf != NCOLS) {
            st = vt_err_set(err, VT_EFORMAT, "%s:%ld: %d fields, expected %d", path, lineno, nf,
                            NCOLS);
            break;
        }
        vt_an_summary_row r;
        memset(&r, 0, sizeof r);
        int badc = -1;
        long iv;
        double dv;
        snprintf(r.id, sizeof r.id, "%s", field[0]);
        snprintf(r.variant, sizeof r.variant, "%s", field[1]);
        if (!r.id[0])
            badc = 0;
        else if (parse_int(field[2], 0, 10000000, &iv))
            badc = 2;
        else if ((r.H = (int)iv), parse_int(field[3], 1, 100000000, &iv))
            badc = 3;
        else if ((r.N = (int)iv), parse_double(field[4], &r.gamma) || !isfinite(r.gamma))
            badc = 4;
        else if (parse_double(field[5], &r.freq) || !(r.freq > 0))
            badc = 5;
        else if (parse_double(field[6], &dv) || !(dv >= 0))
            badc = 6;
        else if ((r.seed = strtoull(field[6], NULL, 10)), parse_int(field[7], 1, 1L << 40, &iv))
            badc = 7;
        else if ((r.cycles = (int)iv), parse_int(field[8], 0, 1L << 40, &iv))
            badc = 8;
        else if ((r.transient = (int)iv), parse_double(field[9], &r.restitution))
            badc = 9;
        else if (parse_double(field[10], &r.e_pp))
            badc = 10;
        else if (parse_double(field[11], &r.e_pw))
            badc = 11;
        for (int k = 0, c = 12; badc < 0 && k < VT_AN_SUM_NFIELDS; k++, c++) {
            if (c == 16) { /* dominant */
                if (strcmp(field[c], "1/1") && strcmp(field[c], "1/2") &&
                    strcmp(field[c], "1/3") && strcmp(field[c], "none")) {
                    badc = c;
                    break;
                }
                snprintf(r.dominant, sizeof r.dominant, "%s", field[c]);
                c++;
            }
            if (parse_double(field[c], &r.v[k]))
                badc = c;
        }
        if (badc < 0 && parse_double(field[21], &r.cutoff))
            badc = 21;
        if (badc >= 0) {
            st = vt_err_set(err, VT_EFORMAT, "%s:%ld: column '%s': '%s' is not valid", path,
                            lineno, columns[badc], field[badc]);
            break;
        }
        st = vt_an_summary_append(s, &r, err);
    }
    if (st == VT_OK && ferror(f))
        st = vt_err_set(err, VT_EIO, "reading %s failed", path);
    if (st == VT_OK && lineno == 0)
        st = vt_err_set(err, VT_EFORMAT, "%s:1: empty file (no header)", path);
    fclose(f);
    if (st) {
        vt_an_summary_free(s);
        return st;
    }
    *out = s;
    return VT_OK;
}
