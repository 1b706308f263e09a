/* metrics.h — segmentation quality as the Princeton Segmentation Benchmark computes it (1 - Rand index,
 * cut discrepancy, Hamming distance, global and local consistency error) and COSEG-style accuracy;
 * definitions in ../shared/docs/metrics.md and the README. Lower is better for all but accuracy. */
#ifndef PS_METRICS_H
#define PS_METRICS_H

#include "shape.h"

typedef struct ps_scores {
    double rand_index; /* 1 - RI over unordered face pairs, faces counted (not area) */
    double cut_discrepancy; /* NaN when exactly one side has no cut */
    double hamming, hamming_rm, hamming_rf; /* area weighted */
    double gce, lce;
    double accuracy; /* area share whose label matches after the best one-to-one label matching */
} ps_scores;

/* Relabels ids into connected segments 0..S-1 over the shape's dual graph (faces of one file polygon stay
 * together); out[nf]. Returns S, or 0 when out of memory. */
size_t ps_segments_from_labels(const ps_shape *s, const uint32_t *labels, uint32_t *out);

/* Scores prediction a against ground truth b (file faces, nf each). s may be NULL: then faces weigh alike
 * and cut discrepancy is NaN. Errors: PS_EFAIL when out of memory. */
int ps_scores_compute(const ps_shape *s, size_t nf, const uint32_t *a, const uint32_t *b, ps_scores *out, ps_error *err);

/* The accuracy part alone, on labellings a and b as given (ps_scores' accuracy; NaN for thousands of labels
 * on both sides). s may be NULL: faces weigh alike. Errors: PS_EFAIL when out of memory. */
int ps_accuracy(const ps_shape *s, size_t nf, const uint32_t *a, const uint32_t *b, double *out, ps_error *err);

/* The Rand index part alone (1 - RI), faces counted; for tests and fast loops. NaN if nf < 2. */
double ps_rand_index(size_t nf, const uint32_t *a, const uint32_t *b);

#endif
