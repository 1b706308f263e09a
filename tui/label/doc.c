/* doc.c — see doc.h. */
#include "doc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

lb_blob *lb_blob_new(size_t np, size_t k, size_t nf, int accepted, uint64_t serial)
{
    lb_blob *b = calloc(1, sizeof *b);
    if (!b)
        return NULL;
    b->refs = 1, b->serial = serial, b->np = np, b->k = k, b->nf = nf;
    b->face = malloc((nf + 1) * sizeof *b->face), b->label = malloc((nf + 1) * sizeof *b->label);
    if (accepted) {
        b->patch = malloc((np + 1) * sizeof *b->patch);
        b->P = malloc((np * k + 1) * sizeof *b->P);
    }
    if (!b->face || !b->label || (accepted && (!b->patch || !b->P))) {
        lb_blob_unref(b);
        return NULL;
    }
    return b;
}

int lb_blob_fits(const lb_blob *b, const ps_prepared *s, uint64_t fingerprint)
{
    return b->nf == s->shape.mesh.nf && (!b->patch || b->np == s->pg.np) && (!b->mesh || b->mesh == fingerprint);
}

lb_blob *lb_blob_ref(lb_blob *b)
{
    if (b)
        b->refs++;
    return b;
}

void lb_blob_unref(lb_blob *b)
{
    if (b && --b->refs <= 0) {
        free(b->patch), free(b->P), free(b->face), free(b->label);
        free(b);
    }
}

lb_modelref *lb_model_ref(lb_modelref *m)
{
    if (m)
        m->refs++;
    return m;
}

void lb_model_unref(lb_modelref *m)
{
    if (m && --m->refs <= 0) {
        ps_model_free(&m->m);
        free(m);
    }
}

void lb_doc_defaults(lb_doc *d)
{
    d->joint.rho0 = d->joint.delta0 = -1;
    d->view.azimuth = 30, d->view.elevation = 20, d->view.zoom = 1;
    d->log_axes = 1; /* rho and delta are heavy-tailed: on linear axes nearly every point sits in one corner */
}

int lb_doc_init(lb_doc *d, size_t ns)
{
    memset(d, 0, sizeof *d);
    d->ns = ns;
    d->own = malloc((ns + 1) * sizeof *d->own);
    d->rel = calloc(ns + 1, sizeof *d->rel);
    d->lab = calloc(ns + 1, sizeof *d->lab);
    d->pred = calloc(ns + 1, sizeof *d->pred);
    if (!d->own || !d->rel || !d->lab || !d->pred) {
        lb_doc_free(d);
        return -1;
    }
    for (size_t i = 0; i < ns; i++)
        d->own[i].rho0 = d->own[i].delta0 = -1;
    lb_doc_defaults(d);
    return 0;
}

int lb_doc_copy(lb_doc *dst, const lb_doc *src)
{
    if (lb_doc_init(dst, src->ns))
        return -1;
    lb_box *own = dst->own;
    lb_relabel **rel = dst->rel;
    lb_blob **lab = dst->lab, **pred = dst->pred;
    *dst = *src;
    dst->own = own, dst->rel = rel, dst->lab = lab, dst->pred = pred, dst->names = NULL, dst->nnames = 0;
    memcpy(own, src->own, src->ns * sizeof *own);
    for (size_t i = 0; i < src->ns; i++)
        if (src->rel[i] && lb_doc_set_relabel(dst, i, src->rel[i])) {
            lb_doc_free(dst);
            return -1;
        }
    if (src->nnames) {
        if (!(dst->names = malloc(src->nnames * sizeof *dst->names))) {
            lb_doc_free(dst);
            return -1;
        }
        memcpy(dst->names, src->names, src->nnames * sizeof *dst->names);
        dst->nnames = src->nnames;
    }
    for (size_t i = 0; i < src->ns; i++) {
        lab[i] = lb_blob_ref(src->lab[i]);
        pred[i] = lb_blob_ref(src->pred[i]);
    }
    lb_model_ref(src->model);
    return 0;
}

int lb_doc_set_relabel(lb_doc *d, size_t i, const lb_relabel *r)
{
    if (!r->n) {
        free(d->rel[i]), d->rel[i] = NULL;
        return 0;
    }
    if (!d->rel[i] && !(d->rel[i] = malloc(sizeof *d->rel[i])))
        return -1;
    *d->rel[i] = *r;
    return 0;
}

const char *lb_doc_name(const lb_doc *d, uint32_t l)
{
    return l < d->nnames && d->names[l][0] ? d->names[l] : NULL;
}

int lb_doc_set_name(lb_doc *d, uint32_t l, const char *name)
{
    if (l >= d->nnames) {
        if (!name[0])
            return 0;
        char (*n)[PS_LABEL_NAME_MAX] = realloc(d->names, (l + 1) * sizeof *n);
        if (!n)
            return -1;
        memset(n + d->nnames, 0, (l + 1 - d->nnames) * sizeof *n);
        d->names = n, d->nnames = l + 1;
    }
    snprintf(d->names[l], PS_LABEL_NAME_MAX, "%s", name);
    while (d->nnames && !d->names[d->nnames - 1][0]) /* trailing empty slots go: a doc without names has none */
        d->nnames--;
    if (!d->nnames)
        free(d->names), d->names = NULL;
    return 0;
}

void lb_doc_free(lb_doc *d)
{
    for (size_t i = 0; d->lab && i < d->ns; i++)
        lb_blob_unref(d->lab[i]);
    for (size_t i = 0; d->pred && i < d->ns; i++)
        lb_blob_unref(d->pred[i]);
    lb_model_unref(d->model);
    for (size_t i = 0; d->rel && i < d->ns; i++)
        free(d->rel[i]);
    free(d->own), free(d->rel), free(d->lab), free(d->pred), free(d->names);
    memset(d, 0, sizeof *d);
}
