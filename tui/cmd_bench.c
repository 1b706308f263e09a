/* cmd_bench.c — `peakseg bench psb ROOT`: the Princeton Segmentation Benchmark protocol of the paper's
 * Table 2. Per category: a fixed seeded 15/5 split; a simulated user who moves the decision graph's box
 * corner over a grid and keeps the box whose preview best matches its intended segmentation of the
 * training shapes; training; segmentation of the 5 test shapes without their ground truth; scores. */
#include "cli.h"
#include "fsutil.h"
#include "seg_output.h"
#include "wrap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "bench.h"
#include "bench_data.h"
#include "bench_user.h"
#include "psb_categories.h"

#include "../core/atomic_file.h"
#include "../core/ensemble.h"
#include "../core/metrics.h"
#include "../core/model_io.h"
#include "../core/parallel.h"
#include "../core/patch_rand.h"
#include "../core/seg_io.h"
#include "../core/segmenter.h"
#include "../core/tune_folds.h"




/* ps_tune_folds' progress: when the folds' networks are trained (step 0), so their time counts as training's */
static int folds_done(void *ctx, int step, size_t changed)
{
    (void)changed;
    if (step == 0)
        *(double *)ctx = cli_seconds();
    return 0;
}

/* Reweights prepared shapes (ps_prepared_reweight of each). */
static int reweight(ps_prepared *sh, size_t n, double *const *unweighted, const double *w, ps_patch_rep rep,
                    ps_error *err)
{
    for (size_t i = 0; i < n; i++) {
        int rc = ps_prepared_reweight(&sh[i], unweighted[i], w, rep, err);
        if (rc)
            return rc;
    }
    return PS_OK;
}

/* One labelling, training and segmentation of the prepared category: scores into r, every shape's face
 * labels into fl, and the training shapes' mean 1 - RI to the user's intent into *intent. With defer, it
 * stops before the final stage, leaves the model and labels in *defer and its folds' score in *intent. */
