/* app_box.c — the decision graph the workstation draws (its axes, each shape's own graph, a first box) and
 * the labelling its box gives: joint clusters matched to the accepted shapes' labels, own clusters voted onto
 * the joint labels or matched to the category's label means, relabelled by hand, onto faces and finished as
 * accepting will write them; the preview's counts. */
#include "app.h"
#include "app_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../../core/hungarian.h"
#include "../../core/label_vote.h"
#include "../../core/metrics.h"
#include "../../core/seg_io.h"

/* --- axes and graphs -------------------------------------------------------------------------------- */

void lb_graph_range(const ps_dpc *d, double *rlo, double *rhi, double *dlo, double *dhi)
{
    *rlo = *dlo = INFINITY, *rhi = *dhi = -INFINITY;
    for (size_t i = 0; i < d->n; i++) {
        *rlo = fmin(*rlo, d->rho[i]), *rhi = fmax(*rhi, d->rho[i]);
        *dlo = fmin(*dlo, d->delta[i]), *dhi = fmax(*dhi, d->delta[i]);
    }
    *rlo = fmin(*rlo, 0), *dlo = fmin(*dlo, 0); /* the axes start at 0: thresholds read as absolute values */
    if (!(*rhi > *rlo))
        *rhi = *rlo + 1;
    if (!(*dhi > *dlo))
        *dhi = *dlo + 1;
}

/* log axes: log(1 + v / s) with s a thousandth of the range, so 0 stays at the origin */
double lb_axis(const lb_app *a, double v, double lo, double hi)
{
    if (!a->doc.log_axes)
        return (v - lo) / (hi - lo);
    double s = (hi - lo) * 1e-3;
    return log1p(fmax(v - lo, 0) / s) / log1p((hi - lo) / s);
}

double lb_axis_inv(const lb_app *a, double u, double lo, double hi)
{
    if (!a->doc.log_axes)
        return lo + u * (hi - lo);
    double s = (hi - lo) * 1e-3;
    return lo + s * expm1(u * log1p((hi - lo) / s));
}

static int own_graph(lb_app *a, size_t i)
{
    if (a->own_ok[i])
        return a->own_ok[i] == 1;
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    dp.threads = a->threads;
    ps_error e;
    const ps_patch_graph *pg = &a->prep[i].pg;
    if (ps_dpc_compute(pg->feat, pg->np, pg->dim, &dp, &a->own[i], &e)) {
        a->own_ok[i] = -1;
        lb_note(a, "%s: own decision graph: %s", a->ses.stem[i], e.msg);
        return 0;
    }
    a->own_ok[i] = 1;
    return 1;
}

/* A box that starts where the automatic choice would: just below its weakest centre. */
static void initial_box(const ps_dpc *d, lb_box *b)
{
    uint32_t c[32];
    size_t k = ps_dpc_centers_auto(d, 20, c, 32);
    b->rho0 = INFINITY, b->delta0 = INFINITY;
    for (size_t i = 0; i < k; i++)
        b->rho0 = fmin(b->rho0, d->rho[c[i]]), b->delta0 = fmin(b->delta0, d->delta[c[i]]);
    if (!isfinite(b->rho0))
        b->rho0 = b->delta0 = 0;
}

int lb_app_graph(lb_app *a, lb_graph *g)
{
    memset(g, 0, sizeof *g);
    size_t i = a->doc.cur;
    if (!a->doc.per_shape) {
        if (atomic_load(&a->graph_state) != 1)
            return 0;
        if (a->doc.joint.rho0 < 0)
            initial_box(&a->jdpc, &a->doc.joint);
        g->dpc = &a->jdpc;
        g->box = a->doc.joint;
        g->label = a->jlabel;
        if (a->joint_of[i] >= 0)
            g->r0 = a->goff[a->joint_of[i]], g->r1 = a->goff[a->joint_of[i] + 1];
    } else {
        if (atomic_load(&a->ready[i]) != 1 || !own_graph(a, i))
            return 0;
        if (a->doc.own[i].rho0 < 0)
            initial_box(&a->own[i], &a->doc.own[i]);
        g->dpc = &a->own[i];
        g->box = a->doc.own[i];
        g->label = a->olabel;
        g->r0 = 0, g->r1 = a->own[i].n;
    }
    g->centers = a->centers, g->ncenters = a->ncenters;
    g->map = a->map; /* the last relabelling's: for this box and shape, as every key that moves them relabels */
    return 1;
}

/* --- the labelling of the box ----------------------------------------------------------------------- */

