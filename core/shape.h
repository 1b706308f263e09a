/* shape.h — a mesh ready for analysis: loaded, its topology built, its winding made consistent and
 * outward, its per-triangle geometry computed. Every feature and later stage takes a ps_shape. */
#ifndef PS_SHAPE_H
#define PS_SHAPE_H

#include "geometry.h"
#include "io/mesh_load.h"
#include "orient.h"
#include "topology.h"

typedef struct ps_shape {
    ps_mesh mesh;
    ps_topology topo;
    ps_geometry geom;
    ps_orient_report orient;
} ps_shape;

/* Loads path (see ps_mesh_load) and prepares it. */
int ps_shape_load(const char *path, ps_reader reader, ps_shape *s, ps_error *err);

/* Prepares a mesh already in memory; takes ownership of *m (it is zeroed) on success and failure alike. */
int ps_shape_from_mesh(ps_mesh *m, ps_shape *s, ps_error *err);

void ps_shape_free(ps_shape *s);

/* Vertices whose position equals another vertex's exactly (counted once per extra copy). */
size_t ps_shape_duplicate_vertices(const ps_mesh *m);

/* File faces all of whose triangles are degenerate. */
size_t ps_shape_degenerate_faces(const ps_shape *s);

#endif
