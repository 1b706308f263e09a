/* shapes.h — analytic test meshes built in memory: polyhedra with known counts, and fine meshes of
 * surfaces with known curvature, diameter and geodesics. */
#ifndef PS_TEST_SHAPES_H
#define PS_TEST_SHAPES_H

#include "../core/mesh.h"

void shape_tetrahedron(ps_mesh *m);
void shape_cube(ps_mesh *m, double ox, double oy, double oz); /* unit cube at origin o, 12 triangles */
void shape_open_box(ps_mesh *m);                             /* the unit cube without its top: 10 triangles */
void shape_two_cubes(ps_mesh *m);
void shape_icosphere(ps_mesh *m, double r, int subdiv); /* 20 * 4^subdiv triangles */
void shape_torus(ps_mesh *m, double R, double r, int nu, int nv);
/* closed cylinder along x, radius r, length len, nu around, nl along; caps are fans */
void shape_cylinder(ps_mesh *m, double r, double len, int nu, int nl);
/* a flat disk of rings * sectors * 2 - sectors triangles whose ring radii grow by growth: triangle areas
 * span growth^(2 rings) */
void shape_graded_disk(ps_mesh *m, int rings, int sectors, double growth);
/* closed box [0,lx]x[0,ly]x[0,lz] tiled by square cells of side 1/per_unit, each split in two */
void shape_box_grid(ps_mesh *m, double lx, double ly, double lz, int per_unit);
/* reverses the winding of triangle t */
void shape_flip(ps_mesh *m, size_t t);

#endif
