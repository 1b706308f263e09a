/* train.c — training: the alternation of the networks (trained on the current labels) and the patch-level
 * graph cuts (on -log P_sdpc - log P_mlp and the pairwise terms), then the ensemble's other networks and the
 * cross-validation folds, one network per task. */
#include "segmenter.h"
#include "segmenter_int.h"
#include "parallel.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

/* mean feature distance between neighbouring patches: the scale of eq. 8's Gaussian */
static double feature_sigma(const ps_prepared *sh, size_t ns)
{
    double s = 0;
    size_t n = 0;
    for (size_t i = 0; i < ns; i++) {
        const ps_patch_graph *g = &sh[i].pg;
        for (size_t e = 0; e < g->ne; e++) {
            double d2 = 0;
            for (size_t k = 0; k < g->dim; k++) {
                double d = g->feat[g->edge[2 * e] * g->dim + k] - g->feat[g->edge[2 * e + 1] * g->dim + k];
                d2 += d * d;
            }
            s += sqrt(d2), n++;
        }
    }
    return n && s > 0 ? s / (double)n : 1.0;
}

/* per-row loss weights: patch area over its label's total area, scaled so they sum to n */
static void class_weights(const uint32_t *labels, const double *area, size_t n, size_t k, double *larea, double *cw)
{
    for (size_t l = 0; l < k; l++)
        larea[l] = 0;
    for (size_t i = 0; i < n; i++)
        larea[labels[i]] += area[i];
    size_t used = 0;
    for (size_t l = 0; l < k; l++)
        used += larea[l] > 0;
    for (size_t i = 0; i < n; i++)
        cw[i] = area[i] / larea[labels[i]] * (double)n / (double)(used ? used : 1);
}

/* Fresh networks on fixed labels, one task each: how the ensemble's other members and the cross-validation
 * folds are trained. Task t trains network first + t % count of models[t / count] on that model's rows
 * (x, y, cw, n of index t / count), seeded seed + salt * (t / count + 1) + 7919 * (its network index),
 * for mp's epochs. A network trains on one thread in a fixed order, so the result is the same for any
 * thread count. */
typedef struct fresh_job {
    ps_model *models;
    const double *const *x, *const *cw;
    const uint32_t *const *y;
    const size_t *n;
    size_t in, k;
    int first, count;
    uint64_t seed, salt;
    ps_mlp_train_params mp;
    size_t nfresh;  /* tasks 0 .. nfresh-1 train fresh networks */
    ps_mlp *warm;   /* NULL, or a trained network that goes on training on model 0's rows: task nfresh */
    ps_mlp_train_params wmp;
    int *rc;
    ps_error *err;
    ps_progress_fn progress; /* polled after each network (iteration -1): non-zero stops the ones not begun */
    void *pctx;
    atomic_int stop;
} fresh_job;

/* A fresh_job's poll within a network (after each epoch): once one worker's poll cancels, every network
 * in progress stops at its next epoch */
static int fresh_cancel(void *ctx)
{
    fresh_job *J = ctx;
    if (atomic_load(&J->stop))
        return 1;
    if (J->progress && J->progress(J->pctx, -1, 0)) {
        atomic_store(&J->stop, 1);
        return 1;
    }
    return 0;
}

/* Task t of a fresh_job: fresh network t, or the warm one after them (the shortest task goes last). */
static int fresh_task(fresh_job *J, size_t t)
{
    if (t >= J->nfresh) {
        ps_mlp_train_params wmp = J->wmp;
        wmp.cancel = fresh_cancel, wmp.cancel_ctx = J;
        return ps_mlp_train(J->warm, J->x[0], J->y[0], NULL, J->cw[0], J->n[0], &wmp, &J->err[t]);
    }
    size_t f = t / (size_t)J->count, i = (size_t)J->first + t % (size_t)J->count;
    ps_mlp_train_params mp = J->mp;
    mp.cancel = fresh_cancel, mp.cancel_ctx = J;
    mp.seed = J->seed + J->salt * (uint64_t)(f + 1) + 7919u * (uint64_t)i;
    int rc = ps_mlp_init(&J->models[f].mlp[i], (int)J->in, 64, (int)J->k, mp.seed, &J->err[t]);
    if (!rc)
        rc = ps_mlp_train(&J->models[f].mlp[i], J->x[f], J->y[f], NULL, J->cw[f], J->n[f], &mp, &J->err[t]);
    return rc;
}

