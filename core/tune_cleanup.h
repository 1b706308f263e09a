/* tune_cleanup.h — the model's clean-up (label joins, small-segment share, flat-border threshold) chosen on
 * shapes whose wanted segmentation is known: what a person does with a slider over the model's predictions
 * for shapes already labelled. Only the clean-up changes; the network and every other parameter stay. */
#ifndef PS_TUNE_CLEANUP_H
#define PS_TUNE_CLEANUP_H

#include "segmenter.h"

/* The grid tried: every share of PS_CLEANUP_SHARES with every threshold of PS_CLEANUP_FLAT_DEG (degrees). */
#define PS_CLEANUP_SHARES {0.001, 0.003, 0.01, 0.02}
#define PS_CLEANUP_FLAT_DEG {0, 2, 4}

/* Segments each shape with m and no clean-up; with joins, first chooses which labels to join (ps_label_join
 * against ref, kept in m->join, NULL when none helps); then applies each pair of the grid and keeps in
 * m->params the pair whose segments agree best (mean 1 - RI) with the segments of ref[i] (file-face labels of
 * shape i, any ids). *score (may be NULL) gets that mean. Ties keep the earlier pair (smaller share, then
 * smaller threshold). Shapes run on m->params.threads threads; the result does not depend on their number.
 * Errors: PS_EUSAGE for no shapes; those of ps_segment. m is unchanged on error. */
int ps_tune_cleanup(ps_model *m, const ps_prepared *sh, size_t ns, const uint32_t *const *ref, int joins,
                    double *score, ps_error *err);

#endif
