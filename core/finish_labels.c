/* finish_labels.c — patch labels onto faces, and the clean-up every labelling written or shown goes
 * through: crease split, flat-border merge, small-segment merge, with each face's label kept apart from the
 * segments' ids. */
#include "segmenter.h"
#include "merge_flat.h"
#include "split_creases.h"

#include <stdlib.h>
#include <string.h>

void ps_patch_to_faces(const ps_prepared *s, const uint32_t *pl, uint32_t *fl)
{
    for (size_t t = 0; t < s->shape.mesh.nt; t++)
        fl[s->shape.mesh.tri_face[t]] = pl[s->pg.patch[t]];
}

int ps_finish_labels(const ps_shape *s, uint32_t *labels, const ps_seg_params *p, uint32_t *semantic, ps_error *err)
{
    size_t nf = s->mesh.nf, added = 0;
    uint32_t top = 0, *origin = NULL; /* origin[x - top - 1]: the label piece x was split from */
    if (semantic) {
        memcpy(semantic, labels, nf * sizeof *labels);
        for (size_t f = 0; f < nf; f++)
            top = labels[f] > top ? labels[f] : top;
    }
    int rc = p->split_crease > 0 ? ps_split_creases(s, labels, p->split_crease, &added, err) : PS_OK;
    if (rc == PS_OK && semantic && added) {
        if (!(origin = malloc(added * sizeof *origin)))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        for (size_t f = 0; origin && f < nf; f++)
            if (labels[f] > top)
                origin[labels[f] - top - 1] = semantic[f];
    }
    if (rc == PS_OK && p->merge_flat > 0)
        rc = ps_merge_flat_borders(s, labels, p->merge_flat, err);
    if (rc == PS_OK && p->min_segment > 0)
        rc = ps_merge_small_segments(s, labels, p->min_segment, err);
    /* the merges only hand a segment an id some other segment has, so every id is still a label or a piece */
    for (size_t f = 0; rc == PS_OK && semantic && f < nf; f++)
        semantic[f] = labels[f] > top && origin ? origin[labels[f] - top - 1] : labels[f];
    free(origin);
    return rc;
}
