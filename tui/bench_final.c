/* bench_final.c — the benchmark's final stage: every shape of a variant segmented as it ends (a training
 * shape as --train-final says, after the user's review where asked; a test shape by the model, with no
 * ground truth in sight) and scored against its humans, one shape per task, summed in shape order. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/metrics.h"
#include "../core/parallel.h"

/* labels: the segments' ids as ps_finish_labels leaves them; semantic: each face's label. PSB's humans drew
 * segments, so its accuracy is the segments', as `eval` scores the .seg written; COSEG's gt is labels. */
static int score(const ps_shape *s, const uint32_t *labels, const uint32_t *semantic, const bench_human *h, tally *t,
                 ps_error *err)
{
    size_t nf = s->mesh.nf;
    ps_scores sum = {0}, sc;
    int ncd = 0;
    uint32_t *seg = malloc(nf * sizeof *seg);
    if (!seg)
        return ps_fail(err, PS_EFAIL, "out of memory");
    size_t nseg = ps_segments_from_labels(s, labels, seg);
    for (int k = 0; k < h->n; k++) {
        int rc = ps_scores_compute(s, nf, h->own ? labels : seg, h->seg[k], &sc, err);
        if (rc == PS_OK && h->own)
            rc = ps_accuracy(s, nf, semantic, h->seg[k], &sc.accuracy, err);
        if (rc) {
            free(seg);
            return rc;
        }
        sum.rand_index += sc.rand_index, sum.hamming += sc.hamming, sum.gce += sc.gce, sum.accuracy += sc.accuracy;
        if (isfinite(sc.cut_discrepancy))
            sum.cut_discrepancy += sc.cut_discrepancy, ncd++;
    }
    free(seg);
    t->ri += sum.rand_index / h->n, t->hd += sum.hamming / h->n, t->gce += sum.gce / h->n, t->acc += sum.accuracy / h->n;
    if (ncd)
        t->cd += sum.cut_discrepancy / ncd, t->ncd++;
    t->segs += (double)nseg;
    t->n++;
    return PS_OK;
}


/* The final segmentation of every shape of a variant, one shape per task: training shapes from their
 * final patch labels through the face level, test shapes by the model; each scored into its own tally. */
typedef struct final_job {
    const ps_prepared *sh;
    const bench_human *hum;
    const ps_model *m, *mt; /* the model; the model with training's clean-up, for training shapes */
    const uint32_t *lab, *acc; /* final patch labels; the labels the user accepted (NULL: not weighed) */
    ps_seg_params accp;        /* the clean-up of an accepted labelling: as the user's previews were scored */
    const size_t *offset;
    int nt, mode; /* mode: TRAIN_FINAL_* */
    uint32_t **fl;
    tally *t;
    int *rc;
    unsigned char *took; /* per training shape: its final segmentation is the trained (0), model's (1), accepted (2),
                          * trained with the model's clean-up (3) */
    ps_error *err;
} final_job;

/* Training shape i as the user accepted it, into faces[2 nf] (segment ids, then labels): its kept box's patch
 * labels, finished as the workstation's accept finishes them. */
static int accepted_faces(const final_job *f, size_t i, uint32_t *faces)
{
    ps_patch_to_faces(&f->sh[i], f->acc + f->offset[i], faces);
    return ps_finish_labels(&f->sh[i].shape, faces, &f->accp, faces + f->sh[i].shape.mesh.nf, &f->err[i]);
}

/* The review: training shape i's trained labelling, the model's segmentation of it and (with acc) the
 * labelling the user accepted, as the workstation writes it, and (--train-final best) the trained labelling
 * finished as the model finishes a segmentation (its joins and tuned clean-up, which the training's own face
 * level predates), each by its segments' 1 - RI to the user's intent; the earlier stays on a tie. fl holds
 * the trained labelling's and ends as the kept one. pred, have: the model's predictions of faces so far
 * (ps_segment_faces_cached), shared by the candidates the model makes. */
static int review_shape(const final_job *f, size_t i, double *pred, unsigned char *have)
{
    const ps_shape *sh = &f->sh[i].shape;
    size_t nf = sh->mesh.nf;
    uint32_t *mine = malloc((2 * nf + 1) * sizeof *mine), *sg = malloc((nf + 1) * sizeof *sg);
    uint32_t *pl = malloc((f->sh[i].pg.np + 1) * sizeof *pl);
    int rc = mine && sg && pl ? PS_OK : ps_fail(&f->err[i], PS_EFAIL, "out of memory");
    double best = INFINITY;
    if (rc == PS_OK) {
        ps_segments_from_labels(sh, f->fl[i], sg);
        best = ps_rand_index(nf, sg, f->hum[i].intent);
    }
    for (int c = 1; rc == PS_OK && c <= 3; c++) { /* 1: the model's; 2: the accepted; 3: trained, model's clean-up */
        if (c == 1) { /* ps_segment, through the shared predictions */
            if ((rc = ps_segment_patches(f->m, &f->sh[i], NULL, NULL, pl, &f->err[i])) == PS_OK)
                rc = ps_segment_faces_cached(f->m, &f->sh[i], pl, pred, have, mine, mine + nf, &f->err[i]);
        } else if (c == 2 && f->acc)
            rc = accepted_faces(f, i, mine);
        else if (c == 3 && f->mode == TRAIN_FINAL_BEST)
            rc = ps_segment_faces_cached(f->m, &f->sh[i], f->lab + f->offset[i], pred, have, mine, mine + nf, &f->err[i]);
        else
            continue;
        if (rc)
            break;
        ps_segments_from_labels(sh, mine, sg);
        double sc = ps_rand_index(nf, sg, f->hum[i].intent);
        if (sc < best) {
            best = sc;
            memcpy(f->fl[i], mine, 2 * nf * sizeof *mine);
            f->took[i] = (unsigned char)c;
        }
    }
    free(mine), free(sg), free(pl);
    return rc;
}

