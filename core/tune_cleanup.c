/* tune_cleanup.c — one patch-level segmentation per shape, a face level per smoothness candidate, then only
 * the cheap steps: the label joins are scored from segment tables, the grid by clean-ups of the kept
 * segmentations, so the whole costs ns patch cuts and ns * candidates face cuts, not ns times the grid. Shapes run in parallel; each writes its own row of scores, summed
 * in shape order afterwards, so the choice is the same for any thread count. */
#include "tune_cleanup.h"
#include "label_join.h"
#include "metrics.h"
#include "merge_flat.h"
#include "parallel.h"
#include "split_creases.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double share[] = PS_CLEANUP_SHARES, flat_deg[] = PS_CLEANUP_FLAT_DEG, split_deg[] = PS_CLEANUP_SPLIT_DEG,
                    face_gammas[] = PS_CLEANUP_FACE_GAMMA;
enum {
    NS = sizeof share / sizeof share[0],
    NF = sizeof flat_deg / sizeof flat_deg[0] * (sizeof split_deg / sizeof split_deg[0]), /* flat x split pairs */
    NSPLIT = sizeof split_deg / sizeof split_deg[0],
    NG_MAX = sizeof face_gammas / sizeof face_gammas[0]
};

typedef struct job {
    const ps_model *raw_m;     /* the model with no clean-up and no joins */
    const ps_model *const *by; /* NULL, or per shape the model whose networks segment it */
    const ps_seg_params *keep; /* its parameters as trained */
    const ps_prepared *sh;
    const uint32_t *const *ref;
    size_t ns, ng;
    const double *gam; /* ng face-level smoothness candidates */
    uint32_t **raw;    /* ng * ns: each shape's segmentation by raw_m at each candidate, then with its joins */
    uint32_t **map;    /* ng: the joins kept at each candidate (label -> label), NULL for none */
    double *sc;        /* ns rows of ng * NS * NF */
    int *rc;           /* ns */
    ps_error *err;
} job;

static int segment_one(const job *j, size_t i)
{
    const ps_prepared *s = &j->sh[i];
    size_t nt = s->shape.mesh.nt, k = j->raw_m->k;
    ps_model rm = *j->raw_m; /* a shallow copy: with shape i's networks when they are another model's */
    if (j->by && j->by[i])
        memcpy(rm.mlp, j->by[i]->mlp, sizeof rm.mlp), rm.params.nets = j->by[i]->params.nets;
    uint32_t *pl = malloc((s->pg.np + 1) * sizeof *pl);
    /* the patch level and the network's face predictions do not depend on the candidate: made once */
    double *pred = j->ng > 1 ? malloc((nt * k + 1) * sizeof *pred) : NULL;
    unsigned char *have = j->ng > 1 ? calloc(nt + 1, 1) : NULL;
    int rc = pl && (j->ng < 2 || (pred && have)) ? ps_segment_patches(&rm, s, NULL, NULL, pl, &j->err[i])
                                                 : ps_fail(&j->err[i], PS_EFAIL, "out of memory");
    for (size_t g = 0; rc == PS_OK && g < j->ng; g++) {
        ps_model q = rm;
        q.params.face_gamma = j->gam[g];
        rc = ps_segment_faces_cached(&q, s, pl, pred, have, j->raw[g * j->ns + i], &j->err[i]);
    }
    free(pl), free(pred), free(have);
    return rc;
}

static void segment_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const job *j = ctx;
    for (size_t i = b; i < e; i++)
        j->rc[i] = segment_one(j, i);
}

static int grid_one(const job *j, size_t i)
{
    const ps_prepared *s = &j->sh[i];
    size_t nf = s->shape.mesh.nf;
    uint32_t *fl = malloc((nf + 1) * sizeof *fl), *split = malloc((nf + 1) * sizeof *split);
    uint32_t *flat = malloc((nf + 1) * sizeof *flat);
    uint32_t *sg = malloc((nf + 1) * sizeof *sg), *rs = malloc((nf + 1) * sizeof *rs);
    int rc = fl && split && flat && sg && rs ? PS_OK : ps_fail(&j->err[i], PS_EFAIL, "out of memory");
    if (rc == PS_OK)
        ps_segments_from_labels(&s->shape, j->ref[i], rs);
    for (size_t g = 0; rc == PS_OK && g < j->ng; g++) {
        uint32_t *raw = j->raw[g * j->ns + i];
        if (j->map[g])
            for (size_t f = 0; f < nf; f++)
                raw[f] = j->map[g][raw[f]];
        /* ps_finish_labels step by step (split, flat merge, small merge), each step once per choice of the
         * steps before it: the same labels as calling it for every combination, at a fraction of the cost */
        for (int c = 0; rc == PS_OK && c < NSPLIT; c++) {
            memcpy(split, raw, nf * sizeof *split);
            if (split_deg[c] > 0 && (rc = ps_split_creases(&s->shape, split, split_deg[c] * M_PI / 180, NULL, &j->err[i])))
                break;
            for (int b = 0; rc == PS_OK && b < NF / NSPLIT; b++) {
                memcpy(flat, split, nf * sizeof *flat);
                if (flat_deg[b] > 0 && (rc = ps_merge_flat_borders(&s->shape, flat, flat_deg[b] * M_PI / 180, &j->err[i])))
                    break;
                for (int a = 0; rc == PS_OK && a < NS; a++) {
                    memcpy(fl, flat, nf * sizeof *fl);
                    if ((rc = ps_merge_small_segments(&s->shape, fl, share[a], &j->err[i])))
                        break;
                    ps_segments_from_labels(&s->shape, fl, sg);
                    j->sc[(i * j->ng + g) * NS * NF + (size_t)(a * NF + b * NSPLIT + c)] = ps_rand_index(nf, sg, rs);
                }
            }
        }
    }
    free(fl), free(split), free(flat), free(sg), free(rs);
    return rc;
}

