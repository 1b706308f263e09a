/* topology.h — edges, the dual graph and connected components of a triangle mesh, built from the file's
 * own face list. An edge with exactly two triangles joins them in the dual graph; a boundary edge has
 * one; a non-manifold edge (three or more) stays one edge but joins nothing: it is treated as a cut.
 * Triangles with a repeated vertex index are collapsed and own no edges. */
#ifndef PS_TOPOLOGY_H
#define PS_TOPOLOGY_H

#include "mesh.h"

#define PS_NO_EDGE UINT32_MAX

typedef struct ps_topology {
    size_t nt;
    size_t ne;
    uint32_t *edge_v;      /* 2*ne: edge_v[2e] < edge_v[2e+1] */
    uint32_t *edge_tstart; /* ne+1: CSR offsets into edge_t */
    uint32_t *edge_t;      /* triangles on each edge, ascending */
    uint32_t *tri_edge;    /* 3*nt: edge of side k (tri[k] -> tri[k+1]); PS_NO_EDGE for a collapsed side */
    uint32_t *adj_start;   /* nt+1: CSR offsets of the dual graph */
    uint32_t *adj_tri;     /* neighbouring triangle across a manifold edge */
    uint32_t *adj_edge;    /* that edge */
    size_t n_boundary_edges;
    size_t n_nonmanifold_edges;
    uint32_t *comp; /* nt: component (over the dual graph), numbered by first triangle */
    size_t ncomp;
} ps_topology;

/* Builds the topology of m. Errors: PS_EFAIL on allocation failure. */
int ps_topology_build(const ps_mesh *m, ps_topology *topo, ps_error *err);
void ps_topology_free(ps_topology *topo);

/* Number of triangles on edge e. */
static inline uint32_t ps_edge_valence(const ps_topology *t, size_t e) { return t->edge_tstart[e + 1] - t->edge_tstart[e]; }

/* Vertices no triangle uses, for reports. */
size_t ps_topology_isolated_vertices(const ps_mesh *m);

#endif
