/* tune_cleanup.h — how the model finishes a segmentation (face-level smoothness, label joins, small-segment
 * share, flat-border threshold) chosen on shapes whose wanted segmentation is known: what a person does with
 * sliders over the model's predictions for shapes already labelled. The network and training stay. */
#ifndef PS_TUNE_CLEANUP_H
#define PS_TUNE_CLEANUP_H

#include "segmenter.h"

/* The grid tried: every share of PS_CLEANUP_SHARES with every flat-border threshold of PS_CLEANUP_FLAT_DEG
 * and every crease-split angle of PS_CLEANUP_SPLIT_DEG (degrees). */
#define PS_CLEANUP_SHARES {0.001, 0.003, 0.01, 0.02}
#define PS_CLEANUP_FLAT_DEG {0, 2, 4}
/* 0: off */
#define PS_CLEANUP_SPLIT_DEG {0, 5, 8, 12, 18, 30}
/* Another share or face-level smoothness than the best choice's, with its price, flat merge and split,
 * counts as equally good when its mean 1 - RI is within this of the best; of those, the one that leaves
 * the fewest pieces (mean over the shapes) is kept. Those two only merge small pieces or straighten
 * borders; the others decide what parts there are (BENCHMARKS.md, twenty-fifth session). */
#define PS_CLEANUP_TOLERANCE 0.001
/* With PS_TUNE_FACE_GAMMA, the face-level smoothness candidates tried under the whole grid. */
#define PS_CLEANUP_FACE_GAMMA {0.5, 1, 2, 4}
/* With PS_TUNE_SEG_PRICE, the prices per patch-level segment tried (0: off), each with every smoothness. */
#define PS_CLEANUP_SEG_PRICE {0, 30}

enum { PS_TUNE_JOINS = 1, PS_TUNE_FACE_GAMMA = 2, PS_TUNE_SEG_PRICE = 4 };

/* Segments each shape with m and no clean-up; with PS_TUNE_FACE_GAMMA in `what`, at each face-level
 * smoothness of PS_CLEANUP_FACE_GAMMA (else at m's own), and with PS_TUNE_SEG_PRICE at each of those for
 * each segment price of PS_CLEANUP_SEG_PRICE (else at m's own); with PS_TUNE_JOINS, chooses at each which
 * labels to join (ps_label_join against ref); then applies each point of the grid and keeps in m the price,
 * smoothness, joins (m->join, replaced: NULL when none helps), share, threshold and split whose segments
 * agree best (mean 1 - RI) with the segments of ref[i] (file-face labels of shape i, any ids); ties keep the
 * earlier choice (smaller price, smoothness, share, threshold, then split). Then, of that choice under the
 * grid's other shares and smoothnesses (each smoothness with its own joins), the one within
 * PS_CLEANUP_TOLERANCE of its mean that leaves the fewest pieces (then the lower mean, the earlier choice).
 * *score (may be NULL) gets the kept choice's mean. Shapes run on m->params.threads threads;
 * the result does not depend on their number. Errors: PS_EUSAGE for no shapes; those of ps_segment. m is
 * unchanged on error. */
int ps_tune_cleanup(ps_model *m, const ps_prepared *sh, size_t ns, const uint32_t *const *ref, int what,
                    double *score, ps_error *err);
/* The same, with shape i segmented by the networks of by[i] (NULL: m's) under m's parameters: the
 * cross-validation folds of ps_train_folds, so the clean-up is chosen on shapes the networks never saw,
 * as new shapes will be. Every by[i] must have m's label count (else PS_EUSAGE). */
int ps_tune_cleanup_by(ps_model *m, const ps_model *const *by, const ps_prepared *sh, size_t ns,
                       const uint32_t *const *ref, int what, double *score, ps_error *err);
/* The same with a tolerance of its own in place of PS_CLEANUP_TOLERANCE (0: the best mean alone). */
int ps_tune_cleanup_tol(ps_model *m, const ps_model *const *by, const ps_prepared *sh, size_t ns,
                        const uint32_t *const *ref, int what, double tolerance, double *score, ps_error *err);

#endif
