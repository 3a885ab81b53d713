/* Speed of the analysis stage: times vt_an_ctx_analyze_dir (read series.csv and run.json,
 * analyse, write the four outputs) on a 200-cycle run at 100 samples per cycle.
 * usage: bench_analyze [RUN_DIR] [REPEATS]. Without RUN_DIR (or with "") it writes a synthetic
 * run of that size (six columns like `vtube run`) into a temporary directory, removed after.
 * Prints the median and the fastest time per analysis and its parts, in milliseconds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "vt_an.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* A synthetic run like an H = 12 pile: Y with f0/2 and f0 modes, R bouncing every 2 T. */
static int write_synthetic(const char *dir)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/run.json", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "{\"freq\": 10, \"samples_per_cycle\": 100}\n");
    if (fclose(f))
        return -1;
    snprintf(path, sizeof path, "%s/series.csv", dir);
    f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "t,plate_y,Y,R,KE,contacts\n");
    unsigned long long s = 7;
    for (int i = 0; i < 20000; i++) {
        double t = 2.0 + 0.001 * i;
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        double u = (double)(s >> 11) / 9007199254740992.0;
        double ph = fmod(t, 0.2) / 0.2;
        double R = 0.3 + 0.01 * u + (ph < 0.6 ? 2.0 * sin(M_PI * ph / 0.6) : 0.0);
        fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%d\n", t, 0.497 * sin(2 * M_PI * 10 * t),
                0.6 + 0.8 * sin(2 * M_PI * 5 * t) + 0.2 * sin(2 * M_PI * 10 * t) + 0.01 * u, R,
                1e4 * u, (int)(150 * u));
    }
    return fclose(f) ? -1 : 0;
}

int main(int argc, char **argv)
{
    char tmpl[] = "/tmp/vtube-bench-analysis-XXXXXX";
    const char *dir = argc > 1 && argv[1][0] ? argv[1] : NULL; /* "" = synthetic */
    int reps = argc > 2 ? atoi(argv[2]) : 50;
    if (reps < 1)
        reps = 1;
    int own = 0;
    if (!dir) {
        if (!mkdtemp(tmpl) || write_synthetic(tmpl) != 0) {
            fprintf(stderr, "bench_analyze: cannot write a synthetic run in /tmp\n");
            return 1;
        }
        dir = tmpl;
        own = 1;
    }
    vt_an_options o;
    vt_an_options_default(&o);
    vt_err err = {0};
    vt_an_ctx *ctx;
    if (vt_an_ctx_create(&ctx, &err))
        return 1;
    double *tot = malloc(reps * sizeof(double)), *rd = malloc(reps * sizeof(double)),
           *an = malloc(reps * sizeof(double)), *wr = malloc(reps * sizeof(double));
    size_t n = 0;
    int rc = 0;
    for (int i = 0; i < reps && !rc; i++) {
        double t0 = now();
        vt_an_result r;
        if (vt_an_ctx_analyze_dir(ctx, dir, &o, &r, &err) != VT_OK) {
            fprintf(stderr, "bench_analyze: %s\n", err.msg);
            rc = 1;
            break;
        }
        double t1 = now();
        n = r.n_samples;
        /* the same in parts */
        vt_an_series *s;
        vt_an_data *d;
        double a0 = now();
        if (vt_an_series_read_dir(dir, &s, &err))
            rc = 1;
        double a1 = now();
        if (!rc && vt_an_analyze_series(ctx, s, &o, &d, &err))
            rc = 1;
        double a2 = now();
        if (!rc && vt_an_write_dir(dir, d, &o, &err))
            rc = 1;
        double a3 = now();
        if (!rc) {
            vt_an_data_free(d);
            vt_an_series_free(s);
        }
        tot[i] = t1 - t0;
        rd[i] = a1 - a0;
        an[i] = a2 - a1;
        wr[i] = a3 - a2;
    }
    if (!rc) {
        qsort(tot, reps, sizeof(double), cmp);
        qsort(rd, reps, sizeof(double), cmp);
        qsort(an, reps, sizeof(double), cmp);
        qsort(wr, reps, sizeof(double), cmp);
        printf("analysis of %zu samples (%s), %d repeats: median %.2f ms, fastest %.2f ms "
               "(read %.2f, analyse %.2f, write %.2f ms median)\n",
               n, own ? "synthetic 200-cycle run" : dir, reps, 1e3 * tot[reps / 2], 1e3 * tot[0],
               1e3 * rd[reps / 2], 1e3 * an[reps / 2], 1e3 * wr[reps / 2]);
    }
    vt_an_ctx_free(ctx);
    free(tot);
    free(rd);
    free(an);
    free(wr);
    if (own) {
        const char *names[] = {"run.json", "series.csv", "analysis.json", "spectrum.csv",
                               "tau.csv", "dtau.csv"};
        char path[4096];
        for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
            snprintf(path, sizeof path, "%s/%s", dir, names[i]);
            unlink(path);
        }
        rmdir(dir);
    }
    return rc;
}
