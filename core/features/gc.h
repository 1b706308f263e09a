/* gc.h — Gaussian curvature: the angle defect at each vertex (2*pi minus the corner angles, pi minus
 * them on a boundary) divided by the vertex's mixed Voronoi area (Meyer et al. 2003), averaged to faces.
 * The defects sum to 2*pi*chi on any mesh (Gauss-Bonnet), which the tests check. */
#ifndef PS_GC_H
#define PS_GC_H

#include "features.h"

/* Per vertex: defect[nv] (radians) and area[nv] (mixed Voronoi area). Either may be NULL. */
int ps_gc_vertex(const ps_shape *s, double *defect, double *area, ps_error *err);

/* Per triangle: the mean of its vertices' K = defect / area (1/length^2); with p->gc_scale > 0, that
 * averaged over geodesic discs of radius gc_scale * sqrt(total area) (ps_disc_average). */
int ps_gc_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err);

/* Both curvatures from one disc pass: raw[nt] as ps_gc_compute, mean[nt] the mean curvature H (1/length, > 0
 * convex) from the turning angles of the edges, a quarter of |e| * angle to each triangle of an edge, over the
 * same discs (NaN on degenerate triangles). Either may be NULL. A unit sphere reads H = 1, a cylinder of
 * radius r 1/2r. */
int ps_gc_pair_compute(const ps_shape *s, const ps_feature_params *p, double *raw, double *mean, ps_error *err);
int ps_mean_curvature_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err);

/* K * A_total / (4 pi) (a sphere reads 1 everywhere), then asinh, then mapped to [0, 1] between the
 * 1st and 99th percentile (clamped): curvature is heavy-tailed and a few spikes must not flatten the rest. */
void ps_gc_normalize(const ps_shape *s, const ps_feature_params *p, double *vals);

#endif
