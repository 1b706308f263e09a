/* dpc_cutoff.h — density peaks' cutoff d_c: the distance below which the given share of the pairwise
 * distances lies, over every pair for small n or a fixed pseudo-random sample of 4M pairs beyond. Exact
 * (the order statistic itself) and the same for any thread count. */
#ifndef PS_DPC_CUTOFF_H
#define PS_DPC_CUTOFF_H

#include <stddef.h>

/* The pairs' sample size for n points: every pair up to 4M of them, else 4M. */
size_t ps_dpc_cutoff_pairs(size_t n);

/* *dc = the distance of rank floor(rate * (m - 1)) (from 0, ascending) among the m = ps_dpc_cutoff_pairs(n)
 * pairs' distances of n >= 2 points of dimension dim (row-major x). The sample: pair k is the k-th (i, j)
 * with i != j drawn by a 64-bit LCG from a fixed seed, two steps a pair. Returns -1 when out of memory. */
int ps_dpc_cutoff(const double *x, size_t n, size_t dim, double rate, int threads, double *dc);

#endif
