/* features.h — the table of per-face shape descriptors (AGD, SDF, GC, anisotropy, tube) and the one call
 * that computes them all. Callers iterate the table, so adding a descriptor touches only its own file and one entry.
 * Values are computed per triangle, then aggregated (area-weighted) to the file's faces. */
#ifndef PS_FEATURES_H
#define PS_FEATURES_H

#include "../shape.h"

typedef struct ps_feature_params {
    int threads;       /* worker threads (>= 1) */
    int raw;           /* 1: skip the per-shape normalisation */
    double sdf_cone_deg; /* full cone angle, default 120 */
    int sdf_rays;      /* rays per face, default 30 */
    int agd_sources;   /* farthest-point sources for AGD, default 64 */
    double sdf_clip;   /* share of the area clipped at each end of SDF's range before its log scale; default 0,
                        * the plain min-max of Shapira et al. (PSB's best configuration uses 0.01) */
    double gc_scale;   /* GC averaged over geodesic discs of this radius (share of sqrt(area)); 0: per vertex */
} ps_feature_params;

void ps_feature_params_default(ps_feature_params *p);

/* The descriptors' columns, in table order. */
enum { PS_DESC_AGD, PS_DESC_SDF, PS_DESC_GC, PS_DESC_ANISO, PS_DESC_TUBE, PS_N_DESCRIPTORS };

typedef struct ps_descriptor {
    const char *name;    /* column name in TSV output */
    const char *summary; /* one line for --help */
    /* Fills raw[nt] with the unnormalised value per triangle. Degenerate triangles may get any value;
     * the caller replaces them with their neighbours'. */
    int (*compute)(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err);
    /* Maps raw values to the documented per-shape normalised scale, in place. */
    void (*normalize)(const ps_shape *s, const ps_feature_params *p, double *vals);
    /* Optional: fills raw[nt] and, from the same work, also[nt] with descriptor `pair`'s raw values (a later
     * entry), so two descriptors of one ray cast cost one cast. NULL: none. */
    int (*compute_pair)(const ps_shape *s, const ps_feature_params *p, double *raw, double *also, ps_error *err);
    int pair;
    /* >= 0: the raw values (neighbour-filled) are multiplied by those of this earlier descriptor before
     * normalising, so a size-free product is one entry; -1: none. */
    int times;
} ps_descriptor;

extern const ps_descriptor ps_descriptors[];
extern const size_t ps_n_descriptors;

/* Computes every descriptor: out[t * ps_n_descriptors + d] for triangle t (nt rows). */
int ps_features_compute(const ps_shape *s, const ps_feature_params *p, double *out, ps_error *err);

/* Aggregates per-triangle rows (dims columns) to file faces: out[f * dims + d], area-weighted
 * (a face whose triangles all have zero area takes their plain mean). */
void ps_features_per_face(const ps_shape *s, const double *tri_vals, size_t dims, double *out);

/* Replaces values of zero-area triangles by the mean of valid dual-graph neighbours, spreading outward
 * until every triangle that can be reached has a value. Shared by the descriptors. */
void ps_fill_from_neighbours(const ps_shape *s, double *vals, unsigned char *valid);

/* Normalisations shared by descriptors (documented in README): */
void ps_normalize_minmax(const ps_shape *s, const ps_feature_params *p, double *vals);
void ps_aniso_normalize(const ps_shape *s, const ps_feature_params *p, double *vals);
/* (x - lo) / (hi - lo) clamped to [0, 1], lo and hi the values below which a share q of the surface area lies
 * and above which q lies: a few faces of extreme value no longer set the scale for the whole shape. q = 0 is
 * the plain min-max. Returns -1 (vals unchanged) when out of memory. */
int ps_normalize_quantile(const ps_shape *s, double *vals, double q);

#endif
