/* model.c — a trained model as data: freeing and copying it, its label names, and its networks' averaged
 * prediction, in blocks of rows summed in network order so the numbers do not depend on the thread count. */
#include "segmenter.h"
#include "parallel.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
