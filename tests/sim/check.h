/* Minimal checking for the engine's test programs: count failures, print each with its values. */
#ifndef VT_TEST_CHECK_H
#define VT_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failures;

#define CHECK(cond, ...)                                                                   \
    do {                                                                                   \
        if (!(cond)) {                                                                     \
            check_failures++;                                                              \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);                                    \
            printf(__VA_ARGS__);                                                           \
            printf("\n");                                                                  \
        }                                                                                  \
    } while (0)

/* |got − want| <= tol·max(1, |want|) */
#define CHECK_NEAR(got, want, tol)                                                         \
    CHECK(fabs((got) - (want)) <= (tol) * fmax(1.0, fabs(want)), "%s = %.12g, expected %.12g", \
          #got, (double)(got), (double)(want))

static int check_done(const char *name)
{
    printf("%s: %s (%d failures)\n", name, check_failures ? "FAILED" : "passed", check_failures);
    return check_failures ? 1 : 0;
}

#endif
