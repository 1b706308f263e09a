/* disc_average.h — per-triangle values averaged over geodesic discs: each triangle's value becomes the
 * area- and Gaussian-weighted mean over the triangles within a dual-graph distance of it. What lets a
 * per-triangle quantity (a normal, a curvature) be read at a scale instead of at the mesh's resolution. */
#ifndef PS_DISC_AVERAGE_H
#define PS_DISC_AVERAGE_H

#include "shape.h"

/* At most this many triangles per disc (nearest first): a disc on a locally very fine mesh stops there.
 * Beyond PS_DISC_EXACT_MAX triangles in a disc of the mesh's mean density, discs are taken at centres
 * PS_DISC_SPACING_DIV to a radius apart and blended (below), each holding up to
 * PS_DISC_MAX_FACES_SAMPLED. */
enum { PS_DISC_MAX_FACES = 4096, PS_DISC_EXACT_MAX = 1024, PS_DISC_SPACING_DIV = 6, PS_DISC_MAX_FACES_SAMPLED = 1 << 17 };

/* out[nt * dim] = for each triangle t, sum_u w_u val[u] / sum_u w_u over the triangles u within `radius`
 * (mesh units) of t along dual-graph paths, w_u = area_u * exp(-d^2 / (2 sigma^2)), sigma = radius / 2.
 * A disc with no area, and every disc when radius <= 0, keeps t's own value. val and out must not
 * overlap. The same result for any thread count. Errors: PS_EFAIL when out of memory. */
int ps_disc_average(const ps_shape *s, double radius, int threads, const double *val, size_t dim, double *out,
                    ps_error *err);

/* The same average for a fine mesh, in time linear in its triangles: exact discs at centres (in triangle
 * order, each triangle not within `spacing` of a centre becomes one), then each triangle the
 * Gaussian-weighted (sigma = spacing) mean of the centres within 2 spacing. ps_disc_average uses it,
 * spacing = radius / PS_DISC_SPACING_DIV, when a disc of the mean density holds more than
 * PS_DISC_EXACT_MAX triangles (about 130,000 triangles at radius 0.05 sqrt(area)), so no PSB mesh. The same
 * result for any thread count. */
int ps_disc_average_sampled(const ps_shape *s, double radius, double spacing, int threads, const double *val,
                            size_t dim, double *out, ps_error *err);

#endif
