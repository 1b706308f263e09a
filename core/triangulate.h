/* triangulate.h — splitting one planar-ish polygon into triangles for the mesh builder.
 * Output winding follows the polygon's; every output index is one of the polygon's. */
#ifndef PS_TRIANGULATE_H
#define PS_TRIANGULATE_H

#include <stddef.h>
#include <stdint.h>

/* Inputs: v (3*nv coordinates), poly (n >= 3 vertex indices). Output: tris, 3*(n-2) indices.
 * Quads are split along the shorter diagonal; larger polygons by ear clipping in the plane of their
 * Newell normal, falling back to a fan for whatever clipping cannot resolve (self-intersecting input). */
void ps_triangulate_polygon(const double *v, const uint32_t *poly, size_t n, uint32_t *tris);

#endif
