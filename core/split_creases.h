/* split_creases.h — splits a segment along closed loops of sharp concave creases. Human part cuts follow
 * concave creases (the minima rule); a vase's base or a cup's inside is fenced off by one even where the
 * descriptors, and so the labels, run on across it. The result stays a labelling: split pieces get new ids. */
#ifndef PS_SPLIT_CREASES_H
#define PS_SPLIT_CREASES_H

#include "shape.h"

/* Within each segment (connected piece of equal label), triangles are joined across every edge except those
 * turning concavely by more than min_turn radians; each resulting piece but the largest (by area; ties to
 * the one with the lowest first triangle) takes a new label, numbered from the largest label + 1 in order
 * of first triangle, so the result is deterministic. A segment no sharp crease cuts apart is unchanged.
 * *added (may be NULL) gets the number of new labels. Errors: PS_EINPUT when the largest label plus the
 * triangle count does not fit below UINT32_MAX, PS_EFAIL when out of memory (labels unchanged either way). */
int ps_split_creases(const ps_shape *s, uint32_t *labels, double min_turn, size_t *added, ps_error *err);

/* The pieces under the split: triangles with equal key[t] join across every edge not turning concavely by
 * more than min_turn, and a file face's triangles always join. parent[nt] gets each triangle's piece as the
 * piece's first triangle (a root is its own parent). Shared by the split and the patch-level scorer that
 * scores it. Errors: PS_EFAIL when out of memory. */
int ps_crease_pieces(const ps_shape *s, const uint32_t *key, double min_turn, uint32_t *parent, ps_error *err);

#endif
