/* Analyses in several threads at once (as `vtube sweep` runs them) give the same bits as one
 * thread: FFTW planning is serialised inside the library, everything else is per call. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "vt_an.h"

enum { NTHREAD = 4, NLEN = 3, REPS = 6 };
static const size_t lens[NLEN] = {4000, 6000, 5000};
static vt_an_series *series[NLEN];
static vt_an_result ref[NLEN];
static int thread_bad[NTHREAD];

static vt_an_series *make(size_t n)
{
    double *t = malloc(n * sizeof(double)), *Y = malloc(n * sizeof(double)),
           *R = malloc(n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
        t[i] = 0.001 * (double)i;
        Y[i] = sin(2 * M_PI * 5 * t[i]) + 0.3 * sin(2 * M_PI * 10 * t[i] + 1) + 1e-3 * (i % 7);
        double ph = fmod(t[i], 0.2) / 0.2;
        R[i] = 0.3 + 1e-3 * (double)(i % 5) + (ph < 0.6 ? sin(M_PI * ph / 0.6) : 0);
    }
    vt_an_series *s = NULL;
    vt_err err = {0};
    if (vt_an_series_from_arrays(n, t, Y, R, 10, 100, &s, &err) != VT_OK)
        fprintf(stderr, "make: %s\n", err.msg);
    free(t);
    free(Y);
    free(R);
    return s;
}

static int same(const vt_an_result *a, const vt_an_result *b)
{
    /* NaN-safe bitwise comparison of the numbers that matter */
    double x[] = {a->peak_freq, a->share_f0, a->share_f0_2, a->share_f0_3, a->tau_mean, a->Q};
    double y[] = {b->peak_freq, b->share_f0, b->share_f0_2, b->share_f0_3, b->tau_mean, b->Q};
    return !memcmp(x, y, sizeof x) && a->tau_count == b->tau_count &&
           !strcmp(a->dominant, b->dominant);
}

static void *worker(void *arg)
{
    int id = (int)(size_t)arg;
    vt_an_options o;
    vt_an_options_default(&o);
    for (int r = 0; r < REPS; r++) {
        int k = (id + r) % NLEN;
        /* a fresh context each time, so plans are made and destroyed concurrently */
        vt_an_ctx *ctx;
        vt_an_data *d;
        vt_err err = {0};
        if (vt_an_ctx_create(&ctx, &err) || vt_an_analyze_series(ctx, series[k], &o, &d, &err)) {
            thread_bad[id]++;
            continue;
        }
        if (!same(&d->result, &ref[k]))
            thread_bad[id]++;
        vt_an_data_free(d);
        vt_an_ctx_free(ctx);
    }
    return NULL;
}

int main(void)
{
    vt_an_options o;
    vt_an_options_default(&o);
    for (int k = 0; k < NLEN; k++) {
        series[k] = make(lens[k]);
        CHECK(series[k] != NULL, "series %d", k);
        vt_an_data *d;
        vt_err err = {0};
        CHECK(vt_an_analyze_series(NULL, series[k], &o, &d, &err) == VT_OK, "%s", err.msg);
        ref[k] = d->result;
        CHECK(ref[k].tau_count > 10, "series %d: only %d intervals", k, ref[k].tau_count);
        vt_an_data_free(d);
    }
    pthread_t th[NTHREAD];
    for (int i = 0; i < NTHREAD; i++)
        pthread_create(&th[i], NULL, worker, (void *)(size_t)i);
    for (int i = 0; i < NTHREAD; i++) {
        pthread_join(th[i], NULL);
        CHECK(thread_bad[i] == 0, "thread %d: %d analyses failed or differed", i, thread_bad[i]);
    }
    for (int k = 0; k < NLEN; k++)
        vt_an_series_free(series[k]);
    return check_done("test_threads");
}
