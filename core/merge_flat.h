/* merge_flat.h — joins neighbouring segments whose shared border is not a concave crease. Part borders
 * follow concave creases (the minima rule, and PSB's human cuts); a border across a smooth surface is a band
 * of the feature clustering, not a part boundary. Labels are file-face labels; the result stays a labelling. */
#ifndef PS_MERGE_FLAT_H
#define PS_MERGE_FLAT_H

#include "shape.h"

/* Repeatedly merges the adjacent pair of segments with the least concave border, while that concavity (the
 * length-weighted mean over the border's mesh edges of max(0, -turn), radians) is below max_concavity: the smaller piece (by area) takes the larger one's label, and so joins its
 * neighbours of that label too. Ties break on segment order, so the result is deterministic.
 * Errors: PS_EFAIL when out of memory (labels then unchanged). */
int ps_merge_flat_borders(const ps_shape *s, uint32_t *labels, double max_concavity, ps_error *err);

#endif
