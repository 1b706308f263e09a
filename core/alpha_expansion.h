/* alpha_expansion.h — multi-label energy minimisation by alpha-expansion (Boykov, Veksler, Zabih 2001):
 * E(l) = sum_p D[p][l_p] + sum_{(p,q)} w_pq [l_p != l_q] (Potts), each move a binary graph cut that lets
 * every node keep its label or switch to alpha. Never raises the energy; within 2x of the optimum. */
#ifndef PS_ALPHA_EXPANSION_H
#define PS_ALPHA_EXPANSION_H

#include <stddef.h>
#include <stdint.h>

#include "ps_error.h"

typedef struct ps_mrf {
    size_t n, k;          /* nodes, labels */
    const double *unary;  /* n*k: unary[p*k + l] >= 0 */
    size_t ne;            /* undirected edges */
    const uint32_t *edge; /* 2*ne node pairs */
    const double *w;      /* ne weights >= 0 */
} ps_mrf;

/* The energy of labels[n]. */
double ps_mrf_energy(const ps_mrf *m, const uint32_t *labels);

/* Improves labels[n] (each < k) in place by expansion sweeps over alpha = 0..k-1 until a sweep lowers the
 * energy by no more than a relative 1e-9, or max_sweeps. *energy (may be NULL) gets the final energy.
 * Errors: PS_EFAIL when out of memory (labels are then still a valid, not worse, labelling). */
int ps_alpha_expansion(const ps_mrf *m, uint32_t *labels, int max_sweeps, double *energy, ps_error *err);

#endif
