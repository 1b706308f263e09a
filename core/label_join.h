/* label_join.h — which of a model's labels to join into one, chosen on shapes whose wanted segmentation is
 * known: best join first while the mean 1 - RI of the joined segments keeps falling. Each candidate is scored
 * from per-shape segment tables, never by relabelling a mesh, so hundreds of candidates cost milliseconds. */
#ifndef PS_LABEL_JOIN_H
#define PS_LABEL_JOIN_H

#include "shape.h"

/* labels[i]: file-face labels (< k) of shape i, ref[i]: its wanted segmentation (any ids). Fills map[k]
 * (label -> the smallest label of its joined group; the identity when no join helps) and *score (may be
 * NULL) with the mean 1 - RI of the joined segments against ref. A join is kept only when it lowers the
 * mean by more than 1e-9; among equal candidates the lowest label pair wins, so the result is deterministic.
 * Errors: PS_EUSAGE for no shapes or k = 0; PS_EFAIL when out of memory. */
int ps_label_join(const ps_shape *const *shapes, const uint32_t *const *labels, const uint32_t *const *ref, size_t ns,
                  uint32_t k, uint32_t *map, double *score, ps_error *err);

#endif
