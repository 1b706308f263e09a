/* maxflow.h — s-t minimum cut by the Boykov-Kolmogorov algorithm (IEEE PAMI 2004): two search trees grown
 * from the terminals, augmentation along the paths where they meet, adoption of orphans. Fast on the
 * sparse, grid-like graphs of mesh labelling. Written for peakseg from the paper (no gco/maxflow code). */
#ifndef PS_MAXFLOW_H
#define PS_MAXFLOW_H

#include <stddef.h>

typedef struct ps_maxflow ps_maxflow;

/* A graph of n nodes with room for about edges_hint edges (it grows). NULL when out of memory. */
ps_maxflow *ps_maxflow_new(size_t n, size_t edges_hint);
void ps_maxflow_free(ps_maxflow *g);

/* Adds capacity from the source to node i and from i to the sink (both >= 0; they accumulate). */
void ps_maxflow_add_tweights(ps_maxflow *g, size_t i, double to_source, double to_sink);

/* Adds the edge i -> j with capacity cap and j -> i with rev (both >= 0). 0, or -1 when out of memory. */
int ps_maxflow_add_edge(ps_maxflow *g, size_t i, size_t j, double cap, double rev);

/* Computes the maximum flow (= minimum cut capacity). Call once per graph. Returns -1 when out of memory. */
double ps_maxflow_solve(ps_maxflow *g);

/* After solve: 1 if node i is on the sink side of the minimum cut, 0 on the source side. Nodes that could
 * go either way are put on the source side. */
int ps_maxflow_is_sink(const ps_maxflow *g, size_t i);

#endif
