/* segment_penalty.c — see segment_penalty.h. A step's change of energy for segment c taking label L is
 *   sum over c's nodes of unary[L] - unary[own]  - (weights of c's inner edges between different labels)
 *   - (weights of c's border edges to nodes labelled L),
 * and the segments drop by the number of distinct segments of L's class beside c (all of them merge with c).
 * Everything is recounted after each step: segments are few (tens) and a recount is linear in the graph. */
#include "segment_penalty.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static uint32_t find(uint32_t *up, uint32_t a)
{
    while (up[a] != a)
        a = up[a] = up[up[a]];
    return a;
}

typedef struct pair {
    uint32_t c, d;
} pair;

static int pair_cmp(const void *x, const void *y)
{
    const pair *a = x, *b = y;
    return a->c != b->c ? (a->c > b->c) - (a->c < b->c) : (a->d > b->d) - (a->d < b->d);
}

int ps_segment_penalty(const ps_mrf *m, const uint32_t *cls, double sigma, uint32_t *labels, ps_error *err)
{
    if (!(sigma > 0) || m->n == 0 || m->k < 2)
        return PS_OK;
    size_t n = m->n, k = m->k, ne = m->ne;
    uint32_t *up = malloc(n * sizeof *up), *comp = malloc(n * sizeof *comp), *rep = malloc(n * sizeof *rep);
    uint32_t *cnt = NULL;
    double *du = NULL, *bw = NULL, *inner = NULL;
    pair *pr = malloc((ne + 1) * sizeof *pr);
    int rc = PS_OK;
    if (!up || !comp || !rep || !pr) {
        rc = ps_fail(err, PS_EFAIL, "out of memory pricing segments");
        goto done;
    }
#define CLS(l) (cls ? cls[l] : (uint32_t)(l))
    for (;;) {
        /* segments, numbered by their lowest node */
        for (size_t i = 0; i < n; i++)
            up[i] = (uint32_t)i;
        for (size_t e = 0; e < ne; e++) {
            uint32_t a = m->edge[2 * e], b = m->edge[2 * e + 1];
            if (CLS(labels[a]) == CLS(labels[b])) {
                uint32_t ra = find(up, a), rb = find(up, b);
                if (ra != rb)
                    up[ra > rb ? ra : rb] = ra < rb ? ra : rb;
            }
        }
        size_t nc = 0;
        for (size_t i = 0; i < n; i++) {
            uint32_t r = find(up, (uint32_t)i);
            comp[i] = r == i ? (uint32_t)nc++ : comp[r];
        }
        if (nc < 2)
            break;
        free(du), free(bw), free(inner), free(cnt);
        du = calloc(nc * k, sizeof *du), bw = calloc(nc * k, sizeof *bw), inner = calloc(nc, sizeof *inner);
        cnt = calloc(nc * k, sizeof *cnt);
        if (!du || !bw || !inner || !cnt) {
            rc = ps_fail(err, PS_EFAIL, "out of memory pricing segments");
            goto done;
        }
        for (size_t i = 0; i < n; i++) {
            const double *u = m->unary + i * k;
            double own = u[labels[i]], *row = du + (size_t)comp[i] * k;
            for (size_t l = 0; l < k; l++)
                row[l] += u[l] - own;
        }
        size_t np = 0;
        for (size_t e = 0; e < ne; e++) {
            uint32_t a = m->edge[2 * e], b = m->edge[2 * e + 1], ca = comp[a], cb = comp[b];
            if (ca == cb) {
                if (labels[a] != labels[b])
                    inner[ca] += m->w[e];
                continue;
            }
            bw[(size_t)ca * k + labels[b]] += m->w[e];
            bw[(size_t)cb * k + labels[a]] += m->w[e];
            pr[np++] = (pair){ca, cb};
        }
        /* a border edge gives each side once; sort both directions' pairs to count neighbours */
        pair *all = malloc((2 * np + 1) * sizeof *all);
        if (!all) {
            rc = ps_fail(err, PS_EFAIL, "out of memory pricing segments");
            goto done;
        }
        for (size_t i = n; i-- > 0;) /* a segment's label: its lowest node's (its class is the segment's) */
            rep[comp[i]] = labels[i];
        for (size_t q = 0; q < np; q++)
            all[2 * q] = pr[q], all[2 * q + 1] = (pair){pr[q].d, pr[q].c};
        qsort(all, 2 * np, sizeof *all, pair_cmp);
        for (size_t q = 0; q < 2 * np; q++)
            if (q == 0 || all[q].c != all[q - 1].c || all[q].d != all[q - 1].d)
                cnt[(size_t)all[q].c * k + CLS(rep[all[q].d])]++;
        free(all);
        double best = 0;
        uint32_t bc = 0, bl = 0;
        int found = 0;
        for (size_t c = 0; c < nc; c++)
            for (size_t l = 0; l < k; l++) {
                if (CLS(l) == CLS(rep[c]) || !cnt[c * k + CLS(l)])
                    continue;
                double g = du[c * k + l] - inner[c] - bw[c * k + l] - sigma * (double)cnt[c * k + CLS(l)];
                if (g < best - 1e-12 * (fabs(best) + 1)) /* strictly better: ties keep the earlier */
                    best = g, bc = (uint32_t)c, bl = (uint32_t)l, found = 1;
            }
        if (!found)
            break;
        for (size_t i = 0; i < n; i++)
            if (comp[i] == bc)
                labels[i] = bl;
    }
#undef CLS
done:
    free(up), free(comp), free(rep), free(pr), free(du), free(bw), free(inner), free(cnt);
    return rc;
}
