/* kdtree.h — exact nearest squared distance from a query to a set of points: a kd-tree over point indices
 * (median splits on the widest axis, leaves of up to 8). The value is the one a full scan with ps_dist2
 * finds, bit for bit, since pruning only skips points that cannot be nearer. The points are not copied. */
#ifndef PS_KDTREE_H
#define PS_KDTREE_H

#include <stddef.h>
#include <stdint.h>

typedef struct ps_kdnode {
    uint32_t begin, end; /* idx[begin..end): the points under this node */
    uint32_t left;       /* children left and left + 1; 0 for a leaf */
    uint32_t axis;
    double split;        /* left holds coordinates <= split, right >= split */
} ps_kdnode;

typedef struct ps_kdtree {
    const double *x; /* row-major points, dim each (the caller's) */
    size_t dim;
    uint32_t *idx;   /* n point indices, in tree order */
    size_t n;
    ps_kdnode *node;
    size_t nnode;
} ps_kdtree;

/* A tree over points idx[n] of x (copied indices; n may be 0). Returns -1 when out of memory. */
int ps_kdtree_build(ps_kdtree *t, const double *x, size_t dim, const uint32_t *idx, size_t n);
void ps_kdtree_free(ps_kdtree *t);

/* min(best, the smallest ps_dist2 from q to a point of the tree); INFINITY for an empty tree and best
 * INFINITY. */
double ps_kdtree_nearest2(const ps_kdtree *t, const double *q, double best);

#endif
