/* dual_dijkstra.h — shortest paths on the dual graph (triangle to triangle, through the shared edge's
 * midpoint: |c_a - m| + |m - c_b|), the geodesic proxy AGD and later stages use. */
#ifndef PS_DUAL_DIJKSTRA_H
#define PS_DUAL_DIJKSTRA_H

#include "shape.h"

/* Per dual-graph entry j (aligned with topo->adj_tri): the length of the step. w[adj_start[nt]]. */
int ps_dual_weights(const ps_shape *s, double **w, ps_error *err);

/* A reusable binary heap workspace for n nodes. */
typedef struct ps_heap {
    size_t n, size;
    uint32_t *node;
    double *key;
} ps_heap;

int ps_heap_init(ps_heap *h, size_t cap);
void ps_heap_free(ps_heap *h);
/* Push returns 0 when the heap cannot grow; pop needs h->size > 0. */
int ps_heap_push(ps_heap *h, uint32_t v, double key);
void ps_heap_pop(ps_heap *h, uint32_t *v, double *key);

/* Dijkstra from src over the dual graph with weights w. dist[nt] must be INFINITY everywhere on entry;
 * on return it holds the distances of the triangles reached, whose indices are written to visited (in
 * settling order) and counted in the return value, so the caller can reset just those. Returns 0 and
 * leaves the search partial only if the heap cannot grow (out of memory). */
size_t ps_dual_dijkstra(const ps_topology *t, const double *w, uint32_t src, double *dist, uint32_t *visited,
                        ps_heap *h);

/* Farthest-point step: relaxes from src only where it beats mindist[] (the distance to the nearest
 * source so far), setting owner[] to src there. mindist must start at INFINITY. */
void ps_dual_dijkstra_improve(const ps_topology *t, const double *w, uint32_t src, double *mindist, uint32_t *owner,
                              ps_heap *h);

#endif
