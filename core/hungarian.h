/* hungarian.h — the assignment problem (Kuhn-Munkres, O(n^3)): the one-to-one matching of rows to columns
 * that maximises total weight. Used to match labels between segmentations and clusters to labels. */
#ifndef PS_HUNGARIAN_H
#define PS_HUNGARIAN_H

#include <stddef.h>

/* w: rows x cols weights, row-major. match[r] = the column matched to row r, or -1 when rows > cols and r
 * is left out. Returns the total matched weight, or -1 when out of memory. A weight that is not finite
 * matches as the lowest of 0 and the finite weights, one beyond +-1e100 as +-1e100: the search always ends. */
double ps_hungarian_max(const double *w, size_t rows, size_t cols, long *match);

#endif