static void final_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const final_job *f = ctx;
    for (size_t i = b; i < e; i++) {
        int train = (int)i < f->nt, rc;
        size_t nf = f->sh[i].shape.mesh.nf;
        if (!train || f->mode == TRAIN_FINAL_MODEL) {
            rc = ps_segment(f->m, &f->sh[i], NULL, NULL, f->fl[i], f->fl[i] + nf, &f->err[i]);
            if (train)
                f->took[i] = 1;
        } else if (f->mode == TRAIN_FINAL_ACCEPTED) {
            rc = accepted_faces(f, i, f->fl[i]);
            f->took[i] = 2;
        } else {
            rc = ps_segment_faces(f->mt, &f->sh[i], f->lab + f->offset[i], f->fl[i], f->fl[i] + nf, &f->err[i]);
            if (rc == PS_OK && (f->mode == TRAIN_FINAL_REVIEW || f->mode == TRAIN_FINAL_BEST)) {
                /* the review's model-made candidates share their faces' predictions (mt, the trained
                 * labelling's, averages only the networks training trained: not shared) */
                size_t nt = f->sh[i].shape.mesh.nt, k = f->m->k;
                double *pred = malloc((nt * k + 1) * sizeof *pred);
                unsigned char *have = calloc(nt + 1, 1);
                rc = pred && have ? review_shape(f, i, pred, have) : ps_fail(&f->err[i], PS_EFAIL, "out of memory");
                free(pred), free(have);
            }
        }
        if (rc == PS_OK)
            rc = score(&f->sh[i].shape, f->fl[i], f->fl[i] + nf, &f->hum[i], &f->t[i], &f->err[i]);
        f->rc[i] = rc;
    }
}


void variant_state_free(variant_state *v)
{
    ps_model_free(&v->m);
    free(v->lab), free(v->acc), free(v->offset);
    memset(v, 0, sizeof *v);
}

/* The final stage of a variant: every shape segmented and scored into r, face labels into fl_out (per shape
 * 2 nf: the segments' ids, then each face's label), and the
 * training shapes' mean 1 - RI to the intent added to *intent. */
int bench_finish_variant(const ps_prepared *sh, const bench_human *hum, int n, int nt, size_t maxf, const bench_opts *bo,
                         const ps_globals *g, const variant_state *vs, result *r, uint32_t **fl_out, double *intent,
                         ps_error *err)
{
    double t3 = cli_seconds();
    uint32_t *sg = malloc((maxf + 1) * sizeof *sg);
    int rc = sg ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory");
    if (rc == PS_OK) {
        /* the tuned clean-up is the model's: a training shape's final patch labels go through the face
         * level with the parameters it was trained with */
        ps_model mt = vs->m; /* a shallow copy: the network is only read */
        mt.params = vs->p, mt.join = NULL;
        /* without an intent (--select auto) there is nothing to review against */
        int mode = bo->train_final;
        if (!bo->oracle && (mode == TRAIN_FINAL_REVIEW || mode == TRAIN_FINAL_BEST))
            mode = TRAIN_FINAL_LABELS;
        int weigh_acc = mode == TRAIN_FINAL_BEST || mode == TRAIN_FINAL_ACCEPTED;
        final_job fj = {sh, hum, &vs->m, &mt, vs->lab, weigh_acc ? vs->acc : NULL, vs->p, vs->offset, nt, mode, fl_out,
                        NULL, NULL, NULL, NULL};
        if (!bo->preview_split) /* the user's previews were scored without the crease split */
            fj.accp.split_crease = 0;
        fj.t = calloc((size_t)n, sizeof *fj.t), fj.rc = calloc((size_t)n, sizeof *fj.rc);
        fj.err = calloc((size_t)n, sizeof *fj.err), fj.took = calloc((size_t)n, 1);
        size_t *order = malloc(((size_t)n + 1) * sizeof *order);
        double *size = malloc(((size_t)n + 1) * sizeof *size);
        for (int i = 0; size && i < n; i++)
            size[i] = (double)sh[i].shape.mesh.nt;
        if (!fj.t || !fj.rc || !fj.err || !fj.took || !order || !size || ps_heaviest_first(size, (size_t)n, order))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        else /* the largest shapes first, so none is left to one worker at the end */
            ps_parallel_for_order(g->threads, (size_t)n, order, final_range, &fj);
        free(order), free(size);
        for (int i = 0; rc == PS_OK && i < n; i++) { /* summed in shape order: the same for any thread count */
            if (fj.rc[i]) {
                rc = fj.rc[i], *err = fj.err[i];
                break;
            }
            tally *t = i < nt ? &r->tr : &r->te;
            r->reviewed += i < nt && fj.took[i] == 1, r->accepted += i < nt && fj.took[i] == 2;
            r->cleaned += i < nt && fj.took[i] == 3;
            t->ri += fj.t[i].ri, t->cd += fj.t[i].cd, t->hd += fj.t[i].hd, t->gce += fj.t[i].gce;
            t->acc += fj.t[i].acc, t->segs += fj.t[i].segs, t->n += fj.t[i].n, t->ncd += fj.t[i].ncd;
            if (i < nt) {
                size_t nf = sh[i].shape.mesh.nf;
                ps_segments_from_labels(&sh[i].shape, fl_out[i], sg);
                *intent += ps_rand_index(nf, sg, hum[i].intent) / nt;
            }
        }
        free(fj.t), free(fj.rc), free(fj.err), free(fj.took);
    }
    free(sg);
    r->t_seg = cli_seconds() - t3;
    return rc;
}
