/* segmenter.c — the energy's unary terms are weighted by patch area and the pairwise terms by border
 * length (both relative to their means), so the balance of lambda and gamma does not depend on how finely
 * a mesh is tessellated or over-segmented. */
#include "segmenter.h"
#include "segment_penalty.h"
#include "parallel.h"
#include "alpha_expansion.h"
#include "hungarian.h"
#include "merge_flat.h"
#include "split_creases.h"
#include "metrics.h"
#include "overseg.h"
#include "vec3.h"

#include <stdatomic.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void ps_seg_params_default(ps_seg_params *p)
{
    p->patches = 750;
    p->lambda = 1.0;
    p->gamma = 0.13;
    p->face_gamma = 0.5;
    p->iters = 4;
    /* measured over the 13 PSB categories (BENCHMARKS.md): the area-weighted mean gives train 0.149 /
     * test 0.157 against 0.152 / 0.165 for the paper's closest-to-mean face */
    p->rep = PS_REP_AREA_MEAN;
    /* measured on the demo category: AGD at full weight splits limbs into bands of equal geodesic
     * distance and GC is noisy; thickness (SDF) tells parts apart best */
    p->weight[0] = 0.3, p->weight[1] = 1.0, p->weight[2] = 0.15, p->weight[3] = PS_ANISO_WEIGHT;
    p->weight[4] = 0; /* the tube: out unless the user, or bench's folds, take it in (PS_TUBE_WEIGHT) */
    /* 0.1 %: at 1 % every table leg and many fingers were merged away (Table train 0.332 -> 0.091 with
     * 1,1,1 weights); over the 13 PSB categories 0.001 gives 0.145 / 0.153 against 0.149 / 0.157 */
    p->min_segment = 0.001;
    p->merge_flat = 0;
    p->split_crease = 0;
    p->seg_price = 0;
    p->context = 0;
    p->self_prior = 0;
    p->nets = 1;
    p->prior_weight = 1;
    p->tune_folds = 0;
    ps_feature_params_default(&p->feat);
    ps_mlp_train_params_default(&p->mlp);
    p->threads = 1;
}

int ps_seg_params_check(const ps_seg_params *p, ps_error *err)
{
    const char *bad = p->patches < 1                                       ? "patches"
                      : !(p->lambda >= 0 && p->lambda <= 1000)             ? "lambda"
                      : !(p->gamma >= 0 && p->gamma <= 1000)               ? "gamma"
                      : !(p->face_gamma >= 0 && p->face_gamma <= 1000)     ? "face-gamma"
                      : p->rep != PS_REP_CLOSEST_TO_MEAN && p->rep != PS_REP_AREA_MEAN ? "rep"
                      : !(p->weight[0] >= 0 && p->weight[0] <= 100)        ? "weight-agd"
                      : !(p->weight[1] >= 0 && p->weight[1] <= 100)        ? "weight-sdf"
                      : !(p->weight[2] >= 0 && p->weight[2] <= 100)        ? "weight-gc"
                      : !(p->weight[3] >= 0 && p->weight[3] <= 100)        ? "weight-aniso"
                      : !(p->weight[4] >= 0 && p->weight[4] <= 100)        ? "weight-tube"
                      : !(p->min_segment >= 0 && p->min_segment <= 0.5)    ? "min-segment"
                      : !(p->merge_flat >= 0 && p->merge_flat <= 2)        ? "merge-flat"
                      : !(p->split_crease >= 0 && p->split_crease <= 3.15) ? "split-crease"
                      : !(p->seg_price >= 0 && p->seg_price <= 1e6)        ? "segment-price"
                      : !(p->prior_weight >= 0 && p->prior_weight <= 100)  ? "prior-weight"
                      : p->context < 0 || p->context > 1                   ? "context"
                      : p->nets < 1 || p->nets > PS_MAX_NETS               ? "nets"
                      : p->tune_folds < 0 || p->tune_folds == 1 || p->tune_folds > PS_MAX_FOLDS ||
                              (long)p->nets * (1 + p->tune_folds) > PS_MAX_NETS
                          ? "tune-folds"
                      : p->feat.sdf_rays < 1 || p->feat.sdf_rays > 512     ? "sdf-rays"
                      : p->feat.agd_sources < 1                            ? "agd-sources"
                      : !(p->feat.sdf_clip >= 0 && p->feat.sdf_clip < 0.5) ? "sdf-clip"
                      : !(p->feat.gc_scale >= 0 && p->feat.gc_scale <= 0.5) ? "gc-scale"
                                                                           : NULL;
    return bad ? ps_fail(err, PS_EINPUT, "parameter %s out of range", bad) : PS_OK;
}