static void grid_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const job *j = ctx;
    for (size_t i = b; i < e; i++)
        j->rc[i] = grid_one(j, i);
}

int ps_tune_cleanup(ps_model *m, const ps_prepared *sh, size_t ns, const uint32_t *const *ref, int what,
                    double *score, ps_error *err)
{
    return ps_tune_cleanup_by(m, NULL, sh, ns, ref, what, score, err);
}

int ps_tune_cleanup_by(ps_model *m, const ps_model *const *by, const ps_prepared *sh, size_t ns,
                       const uint32_t *const *ref, int what, double *score, ps_error *err)
{
    if (ns == 0)
        return ps_fail(err, PS_EUSAGE, "no shapes to tune the clean-up on");
    for (size_t i = 0; by && i < ns; i++)
        if (by[i] && by[i]->k != m->k)
            return ps_fail(err, PS_EUSAGE, "shape %zu's model has %u labels, the tuned one %u", i, by[i]->k, m->k);
    double gam[NG_MAX];
    size_t ng = 0;
    if (what & PS_TUNE_FACE_GAMMA)
        for (size_t g = 0; g < NG_MAX; g++)
            gam[ng++] = face_gammas[g];
    else
        gam[ng++] = m->params.face_gamma;
    double *sc = calloc(ns * ng * NS * NF, sizeof *sc);
    int *rcs = calloc(ns, sizeof *rcs);
    ps_error *errs = calloc(ns, sizeof *errs);
    uint32_t **raw = calloc(ns * ng, sizeof *raw), *map[NG_MAX] = {NULL};
    const ps_shape **shp = malloc(ns * sizeof *shp);
    int rc = sc && rcs && errs && raw && shp ? PS_OK : PS_EFAIL;
    for (size_t i = 0; rc == PS_OK && i < ns * ng; i++)
        if (!(raw[i] = malloc((sh[i % ns].shape.mesh.nf + 1) * sizeof **raw)))
            rc = PS_EFAIL;
    for (size_t g = 0; rc == PS_OK && (what & PS_TUNE_JOINS) && g < ng; g++)
        if (!(map[g] = malloc(((size_t)m->k + 1) * sizeof **map)))
            rc = PS_EFAIL;
    if (rc != PS_OK)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    ps_model raw_m = *m; /* a shallow copy: the network is only read */
    raw_m.params.min_segment = 0, raw_m.params.merge_flat = 0, raw_m.params.split_crease = 0;
    raw_m.join = what & PS_TUNE_JOINS ? NULL : m->join; /* joins are chosen afresh, or the model's kept */
    job j = {&raw_m, by, &m->params, sh, ref, ns, ng, gam, raw, map, sc, rcs, errs};
    if (rc == PS_OK) {
        ps_parallel_for(m->params.threads, ns, 1, segment_range, &j);
        rc = ps_first_error(j.rc, j.err, ns, err);
    }
    for (size_t g = 0; rc == PS_OK && (what & PS_TUNE_JOINS) && g < ng; g++) {
        for (size_t i = 0; i < ns; i++)
            shp[i] = &sh[i].shape;
        rc = ps_label_join(shp, (const uint32_t *const *)(raw + g * ns), ref, ns, m->k, map[g], NULL, err);
    }
    if (rc == PS_OK) {
        ps_parallel_for(m->params.threads, ns, 1, grid_range, &j);
        rc = ps_first_error(j.rc, j.err, ns, err);
    }
    if (rc == PS_OK) {
        size_t nc = ng * NS * NF, best = 0;
        double *total = calloc(nc, sizeof *total);
        if (!total)
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        for (size_t i = 0; total && i < ns; i++) /* in shape order: the same sums for any thread count */
            for (size_t c = 0; c < nc; c++)
                total[c] += sc[i * nc + c] / (double)ns;
        for (size_t c = 1; total && c < nc; c++)
            if (total[c] < total[best])
                best = c;
        if (total) {
            size_t g = best / (NS * NF), ab = best % (NS * NF);
            m->params.face_gamma = gam[g];
            m->params.min_segment = share[ab / NF], m->params.merge_flat = flat_deg[ab % NF / NSPLIT] * M_PI / 180;
            m->params.split_crease = split_deg[ab % NF % NSPLIT] * M_PI / 180;
            if (score)
                *score = total[best];
            if (what & PS_TUNE_JOINS) { /* the model keeps its joins only when there are some */
                size_t moved = 0;
                for (uint32_t l = 0; l < m->k; l++)
                    moved += map[g][l] != l;
                free(m->join);
                m->join = NULL;
                if (moved)
                    m->join = map[g], map[g] = NULL;
            }
        }
        free(total);
    }
    for (size_t i = 0; raw && i < ns * ng; i++)
        free(raw[i]);
    for (size_t g = 0; g < NG_MAX; g++)
        free(map[g]);
    free(sc), free(rcs), free(errs), free(raw), free(shp);
    return rc;
}