static void fresh_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    fresh_job *J = ctx;
    for (size_t t = b; t < e; t++) {
        /* a cancel stops the networks not begun; results never depend on it otherwise */
        J->rc[t] = atomic_load(&J->stop) ? ps_fail(&J->err[t], PS_EFAIL, "cancelled") : fresh_task(J, t);
        if (!atomic_load(&J->stop) && J->progress && J->progress(J->pctx, -1, 0))
            atomic_store(&J->stop, 1);
    }
}

/* fresh_job over nmodels models with count networks each, trained for `epochs` (0: twice the first round's);
 * with warm, that network also goes on training (wmp) on the rows of model 0, alongside */
static int train_fresh(ps_model *models, size_t nmodels, const double *const *x, const uint32_t *const *y,
                       const double *const *cw, const size_t *n, size_t in, size_t k, int first, int count, uint64_t salt,
                       const ps_seg_params *p, int epochs, ps_mlp *warm, const ps_mlp_train_params *wmp,
                       ps_progress_fn progress, void *pctx, ps_error *err)
{
    size_t nf = nmodels * (size_t)count, nt = nf + (warm != NULL);
    int *rcs = calloc(nt + 1, sizeof *rcs);
    ps_error *errs = calloc(nt + 1, sizeof *errs);
    if (!rcs || !errs) {
        free(rcs), free(errs);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    fresh_job J = {models, x, cw, y, n, in, k, first, count, p->mlp.seed, salt, p->mlp, nf, warm, p->mlp, rcs, errs,
                   progress, pctx, 0};
    if (warm)
        J.wmp = *wmp;
    J.mp.epochs = epochs > 0 ? epochs : 2 * p->mlp.epochs;
    ps_parallel_for(p->threads, nt, 1, fresh_range, &J);
    int rc = ps_first_error(rcs, errs, (unsigned long)nt, err);
    free(rcs), free(errs);
    return rc;
}

/* Training's graph cuts, one shape per task: each reads its own rows of the unaries and writes its own
 * labels, so the result is the same for any thread count. */
typedef struct cut_job {
    const ps_prepared *sh;
    const ps_joint *j;
    const double *un;
    size_t k;
    const ps_seg_params *p;
    double sigma;
    uint32_t *labels;
    int *rc;
    ps_error *err;
} cut_job;

static void cut_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const cut_job *c = ctx;
    for (size_t s = b; s < e; s++) {
        size_t o = c->j->offset[s];
        c->rc[s] = ps__patch_cut(&c->sh[s].pg, c->un + o * c->k, c->k, c->p->lambda, c->p->gamma, c->sigma, 0, c->labels + o,
                             &c->err[s]);
    }
}

typedef struct poll_ctx {
    ps_progress_fn progress;
    void *pctx;
} poll_ctx;

static int poll_cancel(void *ctx)
{
    const poll_ctx *c = ctx;
    return c->progress(c->pctx, -1, 0);
}

