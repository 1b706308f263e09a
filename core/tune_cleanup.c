/* tune_cleanup.c — one segmentation per shape, then only the cheap steps per choice: the label joins are
 * scored from segment tables, the grid by clean-ups of the kept segmentations, so the whole costs ns network
 * passes and cuts, not ns times the grid. Shapes run in parallel; each writes its own row of scores, summed
 * in shape order afterwards, so the choice is the same for any thread count. */
#include "tune_cleanup.h"
#include "label_join.h"
#include "metrics.h"
#include "parallel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double share[] = PS_CLEANUP_SHARES, flat_deg[] = PS_CLEANUP_FLAT_DEG;
enum { NS = sizeof share / sizeof share[0], NF = sizeof flat_deg / sizeof flat_deg[0] };

typedef struct job {
    const ps_model *raw_m;     /* the model with no clean-up and no joins */
    const ps_seg_params *keep; /* its parameters as trained */
    const ps_prepared *sh;
    const uint32_t *const *ref;
    uint32_t **raw;   /* ns: each shape's segmentation by raw_m, then with the joins kept */
    const uint32_t *map; /* the joins kept (label -> label), NULL before they are chosen */
    double *sc;       /* ns rows of NS * NF */
    int *rc;          /* ns */
    ps_error *err;
} job;

static void segment_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const job *j = ctx;
    for (size_t i = b; i < e; i++)
        j->rc[i] = ps_segment(j->raw_m, &j->sh[i], NULL, NULL, j->raw[i], &j->err[i]);
}

static int grid_one(const job *j, size_t i)
{
    const ps_prepared *s = &j->sh[i];
    size_t nf = s->shape.mesh.nf;
    uint32_t *raw = j->raw[i], *fl = malloc((nf + 1) * sizeof *fl);
    uint32_t *sg = malloc((nf + 1) * sizeof *sg), *rs = malloc((nf + 1) * sizeof *rs);
    int rc = fl && sg && rs ? PS_OK : ps_fail(&j->err[i], PS_EFAIL, "out of memory");
    if (rc == PS_OK && j->map)
        for (size_t f = 0; f < nf; f++)
            raw[f] = j->map[raw[f]];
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
    free(fl), free(sg), free(rs);
    return rc;
}

static void grid_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const job *j = ctx;
    for (size_t i = b; i < e; i++)
        j->rc[i] = grid_one(j, i);
}

static int first_error(const job *j, size_t ns, ps_error *err)
{
    for (size_t i = 0; i < ns; i++)
        if (j->rc[i]) {
            *err = j->err[i];
            return j->rc[i];
        }
    return PS_OK;
}

int ps_tune_cleanup(ps_model *m, const ps_prepared *sh, size_t ns, const uint32_t *const *ref, int joins,
                    double *score, ps_error *err)
{
    if (ns == 0)
        return ps_fail(err, PS_EUSAGE, "no shapes to tune the clean-up on");
    double *sc = calloc(ns * NS * NF, sizeof *sc);
    int *rcs = calloc(ns, sizeof *rcs);
    ps_error *errs = calloc(ns, sizeof *errs);
    uint32_t **raw = calloc(ns, sizeof *raw), *map = malloc(((size_t)m->k + 1) * sizeof *map);
    const ps_shape **shp = malloc(ns * sizeof *shp);
    int rc = sc && rcs && errs && raw && map && shp ? PS_OK : PS_EFAIL;
    for (size_t i = 0; rc == PS_OK && i < ns; i++)
        if (!(raw[i] = malloc((sh[i].shape.mesh.nf + 1) * sizeof **raw)))
            rc = PS_EFAIL;
    if (rc != PS_OK)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    ps_model raw_m = *m; /* a shallow copy: the network is only read */
    raw_m.params.min_segment = 0, raw_m.params.merge_flat = 0;
    raw_m.join = joins ? NULL : m->join; /* joins are chosen afresh, or the model's kept */
    job j = {&raw_m, &m->params, sh, ref, raw, NULL, sc, rcs, errs};
    if (rc == PS_OK) {
        ps_parallel_for(m->params.threads, ns, 1, segment_range, &j);
        rc = first_error(&j, ns, err);
    }
    if (rc == PS_OK && joins) {
        for (size_t i = 0; i < ns; i++)
            shp[i] = &sh[i].shape;
        rc = ps_label_join(shp, (const uint32_t *const *)raw, ref, ns, m->k, map, NULL, err);
        j.map = map;
    }
    if (rc == PS_OK) {
        ps_parallel_for(m->params.threads, ns, 1, grid_range, &j);
        rc = first_error(&j, ns, err);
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
        if (joins) { /* the model keeps its joins only when there are some */
            size_t moved = 0;
            for (uint32_t l = 0; l < m->k; l++)
                moved += map[l] != l;
            free(m->join);
            m->join = NULL;
            if (moved)
                m->join = map, map = NULL;
        }
    }
    for (size_t i = 0; raw && i < ns; i++)
        free(raw[i]);
    free(sc), free(rcs), free(errs), free(raw), free(map), free(shp);
    return rc;
}
