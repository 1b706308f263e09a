/* geometry.h — per-triangle normals, areas and centroids, and signed dihedral angles across the dual
 * graph's edges. Computed once the mesh is oriented; a degenerate triangle has area 0 and normal 0. */
#ifndef PS_GEOMETRY_H
#define PS_GEOMETRY_H

#include "topology.h"

typedef struct ps_geometry {
    double *normal;   /* 3*nt unit normals (zero for degenerate triangles) */
    double *area;     /* nt */
    double *centroid; /* 3*nt */
    double total_area;
    /* per dual-graph entry j (aligned with topo->adj_tri): the signed turning angle between the two
     * normals in [-pi, pi]: > 0 convex crease, < 0 concave, 0 flat. The interior dihedral angle is
     * pi - dihedral[j]. */
    double *dihedral;
    size_t n_degenerate; /* triangles with area <= degenerate_eps */
} ps_geometry;

/* Triangles with area below this fraction of (bbox diagonal)^2 count as degenerate. */
#define PS_DEGENERATE_REL_AREA 1e-14

int ps_geometry_build(const ps_mesh *m, const ps_topology *topo, ps_geometry *g, ps_error *err);
void ps_geometry_free(ps_geometry *g);

#endif