/* Category label means (dim each) over the accepted shapes other than skip; returns their count K. */
static size_t category_means(const lb_app *a, size_t skip, double **mean)
{
    size_t K = 0, dim = 0;
    for (size_t i = 0; i < a->ses.ns; i++)
        if (i != skip && a->doc.lab[i] && a->ready[i] == 1) {
            K = a->doc.lab[i]->k > K ? a->doc.lab[i]->k : K;
            dim = a->prep[i].pg.dim;
        }
    *mean = NULL;
    if (!K)
        return 0;
    double *m = calloc(K * dim + 1, sizeof *m), *w = calloc(K + 1, sizeof *w);
    if (!m || !w) {
        free(m), free(w);
        return 0;
    }
    for (size_t i = 0; i < a->ses.ns; i++) {
        const lb_blob *b = a->doc.lab[i];
        if (i == skip || !b || a->ready[i] != 1 || !lb_fits(a, b, i))
            continue;
        for (size_t q = 0; q < b->np; q++) {
            uint32_t l = b->patch[q];
            w[l] += 1;
            for (size_t d = 0; d < dim; d++)
                m[l * dim + d] += a->prep[i].pg.feat[q * dim + d];
        }
    }
    for (size_t l = 0; l < K; l++)
        for (size_t d = 0; d < dim; d++)
            m[l * dim + d] = w[l] > 0 ? m[l * dim + d] / w[l] : INFINITY;
    free(w);
    *mean = m;
    return K;
}

/* Per-shape clusters (local[np], kl of them) onto the category's labels by cluster means: one to one
 * (Hungarian, extra clusters to the nearest label), or with nearest each to its nearest label (the `v` mode:
 * alike clusters may share a label); the identity before anything is accepted. */
static void match_clusters(lb_app *a, size_t i, const uint32_t *local, size_t kl, int nearest, uint32_t *map)
{
    double *cat;
    size_t K = category_means(a, i, &cat), dim = a->prep[i].pg.dim, np = a->prep[i].pg.np;
    for (size_t l = 0; l < kl; l++)
        map[l] = (uint32_t)l;
    if (!K)
        return;
    double *m = calloc(kl * dim + 1, sizeof *m), *w = calloc(kl + 1, sizeof *w), *cost = calloc(kl * K + 1, sizeof *cost);
    long *match = malloc((kl + 1) * sizeof *match);
    if (m && w && cost && match) {
        for (size_t q = 0; q < np; q++) {
            w[local[q]] += 1;
            for (size_t d = 0; d < dim; d++)
                m[local[q] * dim + d] += a->prep[i].pg.feat[q * dim + d];
        }
        for (size_t l = 0; l < kl; l++)
            for (size_t c = 0; c < K; c++) {
                double s = 0;
                for (size_t d = 0; d < dim; d++) {
                    double x = (w[l] > 0 ? m[l * dim + d] / w[l] : 0) - cat[c * dim + d];
                    s += x * x;
                }
                cost[l * K + c] = isfinite(s) ? -sqrt(s) : -1e30;
            }
        if (!nearest)
            ps_hungarian_max(cost, kl, K, match);
        else
            for (size_t l = 0; l < kl; l++)
                match[l] = -1;
        for (size_t l = 0; l < kl; l++) {
            size_t best = 0;
            for (size_t c = 1; c < K; c++)
                if (cost[l * K + c] > cost[l * K + best])
                    best = c;
            map[l] = match[l] >= 0 ? (uint32_t)match[l] : (uint32_t)best;
        }
    }
    free(m), free(w), free(cost), free(match), free(cat);
}

/* The joint box's clusters (all[], every joint row's, k of them) onto label ids, map[k]: each takes the
 * accepted shapes' label it shares most area with, one to one (Hungarian; every accepted shape weighs the
 * same), and a cluster left over a new id after every label in use. So moving the box or changing the
 * weighting after shapes are accepted keeps the ids (and colours and names) they mean; with nothing
 * accepted, or no accepted shape in the graph, the clusters' own order (gamma). */
static void joint_map(const lb_app *a, const uint32_t *all, size_t k, uint32_t *map)
{
    size_t K = 0;
    for (size_t i = 0; i < a->ses.ns; i++)
        if (a->doc.lab[i] && a->doc.lab[i]->k > K)
            K = a->doc.lab[i]->k;
    for (size_t l = 0; l < k; l++)
        map[l] = (uint32_t)l;
    double *w = K ? calloc(k * K + 1, sizeof *w) : NULL;
    long *match = K ? malloc((k + 1) * sizeof *match) : NULL;
    double total = 0;
    for (size_t i = 0; w && match && i < a->ses.ns; i++) {
        const lb_blob *b = a->doc.lab[i];
        if (!b || !b->patch || atomic_load(&a->ready[i]) != 1 || a->joint_of[i] < 0 || !lb_fits(a, b, i))
            continue;
        const ps_patch_graph *pg = &a->prep[i].pg;
        size_t r0 = a->goff[a->joint_of[i]];
        if (a->goff[a->joint_of[i] + 1] - r0 != pg->np || b->np != pg->np)
            continue;
        double A = 0;
        for (size_t q = 0; q < pg->np; q++)
            A += pg->area[q];
        for (size_t q = 0; A > 0 && q < pg->np; q++)
            if (all[r0 + q] < k && b->patch[q] < K)
                w[all[r0 + q] * K + b->patch[q]] += pg->area[q] / A, total += pg->area[q] / A;
    }
    if (total > 0 && ps_hungarian_max(w, k, K, match) >= 0) {
        uint32_t next = (uint32_t)K;
        for (size_t l = 0; l < k; l++)
            map[l] = match[l] >= 0 && w[l * K + (size_t)match[l]] > 0 ? (uint32_t)match[l] : next++;
    }
    free(w), free(match);
}