static int run_variant(ps_prepared *sh, const bench_human *hum, ps_patch_rand *pr, int n, int nt, size_t maxf,
                       const bench_opts *bo, const ps_seg_params *pp, const ps_globals *g, result *r, uint32_t **fl_out,
                       double *intent, variant_state *defer, ps_model *keep, ps_error *err)
{
    int rc = PS_OK;
    int oracle = bo->oracle, per_shape = bo->per_shape;
    ps_seg_params p = *pp;
    *intent = 0;
    ps_joint j;
    memset(&j, 0, sizeof j);
    uint32_t *lab = NULL, *fl = NULL, *sg = NULL, *acc = NULL;
    double *P = NULL;
    ps_model m;
    memset(&m, 0, sizeof m);
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    dp.threads = g->threads;
    if (bo->rate > 0)
        dp.neighbour_rate = bo->rate;
    double t1 = cli_seconds(); /* labelling includes building the decision graph */
    if (rc == PS_OK)
        rc = ps_joint_build(sh, (size_t)nt, &dp, &j, err);
    if (rc == PS_OK) {
        lab = malloc(j.n * sizeof *lab), fl = malloc(maxf * sizeof *fl), sg = malloc(maxf * sizeof *sg);
        if (!lab || !fl || !sg)
            rc = ps_fail(err, PS_EFAIL, "out of memory");
    }
    ps_selection sel = {PS_SELECT_AUTO, 0, 0, NULL, 0, 20};
    size_t k = 0;
    if (rc == PS_OK && per_shape) {
        /* every training shape on its own decision graph, its own box; labels matched across shapes */
        ps_dpc *dpcs = calloc((size_t)nt, sizeof *dpcs);
        ps_selection *sels = calloc((size_t)nt, sizeof *sels);
        if (!dpcs || !sels)
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        double prev = 0;
        for (int i = 0; rc == PS_OK && i < nt; i++) {
            size_t o = j.offset[i], ni = j.offset[i + 1] - o;
            sels[i] = sel;
            if ((rc = ps_dpc_compute(j.x + o * j.dim, ni, j.dim, &dp, &dpcs[i], err)))
                break;
            if (oracle)
                prev += bench_user_search(&dpcs[i], &j, pr, (size_t)i, (size_t)i + 1, bo->grid, g->threads, lab,
                                          &sels[i], &r->moves) /
                        nt;
        }
        r->preview = prev;
        if (rc == PS_OK)
            rc = ps_label_per_shape(&j, dpcs, sels, lab, &P, &k, err);
        for (int i = 0; dpcs && i < nt; i++)
            ps_dpc_free(&dpcs[i]);
        free(dpcs), free(sels);
    } else if (rc == PS_OK) {
        if (oracle)
            r->preview = bench_user_search(&j.dpc, &j, pr, 0, (size_t)nt, bo->grid, g->threads, lab, &sel, &r->moves);
        rc = ps_joint_label(&j, &sel, lab, &P, &k, err);
        if (rc == PS_OK && oracle && bo->refine) {
            /* as the workstation's per-shape accept: a redrawn shape's soft rows come from its own graph,
             * cluster by cluster, summed into the labels its clusters took; a shape left as it was keeps its
             * joint rows */
            rc = bench_user_refine(sh, &j, pr, &dp, k, bo->grid, bo->refine_means, nt, g->threads, lab, P, &r->preview,
                                   &r->moves, err);
        }
    }
    r->labels = k;
    r->t_user = cli_seconds() - t1;
    double t2 = cli_seconds();
    int want_acc = bo->train_final == TRAIN_FINAL_ACCEPTED || bo->train_final == TRAIN_FINAL_BEST;
    if (rc == PS_OK && want_acc) { /* training rewrites lab: the accepted labelling is kept as it was */
        if (!(acc = malloc((j.n + 1) * sizeof *acc)))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        else
            memcpy(acc, lab, j.n * sizeof *acc);
    }
    if (rc == PS_OK)
        rc = ps_train(sh, &j, lab, P, k, &p, NULL, NULL, &m, err);
    r->t_train = cli_seconds() - t2;
    /* the flat-border merge: the user tries each threshold on the trained result of its training shapes and
     * keeps the one that agrees best with its intent, as with a slider over the training preview */
    double best_flat = INFINITY, cv = INFINITY; /* cv: the folds' tuned agreement with the intent */
    for (size_t c = 0; rc == PS_OK && oracle && c < bo->nflat; c++) {
        ps_seg_params q = p;
        q.merge_flat = bo->flat[c];
        double sc = 0;
        ps_model mq = m; /* a shallow copy: the training shapes' face level, with this threshold */
        mq.params = q, mq.join = NULL;
        for (int i = 0; rc == PS_OK && i < nt; i++) {
            size_t nf = sh[i].shape.mesh.nf;
            if ((rc = ps_segment_faces(&mq, &sh[i], lab + j.offset[i], fl, NULL, err)))
                break;
            ps_segments_from_labels(&sh[i].shape, fl, sg);
            sc += ps_rand_index(nf, sg, hum[i].intent) / nt;
        }
        if (sc < best_flat)
            best_flat = sc, r->merge_flat = q.merge_flat;
    }
    if (bo->nflat)
        p.merge_flat = m.params.merge_flat = r->merge_flat;
    if (rc == PS_OK && oracle && bo->tune_post) {
        /* the user tunes the clean-up on the model's segmentations of its training shapes against its
         * intent, as with a slider over the model's predictions; test shapes are never seen */
        double t4 = cli_seconds(), t_folds = 0;
        const uint32_t **ref = malloc((size_t)nt * sizeof *ref);
        if (!ref)
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        for (int i = 0; rc == PS_OK && i < nt; i++) /* NULL: the trained labels */
            ref[i] = bo->tune_painted < 0 || i < bo->tune_painted ? hum[i].intent : NULL;
        /* with folds, each training shape is segmented by networks that never saw it, as a new shape is:
         * the networks fit their own training shapes too well to show how much a new one needs cleaning;
         * with --fold-ensemble their networks then average with the model's (bagging: already trained) */
        size_t nfold = bo->tune_folds >= 2 ? (size_t)bo->tune_folds : 0;
        double t_done = t4;
        if (rc == PS_OK)
            rc = ps_tune_folds(&m, sh, &j, lab, nfold, bo->fold_nets, bo->fold_epochs, ref,
                               (bo->tune_join ? PS_TUNE_JOINS : 0) | (bo->tune_smooth ? PS_TUNE_FACE_GAMMA : 0) |
                                   (bo->tune_price ? PS_TUNE_SEG_PRICE : 0),
                               bo->fold_ensemble, folds_done, &t_done, &cv, err);
        t_folds = nfold ? t_done - t4 : 0;
        r->t_train += t_folds; /* training, not the user's time */
        if (rc == PS_OK)
            r->merge_flat = m.params.merge_flat, r->min_segment = m.params.min_segment, r->tuned = 1;
        r->split_crease = m.params.split_crease;
        r->face_gamma = m.params.face_gamma, r->seg_price = m.params.seg_price;
        for (uint32_t l = 0; rc == PS_OK && m.join && l < m.k; l++)
            r->joined += m.join[l] != l;
        free(ref);
        r->t_user += cli_seconds() - t4 - t_folds; /* the user's time, as the labelling is */
    }
    r->cv = cv;
    r->nets = m.params.nets;
    if (rc == PS_OK && defer) { /* the final stage waits until the top variants have been compared */
        defer->m = m, defer->p = p, defer->lab = lab, defer->acc = acc, defer->offset = j.offset;
        memset(&m, 0, sizeof m), lab = NULL, acc = NULL, j.offset = NULL;
        *intent = cv;
    } else if (rc == PS_OK) {
        variant_state vs = {m, p, lab, acc, j.offset};
        rc = bench_finish_variant(sh, hum, n, nt, maxf, bo, g, &vs, r, fl_out, intent, err);
    }
    if (rc == PS_OK && bo->rivals && isfinite(cv))
        *intent = cv; /* the top variants compete on shapes their networks never saw */
    if (rc == PS_OK && keep) /* finished here: the caller keeps the model of the variant it keeps */
        *keep = m, memset(&m, 0, sizeof m);
    ps_model_free(&m);
    ps_joint_free(&j);
    free(lab), free(fl), free(sg), free(P), free(acc);
    return rc;
}
/* The simulated user's best preview on the joint graph of the training shapes as they are weighted now. */
static int variant_preview(const ps_prepared *sh, ps_patch_rand *pr, int nt, const bench_opts *bo, const ps_globals *g,
                           double *score, ps_error *err)
{
    ps_joint j;
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    dp.threads = g->threads;
    if (bo->rate > 0)
        dp.neighbour_rate = bo->rate;
    int rc = ps_joint_build(sh, (size_t)nt, &dp, &j, err);
    if (rc)
        return rc;
    uint32_t *lab = malloc((j.n + 1) * sizeof *lab);
    if (!lab)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    ps_selection sel;
    int moves = 0;
    if (rc == PS_OK)
        *score = bench_user_search(&j.dpc, &j, pr, 0, (size_t)nt, bo->grid, g->threads, lab, &sel, &moves);
    free(lab);
    ps_joint_free(&j);
    return rc;
}

