/* tune_cleanup.c — one segmentation per shape, then only the cheap clean-up per grid pair: the grid costs
 * ns network passes and cuts, not ns times the grid. */
#include "tune_cleanup.h"
#include "metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ps_tune_cleanup(ps_model *m, const ps_prepared *sh, size_t ns, const uint32_t *const *ref, double *score,
                    ps_error *err)
{
    static const double share[] = PS_CLEANUP_SHARES, flat_deg[] = PS_CLEANUP_FLAT_DEG;
    enum { NS = sizeof share / sizeof share[0], NF = sizeof flat_deg / sizeof flat_deg[0] };
    if (ns == 0)
        return ps_fail(err, PS_EUSAGE, "no shapes to tune the clean-up on");
    size_t maxf = 0;
    for (size_t i = 0; i < ns; i++)
        maxf = sh[i].shape.mesh.nf > maxf ? sh[i].shape.mesh.nf : maxf;
    double sc[NS * NF] = {0};
    ps_seg_params keep = m->params;
    uint32_t *raw = malloc((maxf + 1) * sizeof *raw), *fl = malloc((maxf + 1) * sizeof *fl);
    uint32_t *sg = malloc((maxf + 1) * sizeof *sg), *rs = malloc((maxf + 1) * sizeof *rs);
    int rc = raw && fl && sg && rs ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory");
    m->params.min_segment = 0, m->params.merge_flat = 0;
    for (size_t i = 0; rc == PS_OK && i < ns; i++) {
        size_t nf = sh[i].shape.mesh.nf;
        if ((rc = ps_segment(m, &sh[i], NULL, NULL, raw, err)))
            break;
        ps_segments_from_labels(&sh[i].shape, ref[i], rs);
        for (int a = 0; rc == PS_OK && a < NS; a++)
            for (int b = 0; rc == PS_OK && b < NF; b++) {
                ps_seg_params q = keep;
                q.min_segment = share[a], q.merge_flat = flat_deg[b] * M_PI / 180;
                memcpy(fl, raw, nf * sizeof *fl);
                if ((rc = ps_finish_labels(&sh[i].shape, fl, &q, err)))
                    break;
                ps_segments_from_labels(&sh[i].shape, fl, sg);
                sc[a * NF + b] += ps_rand_index(nf, sg, rs) / (double)ns;
            }
    }
    m->params = keep;
    if (rc == PS_OK) {
        int best = 0;
        for (int c = 1; c < NS * NF; c++)
            if (sc[c] < sc[best])
                best = c;
        m->params.min_segment = share[best / NF], m->params.merge_flat = flat_deg[best % NF] * M_PI / 180;
        if (score)
            *score = sc[best];
    }
    free(raw), free(fl), free(sg), free(rs);
    return rc;
}
