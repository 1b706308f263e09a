/* seg_output.c — labels become segments here, once, for train --seg-out, segment and bench --out. */
#include "seg_output.h"

#include <stdio.h>
#include <stdlib.h>

#include "../core/atomic_file.h"
#include "../core/metrics.h"
#include "../core/seg_io.h"

int seg_output_write(const ps_shape *s, const uint32_t *labels, const uint32_t *semantic, const char *dir,
                     const char *stem, int with_labels, size_t *nseg, ps_error *err)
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
        rc = ps_seg_write(path, semantic ? semantic : labels, nf, err);
    }
    return rc;
}

int seg_output_names(const ps_model *m, const char *dir, ps_error *err)
{
    char path[4600];
    snprintf(path, sizeof path, "%s/label-names.txt", dir);
    ps_afile a;
    if (ps_afile_open(&a, path, err))
        return err->code;
    for (uint32_t l = 0; l < m->k; l++) {
        char buf[PS_LABEL_NAME_MAX];
        if (!m->join || m->join[l] == l)
            fprintf(a.f, "%u\t%s\n", l, ps_model_label_name(m, l, buf));
    }
    return ps_afile_commit(&a, err);
}