int ps_train(const ps_prepared *sh, const ps_joint *j, uint32_t *labels, const double *P, size_t k,
             const ps_seg_params *p, ps_progress_fn progress, void *pctx, ps_model *out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    if (p->nets < 1 || p->nets > PS_TRAIN_NETS)
        return ps_fail(err, PS_EUSAGE, "training trains 1..%d networks (asked for %d)", PS_TRAIN_NETS, p->nets);
    if (k < 2 || k > PS_MAX_LABELS)
        return ps_fail(err, PS_EUSAGE, "training needs 2..%d labels (given %zu)", PS_MAX_LABELS, k);
    size_t n = j->n, dim = j->dim;
    /* labels index per-label arrays, P's rows are probabilities: a caller's out-of-range row is an error
     * here, not a write past an array */
    for (size_t i = 0; i < n; i++) {
        if (labels[i] >= k)
            return ps_fail(err, PS_EUSAGE, "training row %zu has label %u of %zu", i, labels[i], k);
        for (size_t l = 0; l < k; l++)
            if (!(P[i * k + l] >= 0 && P[i * k + l] <= 1 + 1e-9)) /* rounding may pass 1 by an ulp */
                return ps_fail(err, PS_EUSAGE, "training row %zu: P of label %zu is %g, not a probability", i, l,
                               P[i * k + l]);
    }
    size_t in = ps_net_inputs(p->context, dim);
    int rc = ps_mlp_init(&out->mlp[0], (int)in, 64, (int)k, p->mlp.seed, err);
    if (rc)
        return rc;
    double *xm = malloc((n * in + 1) * sizeof *xm); /* the network's inputs: features (and context) */
    if (!xm) {
        ps_model_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t s = 0; s < j->ns; s++)
        for (size_t i = 0; i < sh[s].pg.np; i++)
            ps__net_input(&sh[s].pg, p->context, sh[s].pg.feat + i * dim, i, xm + (j->offset[s] + i) * in);
    out->k = (uint32_t)k;
    out->params = *p;
    out->feat_sigma = feature_sigma(sh, j->ns);
    double *w = malloc((n + 1) * sizeof *w), *pm = malloc((n * k + 1) * sizeof *pm);
    double *un = malloc((n * k + 1) * sizeof *un);
    uint32_t *prev = malloc((n + 1) * sizeof *prev);
    int *crc = calloc(j->ns + 1, sizeof *crc);
    ps_error *cerr = calloc(j->ns + 1, sizeof *cerr);
    if (!w || !pm || !un || !prev || !crc || !cerr) {
        rc = ps_fail(err, PS_EFAIL, "out of memory training on %zu patches", n);
        goto done;
    }
    for (size_t s = 0; s < j->ns; s++)
        for (size_t i = 0; i < sh[s].pg.np; i++)
            w[j->offset[s] + i] = sh[s].pg.area[i];
    ps_mlp_train_params mp = p->mlp;
    poll_ctx pc = {progress, pctx};
    if (progress) /* a cancel reaches the network in training within an epoch */
        mp.cancel = poll_cancel, mp.cancel_ctx = &pc;
    double *cw = malloc((n + 1) * sizeof *cw), *larea = malloc((k + 1) * sizeof *larea);
    if (!cw || !larea) {
        free(cw), free(larea);
        rc = ps_fail(err, PS_EFAIL, "out of memory");
        goto done;
    }
    for (int it = 0; it < p->iters; it++) {
        /* (a) the network learns the current labels (warm-started after the first round); each label
         * weighs alike in the loss, or a small part (a cup's handle) loses to the large ones */
        class_weights(labels, w, n, k, larea, cw);
        if (it > 0)
            mp.epochs = p->mlp.epochs / 2 > 1 ? p->mlp.epochs / 2 : 1;
        mp.seed = p->mlp.seed + (uint64_t)it;
        if ((rc = ps_mlp_train(&out->mlp[0], xm, labels, NULL, cw, n, &mp, err))) {
            free(cw), free(larea);
            goto done;
        }
        if ((rc = ps_mlp_predict_rows(&out->mlp[0], xm, n, pm, err))) {
            free(cw), free(larea);
            goto done;
        }
        /* (b) graph cuts on every shape with both probability terms */
        memcpy(prev, labels, n * sizeof *prev);
        for (size_t i = 0; i < n * k; i++)
            un[i] = p->prior_weight * ps__nlog(P[i]) + ps__nlog(pm[i]);
        for (size_t i = 0; i < n; i++)
            for (size_t l = 0; l < k; l++)
                un[i * k + l] *= w[i];
        {
            cut_job cj = {sh, j, un, k, p, out->feat_sigma, labels, crc, cerr};
            ps_parallel_for(p->threads, j->ns, 1, cut_range, &cj);
            if ((rc = ps_first_error(crc, cerr, j->ns, err))) {
                free(cw), free(larea);
                goto done;
            }
        }
        size_t changed = 0;
        for (size_t i = 0; i < n; i++)
            changed += labels[i] != prev[i];
        if (progress && progress(pctx, it, changed)) {
            free(cw), free(larea);
            rc = ps_fail(err, PS_EFAIL, "cancelled");
            goto done;
        }
        if (changed == 0)
            break;
    }
    /* the final labels are what the network should reproduce on new shapes */
    mp.epochs = p->mlp.epochs / 2 > 1 ? p->mlp.epochs / 2 : 1;
    class_weights(labels, w, n, k, larea, cw);
    if (p->nets > 1)
        /* the ensemble's other members: fresh networks of their own seeds on training's final labels,
         * trained as long as the alternating one was in all (twice the first round's epochs), while the
         * alternating one takes its last round on them */
        rc = train_fresh(out, 1, (const double *const *)&xm, (const uint32_t *const *)&labels, (const double *const *)&cw, &n, in, k, 1,
                         p->nets - 1, 0, p, 0, &out->mlp[0], &mp, progress, pctx, err);
    else
        rc = ps_mlp_train(&out->mlp[0], xm, labels, NULL, cw, n, &mp, err);
    free(cw), free(larea);
done:
    free(w), free(pm), free(un), free(prev), free(xm), free(crc), free(cerr);
    if (rc)
        ps_model_free(out);
    return rc;
}