static int bench_category(const bench_layout *L, const psb_category *c, const bench_opts *o, const char *outdir, const ps_seg_params *base,
                          const double (*wlist)[PS_N_DESCRIPTORS],
                          const ps_patch_rep *wrep, size_t nw, const ps_globals *g, result *r, ps_error *err)
{
    memset(r, 0, sizeof *r);
    r->c = c;
    if (c->first == 0)
        bench_folder_ids(L, r->ids, &r->nids);
    for (int id = c->first; c->first != 0 && id < c->first + 20; id++) {
        char p[4096];
        bench_mesh_path(L, id, p, sizeof p);
        struct stat st;
        if (stat(p, &st) == 0)
            r->ids[r->nids++] = id;
    }
    if (r->nids < 4)
        return PS_OK; /* category absent */
    /* the split: a Fisher-Yates shuffle seeded by the category's first id, the same on every run */
    uint64_t s = 0x9E3779B97F4A7C15ull * (uint64_t)c->first;
    for (int i = r->nids - 1; i > 0; i--) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        int k = (int)((s >> 33) % (uint64_t)(i + 1)), t = r->ids[i];
        r->ids[i] = r->ids[k], r->ids[k] = t;
    }
    r->ntrain = r->nids * 3 / 4;
    int n = r->nids, nt = r->ntrain;
    ps_seg_params p = *base;
    p.threads = g->threads;
    ps_prepared *sh = calloc((size_t)n, sizeof *sh);
    double **unw = nw ? calloc((size_t)n, sizeof *unw) : NULL; /* with variants: the face features unweighted */
    bench_human *hum = calloc((size_t)n, sizeof *hum);
    int rc = sh && hum && (unw || !nw) ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory");
    for (int d = 0; nw && d < PS_N_DESCRIPTORS; d++) /* prepared unweighted, each variant weighted from those */
        p.weight[d] = 1;
    double t0 = cli_seconds();
    int ready = 0;
    char(*paths)[4096] = rc == PS_OK ? malloc((size_t)n * sizeof *paths) : NULL;
    const char **pp = rc == PS_OK ? malloc((size_t)n * sizeof *pp) : NULL;
    if (rc == PS_OK && (!paths || !pp))
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    for (int i = 0; rc == PS_OK && i < n; i++) {
        bench_mesh_path(L, r->ids[i], paths[i], sizeof paths[i]);
        pp[i] = paths[i];
    }
    if (rc == PS_OK && (rc = ps_prepare_all(pp, (size_t)n, &p, sh, err)) == PS_OK)
        ready = n;
    free(paths), free(pp);
    for (int i = 0; rc == PS_OK && nw && i < ready; i++) {
        size_t len = sh[i].shape.mesh.nt * ps_n_descriptors;
        if (!(unw[i] = malloc((len + 1) * sizeof **unw)))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        else
            memcpy(unw[i], sh[i].tri_feat, len * sizeof **unw);
    }
    if (nw) {
        memcpy(p.weight, wlist[0], sizeof p.weight), p.rep = wrep[0];
        if (rc == PS_OK)
            rc = reweight(sh, (size_t)ready, unw, wlist[0], wrep[0], err);
    }
    if (rc == PS_OK) {
        rc = bench_load_humans(L, r->ids, sh, (size_t)n, o->intent_first, g->threads, hum, err);
    }
    r->t_prep = cli_seconds() - t0;
    size_t maxf = 0;
    for (int i = 0; i < ready; i++)
        maxf = sh[i].shape.mesh.nf > maxf ? sh[i].shape.mesh.nf : maxf;
    /* one run per descriptor weighting; the simulated user keeps the one whose trained segmentation of its
     * training shapes agrees best with its intent (it never sees the test shapes) */
    uint32_t **fl = calloc((size_t)n, sizeof *fl), **best_fl = calloc((size_t)n, sizeof *best_fl);
    for (int i = 0; rc == PS_OK && i < n; i++) /* each shape's segment ids, then its faces' labels */
        if (!(fl[i] = malloc((2 * sh[i].shape.mesh.nf + 1) * sizeof **fl)) ||
            !(best_fl[i] = malloc((2 * sh[i].shape.mesh.nf + 1) * sizeof **best_fl)))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
    /* each training shape's intent, scored on its patches: patches do not change between variants */
    ps_patch_rand *pr = calloc((size_t)nt, sizeof *pr);
    if (!pr && rc == PS_OK)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    for (int i = 0; rc == PS_OK && o->oracle && i < nt; i++)
        rc = ps_patch_rand_init(&pr[i], &sh[i].shape, &sh[i].pg, hum[i].intent, o->preview_split ? base->split_crease : 0,
                                err);
    double best_intent = INFINITY;
    result keep = *r;
    size_t cur_v = 0; /* the weighting sh has now */
    unsigned char chosen[MAX_VARIANTS]; /* the variants trained */
    memset(chosen, 1, sizeof chosen);
    if (rc == PS_OK && nw > 1 && o->pick_preview && o->oracle) {
        /* the user compares the variants' decision graphs by their best previews, and trains the best
         * (with --pick-top N the best N of each tube weight tried, keeping the one its cross-validation folds
         * find best: previews cannot tell whether the tube descriptor helps, the folds can, BENCHMARKS.md) */
        double t1 = cli_seconds(), prev[MAX_VARIANTS];
        for (size_t v = 0; v < nw; v++)
            prev[v] = INFINITY;
        for (size_t v = 0; rc == PS_OK && v < nw; v++) {
            if (v > 0 && (rc = reweight(sh, (size_t)ready, unw, wlist[v], wrep[v], err)))
                break;
            rc = variant_preview(sh, pr, nt, o, g, &prev[v], err);
            cur_v = v;
        }
        for (size_t v = 0; v < nw; v++) { /* ranked by preview, ties to the earlier variant */
            size_t better = 0, better_here = 0; /* of all; of those with v's tube weight */
            for (size_t u = 0; u < nw; u++) {
                int b = prev[u] < prev[v] || (prev[u] == prev[v] && u < v);
                better += b;
                better_here += b && wlist[u][PS_DESC_TUBE] == wlist[v][PS_DESC_TUBE];
            }
            chosen[v] = better_here < (size_t)(o->pick_top > 1 ? o->pick_top : 1);
            if (rc == PS_OK && better == 0 && v != cur_v) { /* the best preview's graph, for --try-rates */
                rc = reweight(sh, (size_t)ready, unw, wlist[v], wrep[v], err);
                cur_v = v;
            }
        }
        r->t_user += cli_seconds() - t1;
    }
    keep.trained = 0;
    for (size_t v = 0; v < (nw ? nw : 1); v++)
        keep.trained += chosen[v];
    r->trained = keep.trained;
    bench_opts oo = *o; /* with the neighbour rate the user keeps */
    oo.rivals = o->pick_preview && keep.trained > 1;
    if (rc == PS_OK && o->nrates && o->oracle) {
        /* the user also redraws the kept variant's decision graph at other neighbour rates, and keeps the
         * rate whose best preview is best */
        double t1 = cli_seconds(), bestp = INFINITY;
        for (size_t q = 0; rc == PS_OK && q < o->nrates; q++) {
            bench_opts t = *o;
            t.rate = o->rates[q];
            double sc = INFINITY;
            rc = variant_preview(sh, pr, nt, &t, g, &sc, err);
            if (rc == PS_OK && sc < bestp)
                bestp = sc, oo.rate = t.rate;
        }
        r->t_user += cli_seconds() - t1;
    }
    o = &oo;
    r->rate = oo.rate;
    keep.rate = oo.rate;
    /* the top variants compete by their tuned folds, known before the final stage: only the one kept
     * segments the shapes, from its model and from the face features it was trained on */
    int defer = o->rivals && o->oracle && o->tune_post;
    variant_state vs[MAX_VARIANTS];
    memset(vs, 0, sizeof vs);
    ps_model best_m; /* the kept variant's final model */
    memset(&best_m, 0, sizeof best_m);
    size_t best_v = 0;
    for (size_t v = 0; rc == PS_OK && v < (nw ? nw : 1); v++) {
        if (!chosen[v])
            continue;
        if (v != cur_v && (rc = reweight(sh, (size_t)ready, unw, wlist[v], wrep[v], err)))
            break;
        cur_v = v;
        result rv = keep;
        double intent = INFINITY;
        ps_seg_params pv = p; /* what the model of this variant records */
        if (nw)
            memcpy(pv.weight, wlist[v], sizeof pv.weight), pv.rep = wrep[v];
        ps_model mv; /* the variant's model when it was finished in run_variant */
        memset(&mv, 0, sizeof mv);
        if (rc == PS_OK)
            rc = run_variant(sh, hum, pr, n, nt, maxf, o, &pv, g, &rv, fl, &intent, defer ? &vs[v] : NULL,
                             defer ? NULL : &mv, err);
        r->t_user += rv.t_user, r->t_train += rv.t_train, r->t_seg += rv.t_seg;
        if (rc == PS_OK && intent < best_intent) {
            double tu = r->t_user, ttr = r->t_train, tsg = r->t_seg, tp = r->t_prep;
            *r = rv;
            r->t_user = tu, r->t_train = ttr, r->t_seg = tsg, r->t_prep = tp;
            r->variant = (int)v;
            best_intent = intent, best_v = v;
            for (int i = 0; !defer && i < n; i++)
                memcpy(best_fl[i], fl[i], 2 * sh[i].shape.mesh.nf * sizeof **fl);
            ps_model_free(&best_m);
            best_m = mv, memset(&mv, 0, sizeof mv);
        }
        ps_model_free(&mv);
    }
    if (rc == PS_OK && defer && isfinite(best_intent)) {
        /* the kept variant's features back (the same bits it trained on: reweighting is one product from the
         * unweighted features), then its final stage */
        if (best_v != cur_v)
            rc = reweight(sh, (size_t)ready, unw, wlist[best_v], wrep[best_v], err);
        double sink = 0, tsg = r->t_seg;
        if (rc == PS_OK)
            rc = bench_finish_variant(sh, hum, n, nt, maxf, o, g, &vs[best_v], r, best_fl, &sink, err);
        r->t_seg += tsg;
        if (rc == PS_OK)
            ps_model_free(&best_m), best_m = vs[best_v].m, memset(&vs[best_v].m, 0, sizeof vs[best_v].m);
    }
    for (size_t v = 0; v < MAX_VARIANTS; v++)
        variant_state_free(&vs[v]);
    char dir[4096];
    if (rc == PS_OK && o->models && ready) { /* the kept variant's model, as `train` would write it */
        snprintf(dir, sizeof dir, "%s/%s.psm", o->models, c->name);
        if (!best_m.k)
            rc = ps_fail(err, PS_EFAIL, "%s: no model was trained for %s", dir, c->name);
        else if (fs_mkdirs(o->models))
            rc = ps_fail(err, PS_EFAIL, "%s: cannot create", o->models);
        else
            rc = ps_model_write(&best_m, dir, err);
    }
    ps_model_free(&best_m);
    if (rc == PS_OK && outdir) {
        snprintf(dir, sizeof dir, "%s/%s", outdir, c->name);
        if (fs_mkdirs(dir))
            rc = ps_fail(err, PS_EFAIL, "%s: cannot create", dir);
        for (int i = 0; rc == PS_OK && i < n; i++) {
            char stem[32];
            snprintf(stem, sizeof stem, "%d", r->ids[i]);
            rc = seg_output_write(&sh[i].shape, best_fl[i], best_fl[i] + sh[i].shape.mesh.nf, dir, stem, L->coseg, NULL,
                                  err); /* COSEG: labels too */
        }
    }
    for (int i = 0; i < n; i++)
        free(fl ? fl[i] : NULL), free(best_fl ? best_fl[i] : NULL);
    free(fl), free(best_fl);
    for (int i = 0; pr && i < nt; i++)
        ps_patch_rand_free(&pr[i]);
    free(pr);
    for (int i = 0; i < ready; i++)
        ps_prepared_free(&sh[i]), bench_free_humans(&hum[i]);
    for (int i = 0; unw && i < n; i++)
        free(unw[i]);
    free(sh), free(hum), free(unw);
    return rc;
}

