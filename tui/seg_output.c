/* seg_output.c — labels become segments here, once, for train --seg-out, segment and bench --out. */
#include "seg_output.h"

#include <stdio.h>
#include <stdlib.h>

#include "../core/metrics.h"
#include "../core/seg_io.h"

int seg_output_write(const ps_shape *s, const uint32_t *labels, const char *dir, const char *stem, int with_labels,
                     size_t *nseg, ps_error *err)
{
    size_t nf = s->mesh.nf;
    uint32_t *sg = malloc((nf + 1) * sizeof *sg);
    if (!sg)
        return ps_fail(err, PS_EFAIL, "out of memory");
    size_t n = ps_segments_from_labels(s, labels, sg);
    if (nseg)
        *nseg = n;
    char path[4600];
    snprintf(path, sizeof path, "%s/%s.seg", dir, stem);
    int rc = n ? ps_seg_write(path, sg, nf, err) : ps_fail(err, PS_EFAIL, "out of memory");
    free(sg);
    if (!rc && with_labels) {
        snprintf(path, sizeof path, "%s/%s.labels", dir, stem);
        rc = ps_seg_write(path, labels, nf, err);
    }
    return rc;
}
