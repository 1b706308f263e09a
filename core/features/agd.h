/* agd.h — Average Geodesic Distance: for each triangle, the area-weighted mean geodesic distance (on the
 * dual graph) to every point of its connected component. Exact all-pairs is O(n^2 log n); peakseg uses
 * k farthest-point sources, each weighted by the area of its geodesic Voronoi cell. */
#ifndef PS_AGD_H
#define PS_AGD_H

#include "features.h"

/* Approximate AGD (p->agd_sources sources, at least one per component) per triangle, in mesh units. */
int ps_agd_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err);

/* Exact AGD on the same dual graph (all pairs), for tests and error measurement. */
int ps_agd_exact(const ps_shape *s, int threads, double *out, ps_error *err);

/* The farthest-point sources AGD would use: src[*n] (at most cap). Exposed for tests. */
int ps_agd_sources(const ps_shape *s, const double *w, int k, uint32_t *src, size_t cap, size_t *n, double *cell_area,
                   ps_error *err);

#endif
