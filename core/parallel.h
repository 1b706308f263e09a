/* parallel.h — a parallel for-loop over [0, n) in fixed chunks on pthreads. The chunking depends only on
 * n and grain, never on the thread count, so work that writes per-item (or per-chunk) results is
 * bit-identical for any number of threads. */
#ifndef PS_PARALLEL_H
#define PS_PARALLEL_H

#include <stddef.h>

/* Called for each chunk [begin, end); worker is in [0, threads). */
typedef void (*ps_range_fn)(void *ctx, size_t begin, size_t end, int worker);

/* Runs fn over [0, n) in chunks of `grain` items with up to `threads` threads (<= 1: in the caller).
 * Returns the number of threads actually used. */
int ps_parallel_for(int threads, size_t n, size_t grain, ps_range_fn fn, void *ctx);

/* The same with grain 1, items handed out in order[0..n) (a permutation of 0..n-1). Which worker runs an
 * item changes, what it computes does not: for jobs whose items are independent. */
int ps_parallel_for_order(int threads, size_t n, const size_t *order, ps_range_fn fn, void *ctx);

/* order = 0..n-1 by weight, heaviest first (ties: lower index): handed out so, the last item to start is
 * a light one and the workers finish close together. Returns -1 (order the identity) without memory. */
int ps_heaviest_first(const double *weight, size_t n, size_t *order);

/* The default thread count: the number of online CPUs (at least 1). */
int ps_default_threads(void);

#endif
