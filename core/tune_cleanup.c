/* tune_cleanup.c — one segmentation per shape, then only the cheap clean-up per grid pair: the grid costs
 * ns network passes and cuts, not ns times the grid. Shapes run in parallel; each writes its own row of
 * scores, summed in shape order afterwards, so the choice is the same for any thread count. */
#include "tune_cleanup.h"
#include "metrics.h"
#include "parallel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double share[] = PS_CLEANUP_SHARES, flat_deg[] = PS_CLEANUP_FLAT_DEG;
enum { NS = sizeof share / sizeof share[0], NF = sizeof flat_deg / sizeof flat_deg[0] };

typedef struct job {
    const ps_model *raw_m;     /* the model with no clean-up */
    const ps_seg_params *keep; /* its parameters as trained */
    const ps_prepared *sh;
    const uint32_t *const *ref;
    double *sc; /* ns rows of NS * NF */
    int *rc;    /* ns */
    ps_error *err;
} job;

static int tune_one(const job *j, size_t i)
{
    const ps_prepared *s = &j->sh[i];
    size_t nf = s->shape.mesh.nf;
    uint32_t *raw = malloc((nf + 1) * sizeof *raw), *fl = malloc((nf + 1) * sizeof *fl);
    uint32_t *sg = malloc((nf + 1) * sizeof *sg), *rs = malloc((nf + 1) * sizeof *rs);
    int rc = raw && fl && sg && rs ? PS_OK : ps_fail(&j->err[i], PS_EFAIL, "out of memory");
    if (rc == PS_OK)
        rc = ps_segment(j->raw_m, s, NULL, NULL, raw, &j->err[i]);
    if (rc == PS_OK)
        ps_segments_from_labels(&s->shape, j->ref[i], rs);
    for (int a = 0; rc == PS_OK && a < NS; a++)
        for (int b = 0; rc == PS_OK && b < NF; b++) {
            ps_seg_params q = *j->keep;
            q.min_segment = share[a], q.merge_flat = flat_deg[b] * M_PI / 180;
            memcpy(fl, raw, nf * sizeof *fl);
            if ((rc = ps_finish_labels(&s->shape, fl, &q, &j->err[i])))
                break;
            ps_segments_from_labels(&s->shape, fl, sg);
            j->sc[i * NS * NF + (size_t)(a * NF + b)] = ps_rand_index(nf, sg, rs);
        }
    free(raw), free(fl), free(sg), free(rs);
    return rc;
}

static void tune_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const job *j = ctx;
    for (size_t i = b; i < e; i++)
        j->rc[i] = tune_one(j, i);
}

int ps_tune_cleanup(ps_model *m, const ps_prepared *sh, size_t ns, const uint32_t *const *ref, double *score,
                    ps_error *err)
{
    if (ns == 0)
        return ps_fail(err, PS_EUSAGE, "no shapes to tune the clean-up on");
    double *sc = calloc(ns * NS * NF, sizeof *sc);
    int *rcs = calloc(ns, sizeof *rcs);
    ps_error *errs = calloc(ns, sizeof *errs);
    if (!sc || !rcs || !errs) {
        free(sc), free(rcs), free(errs);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    ps_model raw_m = *m; /* a shallow copy: the network is only read */
    raw_m.params.min_segment = 0, raw_m.params.merge_flat = 0;
    job j = {&raw_m, &m->params, sh, ref, sc, rcs, errs};
    ps_parallel_for(m->params.threads, ns, 1, tune_range, &j);
    int rc = PS_OK;
    for (size_t i = 0; i < ns && rc == PS_OK; i++)
        if (rcs[i]) {
            rc = rcs[i];
            *err = errs[i];
        }
    if (rc == PS_OK) {
        double total[NS * NF] = {0};
        for (size_t i = 0; i < ns; i++)
            for (int c = 0; c < NS * NF; c++)
                total[c] += sc[i * NS * NF + (size_t)c] / (double)ns;
        int best = 0;
        for (int c = 1; c < NS * NF; c++)
            if (total[c] < total[best])
                best = c;
        m->params.min_segment = share[best / NF], m->params.merge_flat = flat_deg[best % NF] * M_PI / 180;
        if (score)
            *score = total[best];
    }
    free(sc), free(rcs), free(errs);
    return rc;
}
