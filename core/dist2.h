/* dist2.h — the squared Euclidean distance every nearest-point search in core/ uses: one expression, so a
 * tree search and a full scan find bit-identical minima (core/ builds with -ffp-contract=off). */
#ifndef PS_DIST2_H
#define PS_DIST2_H

#include <stddef.h>

static inline double ps_dist2(const double *a, const double *b, size_t dim)
{
    double s = 0;
    for (size_t k = 0; k < dim; k++)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    return s;
}

#endif
