/* dpc_cutoff.c — the order statistic in two passes over the pairs instead of one array of them: the first
 * counts the distances by the top 16 bits of their squares (non-negative doubles order as their bit
 * patterns), the second keeps only the bucket that holds the rank and selects in it. The array of 4M
 * doubles it replaces cost more in fresh pages than in arithmetic, once per decision graph. The sample's
 * pairs come in fixed chunks, each starting from the LCG jumped ahead to its first pair; a pair that
 * draws i == j is skipped there and made up for after the last chunk, in order, so the sample is exactly
 * the sequential one. Counts and the bucket's contents do not depend on the order they are gathered in. */
#include "dpc_cutoff.h"
#include "parallel.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAX_PAIRS 4000000u
#define NBUCKET 65536u
#define CHUNK 65536u /* pairs per parallel task */
#define LCG_A 6364136223846793005ull
#define LCG_C 1442695040888963407ull
#define SEED 0x9E3779B97F4A7C15ull
#define MAX_WORKERS 64

size_t ps_dpc_cutoff_pairs(size_t n)
{
    size_t np = n * (n - 1) / 2;
    return np < MAX_PAIRS ? np : MAX_PAIRS;
}

static double dist2(const double *a, const double *b, size_t dim)
{
    double s = 0;
    for (size_t k = 0; k < dim; k++)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    return s;
}

static uint32_t bucket(double d2)
{
    uint64_t u;
    memcpy(&u, &d2, sizeof u);
    return (uint32_t)(u >> 48);
}

/* The LCG's state after `steps` steps from r. */
static uint64_t lcg_jump(uint64_t r, uint64_t steps)
{
    uint64_t am = 1, ac = 0, m = LCG_A, c = LCG_C;
    for (; steps; steps >>= 1) {
        if (steps & 1)
            am *= m, ac = ac * m + c;
        c *= m + 1, m *= m;
    }
    return am * r + ac;
}

typedef struct vals {
    double *v;
    size_t n, cap;
} vals;

typedef struct cut_job {
    const double *x;
    size_t n, dim, npairs;
    int sampled;
    int pass;            /* 1: count, 2: collect the bucket */
    uint32_t target;     /* pass 2's bucket */
    uint32_t *hist;      /* per worker, NBUCKET */
    size_t skipped[MAX_WORKERS];
    vals got[MAX_WORKERS];
    int oom[MAX_WORKERS];
} cut_job;

static void take(cut_job *J, int w, double d2)
{
    uint32_t b = bucket(d2);
    if (J->pass == 1) {
        J->hist[(size_t)w * NBUCKET + b]++;
        return;
    }
    if (b != J->target)
        return;
    vals *g = &J->got[w];
    if (g->n == g->cap) {
        size_t cap = g->cap ? 2 * g->cap : 4096;
        double *v = realloc(g->v, cap * sizeof *v);
        if (!v) {
            J->oom[w] = 1;
            return;
        }
        g->v = v, g->cap = cap;
    }
    g->v[g->n++] = d2;
}

/* One draw of the sample's stream at state *r: the pair (i, j), or 0 when i == j. */
static int draw(uint64_t *r, size_t n, size_t *i, size_t *j)
{
    /* 32-bit remainders where n fits: the same numbers as 64-bit ones, at a fraction of the cost */
    int small = n <= UINT32_MAX;
    *r = *r * LCG_A + LCG_C;
    *i = small ? (uint32_t)(*r >> 33) % (uint32_t)n : (size_t)(*r >> 33) % n;
    *r = *r * LCG_A + LCG_C;
    *j = small ? (uint32_t)(*r >> 33) % (uint32_t)n : (size_t)(*r >> 33) % n;
    return *i != *j;
}

static void chunk(void *ctx, size_t b, size_t e, int w)
{
    cut_job *J = ctx;
    const double *x = J->x;
    size_t dim = J->dim;
    if (!J->sampled) { /* b..e are rows i, each paired with every j > i */
        for (size_t i = b; i < e; i++)
            for (size_t j = i + 1; j < J->n; j++)
                take(J, w, dist2(x + i * dim, x + j * dim, dim));
        return;
    }
    uint64_t r = lcg_jump(SEED, 2 * (uint64_t)b);
    for (size_t k = b; k < e; k++) {
        size_t i, j;
        if (draw(&r, J->n, &i, &j))
            take(J, w, dist2(x + i * dim, x + j * dim, dim));
        else
            J->skipped[w]++;
    }
}

static double select_kth(double *a, size_t n, size_t k) /* quickselect, deterministic middle pivot */
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        double piv = a[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (a[i] < piv)
                i++;
            while (a[j] > piv)
                j--;
            if (i <= j) {
                double t = a[i];
                a[i] = a[j], a[j] = t;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return a[k];
    }
    return a[k];
}

/* One pass over the pairs, the parallel chunks then the sequential make-up draws. */
static void pass(cut_job *J, int threads)
{
    memset(J->skipped, 0, sizeof J->skipped);
    if (!J->sampled) {
        ps_parallel_for(threads, J->n - 1, 16, chunk, J);
        return;
    }
    ps_parallel_for(threads, J->npairs, CHUNK, chunk, J);
    size_t owed = 0;
    for (int w = 0; w < MAX_WORKERS; w++)
        owed += J->skipped[w];
    uint64_t r = lcg_jump(SEED, 2 * (uint64_t)J->npairs);
    while (owed) {
        size_t i, j;
        if (draw(&r, J->n, &i, &j))
            take(J, 0, dist2(J->x + i * J->dim, J->x + j * J->dim, J->dim)), owed--;
    }
}

int ps_dpc_cutoff(const double *x, size_t n, size_t dim, double rate, int threads, double *dc)
{
    if (threads < 1)
        threads = 1;
    if (threads > MAX_WORKERS)
        threads = MAX_WORKERS;
    size_t m = ps_dpc_cutoff_pairs(n), k = (size_t)(rate * (double)(m - 1));
    cut_job *J = calloc(1, sizeof *J);
    if (!J)
        return -1;
    *J = (cut_job){.x = x, .n = n, .dim = dim, .npairs = m, .sampled = m < n * (n - 1) / 2, .pass = 1};
    J->hist = calloc((size_t)threads * NBUCKET, sizeof *J->hist);
    if (!J->hist) {
        free(J);
        return -1;
    }
    pass(J, threads);
    size_t below = 0;
    uint32_t b = 0;
    for (;; b++) {
        size_t c = 0;
        for (int w = 0; w < threads; w++)
            c += J->hist[(size_t)w * NBUCKET + b];
        if (k < below + c || b == NBUCKET - 1)
            break;
        below += c;
    }
    free(J->hist), J->hist = NULL;
    J->pass = 2, J->target = b;
    pass(J, threads);
    int rc = 0;
    size_t total = 0;
    for (int w = 0; w < MAX_WORKERS; w++)
        total += J->got[w].n, rc |= J->oom[w];
    double *all = rc ? NULL : malloc((total + 1) * sizeof *all);
    if (!all || total == 0 || k - below >= total)
        rc = -1;
    else {
        size_t o = 0;
        for (int w = 0; w < MAX_WORKERS; w++) /* worker order: the selection does not depend on it */
            if (J->got[w].n)
                memcpy(all + o, J->got[w].v, J->got[w].n * sizeof *all), o += J->got[w].n;
        *dc = sqrt(select_kth(all, total, k - below));
    }
    free(all);
    for (int w = 0; w < MAX_WORKERS; w++)
        free(J->got[w].v);
    free(J);
    return rc;
}