size_t lb_joint_labels(lb_app *a)
{
    if (atomic_load(&a->graph_state) != 1 || a->doc.joint.rho0 < 0)
        return 0;
    uint32_t c[256];
    size_t k = ps_dpc_centers_box(&a->jdpc, a->doc.joint.rho0, a->doc.joint.delta0, c, 256), K = 0;
    uint32_t *all = k && k <= 256 ? malloc((a->jdpc.n + 1) * sizeof *all) : NULL, jm[256];
    ps_error e;
    if (all && !ps_dpc_assign(&a->jdpc, c, k, all, &e)) {
        joint_map(a, all, k, jm);
        for (size_t l = 0; l < k; l++)
            K = jm[l] + 1u > K ? jm[l] + 1u : K;
    }
    free(all);
    return K ? K : k;
}

/* Per-shape clusters onto the labels the joint box gives this shape: each cluster takes the joint label
 * most of its area has, so the shape's own graph redraws borders while label ids stay the category's
 * (measured better than matching on cluster means: BENCHMARKS.md, "--refine"). 0 when the joint graph or
 * its box is not there yet (the caller then matches on means). */
static int vote_joint(lb_app *a, size_t i, const uint32_t *local, size_t kl, uint32_t *map)
{
    if (atomic_load(&a->graph_state) != 1 || a->joint_of[i] < 0 || a->doc.joint.rho0 < 0)
        return 0;
    uint32_t c[256];
    size_t k = ps_dpc_centers_box(&a->jdpc, a->doc.joint.rho0, a->doc.joint.delta0, c, 256);
    if (k < 2 || k > 256)
        return 0;
    const ps_prepared *s = &a->prep[i];
    size_t r0 = a->goff[a->joint_of[i]], np = s->pg.np;
    uint32_t *all = malloc((a->jdpc.n + 1) * sizeof *all), *jm = malloc((k + 1) * sizeof *jm), *ref = malloc((np + 1) * sizeof *ref);
    ps_error e;
    int ok = all && jm && ref && a->goff[a->joint_of[i] + 1] - r0 == np && !ps_dpc_assign(&a->jdpc, c, k, all, &e);
    size_t K = 0;
    if (ok) { /* the joint labels as the joint graph shows them */
        joint_map(a, all, k, jm);
        for (size_t q = 0; q < np; q++)
            ref[q] = jm[all[r0 + q]], K = ref[q] + 1u > K ? ref[q] + 1u : K;
    }
    ok = ok && !ps_label_vote(local, ref, s->pg.area, np, kl, K, map, &e);
    free(all), free(jm), free(ref);
    return ok;
}

