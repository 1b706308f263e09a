/* dpc_density.h — density peaks' local density rho: every pair of points once, in tiles of points, four
 * pairs a step; the same bits for any thread count and every instruction set. */
#ifndef PS_DPC_DENSITY_H
#define PS_DPC_DENSITY_H

#include <stddef.h>

/* rho[n] of n points of dimension dim (row-major x) at cutoff dc > 0. gaussian = 0: the count of points
 * closer than dc plus, below 1 and only to break ties, their Gaussian sum over 6 dc scaled by 1/(n + 1);
 * gaussian = 1: the sum of exp(-(d/dc)^2) over 6 dc. Terms beyond 6 dc (below e^-36 of a neighbour's)
 * cannot change which of two points is denser. Returns -1 when out of memory. */
int ps_dpc_density(const double *x, size_t n, size_t dim, double dc, int gaussian, int threads, double *rho);
/* The widest instruction set the kernel may use: the CPU's best up to it. */
enum { PS_DENSITY_GENERIC = 0, PS_DENSITY_AVX2 = 1, PS_DENSITY_AVX512 = 2 };
/* The same with the instruction set capped at isa: for the tests, which compare the kernels. */
int ps_dpc_density_kernel(const double *x, size_t n, size_t dim, double dc, int gaussian, int threads, int isa,
                          double *rho);

#endif
