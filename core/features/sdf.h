/* sdf.h — the Shape Diameter Function (Shapira et al. 2008) with Embree: from each triangle's centroid,
 * rays in a cone about the inward normal; hits on faces seen from their front (wrong side) are dropped,
 * lengths outside median +- 1.5 MAD are dropped, the rest averaged with cosine weights. The same rays
 * also give the anisotropy descriptor (a tube's against a slab's), from one cast. */
#ifndef PS_SDF_H
#define PS_SDF_H

#include "features.h"

/* Ray directions in the cone, in the cone's frame (axis +z): dirs[3*n] unit vectors, a Fibonacci
 * spiral uniform in solid angle over the cap of half-angle cone_deg/2. Exposed for the tests' oracle. */
void ps_sdf_cone_dirs(double cone_deg, int n, double *dirs);

/* Raw SDF per triangle in mesh units; triangles with no valid ray get NaN in *raw before the caller's
 * neighbour fill (ps_features_compute treats them as invalid). */
int ps_sdf_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err);

/* Shapira's log normalisation, n = (x - lo) / (hi - lo) then log(4 n + 1) / log(5), in [0, 1], with lo and hi
 * the values p->sdf_clip of the area lies below and above (ps_normalize_quantile; 0: the min and max). */
void ps_sdf_normalize(const ps_shape *s, const ps_feature_params *p, double *vals);

/* The SDF of one ray set from the lengths and cosines of its valid rays (median +- 1.5 MAD, cosine-
 * weighted mean); NaN when n == 0. len and cosw are reordered. Exposed for tests. */
double ps_sdf_combine(double *len, double *cosw, int n);

/* Anisotropy of the same rays (mesh-independent, in [0, 1)): 0 on a slab or a ball, large on a tube,
 * so it tells a finger from a palm or a handle from a cup's wall where their thickness is the same. NaN
 * when no ray is valid. */
int ps_sdf_aniso_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err);

/* Both from one cast of the rays: raw[nt] the SDF, aniso[nt] the anisotropy (either may be NULL). */
int ps_sdf_pair_compute(const ps_shape *s, const ps_feature_params *p, double *raw, double *aniso, ps_error *err);

/* The anisotropy of one ray set: len[n] lengths, dir[3n] their cone-frame directions (axis +z). Exposed
 * for tests. */
double ps_sdf_anisotropy(const double *len, const double *dir, int n);

#endif