size_t ps_net_inputs(int context, size_t dim) { return context ? 2 * dim : dim; }

/* One row of the network's input: own features (a patch's or a face's), then the context of its patch. */
static void net_input(const ps_patch_graph *g, int context, const double *own, size_t patch, double *in)
{
    size_t dim = g->dim;
    memcpy(in, own, dim * sizeof *in);
    if (context)
        memcpy(in + dim, g->ctx + patch * dim, dim * sizeof *in);
}

void ps_prepared_free(ps_prepared *s)
{
    if (!s)
        return;
    ps_shape_free(&s->shape);
    free(s->tri_feat);
    ps_patch_graph_free(&s->pg);
    memset(s, 0, sizeof *s);
}

int ps_prepare_mesh(ps_mesh *m, const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    int rc = ps_shape_from_mesh(m, &out->shape, err);
    return rc ? rc : ps_prepare_shape(p, out, err);
}

typedef struct overseg_job {
    const ps_shape *s;
    size_t n;
    uint32_t *patch;
    size_t np;
    int rc;
    ps_error err;
} overseg_job;

static void *overseg_thread(void *arg)
{
    overseg_job *o = arg;
    o->rc = ps_overseg(o->s, o->n, o->patch, &o->np, &o->err);
    return NULL;
}

int ps_prepare_shape(const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    int rc;
    size_t nt = out->shape.mesh.nt, nd = ps_n_descriptors;
    out->tri_feat = malloc((nt * nd + 1) * sizeof *out->tri_feat);
    if (!out->tri_feat) {
        ps_prepared_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    ps_feature_params fp = p->feat;
    fp.threads = p->threads;
    fp.raw = 0;
    /* the over-segmentation needs only the mesh: given threads, it runs on one more beside the descriptors
     * (METIS is serial; alone after them it was a third of segmenting one mesh) */
    overseg_job oj = {&out->shape, p->patches, malloc((nt + 1) * sizeof(uint32_t)), 0, PS_OK, {0, {0}}};
    if (!oj.patch) {
        ps_prepared_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    pthread_t th;
    int beside = p->threads > 1 && pthread_create(&th, NULL, overseg_thread, &oj) == 0;
    rc = ps_features_compute(&out->shape, &fp, out->tri_feat, err);
    if (beside)
        pthread_join(th, NULL);
    else if (!rc)
        overseg_thread(&oj);
    if (!rc && oj.rc)
        rc = oj.rc, *err = oj.err;
    for (size_t t = 0; !rc && t < nt; t++)
        for (size_t d = 0; d < nd; d++)
            out->tri_feat[t * nd + d] *= p->weight[d];
    if (rc)
        free(oj.patch);
    else /* the graph owns the patches from here, also when it fails */
        rc = ps_patch_graph_from_patches(&out->shape, out->tri_feat, nd, oj.patch, oj.np, p->rep, &out->pg, err);
    if (rc)
        ps_prepared_free(out);
    return rc;
}

int ps_prepare(const char *path, const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    ps_mesh m;
    memset(out, 0, sizeof *out);
    int rc = ps_mesh_load(path, PS_READER_AUTO, NULL, &m, err);
    return rc ? rc : ps_prepare_mesh(&m, p, out, err);
}

typedef struct prep_job {
    const char *const *paths;
    const ps_seg_params *p;
    ps_prepared *out;
    int *rc;
    ps_error *err;
} prep_job;

static void prep_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    prep_job *J = ctx;
    ps_seg_params one = *J->p;
    one.threads = 1; /* descriptors do not depend on the thread count */
    for (size_t i = b; i < e; i++)
        J->rc[i] = ps_prepare(J->paths[i], &one, &J->out[i], &J->err[i]);
}

int ps_prepare_all(const char *const *paths, size_t n, const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    memset(out, 0, n * sizeof *out);
    int *rcs = calloc(n + 1, sizeof *rcs);
    ps_error *errs = calloc(n + 1, sizeof *errs);
    if (!rcs || !errs) {
        free(rcs), free(errs);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    prep_job J = {paths, p, out, rcs, errs};
    /* the largest files first, so no large mesh is left to one worker at the end */
    double *bytes = malloc((n + 1) * sizeof *bytes);
    size_t *order = malloc((n + 1) * sizeof *order);
    for (size_t i = 0; bytes && i < n; i++) {
        struct stat st;
        bytes[i] = stat(paths[i], &st) == 0 ? (double)st.st_size : 0;
    }
    if (bytes && order && ps_heaviest_first(bytes, n, order) == 0)
        ps_parallel_for_order(p->threads, n, order, prep_range, &J);
    else
        ps_parallel_for(p->threads, n, 1, prep_range, &J);
    free(bytes), free(order);
    int rc = ps_first_error(rcs, errs, n, err);
    if (rc)
        for (size_t i = 0; i < n; i++)
            ps_prepared_free(&out[i]);
    free(rcs), free(errs);
    return rc;
}

void ps_joint_free(ps_joint *j)
{
    if (!j)
        return;
    free(j->offset), free(j->x);
    ps_dpc_free(&j->dpc);
    memset(j, 0, sizeof *j);
}

int ps_joint_rows(const ps_prepared *sh, size_t ns, ps_joint *j, ps_error *err)
{
    memset(j, 0, sizeof *j);
    j->ns = ns, j->dim = ps_n_descriptors;
    j->offset = malloc((ns + 1) * sizeof *j->offset);
    if (!j->offset)
        return ps_fail(err, PS_EFAIL, "out of memory");
    j->offset[0] = 0;
    for (size_t i = 0; i < ns; i++)
        j->offset[i + 1] = j->offset[i] + sh[i].pg.np;
    j->n = j->offset[ns];
    j->x = malloc((j->n * j->dim + 1) * sizeof *j->x);
    if (!j->x) {
        ps_joint_free(j);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t i = 0; i < ns; i++)
        memcpy(j->x + j->offset[i] * j->dim, sh[i].pg.feat, sh[i].pg.np * j->dim * sizeof *j->x);
    return PS_OK;
}

int ps_joint_build(const ps_prepared *sh, size_t ns, const ps_dpc_params *dp, ps_joint *j, ps_error *err)
{
    int rc = ps_joint_rows(sh, ns, j, err);
    if (rc)
        return rc;
    rc = ps_dpc_compute(j->x, j->n, j->dim, dp, &j->dpc, err);
    if (rc)
        ps_joint_free(j);
    return rc;
}

int ps_joint_label(const ps_joint *j, const ps_selection *sel, uint32_t *labels, double **P, size_t *k, ps_error *err)
{
    uint32_t cbuf[256];
    const uint32_t *centers = cbuf;
    size_t nc;
    *P = NULL;
    switch (sel->mode) {
    case PS_SELECT_BOX:
        nc = ps_dpc_centers_box(&j->dpc, sel->rho0, sel->delta0, cbuf, 256);
        break;
    case PS_SELECT_AUTO:
        nc = ps_dpc_centers_auto(&j->dpc, sel->kmax ? sel->kmax : 20, cbuf, 256);
        break;
    default:
        centers = sel->centers, nc = sel->ncenters;
        for (size_t c = 0; c < nc; c++)
            if (centers[c] >= j->n)
                return ps_fail(err, PS_EUSAGE, "centre %u is not a patch (there are %zu)", centers[c], j->n);
    }
    if (nc > PS_MAX_LABELS)
        return ps_fail(err, PS_EUSAGE, "the selection holds %zu centres; at most %d labels", nc, PS_MAX_LABELS);
    if (nc < 2)
        return ps_fail(err, PS_EUSAGE, "the selection gives %zu centre%s; at least 2 are needed", nc, nc == 1 ? "" : "s");
    int rc = ps_dpc_assign(&j->dpc, centers, nc, labels, err);
    if (rc)
        return rc;
    *P = malloc(j->n * nc * sizeof **P);
    if (!*P)
        return ps_fail(err, PS_EFAIL, "out of memory");
    rc = ps_dpc_soft(&j->dpc, j->x, labels, nc, *P, err);
    if (rc) {
        free(*P);
        *P = NULL;
    }
    *k = nc;
    return rc;
}

int ps_finish_labels(const ps_shape *s, uint32_t *labels, const ps_seg_params *p, uint32_t *semantic, ps_error *err)
{
    size_t nf = s->mesh.nf, added = 0;
    uint32_t top = 0, *origin = NULL; /* origin[x - top - 1]: the label piece x was split from */
    if (semantic) {
        memcpy(semantic, labels, nf * sizeof *labels);
        for (size_t f = 0; f < nf; f++)
            top = labels[f] > top ? labels[f] : top;
    }
    int rc = p->split_crease > 0 ? ps_split_creases(s, labels, p->split_crease, &added, err) : PS_OK;
    if (rc == PS_OK && semantic && added) {
        if (!(origin = malloc(added * sizeof *origin)))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        for (size_t f = 0; origin && f < nf; f++)
            if (labels[f] > top)
                origin[labels[f] - top - 1] = semantic[f];
    }
    if (rc == PS_OK && p->merge_flat > 0)
        rc = ps_merge_flat_borders(s, labels, p->merge_flat, err);
    if (rc == PS_OK && p->min_segment > 0)
        rc = ps_merge_small_segments(s, labels, p->min_segment, err);
    /* the merges only hand a segment an id some other segment has, so every id is still a label or a piece */
    for (size_t f = 0; rc == PS_OK && semantic && f < nf; f++)
        semantic[f] = labels[f] > top && origin ? origin[labels[f] - top - 1] : labels[f];
    free(origin);
    return rc;
}

/* centres of one shape's own graph for a selection */
static size_t shape_centers(const ps_dpc *d, const ps_selection *sel, uint32_t *c, size_t cap)
{
    if (sel->mode == PS_SELECT_BOX)
        return ps_dpc_centers_box(d, sel->rho0, sel->delta0, c, cap);
    if (sel->mode == PS_SELECT_AUTO)
        return ps_dpc_centers_auto(d, sel->kmax ? sel->kmax : 20, c, cap);
    size_t n = sel->ncenters < cap ? sel->ncenters : cap;
    memcpy(c, sel->centers, n * sizeof *c);
    return n;
}

int ps_label_per_shape(const ps_joint *j, const ps_dpc *dpc, const ps_selection *sel, uint32_t *labels, double **Pout,
                       size_t *kout, ps_error *err)
{
    size_t ns = j->ns, dim = j->dim;
    size_t *kk = calloc(ns, sizeof *kk);
    uint32_t *local = malloc((j->n + 1) * sizeof *local);
    double **lp = calloc(ns, sizeof *lp), **mean = calloc(ns, sizeof *mean);
    long **map = calloc(ns, sizeof *map);
    int rc = kk && local && lp && mean && map ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory");
    for (size_t i = 0; rc == PS_OK && i < ns; i++) {
        uint32_t c[256];
        size_t o = j->offset[i], ni = j->offset[i + 1] - o;
        kk[i] = shape_centers(&dpc[i], &sel[i], c, 256);
        if (kk[i] < 2 || kk[i] > 256) {
            rc = ps_fail(err, PS_EUSAGE, "shape %zu: the selection gives %zu centres (2..256 needed)", i + 1, kk[i]);
            break;
        }
        lp[i] = malloc(ni * kk[i] * sizeof **lp), mean[i] = calloc(kk[i] * dim, sizeof **mean);
        map[i] = malloc(kk[i] * sizeof **map);
        if (!lp[i] || !mean[i] || !map[i]) {
            rc = ps_fail(err, PS_EFAIL, "out of memory");
            break;
        }
        if ((rc = ps_dpc_assign(&dpc[i], c, kk[i], local + o, err)) ||
            (rc = ps_dpc_soft(&dpc[i], j->x + o * dim, local + o, kk[i], lp[i], err)))
            break;
        double *cnt = calloc(kk[i], sizeof *cnt);
        for (size_t q = 0; cnt && q < ni; q++) {
            cnt[local[o + q]] += 1;
            for (size_t d = 0; d < dim; d++)
                mean[i][local[o + q] * dim + d] += j->x[(o + q) * dim + d];
        }
        for (size_t l = 0; cnt && l < kk[i]; l++)
            for (size_t d = 0; d < dim; d++)
                mean[i][l * dim + d] /= cnt[l] > 0 ? cnt[l] : 1;
        free(cnt);
    }
    size_t ref = 0, K = 0;
    for (size_t i = 0; rc == PS_OK && i < ns; i++)
        if (kk[i] > kk[ref])
            ref = i;
    if (rc == PS_OK) {
        K = kk[ref];
        double *w = malloc(256 * 256 * sizeof *w);
        if (!w)
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        for (size_t i = 0; rc == PS_OK && i < ns; i++) {
            /* weight = how close a cluster's mean is to a reference cluster's */
            double far = 0;
            for (size_t a = 0; a < kk[i]; a++)
                for (size_t b = 0; b < K; b++) {
                    double d2 = 0;
                    for (size_t d = 0; d < dim; d++)
                        d2 += pow(mean[i][a * dim + d] - mean[ref][b * dim + d], 2);
                    w[a * K + b] = sqrt(d2);
                    far = fmax(far, w[a * K + b]);
                }
            for (size_t a = 0; a < kk[i] * K; a++)
                w[a] = far - w[a];
            ps_hungarian_max(w, kk[i], K, map[i]);
            for (size_t a = 0; a < kk[i]; a++)
                if (map[i][a] < 0) { /* more clusters than the reference: the nearest label */
                    size_t best = 0;
                    for (size_t b = 1; b < K; b++)
                        if (w[a * K + b] > w[a * K + best])
                            best = b;
                    map[i][a] = (long)best;
                }
        }
        free(w);
    }
    double *P = rc == PS_OK ? calloc(j->n * K + 1, sizeof *P) : NULL;
    if (rc == PS_OK && !P)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    for (size_t i = 0; rc == PS_OK && i < ns; i++) {
        size_t o = j->offset[i], ni = j->offset[i + 1] - o;
        uint32_t m32[256];
        for (size_t a = 0; a < kk[i]; a++)
            m32[a] = (uint32_t)map[i][a];
        for (size_t q = 0; q < ni; q++)
            labels[o + q] = m32[local[o + q]];
        ps_dpc_fold(lp[i], ni, kk[i], m32, K, P + o * K);
    }
    for (size_t i = 0; i < ns; i++) {
        if (lp)
            free(lp[i]);
        if (mean)
            free(mean[i]);
        if (map)
            free(map[i]);
    }
    free(kk), free(local), free(lp), free(mean), free(map);
    if (rc) {
        free(P);
        return rc;
    }
    *Pout = P;
    *kout = K;
    return PS_OK;
}

void ps_patch_to_faces(const ps_prepared *s, const uint32_t *pl, uint32_t *fl)
{
    for (size_t t = 0; t < s->shape.mesh.nt; t++)
        fl[s->shape.mesh.tri_face[t]] = pl[s->pg.patch[t]];
}

void ps_model_free(ps_model *m)
{
    if (!m)
        return;
    for (int i = 0; i < PS_MAX_NETS; i++)
        ps_mlp_free(&m->mlp[i]);
    free(m->join), free(m->names);
    memset(m, 0, sizeof *m);
}

int ps_model_copy(ps_model *dst, const ps_model *src, ps_error *err)
{
    memset(dst, 0, sizeof *dst);
    dst->k = src->k, dst->feat_sigma = src->feat_sigma, dst->params = src->params;
    for (int i = 0; i < PS_MAX_NETS; i++)
        if (ps_mlp_copy(&dst->mlp[i], &src->mlp[i], err)) {
            ps_model_free(dst);
            return PS_EFAIL;
        }
    if ((src->join && !(dst->join = malloc((size_t)src->k * sizeof *dst->join))) ||
        (src->names && !(dst->names = malloc((size_t)src->k * PS_LABEL_NAME_MAX)))) {
        ps_model_free(dst);
        return ps_fail(err, PS_EFAIL, "out of memory for a model");
    }
    if (src->join)
        memcpy(dst->join, src->join, (size_t)src->k * sizeof *dst->join);
    if (src->names)
        memcpy(dst->names, src->names, (size_t)src->k * PS_LABEL_NAME_MAX);
    return PS_OK;
}

int ps_model_set_names(ps_model *m, const char (*names)[PS_LABEL_NAME_MAX], uint32_t n, ps_error *err)
{
    int any = 0;
    for (uint32_t l = 0; l < n && l < m->k; l++)
        any |= names[l][0] != 0;
    char *nm = NULL;
    if (any) { /* a model with no name keeps NULL, as one trained without names has */
        if (!(nm = calloc((size_t)m->k, PS_LABEL_NAME_MAX)))
            return ps_fail(err, PS_EFAIL, "out of memory for label names");
        for (uint32_t l = 0; l < n && l < m->k; l++)
            memcpy(nm + (size_t)l * PS_LABEL_NAME_MAX, names[l], PS_LABEL_NAME_MAX);
    }
    free(m->names);
    m->names = nm;
    return PS_OK;
}

const char *ps_model_label_name(const ps_model *m, uint32_t l, char buf[PS_LABEL_NAME_MAX])
{
    if (m->names && l < m->k && m->names[(size_t)l * PS_LABEL_NAME_MAX])
        return m->names + (size_t)l * PS_LABEL_NAME_MAX;
    snprintf(buf, PS_LABEL_NAME_MAX, "label%u", l);
    return buf;
}

int ps_label_name_ok(const char *s)
{
    size_t n = 0;
    for (; s[n]; n++)
        if (!((s[n] >= 'A' && s[n] <= 'Z') || (s[n] >= 'a' && s[n] <= 'z') || (s[n] >= '0' && s[n] <= '9') ||
              s[n] == '_' || s[n] == '.' || s[n] == '-'))
            return 0;
    return n >= 1 && n < PS_LABEL_NAME_MAX;
}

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

/* alpha-expansion on one patch graph; unary[np*k] given, pairwise from the graph; then, with a price per
 * segment (seg_price > 0), segments that do not pay for themselves are relabelled. Segments of the model's
 * labels, not of joined ones (no classes): the price is tuned before the joins are chosen. */
static int patch_cut(const ps_patch_graph *g, const double *unary, size_t k, double lambda, double gamma, double sigma,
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

static double nlog(double p) { return -log(p > 1e-6 ? p : 1e-6); }

void ps_model_predict(const ps_model *m, const double *in, double *prob)
{
    int nn = m->params.nets > 1 ? m->params.nets : 1;
    ps_mlp_predict(&m->mlp[0], in, prob);
    if (nn == 1)
        return;
    double pr[PS_MAX_LABELS];
    for (int i = 1; i < nn; i++) {
        ps_mlp_predict(&m->mlp[i], in, pr);
        for (uint32_t l = 0; l < m->k; l++)
            prob[l] += pr[l];
    }
    for (uint32_t l = 0; l < m->k; l++)
        prob[l] /= nn;
}

/* One block of rows through every network of the ensemble, summed in network order: a row's numbers do
 * not depend on the block it is in (ps_mlp_predict_rows is bit for bit one row at a time). */
typedef struct predict_job {
    const ps_model *m;
    const double *in;
    double *prob;
    int nn;
    int *rc;
    ps_error *err;
} predict_job;

#define PREDICT_BLOCK 2048 /* rows a task: large enough that a thread's start costs nothing beside it */

static void predict_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const predict_job *J = ctx;
    const ps_model *m = J->m;
    size_t k = m->k, in = (size_t)m->mlp[0].in, n = e - b, c = b / PREDICT_BLOCK;
    double *prob = J->prob + b * k;
    int rc = ps_mlp_predict_rows(&m->mlp[0], J->in + b * in, n, prob, &J->err[c]);
    double *pr = rc || J->nn == 1 ? NULL : malloc((n * k + 1) * sizeof *pr);
    if (!rc && J->nn > 1 && !pr)
        rc = ps_fail(&J->err[c], PS_EFAIL, "out of memory predicting");
    for (int i = 1; rc == PS_OK && i < J->nn; i++)
        if ((rc = ps_mlp_predict_rows(&m->mlp[i], J->in + b * in, n, pr, &J->err[c])) == PS_OK)
            for (size_t r = 0; r < n * k; r++)
                prob[r] += pr[r];
    for (size_t r = 0; rc == PS_OK && J->nn > 1 && r < n * k; r++)
        prob[r] /= J->nn;
    free(pr);
    J->rc[c] = rc;
}

int ps_model_predict_rows(const ps_model *m, const double *in, size_t n, double *prob, ps_error *err)
{
    size_t nb = (n + PREDICT_BLOCK - 1) / PREDICT_BLOCK;
    int *rcs = calloc(nb + 1, sizeof *rcs);
    ps_error *errs = calloc(nb + 1, sizeof *errs);
    if (!rcs || !errs) {
        free(rcs), free(errs);
        return ps_fail(err, PS_EFAIL, "out of memory predicting");
    }
    predict_job J = {m, in, prob, m->params.nets > 1 ? m->params.nets : 1, rcs, errs};
    ps_parallel_for(m->params.threads, n, PREDICT_BLOCK, predict_range, &J);
    int rc = ps_first_error(rcs, errs, (unsigned long)nb, err);
    free(rcs), free(errs);
    return rc;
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
        c->rc[s] = patch_cut(&c->sh[s].pg, c->un + o * c->k, c->k, c->p->lambda, c->p->gamma, c->sigma, 0, c->labels + o,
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
    size_t n = j->n, dim = j->dim;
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
            net_input(&sh[s].pg, p->context, sh[s].pg.feat + i * dim, i, xm + (j->offset[s] + i) * in);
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
            un[i] = p->prior_weight * nlog(P[i]) + nlog(pm[i]);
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
                net_input(&sh[s].pg, p->context, sh[s].pg.feat + i * j->dim, i, x[f] + r * in);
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
            net_input(g, m->params.context, g->feat + i * dim, i, in);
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
        net_input(g, m->params.context, g->feat + i * dim, i, xin + i * nin);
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
            double u = prior ? nlog(prior[i * k + l]) + nlog(pr[l]) : 2 * nlog(pr[l]);
            un[i * k + l] = g->area[i] * u;
            if (pr[l] > pr[arg])
                arg = (uint32_t)l;
        }
        pl[i] = init ? init[i] : arg;
    }
    rc = patch_cut(g, un, k, p->lambda, p->gamma, m->feat_sigma, p->seg_price, pl, err);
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
            net_input(g, p->context, s->tri_feat + (size_t)face[i] * dim, g->patch[face[i]], xin + q++ * nin);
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
            row[c] = a * nlog(0.6 * (lab[c] == lp) + 0.4 * pr[lab[c]]);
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
