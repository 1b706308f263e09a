/* label_join.c — per shape, once: its segments, their labels and sizes, which segments touch, and the
 * contingency cells of segments against the wanted segments. A candidate join is then a union-find over the
 * segments that touch and share a group, and the Rand index follows from the merged cells. */
#include "label_join.h"
#include "metrics.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct table {
    size_t nf, nseg, nref, nc, ne;
    uint32_t *slab;          /* nseg: each segment's label */
    double *asz;             /* nseg: faces per segment */
    uint32_t *cs, *cr;       /* nc cells: segment, wanted segment */
    double *cn;              /* nc: faces in the cell */
    uint32_t *ea, *eb;       /* ne pairs of touching segments */
    double sb;               /* pairs within wanted segments (fixed) */
    uint32_t *parent, *touched;
    double *gsz, *acc;       /* nseg; nseg * nref */
} table;

static double pairs(double x) { return 0.5 * x * (x - 1); }

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

static void table_free(table *t)
{
    free(t->slab), free(t->asz), free(t->cs), free(t->cr), free(t->cn), free(t->ea), free(t->eb);
    free(t->parent), free(t->touched), free(t->gsz), free(t->acc);
}

static int table_build(const ps_shape *s, const uint32_t *labels, const uint32_t *ref, table *t)
{
    memset(t, 0, sizeof *t);
    const ps_mesh *m = &s->mesh;
    size_t nf = m->nf, nt = m->nt;
    t->nf = nf;
    uint32_t *seg = malloc((nf + 1) * sizeof *seg), *rseg = malloc((nf + 1) * sizeof *rseg);
    size_t na = s->topo.adj_start[nt];
    uint64_t *key = malloc((nf + na + 1) * sizeof *key);
    int ok = seg && rseg && key;
    if (ok) {
        t->nseg = ps_segments_from_labels(s, labels, seg);
        t->nref = ps_segments_from_labels(s, ref, rseg);
        ok = t->nseg > 0 && t->nref > 0;
    }
    if (ok) {
        t->slab = malloc(t->nseg * sizeof *t->slab), t->asz = calloc(t->nseg, sizeof *t->asz);
        t->parent = malloc(t->nseg * sizeof *t->parent), t->gsz = malloc(t->nseg * sizeof *t->gsz);
        t->acc = calloc(t->nseg * t->nref, sizeof *t->acc);
        double *bsz = calloc(t->nref, sizeof *bsz);
        ok = t->slab && t->asz && t->parent && t->gsz && t->acc && bsz;
        for (size_t f = 0; ok && f < nf; f++)
            t->slab[seg[f]] = labels[f], t->asz[seg[f]] += 1, bsz[rseg[f]] += 1;
        for (size_t r = 0; ok && r < t->nref; r++)
            t->sb += pairs(bsz[r]);
        free(bsz);
    }
    if (ok) { /* cells: sorted (segment, wanted segment) keys, counted */
        for (size_t f = 0; f < nf; f++)
            key[f] = (uint64_t)seg[f] * t->nref + rseg[f];
        qsort(key, nf, sizeof *key, cmp_u64);
        size_t nc = 0;
        for (size_t f = 0; f < nf; f++)
            nc += f == 0 || key[f] != key[f - 1];
        t->cs = malloc(nc * sizeof *t->cs), t->cr = malloc(nc * sizeof *t->cr), t->cn = malloc(nc * sizeof *t->cn);
        t->touched = malloc(nc * sizeof *t->touched);
        ok = t->cs && t->cr && t->cn && t->touched;
        for (size_t f = 0; ok && f < nf; f++) {
            if (f == 0 || key[f] != key[f - 1])
                t->cs[t->nc] = (uint32_t)(key[f] / t->nref), t->cr[t->nc] = (uint32_t)(key[f] % t->nref), t->cn[t->nc++] = 0;
            t->cn[t->nc - 1] += 1;
        }
    }
    if (ok) { /* touching segment pairs, once each */
        size_t n = 0;
        for (size_t a = 0; a < nt; a++)
            for (uint32_t j = s->topo.adj_start[a]; j < s->topo.adj_start[a + 1]; j++) {
                uint32_t x = seg[m->tri_face[a]], y = seg[m->tri_face[s->topo.adj_tri[j]]];
                if (x < y)
                    key[n++] = (uint64_t)x * t->nseg + y;
            }
        qsort(key, n, sizeof *key, cmp_u64);
        size_t ne = 0;
        for (size_t i = 0; i < n; i++)
            ne += i == 0 || key[i] != key[i - 1];
        t->ea = malloc((ne + 1) * sizeof *t->ea), t->eb = malloc((ne + 1) * sizeof *t->eb);
        ok = t->ea && t->eb;
        for (size_t i = 0; ok && i < n; i++)
            if (i == 0 || key[i] != key[i - 1])
                t->ea[t->ne] = (uint32_t)(key[i] / t->nseg), t->eb[t->ne++] = (uint32_t)(key[i] % t->nseg);
    }
    free(seg), free(rseg), free(key);
    if (!ok) {
        table_free(t);
        memset(t, 0, sizeof *t);
    }
    return ok ? 0 : -1;
}