/* "X,X,...": at most cap numbers in [lo, hi], each times scale into out; 0 on anything else. */
static int number_list(const char *v, double lo, double hi, double scale, double *out, size_t cap, size_t *n)
{
    *n = 0;
    for (const char *q = v; *q;) {
        char *end;
        double d = strtod(q, &end);
        if (end == q || !(d >= lo && d <= hi) || (*end && *end != ',') || *n == cap)
            return 0;
        out[(*n)++] = d * scale;
        q = *end ? end + 1 : end;
    }
    return *n > 0;
}

static int bench_list(const bench_layout *L, const psb_category *list, size_t nlist, const char *only, const bench_opts *op,
                      const char *outdir, const char *json, const ps_seg_params *basep,
                      double (*wlist)[PS_N_DESCRIPTORS], const ps_patch_rep *wrep, size_t nw, const ps_globals *g,
                      result *res);

static int run(int argc, char **argv, const ps_globals *g)
{
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *what = NULL, *root = NULL, *only = NULL, *outdir = NULL, *json = NULL, *s, *v;
    int is_opt, h;
    long x;
    bench_opts o = {.oracle = 1, .grid = 14, .fold_nets = 1, .tune_painted = -1};
    double wlist[MAX_VARIANTS][PS_N_DESCRIPTORS];
    ps_patch_rep wrep[MAX_VARIANTS];
    size_t nw = 0;
    int tube_both = 0; /* --try-weights tube: each variant also with the tube out */
    ps_seg_params base;
    ps_seg_params_default(&base);
    base.mlp.epochs = 20;
    while ((s = cli_next(&a, &is_opt))) {
        if (!is_opt) {
            if (!what)
                what = s;
            else if (!root)
                root = s;
            else {
                cli_error("bench: one ROOT at a time ('%s' is a second)", s);
                return cli_usage(&cmd_bench, 0);
            }
        } else if (strcmp(s, "--try-weights") == 0) {
            /* A,S,G/A,S,G/...: the simulated user tries each weighting and keeps the one whose trained result
             * agrees best with its intent on the training shapes */
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            if (strcmp(v, "standard") == 0) /* the eight variants measured in BENCHMARKS.md */
                v = "0.3,1,0.15/1,1,1/0.3,1,1/1,1,0.15/0.3,1,0.15:closest/1,1,1:closest/0.3,1,1:closest/1,1,0.15:closest";
            tube_both = strcmp(v, "tube") == 0;
            if (strcmp(v, "wide") == 0 || tube_both) /* the same eight with the anisotropy nearly out of the
                                                      * decision graph (0.01; the network still reads it) and at 1 */
                v = "0.3,1,0.15,0.01/1,1,1,0.01/0.3,1,1,0.01/1,1,0.15,0.01/0.3,1,0.15,0.01:closest/1,1,1,0.01:closest/"
                    "0.3,1,1,0.01:closest/1,1,0.15,0.01:closest/0.3,1,0.15,1/1,1,1,1/0.3,1,1,1/1,1,0.15,1/"
                    "0.3,1,0.15,1:closest/1,1,1,1:closest/0.3,1,1,1:closest/1,1,0.15,1:closest";
            nw = 0;
            for (const char *q = v; *q && nw < MAX_VARIANTS;) {
                char *end;
                for (int d = 3; d < PS_N_DESCRIPTORS; d++)
                    wlist[nw][d] = NAN; /* the anisotropy's and the tube's, when not given: --weights' (below) */
                for (int d = 0; d < PS_N_DESCRIPTORS; d++) {
                    wlist[nw][d] = strtod(q, &end);
                    /* AGD, SDF and GC must stay in; the anisotropy and the tube may be taken out (0) */
                    if (end == q || !(wlist[nw][d] >= (d < 3 ? 1e-300 : 0) && wlist[nw][d] <= 100) ||
                        (d < 2 && *end != ',')) {
                        cli_error("--try-weights: expected A,S,G[,T[,U]]/... with A, S, G in (0, 100] and T, U in "
                                  "[0, 100], got '%s'",
                                  v);
                        return EXIT_USAGE;
                    }
                    q = end + (d < PS_N_DESCRIPTORS - 1 && *end == ',');
                    if (d >= 2 && *end != ',')
                        break;
                }
                wrep[nw] = base.rep;
                if (strncmp(q, ":mean", 5) == 0)
                    wrep[nw] = PS_REP_AREA_MEAN, q += 5;
                else if (strncmp(q, ":closest", 8) == 0)
                    wrep[nw] = PS_REP_CLOSEST_TO_MEAN, q += 8;
                nw++;
                if (*q == '/')
                    q++;
                else if (*q) {
                    cli_error("--try-weights: expected A,S,G[,T[,U]][:mean|:closest]/..., got '%s'", v);
                    return EXIT_USAGE;
                }
            }
        } else if (strcmp(s, "--graph") == 0) {
            if (!(v = cli_value(&a, s)) || (strcmp(v, "joint") && strcmp(v, "per-shape"))) {
                cli_error("--graph: expected joint or per-shape");
                return EXIT_USAGE;
            }
            o.per_shape = strcmp(v, "per-shape") == 0;
        } else if (strcmp(s, "--try-merge-flat") == 0) {
            /* D,D,...: flat-border thresholds in degrees for the simulated user to choose from */
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            if (!number_list(v, 0, 90, M_PI / 180, o.flat, 8, &o.nflat)) {
                cli_error("--try-merge-flat: expected up to 8 angles in degrees (0..90) separated by commas, got '%s'", v);
                return EXIT_USAGE;
            }
        } else if (strcmp(s, "--pick-variant") == 0) {
            if (!(v = cli_value(&a, s)) || (strcmp(v, "trained") && strcmp(v, "preview"))) {
                cli_error("--pick-variant: expected trained or preview");
                return EXIT_USAGE;
            }
            o.pick_preview = strcmp(v, "preview") == 0;
        } else if (strcmp(s, "--refine") == 0) {
            o.refine = 1;
        } else if (strcmp(s, "--tune-post") == 0) {
            o.tune_post = 1;
        } else if (strcmp(s, "--tune-join") == 0) {
            o.tune_post = o.tune_join = 1;
        } else if (strcmp(s, "--refine-means") == 0) {
            o.refine = o.refine_means = 1;
        } else if (strcmp(s, "--preview-split") == 0) {
            o.preview_split = 1;
        } else if (strcmp(s, "--tune-folds") == 0) { /* each fold holds at least one of the 15 training shapes out */
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 2, 15, &x))
                return EXIT_USAGE;
            o.tune_folds = (int)x, o.tune_post = 1;
        } else if (strcmp(s, "--fold-nets") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 1, PS_TRAIN_NETS, &x))
                return EXIT_USAGE;
            o.fold_nets = (int)x;
        } else if (strcmp(s, "--fold-ensemble") == 0) {
            o.fold_ensemble = 1;
        } else if (strcmp(s, "--fold-epochs") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 1, 100000, &x))
                return EXIT_USAGE;
            o.fold_epochs = (int)x;
        } else if (strcmp(s, "--pick-top") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 1, 8, &x))
                return EXIT_USAGE;
            o.pick_top = (int)x;
        } else if (strcmp(s, "--train-final") == 0) {
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            int f = 0;
            while (f <= TRAIN_FINAL_BEST && strcmp(v, train_final_name[f]))
                f++;
            if (f > TRAIN_FINAL_BEST) {
                cli_error("--train-final: expected labels, model, review, accepted or best");
                return EXIT_USAGE;
            }
            o.train_final = f;
        } else if (strcmp(s, "--tune-smooth") == 0) {
            o.tune_post = o.tune_smooth = 1;
        } else if (strcmp(s, "--tune-ref") == 0) {
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            char *end;
            long np = -1; /* intent */
            if (strcmp(v, "labels") == 0)
                np = 0;
            else if (strncmp(v, "intent:", 7) == 0 && v[7] && (np = strtol(v + 7, &end, 10), !*end) && np >= 0 && np <= 15)
                ;
            else if (strcmp(v, "intent") != 0) {
                cli_error("--tune-ref: expected intent, labels or intent:N (N in 0..15), got '%s'", v);
                return EXIT_USAGE;
            }
            o.tune_painted = (int)np;
        } else if (strcmp(s, "--tune-price") == 0) {
            o.tune_post = o.tune_price = 1;
        } else if (strcmp(s, "--try-rates") == 0) { /* percent, comma-separated */
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            if (!number_list(v, 1e-9, 50, 0.01, o.rates, 4, &o.nrates)) {
                cli_error("--try-rates: expected up to 4 percentages in (0, 50] separated by commas, got '%s'", v);
                return EXIT_USAGE;
            }


        } else if (strcmp(s, "--grid") == 0) {
            char *end;
            long n_ = (v = cli_value(&a, s)) ? strtol(v, &end, 10) : 0;
            if (!v || *end || n_ < 2 || n_ > 200) {
                cli_error("--grid: expected an integer from 2 to 200");
                return EXIT_USAGE;
            }
            o.grid = (int)n_;
        } else if ((h = cli_seg_option(&a, s, &base)) != 0) {
            if (h < 0)
                return EXIT_USAGE;
        } else if (strcmp(s, "--categories") == 0) {
            if (!(only = cli_value(&a, s)))
                return EXIT_USAGE;
        } else if (strcmp(s, "--out") == 0) {
            if (!(outdir = cli_value(&a, s)))
                return EXIT_USAGE;
        } else if (strcmp(s, "--json") == 0) {
            if (!(json = cli_value(&a, s)))
                return EXIT_USAGE;
        } else if (strcmp(s, "--models") == 0) {
            if (!(o.models = cli_value(&a, s)))
                return EXIT_USAGE;
        } else if (strcmp(s, "--select") == 0) {
            if (!(v = cli_value(&a, s)) || (strcmp(v, "oracle") && strcmp(v, "auto"))) {
                cli_error("--select: expected oracle or auto");
                return EXIT_USAGE;
            }
            o.oracle = strcmp(v, "oracle") == 0;
        } else if (strcmp(s, "--intent") == 0) {
            if (!(v = cli_value(&a, s)) || (strcmp(v, "typical") && strcmp(v, "first"))) {
                cli_error("--intent: expected typical or first");
                return EXIT_USAGE;
            }
            o.intent_first = strcmp(v, "first") == 0;
        } else {
            cli_error("bench: unknown option '%s'", s);
            return cli_usage(&cmd_bench, 0);
        }
    }
    if (!what || (strcmp(what, "psb") != 0 && strcmp(what, "category") != 0 && strcmp(what, "coseg") != 0) || !root) {
        if (what && strcmp(what, "psb") != 0 && strcmp(what, "category") != 0 && strcmp(what, "coseg") != 0)
            cli_error("bench: expected psb, category or coseg, got '%s'", what);
        else
            cli_error("bench needs psb ROOT, category DIR or coseg ROOT");
        return cli_usage(&cmd_bench, 0);
    }
    for (size_t v = 0; v < nw; v++) /* a variant without its own anisotropy or tube weight takes --weights' */
        for (int d = 3; d < PS_N_DESCRIPTORS; d++)
            if (isnan(wlist[v][d]))
                wlist[v][d] = base.weight[d];
    if (tube_both) /* the sixteen with the tube out, then in (at --weights' fifth, or its scale when that is 0) */
        for (size_t v = 0; v < nw; v++) {
            memcpy(wlist[nw + v], wlist[v], sizeof wlist[v]), wrep[nw + v] = wrep[v];
            wlist[v][PS_DESC_TUBE] = 0;
            if (wlist[nw + v][PS_DESC_TUBE] == 0)
                wlist[nw + v][PS_DESC_TUBE] = PS_TUBE_WEIGHT;
        }
    nw *= tube_both ? 2 : 1;
    /* the benchmark's tuning is its own (--tune-folds, against the intent): a --preset's is not read */
    base.tune_folds = 0;
    if (o.tune_painted >= 0 && (!o.tune_post || o.pick_top)) { /* rivals would be compared against labels, not the intent */
        cli_error("--tune-ref labels or intent:N: needs a tuning (--tune-post, --tune-join, --tune-smooth or --tune-folds) and no --pick-top");
        return EXIT_USAGE;
    }
    if (o.fold_ensemble && o.tune_folds < 2) {
        cli_error("--fold-ensemble: the folds' networks come from --tune-folds F, which is not given");
        return EXIT_USAGE;
    }
    /* the folders are written at each category's end: one that cannot be is refused before any work */
    const char *dirs[2] = {outdir, o.models};
    for (int q = 0; q < 2; q++)
        if (dirs[q] && (fs_mkdirs(dirs[q]) || access(dirs[q], W_OK) != 0)) {
            cli_error("%s: cannot write there", dirs[q]);
            return EXIT_FAIL;
        }
    const psb_category folder = {"Category", 0, NAN, NAN};
    const psb_category *list = psb_categories;
    size_t nlist = PSB_NCATEGORIES;
    bench_layout L = {root, 0, 0};
    psb_category *sets = NULL; /* bench coseg: one category per set folder */
    if (strcmp(what, "category") == 0) {
        list = &folder, nlist = 1, only = NULL;
        L.coseg = bench_is_coseg(root);
    } else if (strcmp(what, "coseg") == 0) {
        int rc = bench_coseg_sets(root, &sets, &nlist, &L.sets);
        if (rc != EXIT_OK)
            return rc;
        list = sets, L.coseg = 1;
    }
    result *res = calloc(nlist + 1, sizeof *res);
    if (!res) {
        bench_free_sets(sets, nlist);
        cli_error("out of memory");
        return EXIT_FAIL;
    }
    char jbuf[32];
    json = cli_output_path(json, g, jbuf, sizeof jbuf);
    if (json && fs_file_writable(json)) { /* now, not after the whole benchmark */
        free(res);
        bench_free_sets(sets, nlist);
        return EXIT_FAIL;
    }
    int ret = bench_list(&L, list, nlist, only, &o, outdir, json, &base, wlist, wrep, nw, g, res);
    free(res);
    bench_free_sets(sets, nlist);
    return ret;
}

