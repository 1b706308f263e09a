/* patch_rand.h — 1 - Rand index of the segments of a patch labelling against a reference face labelling,
 * computed on the patch graph: the faces of each (patch, reference label) pair are counted once, so a score
 * costs O(patches + patch borders), not O(faces). Exact (to rounding) when every file face lies in one patch,
 * which always holds for triangle meshes; otherwise a face counts in the patch of its last triangle. With a
 * crease split, the units flooded are the pieces of patches between sharp concave edges, and no segment
 * crosses such an edge: the segments ps_split_creases leaves, scored at the same cost. */
#ifndef PS_PATCH_RAND_H
#define PS_PATCH_RAND_H

#include "patch_graph.h"

typedef struct ps_patch_rand {
    size_t np, nf, nref;       /* np: units flooded (the patches, or their pieces with a crease split) */
    uint32_t *upatch;          /* np: each unit's patch; NULL when the units are the patches */
    uint32_t *ulab;            /* scratch, np: each unit's label during a score */
    uint32_t *cstart;          /* np + 1: patch p's cells are [cstart[p], cstart[p+1]) */
    uint32_t *cref;            /* reference label (compressed to 0..nref-1) of each cell */
    double *ccount;            /* faces of each cell */
    double *psize;             /* faces of each patch */
    double ref_pairs;          /* sum over reference labels of C(faces, 2) */
    uint32_t *astart, *adj;    /* patch adjacency, both directions */
    uint32_t *seen, *stack;    /* scratch, np each */
    double *acc;               /* scratch, nref */
    uint32_t *touched;         /* scratch, nref */
} ps_patch_rand;

/* ref[nf] (file faces of s, any ids). split: 0, or the crease split's angle (radians; see
 * ps_split_creases). Errors: PS_EFAIL when out of memory. */
int ps_patch_rand_init(ps_patch_rand *r, const ps_shape *s, const ps_patch_graph *g, const uint32_t *ref, double split,
                       ps_error *err);
/* 1 - RI of the connected segments of labels[patches] against the reference (split at sharp creases when
 * r was made with a split); *nseg (may be NULL) their count. */
double ps_patch_rand_score(ps_patch_rand *r, const uint32_t *labels, size_t *nseg);
/* dst: a copy of src with scratch of its own, so two threads can score against one reference at once.
 * Errors: PS_EFAIL when out of memory (dst is then empty). */
int ps_patch_rand_clone(ps_patch_rand *dst, const ps_patch_rand *src, ps_error *err);
void ps_patch_rand_free(ps_patch_rand *r);

#endif
