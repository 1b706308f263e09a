/* overseg.h — over-segmentation of a mesh into about n connected patches of similar area whose borders
 * prefer concave creases: METIS k-way on each component's dual graph (contiguous parts), triangle areas as
 * vertex weights, edge weights that make concave edges cheap to cut. */
#ifndef PS_OVERSEG_H
#define PS_OVERSEG_H

#include "shape.h"

/* patch[nt] receives a patch id per triangle (0..*npatch-1), every patch connected in the dual graph.
 * n >= the triangle count gives one triangle per patch. Deterministic (fixed METIS seed).
 * Errors: PS_EUSAGE for n < 1, PS_EFAIL (METIS failure, memory). */
int ps_overseg(const ps_shape *s, size_t n, uint32_t *patch, size_t *npatch, ps_error *err);

/* Splits patches that are not connected into connected pieces (renumbering 0..); returns the new count. */
size_t ps_patches_make_connected(const ps_shape *s, uint32_t *patch, size_t npatch);

#endif