/* The categories' runs, their table and JSON. */
static int bench_list(const bench_layout *L, const psb_category *list, size_t nlist, const char *only, const bench_opts *op,
                      const char *outdir, const char *json, const ps_seg_params *basep,
                      double (*wlist)[PS_N_DESCRIPTORS], const ps_patch_rep *wrep, size_t nw, const ps_globals *g,
                      result *res)
{
    const bench_opts o = *op;
    const ps_seg_params base = *basep;
    const char *root = L->root;
    ps_error err;
    ps_error_clear(&err);
    size_t nres = 0;
    int width = wrap_width(g->out);
    bench_report_header(g->out, width);
    for (size_t c = 0; c < nlist; c++) {
        if (only) {
            const char *q = strstr(only, list[c].name);
            size_t l = strlen(list[c].name);
            if (!q || (q != only && q[-1] != ',') || (q[l] != ',' && q[l] != 0))
                continue;
        }
        result *r = &res[nres];
        char set[4400];
        bench_layout Lc = *L; /* bench coseg: the set's own folder */
        if (L->sets) {
            snprintf(set, sizeof set, "%.4000s/%s", L->root, list[c].name);
            Lc.root = set;
        }
        int rc = bench_category(&Lc, &list[c], &o, outdir, &base, (const double(*)[PS_N_DESCRIPTORS])wlist,
                                wrep, nw, g, r, &err);
        if (rc)
            return cli_report(&err);
        if (r->nids < 4)
            continue;
        nres++;
        bench_report_row(g->out, r, &o, (const double(*)[PS_N_DESCRIPTORS])wlist, wrep, nw, width);
    }
    if (!nres) {
        cli_error("%s: no category found (expected at least 4 meshes %s/<id>.off)", root, L->coseg ? "shapes" : "data/off");
        return EXIT_INPUT;
    }
    if (bench_report_mean(g->out, res, nres, json, &o, &base, (const double(*)[PS_N_DESCRIPTORS])wlist, wrep, nw, width,
                          &err))
        return cli_report(&err);
    return EXIT_OK;
}

