/* segment.c — a new shape segmented by a model: the networks and the patch-level cut (with a shape's own
 * density peaks as the prior, where asked), then the face-level cut that moves borders onto the concave
 * creases inside a patch's reach, then the model's clean-up. */
#include "segmenter.h"
#include "segmenter_int.h"
#include "alpha_expansion.h"
#include "hungarian.h"
#include "segment_penalty.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* alpha-expansion on one patch graph; unary[np*k] given, pairwise from the graph; then, with a price per
 * segment (seg_price > 0), segments that do not pay for themselves are relabelled. Segments of the model's
 * labels, not of joined ones (no classes): the price is tuned before the joins are chosen. */
int ps__patch_cut(const ps_patch_graph *g, const double *unary, size_t k, double lambda, double gamma, double sigma,
                  double seg_price, uint32_t *labels, ps_error *err)
{
    double *w = malloc((g->ne + 1) * sizeof *w);
    if (!w)
        return ps_fail(err, PS_EFAIL, "out of memory");
    for (size_t e = 0; e < g->ne; e++) {
        double d2 = 0;
        for (size_t c = 0; c < g->dim; c++) {
            double d = g->feat[g->edge[2 * e] * g->dim + c] - g->feat[g->edge[2 * e + 1] * g->dim + c];
            d2 += d * d;
        }
        w[e] = g->border[e] * (lambda * exp(-d2 / (2 * sigma * sigma)) + gamma * g->smooth[e]);
    }
    ps_mrf mrf = {g->np, k, unary, g->ne, g->edge, w};
    int rc = ps_alpha_expansion(&mrf, labels, 8, NULL, err);
    if (rc == PS_OK && seg_price > 0)
        rc = ps_segment_penalty(&mrf, NULL, seg_price, labels, err);
    free(w);
    return rc;
}

/* The shape's own soft density peaks (auto centres), each cluster mapped to the model label the network
 * gives most of its area (one to one where possible), as rows over the model's k labels. */
static double *self_prior(const ps_model *m, const ps_prepared *s, ps_error *err)
{
    const ps_patch_graph *g = &s->pg;
    size_t np = g->np, dim = g->dim, k = m->k;
    ps_dpc d;
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    if (ps_dpc_compute(g->feat, np, dim, &dp, &d, err))
        return NULL;
    uint32_t c[256];
    size_t kc = ps_dpc_centers_auto(&d, k + 4 < 40 ? k + 4 : 40, c, 256);
    uint32_t *lab = malloc(np * sizeof *lab);
    double *pc = malloc(np * (kc + 1) * sizeof *pc), *co = calloc(kc * k + 1, sizeof *co), *P = calloc(np * k + 1, sizeof *P);
    double pr[256], in[64];
    long map[256];
    int ok = lab && pc && co && P && kc >= 2 && !ps_dpc_assign(&d, c, kc, lab, err) &&
             !ps_dpc_soft(&d, g->feat, lab, kc, pc, err);
    if (ok) {
        for (size_t i = 0; i < np; i++) {
            ps__net_input(g, m->params.context, g->feat + i * dim, i, in);
            ps_model_predict(m, in, pr);
            for (size_t l = 0; l < k; l++)
                co[lab[i] * k + l] += g->area[i] * pr[l];
        }
        ps_hungarian_max(co, kc, k, map);
        for (size_t a = 0; a < kc; a++)
            if (map[a] < 0) {
                size_t best = 0;
                for (size_t l = 1; l < k; l++)
                    if (co[a * k + l] > co[a * k + best])
                        best = l;
                map[a] = (long)best;
            }
        for (size_t i = 0; i < np; i++)
            for (size_t a = 0; a < kc; a++)
                P[i * k + (size_t)map[a]] += pc[i * kc + a];
    }
    free(lab), free(pc), free(co);
    ps_dpc_free(&d);
    if (!ok) {
        free(P);
        return NULL;
    }
    return P;
}

int ps_model_patch_probs(const ps_model *m, const ps_prepared *s, double *prob, ps_error *err)
{
    const ps_patch_graph *g = &s->pg;
    size_t np = g->np, dim = g->dim, nin = ps_net_inputs(m->params.context, dim);
    double *xin = malloc((np * nin + 1) * sizeof *xin);
    if (!xin)
        return ps_fail(err, PS_EFAIL, "out of memory segmenting");
    for (size_t i = 0; i < np; i++)
        ps__net_input(g, m->params.context, g->feat + i * dim, i, xin + i * nin);
    int rc = ps_model_predict_rows(m, xin, np, prob, err);
    free(xin);
    return rc;
}

