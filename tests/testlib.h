/* testlib.h — a minimal check harness: each test program runs its cases, prints one line per failed
 * check with file:line, and exits non-zero if any failed (77 = skipped, as meson expects). */
#ifndef PS_TESTLIB_H
#define PS_TESTLIB_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int tl_failures;

#define CHECK(cond)                                                                                                    \
    do {                                                                                                               \
        if (!(cond)) {                                                                                                 \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);                                   \
            tl_failures++;                                                                                             \
        }                                                                                                              \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                                                          \
    do {                                                                                                               \
        double tl_a = (a), tl_b = (b);                                                                                 \
        if (!(fabs(tl_a - tl_b) <= (tol))) {                                                                           \
            fprintf(stderr, "%s:%d: %s = %.10g, expected %s = %.10g (tol %g)\n", __FILE__, __LINE__, #a, tl_a, #b,     \
                    tl_b, (double)(tol));                                                                              \
            tl_failures++;                                                                                             \
        }                                                                                                              \
    } while (0)

#define CHECK_OK(rc, err)                                                                                              \
    do {                                                                                                               \
        if ((rc) != 0) {                                                                                               \
            fprintf(stderr, "%s:%d: unexpected error %d: %s\n", __FILE__, __LINE__, (rc), (err)->msg);                 \
            tl_failures++;                                                                                             \
        }                                                                                                              \
    } while (0)

#define RUN(fn)                                                                                                        \
    do {                                                                                                               \
        int tl_before = tl_failures;                                                                                   \
        fn();                                                                                                          \
        printf("%s %s\n", tl_failures == tl_before ? "ok  " : "FAIL", #fn);                                            \
    } while (0)

#define TEST_END() return tl_failures ? 1 : 0

/* Removes a test's scratch folder and all in it; 0 when done. */
static inline int tl_remove_tree(const char *dir)
{
    char cmd[4300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd);
}

#endif