const ps_command cmd_bench = {
    "bench", "benchmark on PSB, COSEG or a category folder (simulated user)",
    "psb ROOT [--categories A,B,...] [--out DIR] [--json FILE] [--models DIR]\n"
    "       [--select oracle|auto] [--intent typical|first]\n"
    "       category DIR [same options]\n"
    "       coseg ROOT [same options]\n"
    "\n"
    "ROOT is the original PSB layout (data/off/<id>.off, data/seg/Benchmark/<id>/<id>_<k>.seg); every category\n"
    "present is run. Per category: a fixed seeded 15/5 train/test split; a simulated user moves the box corner over\n"
    "a grid on the joint decision graph of the training shapes and keeps the box whose preview best matches its\n"
    "intent (the most typical human segmentation of each training shape, or <id>_0 with --intent first; --select\n"
    "auto uses automatic centres and no oracle); training; segmentation of the test shapes. Scores are means over\n"
    "each mesh's human segmentations, as PSB computes them. --out writes OUT/<Category>/<id>.seg; --json the same\n"
    "table with train_ids and test_ids. 'bench category DIR' runs the same protocol on one category in the PSB\n"
    "layout whatever its ids (the first 20 present), e.g. the generated demo category, or on one COSEG set\n"
    "(DIR/shapes/<id>.off, DIR/gt/<id>.seg). 'bench coseg ROOT' runs every COSEG set folder of ROOT (or ROOT\n"
    "itself), by name. COSEG's one labelling per shape is its human: the simulated user intends its connected\n"
    "segments, the 1-RI, CD, HD and GCE compare segments as on PSB, and accuracy compares the predicted labels with\n"
    "gt's labels (COSEG style); --out also writes OUT/<set>/<id>.labels.\n"
    "\n"
    "--models DIR: each category's final model as DIR/<category>.psm, for `peakseg segment -m`\n"
    "\n"
    "Experiments (the best command is in the README): --graph joint|per-shape, --context, --self-prior, --iters N,\n"
    "--patches N, --lambda X, --gamma X, --rep closest|mean, --merge-flat DEG, --min-segment X; the others:\n"
    "\n"
    "  --prior-weight X      of -log P_sdpc in training's unary, default 1\n"
    "  --nets N              networks averaged, 1..8, default 1; also for train\n"
    "  --seed N              the networks' initialisation and shuffling, default 1\n"
    "  --weights A,S,G[,T[,U]]  T the anisotropy's, U the tube's\n"
    "  --sdf-clip Q          area share clipped at each end of SDF's range, default 0: plain min-max\n"
    "  --gc-scale R          GC averaged over discs of radius R * sqrt(area), default 0\n"
    "  --try-weights A,S,G[,T[,U]][:mean|:closest]/...  T, U: the anisotropy's and the tube's, default --weights',\n"
    "                        0 takes them out; the simulated user trains with each descriptor weighting and keeps\n"
    "                        the one whose training result agrees best with its intent\n"
    "  --try-weights standard|wide|tube  standard: eight variants (AGD 0.3|1 x GC 0.15|1 x closest|mean), wide: the\n"
    "                        same eight at anisotropy 0.01 and 1 (sixteen), tube: the sixteen with the tube out and\n"
    "                        in (32; --pick-top then takes its N best of each)\n"
    "  --pick-variant preview  compare the variants by their best previews and train only the best one (default:\n"
    "                        train each)\n"
    "  --try-merge-flat D,D,...  after training, the simulated user tries each flat-border merge threshold, in\n"
    "                        degrees, on its training shapes and keeps the best\n"
    "  --split-crease DEG    segments split along closed loops of edges more concave than DEG; also for train\n"
    "  --preview-split       the user's previews are scored after that split, as the workstation shows them;\n"
    "                        measured worse\n"
    "  --grid N              box corners tried: N x N, default 14; previews are scored exactly on patches\n"
    "  --refine              after the joint box, the user redraws each training shape on its own graph, whose\n"
    "                        clusters take the joint label most of their area has, and whose soft rows come from\n"
    "                        that graph, as the workstation's per-shape mode does\n"
    "  --refine-means        --refine that also tries, for each box, the workstation's v: clusters matched to the\n"
    "                        category's nearest label means\n"
    "  --tune-post           after training, the user segments its training shapes with the model and keeps the\n"
    "                        small-segment share, flat-border threshold and crease split (off, 5, 8, 12, 18, 30\n"
    "                        degrees) that agree best with its intent\n"
    "  --tune-join           --tune-post that also joins labels, best join first, while the model's segmentations\n"
    "                        of the training shapes agree better with the intent\n"
    "  --tune-smooth         --tune-join that also picks the model's face-level smoothness among 0.5, 1, 2, 4\n"
    "  --tune-price          --tune-join that also picks a price per patch-level segment, 0 or 30: segments not\n"
    "                        worth it to the energy are relabelled; also --segment-price X, fixed\n"
    "  --try-rates P,P,...   the user also redraws the kept decision graph with d_c at each neighbour rate, in\n"
    "                        percent, and keeps the best preview\n"
    "  --train-final labels|model|review|accepted|best  a training shape ends as its trained labels through the\n"
    "                        face level, the default; as the model segments a new shape; after the user's review of\n"
    "                        each training shape, whichever of the two agrees better with its intent; as the user\n"
    "                        accepted it, the workstation's labels/<name>.seg; or whichever agrees best of those\n"
    "                        three and the trained labels finished with the model's tuned clean-up\n"
    "  --tune-folds F        --tune-post on each training shape as segmented by networks of F cross-validation\n"
    "                        folds that never saw it, as a new shape is\n"
    "  --tune-ref intent|labels|intent:N  what the tuning agrees with: the intent, the default; the labels training\n"
    "                        ended with, as `train --tune-folds` does; or the intent of the first N training shapes\n"
    "                        and the labels of the others, as `train --tune-ref` with N painted segmentations\n"
    "  --fold-nets N         networks per fold, default 1\n"
    "  --fold-epochs E       their epochs, default twice --epochs\n"
    "  --fold-ensemble       after the tuning, the folds' networks join the model's ensemble for segmenting\n"
    "  --pick-top N          --pick-variant preview trains the N best previews of each tube weight tried and keeps\n"
    "                        the one whose folds agree best with the intent; without --tune-folds, the one whose\n"
    "                        training shapes do\n",
    run,
    NULL,
};