static uint32_t find(uint32_t *p, uint32_t x)
{
    while (p[x] != x)
        x = p[x] = p[p[x]];
    return x;
}

/* 1 - RI of the shape's segments after joining the labels of each group (root[label]) */
static double table_score(table *t, const uint32_t *root)
{
    for (size_t s = 0; s < t->nseg; s++)
        t->parent[s] = (uint32_t)s, t->gsz[s] = 0;
    for (size_t e = 0; e < t->ne; e++)
        if (root[t->slab[t->ea[e]]] == root[t->slab[t->eb[e]]]) {
            uint32_t a = find(t->parent, t->ea[e]), b = find(t->parent, t->eb[e]);
            if (a != b)
                t->parent[a > b ? a : b] = a < b ? a : b;
        }
    double sa = 0, sab = 0;
    for (size_t s = 0; s < t->nseg; s++)
        t->gsz[find(t->parent, (uint32_t)s)] += t->asz[s];
    for (size_t s = 0; s < t->nseg; s++)
        sa += pairs(t->gsz[s]);
    size_t nt = 0;
    for (size_t c = 0; c < t->nc; c++) {
        uint32_t k = find(t->parent, t->cs[c]) * (uint32_t)t->nref + t->cr[c];
        if (t->acc[k] == 0)
            t->touched[nt++] = k;
        t->acc[k] += t->cn[c];
    }
    for (size_t i = 0; i < nt; i++)
        sab += pairs(t->acc[t->touched[i]]), t->acc[t->touched[i]] = 0;
    return (sa + t->sb - 2 * sab) / pairs((double)t->nf);
}

static double mean_score(table *t, size_t ns, const uint32_t *root)
{
    double s = 0;
    for (size_t i = 0; i < ns; i++)
        s += table_score(&t[i], root) / (double)ns;
    return s;
}

int ps_label_join(const ps_shape *const *shapes, const uint32_t *const *labels, const uint32_t *const *ref, size_t ns,
                  uint32_t k, uint32_t *map, double *score, ps_error *err)
{
    if (ns == 0 || k == 0)
        return ps_fail(err, PS_EUSAGE, "no shapes or labels to join");
    table *t = calloc(ns, sizeof *t);
    uint32_t *cand = malloc((size_t)k * sizeof *cand);
    uint64_t *pairs_ = NULL;
    size_t npairs_cap = 0;
    int rc = t && cand ? PS_OK : PS_EFAIL;
    size_t built = 0;
    for (; rc == PS_OK && built < ns; built++)
        if (table_build(shapes[built], labels[built], ref[built], &t[built]))
            rc = PS_EFAIL;
        else
            npairs_cap += t[built].ne;
    if (rc == PS_OK && !(pairs_ = malloc((npairs_cap + 1) * sizeof *pairs_)))
        rc = PS_EFAIL;
    for (uint32_t l = 0; l < k; l++)
        map[l] = l;
    double cur = rc == PS_OK ? mean_score(t, ns, map) : 0;
    while (rc == PS_OK) {
        /* the candidates: label groups that touch on some shape */
        size_t np = 0;
        for (size_t i = 0; i < ns; i++)
            for (size_t e = 0; e < t[i].ne; e++) {
                uint32_t a = map[t[i].slab[t[i].ea[e]]], b = map[t[i].slab[t[i].eb[e]]];
                if (a != b)
                    pairs_[np++] = a < b ? (uint64_t)a * k + b : (uint64_t)b * k + a;
            }
        qsort(pairs_, np, sizeof *pairs_, cmp_u64);
        double best = cur - 1e-9;
        uint32_t ba = 0, bb = 0;
        int found = 0;
        for (size_t c = 0; c < np; c++) {
            if (c > 0 && pairs_[c] == pairs_[c - 1])
                continue;
            uint32_t a = (uint32_t)(pairs_[c] / k), b = (uint32_t)(pairs_[c] % k);
            for (uint32_t l = 0; l < k; l++)
                cand[l] = map[l] == b ? a : map[l];
            double sc = mean_score(t, ns, cand);
            if (sc < best)
                best = sc, ba = a, bb = b, found = 1;
        }
        if (!found)
            break;
        for (uint32_t l = 0; l < k; l++)
            map[l] = map[l] == bb ? ba : map[l];
        cur = best;
    }
    if (rc == PS_OK && score)
        *score = cur;
    for (size_t i = 0; i < built && t; i++)
        table_free(&t[i]);
    free(t), free(cand), free(pairs_);
    if (rc != PS_OK) {
        for (uint32_t l = 0; l < k; l++)
            map[l] = l;
        return ps_fail(err, PS_EFAIL, "out of memory choosing label joins");
    }
    return PS_OK;
}