int ps_segment_patches(const ps_model *m, const ps_prepared *s, const double *prior, const uint32_t *init, uint32_t *pl,
                       ps_error *err)
{
    double *own = NULL;
    if (!prior && m->params.self_prior) {
        own = self_prior(m, s, err);
        prior = own; /* when it cannot be had (one cluster), the network alone decides */
    }
    const ps_patch_graph *g = &s->pg;
    size_t k = m->k, np = g->np;
    const ps_seg_params *p = &m->params;
    double *un = malloc((np * k + 1) * sizeof *un), *prob = malloc((np * k + 1) * sizeof *prob);
    int rc = PS_OK;
    if (!un || !prob) {
        rc = ps_fail(err, PS_EFAIL, "out of memory segmenting");
        goto done;
    }
    /* patch level: the network (and the prior, where given), as in training */
    if ((rc = ps_model_patch_probs(m, s, prob, err)))
        goto done;
    for (size_t i = 0; i < np; i++) {
        const double *pr = prob + i * k;
        uint32_t arg = 0;
        for (size_t l = 0; l < k; l++) {
            double u = prior ? ps__nlog(prior[i * k + l]) + ps__nlog(pr[l]) : 2 * ps__nlog(pr[l]);
            un[i * k + l] = g->area[i] * u;
            if (pr[l] > pr[arg])
                arg = (uint32_t)l;
        }
        pl[i] = init ? init[i] : arg;
    }
    rc = ps__patch_cut(g, un, k, p->lambda, p->gamma, m->feat_sigma, p->seg_price, pl, err);
done:
    free(un), free(prob), free(own);
    return rc;
}

int ps_segment(const ps_model *m, const ps_prepared *s, const double *prior, const uint32_t *init, uint32_t *face_labels,
               uint32_t *semantic, ps_error *err)
{
    uint32_t *pl = malloc((s->pg.np + 1) * sizeof *pl);
    if (!pl)
        return ps_fail(err, PS_EFAIL, "out of memory segmenting");
    int rc = ps_segment_patches(m, s, prior, init, pl, err);
    if (rc == PS_OK)
        rc = ps_segment_faces(m, s, pl, face_labels, semantic, err);
    free(pl);
    return rc;
}

enum { FACE_REACH = 2 }; /* rings of patches about a patch border whose faces the face level may move */

int ps_segment_faces(const ps_model *m, const ps_prepared *s, const uint32_t *pl, uint32_t *face_labels, uint32_t *semantic,
                     ps_error *err)
{
    return ps_segment_faces_cached(m, s, pl, NULL, NULL, face_labels, semantic, err);
}

