/* joint.c — the decision graphs a category is labelled on: one joint graph over every training shape's
 * patches (one box, the same label ids on every shape), and each shape's own graph, whose clusters take
 * the category's labels. */
#include "segmenter.h"
#include "segmenter_int.h"
#include "hungarian.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* "st", "nd", "rd" or "th" after n */
static const char *ordinal(size_t n)
{
    if (n % 100 >= 11 && n % 100 <= 13)
        return "th";
    return n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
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
        for (size_t c = 0; c < nc; c++) {
            if (centers[c] >= j->n)
                return ps_fail(err, PS_EUSAGE, "centre %u is not a patch (there are %zu)", centers[c], j->n);
            for (size_t b = 0; b < c; b++) /* two labels with one centre: the second would own no patch */
                if (centers[b] == centers[c])
                    return ps_fail(err, PS_EUSAGE, "centre %u is given twice (the %zu%s and the %zu%s)", centers[c],
                                   b + 1, ordinal(b + 1), c + 1, ordinal(c + 1));
        }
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
