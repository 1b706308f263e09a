/* disc_average.h — per-triangle values averaged over geodesic discs: each triangle's value becomes the
 * area- and Gaussian-weighted mean over the triangles within a dual-graph distance of it. What lets a
 * per-triangle quantity (a normal, a curvature) be read at a scale instead of at the mesh's resolution. */
#ifndef PS_DISC_AVERAGE_H
#define PS_DISC_AVERAGE_H

#include "shape.h"

/* At most this many triangles per disc (nearest first): a disc on a locally very fine mesh stops there. */
enum { PS_DISC_MAX_FACES = 4096 };

/* out[nt * dim] = for each triangle t, sum_u w_u val[u] / sum_u w_u over the triangles u within `radius`
 * (mesh units) of t along dual-graph paths, w_u = area_u * exp(-d^2 / (2 sigma^2)), sigma = radius / 2.
 * A disc with no area, and every disc when radius <= 0, keeps t's own value. val and out must not
 * overlap. The same result for any thread count. Errors: PS_EFAIL when out of memory. */
int ps_disc_average(const ps_shape *s, double radius, int threads, const double *val, size_t dim, double *out,
                    ps_error *err);

#endif