int ps_segment_faces_cached(const ps_model *m, const ps_prepared *s, const uint32_t *pl, double *pred, unsigned char *have,
                            uint32_t *face_labels, uint32_t *semantic, ps_error *err)
{
    const ps_patch_graph *g = &s->pg;
    const ps_topology *t = &s->shape.topo;
    size_t k = m->k, nt = s->shape.mesh.nt, dim = g->dim, np = g->np;
    const ps_seg_params *p = &m->params;
    const uint32_t none = UINT32_MAX;
    double *own = NULL, *fu = NULL, *fw = NULL;
    uint32_t *tl = NULL, *fe = NULL, *cid = malloc((k + 1) * sizeof *cid), *lab = malloc((k + 1) * sizeof *lab);
    uint32_t *node = malloc((nt + 1) * sizeof *node), *face = malloc((nt + 1) * sizeof *face);
    unsigned char *active = calloc(np + 1, 1);
    int rc = PS_OK;
    if (!cid || !lab || !node || !face || !active) {
        rc = ps_fail(err, PS_EFAIL, "out of memory segmenting");
        goto done;
    }
    /* only the labels the patches carry compete: a face leaves its patch's label only for a neighbour's,
     * since its unary for any other label (-log(0.4 p) >= 0.92) is above its own (<= 0.51) and a label
     * present nowhere near cannot shorten a border, so the cut runs over far fewer labels than the model's */
    size_t kc = 0;
    for (size_t l = 0; l < k; l++)
        cid[l] = none;
    for (size_t i = 0; i < np; i++)
        cid[pl[i]] = 0;
    for (size_t l = 0; l < k; l++)
        if (cid[l] != none)
            cid[l] = (uint32_t)kc, lab[kc++] = (uint32_t)l;
    /* and only the faces of patches on a border move: a border shifts within a patch's reach, so the faces
     * of a patch whose neighbours all share its label keep it and enter the cut as fixed neighbours */
    for (size_t e = 0; e < g->ne; e++)
        if (pl[g->edge[2 * e]] != pl[g->edge[2 * e + 1]])
            active[g->edge[2 * e]] = active[g->edge[2 * e + 1]] = 1;
    for (int ring = 2; ring <= FACE_REACH; ring++) /* the reach: FACE_REACH rings of patches about a border */
        for (size_t e = 0; e < g->ne; e++) {
            uint32_t a = g->edge[2 * e], b = g->edge[2 * e + 1];
            if (active[a] == ring - 1 && !active[b])
                active[b] = (unsigned char)ring;
            else if (active[b] == ring - 1 && !active[a])
                active[a] = (unsigned char)ring;
        }
    size_t na = 0, ne = 0, nall = 0;
    double mean_len = 0;
    for (size_t f = 0; f < nt; f++) {
        node[f] = active[g->patch[f]] ? (uint32_t)na : none;
        if (node[f] != none)
            face[na++] = (uint32_t)f;
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++) {
            uint32_t u = t->adj_tri[j], me = t->adj_edge[j];
            if (u <= f)
                continue;
            mean_len += v3_dist(s->shape.mesh.v + 3 * (size_t)t->edge_v[2 * me], s->shape.mesh.v + 3 * (size_t)t->edge_v[2 * me + 1]);
            nall++;
        }
    }
    mean_len /= (double)(nall ? nall : 1);
    for (size_t f = 0; f < nt; f++)
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++)
            ne += t->adj_tri[j] > f && node[f] != none && node[t->adj_tri[j]] != none;
    fu = malloc((na * kc + 1) * sizeof *fu), tl = malloc((na + 1) * sizeof *tl);
    fe = malloc((2 * ne + 1) * sizeof *fe), fw = malloc((ne + 1) * sizeof *fw);
    if (!fu || !tl || !fe || !fw) {
        rc = ps_fail(err, PS_EFAIL, "out of memory segmenting");
        goto done;
    }
    /* the network's view of every moving face not predicted yet, in one batch (a face's context: its
     * patch's); rows of own follow face[], or of pred the face ids */
    size_t nq = 0, nin = ps_net_inputs(p->context, dim);
    for (size_t i = 0; i < na; i++)
        nq += !(pred && have[face[i]]);
    double *xin = malloc((nq * nin + 1) * sizeof *xin), *qp = malloc((nq * k + 1) * sizeof *qp);
    own = pred ? NULL : malloc((na * k + 1) * sizeof *own);
    if (!xin || !qp || (!pred && !own)) {
        free(xin), free(qp);
        rc = ps_fail(err, PS_EFAIL, "out of memory segmenting");
        goto done;
    }
    for (size_t i = 0, q = 0; i < na; i++)
        if (!(pred && have[face[i]]))
            ps__net_input(g, p->context, s->tri_feat + (size_t)face[i] * dim, g->patch[face[i]], xin + q++ * nin);
    rc = ps_model_predict_rows(m, xin, nq, qp, err);
    for (size_t i = 0, q = 0; rc == PS_OK && i < na; i++)
        if (!(pred && have[face[i]])) {
            memcpy(pred ? pred + (size_t)face[i] * k : own + i * k, qp + q++ * k, k * sizeof *qp);
            if (pred)
                have[face[i]] = 1;
        }
    free(xin), free(qp);
    if (rc)
        goto done;
    /* the patch labels, loosened by each face's own prediction, so borders can move onto the concave
     * creases inside a patch's reach */
    double mean_area = s->shape.geom.total_area / (double)nt;
    size_t e = 0;
    for (size_t i = 0; i < na; i++) {
        uint32_t f = face[i], lp = pl[g->patch[f]];
        const double *pr = pred ? pred + (size_t)f * k : own + i * k;
        double a = s->shape.geom.area[f] / mean_area, *row = fu + i * kc;
        for (size_t c = 0; c < kc; c++)
            row[c] = a * ps__nlog(0.6 * (lab[c] == lp) + 0.4 * pr[lab[c]]);
        tl[i] = cid[lp];
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++) {
            uint32_t u = t->adj_tri[j], me = t->adj_edge[j];
            if (node[u] != none && u < f)
                continue; /* an edge between moving faces is added once, from its lower face */
            double len = v3_dist(s->shape.mesh.v + 3 * (size_t)t->edge_v[2 * me], s->shape.mesh.v + 3 * (size_t)t->edge_v[2 * me + 1]);
            double w = len * ps_crease_cost(s->shape.geom.dihedral[j]) * p->face_gamma / mean_len;
            if (node[u] == none) { /* a fixed neighbour: its border is paid by every other label */
                for (size_t c = 0; c < kc; c++)
                    row[c] += lab[c] == pl[g->patch[u]] ? 0 : w;
            } else {
                fe[2 * e] = (uint32_t)i, fe[2 * e + 1] = node[u], fw[e] = w;
                e++;
            }
        }
    }
    ps_mrf mrf = {na, kc, fu, e, fe, fw};
    if (na && (rc = ps_alpha_expansion(&mrf, tl, 4, NULL, err)))
        goto done;
    for (size_t f = 0; f < nt; f++) {
        uint32_t l = node[f] == none ? pl[g->patch[f]] : lab[tl[node[f]]];
        face_labels[s->shape.mesh.tri_face[f]] = m->join ? m->join[l] : l;
    }
    rc = ps_finish_labels(&s->shape, face_labels, p, semantic, err);
done:
    free(own), free(fu), free(fw), free(tl), free(fe), free(cid), free(lab), free(node), free(face), free(active);
    return rc;
}
