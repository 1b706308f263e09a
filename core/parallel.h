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

/* The default thread count: the number of online CPUs (at least 1). */
int ps_default_threads(void);

#endif
