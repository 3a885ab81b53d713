/* A minimal check harness for the analysis tests: CHECK counts failures and says where. */
#ifndef AN_CHECK_H
#define AN_CHECK_H

#include <math.h>
#include <stdio.h>

static int an_failures = 0;

#define CHECK(cond, ...)                                                                        \
    do {                                                                                        \
        if (!(cond)) {                                                                          \
            an_failures++;                                                                      \
            fprintf(stderr, "%s:%d: FAILED %s: ", __FILE__, __LINE__, #cond);                   \
            fprintf(stderr, __VA_ARGS__);                                                       \
            fprintf(stderr, "\n");                                                              \
        }                                                                                       \
    } while (0)

/* |a - b| <= rel * |b| (or <= rel when b == 0) */
#define CHECK_REL(a, b, rel, what)                                                              \
    do {                                                                                        \
        double a_ = (a), b_ = (b);                                                              \
        double s_ = fabs(b_) > 0 ? fabs(b_) : 1.0;                                              \
        CHECK(fabs(a_ - b_) <= (rel) * s_, "%s: got %.17g, expected %.17g (rel err %.3g)",     \
              what, a_, b_, fabs(a_ - b_) / s_);                                                \
    } while (0)

static int an_report(const char *name)
{
    if (an_failures)
        fprintf(stderr, "%s: %d check(s) failed\n", name, an_failures);
    else
        printf("%s: all checks passed\n", name);
    return an_failures ? 1 : 0;
}

#endif
