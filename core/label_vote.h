/* label_vote.h — clusters onto reference labels by weighted majority: each cluster takes the reference
 * label that most of its weight (area) carries. Many clusters may take one label (not a matching); ties go
 * to the lower label, so the result is deterministic. How a shape's own clusters keep a category's labels. */
#ifndef PS_LABEL_VOTE_H
#define PS_LABEL_VOTE_H

#include "ps_error.h"

#include <stddef.h>
#include <stdint.h>

/* cluster[n] < kc, ref[n] < k, weight[n] >= 0 (NULL: 1 each); map[kc] the label of each cluster (0 for a
 * cluster with no weight). Errors: PS_EUSAGE for an id out of range, PS_EFAIL when out of memory. */
int ps_label_vote(const uint32_t *cluster, const uint32_t *ref, const double *weight, size_t n, size_t kc, size_t k,
                  uint32_t *map, ps_error *err);

#endif