int ps_train_folds(const ps_model *m, const ps_prepared *sh, const ps_joint *j, const uint32_t *labels, size_t nfolds,
                   int nets, int epochs, ps_progress_fn progress, void *pctx, ps_model *folds, ps_error *err)
{
    if (nfolds < 2 || nfolds > j->ns || nets < 1 || nets > PS_TRAIN_NETS)
        return ps_fail(err, PS_EUSAGE, "folds: %zu folds of %zu shapes with %d networks each is not possible", nfolds,
                       j->ns, nets);
    memset(folds, 0, nfolds * sizeof *folds);
    const ps_seg_params *p = &m->params;
    size_t in = ps_net_inputs(p->context, j->dim), k = m->k;
    double **x = calloc(nfolds, sizeof *x), **cw = calloc(nfolds, sizeof *cw);
    uint32_t **y = calloc(nfolds, sizeof *y);
    size_t *n = calloc(nfolds, sizeof *n);
    double *larea = malloc((k + 1) * sizeof *larea), *area = NULL;
    int rc = x && cw && y && n && larea ? PS_OK : PS_EFAIL;
    for (size_t f = 0; rc == PS_OK && f < nfolds; f++) {
        for (size_t s = 0; s < j->ns; s++)
            n[f] += s % nfolds != f ? sh[s].pg.np : 0;
        x[f] = malloc((n[f] * in + 1) * sizeof **x), cw[f] = malloc((n[f] + 1) * sizeof **cw);
        y[f] = malloc((n[f] + 1) * sizeof **y);
        double *ar = realloc(area, (n[f] + 1) * sizeof *area);
        area = ar ? ar : area;
        if (!x[f] || !cw[f] || !y[f] || !ar) {
            rc = PS_EFAIL;
            break;
        }
        size_t r = 0;
        for (size_t s = 0; s < j->ns; s++) {
            if (s % nfolds == f)
                continue; /* shape s is held out of fold s % nfolds */
            for (size_t i = 0; i < sh[s].pg.np; i++, r++) {
                ps__net_input(&sh[s].pg, p->context, sh[s].pg.feat + i * j->dim, i, x[f] + r * in);
                y[f][r] = labels[j->offset[s] + i], area[r] = sh[s].pg.area[i];
            }
        }
        class_weights(y[f], area, n[f], k, larea, cw[f]);
    }
    if (rc != PS_OK)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    else /* as the ensemble's members are trained, or for `epochs` */
        rc = train_fresh(folds, nfolds, (const double *const *)x, (const uint32_t *const *)y, (const double *const *)cw,
                         n, in, k, 0, nets, 104729u, p, epochs, NULL, NULL, progress, pctx, err);
    for (size_t f = 0; f < nfolds; f++) {
        if (rc == PS_OK) {
            folds[f].k = m->k, folds[f].feat_sigma = m->feat_sigma, folds[f].params = m->params;
            folds[f].params.nets = nets;
        } else
            ps_model_free(&folds[f]);
        if (x)
            free(x[f]);
        if (cw)
            free(cw[f]);
        if (y)
            free(y[f]);
    }
    free(x), free(cw), free(y), free(n), free(larea), free(area);
    return rc;
}
