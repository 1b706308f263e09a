/* marching_tets.h — polygonising an implicit surface on a regular grid: marching cubes with every cube
 * split into six tetrahedra around its main diagonal (Kuhn). The split is the same in every cube, so
 * neighbouring cubes agree on their shared faces and the surface is closed and manifold by construction
 * (the classic 15-case cube table can leave holes at ambiguous faces). */
#ifndef PS_MARCHING_TETS_H
#define PS_MARCHING_TETS_H

#include "../mesh.h"

typedef double (*ps_field_fn)(const void *ctx, const double p[3]);

/* Samples f over the box [lo, hi] with spacing h (the box is padded by one cell) and extracts f = 0 with
 * outward (towards f > 0) winding. Grid values closer to 0 than 1e-3 h are pushed off zero so no mesh
 * vertex sits on a grid vertex (which would create zero-area triangles). Errors: PS_EUSAGE for a grid
 * of more than 2^31 samples, PS_EFAIL on allocation failure, PS_EINPUT when the surface is empty. */
int ps_marching_tets(ps_field_fn f, const void *ctx, const double lo[3], const double hi[3], double h, int threads,
                     ps_mesh *out, ps_error *err);

#endif