void lb_app_relabel(lb_app *a)
{
    lb_graph g;
    free(a->map), free(a->map0); /* valid only for the box and shape relabelled last */
    a->map = a->map0 = NULL;
    a->preview_ok = 0;
    a->ncenters = a->nclusters = a->nsegments = 0;
    if (!lb_app_graph(a, &g))
        return;
    size_t i = a->doc.cur;
    a->ncenters = ps_dpc_centers_box(g.dpc, g.box.rho0, g.box.delta0, a->centers, 256);
    if (a->ncenters > 256)
        a->ncenters = 256;
    if (a->ncenters < 1)
        return;
    ps_error e;
    uint32_t *lab = a->doc.per_shape ? NULL : a->jlabel;
    if (a->doc.per_shape) {
        free(a->olabel);
        if (!(a->olabel = malloc((g.dpc->n + 1) * sizeof *a->olabel)))
            return;
        lab = a->olabel;
    }
    if (ps_dpc_assign(g.dpc, a->centers, a->ncenters, lab, &e))
        return;
    if (!a->doc.per_shape) { /* one numbering for every shape of the joint graph */
        a->map = malloc((a->ncenters + 1) * sizeof *a->map);
        a->map0 = malloc((a->ncenters + 1) * sizeof *a->map0);
        if (!a->map || !a->map0) {
            free(a->map), free(a->map0), a->map = a->map0 = NULL;
            return;
        }
        joint_map(a, lab, a->ncenters, a->map);
        memcpy(a->map0, a->map, a->ncenters * sizeof *a->map0);
    }
    if (atomic_load(&a->ready[i]) != 1 || (!a->doc.per_shape && a->joint_of[i] < 0))
        return;
    const ps_prepared *s = &a->prep[i];
    uint32_t *patch = malloc((s->pg.np + 1) * sizeof *patch);
    if (!patch)
        return;
    if (a->doc.per_shape) {
        a->map = malloc((a->ncenters + 1) * sizeof *a->map);
        a->map0 = malloc((a->ncenters + 1) * sizeof *a->map0);
        if (!a->map || !a->map0) {
            free(a->map), free(a->map0), a->map = a->map0 = NULL;
            free(patch);
            return;
        }
        if (a->doc.match_means)
            match_clusters(a, i, lab, a->ncenters, 1, a->map);
        else if (!vote_joint(a, i, lab, a->ncenters, a->map))
            match_clusters(a, i, lab, a->ncenters, 0, a->map);
        memcpy(a->map0, a->map, a->ncenters * sizeof *a->map0);
        static const lb_relabel none = {0, {0}, {0}};
        const lb_relabel *r = a->doc.rel[i] ? a->doc.rel[i] : &none;
        for (uint32_t t = 0; t < r->n; t++) /* the clusters labelled by hand */
            if (r->cluster[t] < a->ncenters)
                a->map[r->cluster[t]] = r->label[t];
        for (size_t q = 0; q < s->pg.np; q++)
            patch[q] = a->map[lab[q]];
    } else {
        for (size_t q = 0; q < s->pg.np; q++)
            patch[q] = a->map[lab[g.r0 + q]];
    }
    if (a->face_n != s->shape.mesh.nf) {
        free(a->face);
        a->face_n = 0;
        if (!(a->face = malloc((2 * s->shape.mesh.nf + 1) * sizeof *a->face))) { /* segment ids, then labels */
            free(patch);
            return;
        }
        a->face_n = s->shape.mesh.nf;
    }
    ps_patch_to_faces(s, patch, a->face);
    free(patch);
    /* as accept will write it: the same merges, so the preview is the result */
    ps_finish_labels(&s->shape, a->face, &a->ses.params, a->face + a->face_n, &e);
    a->preview_ok = 1;
}

int lb_ref_load(lb_app *a, size_t i)
{
    if (a->ref_read[i] || atomic_load(&a->ready[i]) != 1) /* a segmentation painted elsewhere, if the user put one in reference/ */
        return 0;
    a->ref_read[i] = 1;
    char path[4400];
    snprintf(path, sizeof path, "%.4000s/reference/%s.seg", a->ses.dir, a->ses.stem[i]);
    size_t n;
    ps_error e;
    if (access(path, F_OK) == 0 && ps_seg_read(path, a->prep[i].shape.mesh.nf, &a->ref[i], &n, &e)) {
        a->ref[i] = NULL;
        lb_note(a, "%s", e.msg);
        return 1;
    }
    return 0;
}

static void count_preview(lb_app *a, const uint32_t *face, const uint32_t *label)
{
    const ps_prepared *s = &a->prep[a->doc.cur];
    size_t nf = s->shape.mesh.nf;
    uint32_t *tmp = malloc((nf + 1) * sizeof *tmp);
    memset(a->shown, 0, sizeof a->shown);
    a->nclusters = 0;
    for (size_t f = 0; f < nf; f++)
        if (label[f] < 256 && !a->shown[label[f]])
            a->shown[label[f]] = 1, a->nclusters++;
    a->nsegments = tmp ? ps_segments_from_labels(&s->shape, face, tmp) : 0;
    size_t i = a->doc.cur;
    lb_ref_load(a, i);
    a->ref_score = tmp && a->nsegments && a->ref[i] ? ps_rand_index(nf, tmp, a->ref[i]) : NAN;
    free(tmp);
}

const uint32_t *lb_app_preview(lb_app *a, const uint32_t **label)
{
    size_t i = a->doc.cur;
    a->ref_score = NAN; /* until a preview of this shape is counted */
    *label = NULL;
    if (atomic_load(&a->ready[i]) != 1)
        return NULL;
    const uint32_t *f = NULL;
    if (!a->box_dirty && a->doc.lab[i] && lb_fits(a, a->doc.lab[i], i))
        f = a->doc.lab[i]->face, *label = a->doc.lab[i]->label;
    else if (!a->box_dirty && a->doc.pred[i] && lb_fits(a, a->doc.pred[i], i))
        f = a->doc.pred[i]->face, *label = a->doc.pred[i]->label;
    else if (a->preview_ok)
        f = a->face, *label = a->face + a->face_n;
    if (f)
        count_preview(a, f, *label);
    return f;
}
