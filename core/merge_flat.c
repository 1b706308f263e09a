/* merge_flat.c — segment borders are gathered once as (segment pair, length, concave length) records; each
 * round re-aggregates them over the current union-find roots. Rounds are few (at most the segment count)
 * and records short (the segment borders, not the mesh), so this costs little beside the segmentation. */
#include "merge_flat.h"
#include "metrics.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct border {
    uint32_t a, b; /* a < b */
    double len, conc;
} border;

static int cmp_border(const void *x, const void *y)
{
    const border *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    return (p->b > q->b) - (p->b < q->b);
}

static uint32_t root(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
    return x;
}

/* ties between equally flat borders: the pair whose sets come first in mesh order (lower first triangle,
 * then the other's) */
static int pair_before(const uint32_t *first, const border *x, const border *y)
{
    uint32_t xa = first[x->a] < first[x->b] ? first[x->a] : first[x->b], xb = first[x->a] ^ first[x->b] ^ xa;
    uint32_t ya = first[y->a] < first[y->b] ? first[y->a] : first[y->b], yb = first[y->a] ^ first[y->b] ^ ya;
    return xa < ya || (xa == ya && xb < yb);
}

/* sorts and sums records of equal pairs in place; returns the new count */
static size_t aggregate(border *r, size_t n)
{
    qsort(r, n, sizeof *r, cmp_border);
    size_t w = 0;
    for (size_t i = 0; i < n; i++) {
        if (w > 0 && r[w - 1].a == r[i].a && r[w - 1].b == r[i].b)
            r[w - 1].len += r[i].len, r[w - 1].conc += r[i].conc;
        else
            r[w++] = r[i];
    }
    return w;
}

int ps_merge_flat_borders(const ps_shape *s, uint32_t *labels, double max_conc, ps_error *err)
{
    const ps_mesh *m = &s->mesh;
    const ps_topology *t = &s->topo;
    size_t nf = m->nf, nt = m->nt;
    uint32_t *seg = malloc((nf + 1) * sizeof *seg);
    size_t ns = seg ? ps_segments_from_labels(s, labels, seg) : 0;
    size_t nb = 0;
    for (size_t f = 0; f < nt; f++)
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++)
            nb += t->adj_tri[j] > f;
    border *rec = malloc((nb + 1) * sizeof *rec), *cur = malloc((nb + 1) * sizeof *cur);
    double *area = calloc(ns + 1, sizeof *area);
    uint32_t *lab = malloc((ns + 1) * sizeof *lab), *parent = malloc((ns + 1) * sizeof *parent);
    uint32_t *first = malloc((ns + 1) * sizeof *first); /* a set's first triangle: the order ties follow */
    if (!seg || !ns || !rec || !cur || !area || !lab || !parent || !first) {
        free(seg), free(rec), free(cur), free(area), free(lab), free(parent), free(first);
        return ps_fail(err, PS_EFAIL, "out of memory merging segments");
    }
    size_t n = 0;
    for (size_t k = 0; k < ns; k++)
        first[k] = UINT32_MAX;
    for (size_t f = 0; f < nt; f++) {
        uint32_t a = seg[m->tri_face[f]];
        area[a] += s->geom.area[f], lab[a] = labels[m->tri_face[f]];
        if (first[a] == UINT32_MAX)
            first[a] = (uint32_t)f;
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++) {
            uint32_t u = t->adj_tri[j], b = seg[m->tri_face[u]];
            if (u <= f || a == b)
                continue;
            uint32_t e = t->adj_edge[j];
            double len = v3_dist(m->v + 3 * (size_t)t->edge_v[2 * e], m->v + 3 * (size_t)t->edge_v[2 * e + 1]);
            double turn = s->geom.dihedral[j];
            rec[n++] = (border){a < b ? a : b, a < b ? b : a, len, len * (turn < 0 ? -turn : 0)};
        }
    }
    n = aggregate(rec, n);
    for (size_t k = 0; k < ns; k++)
        parent[k] = (uint32_t)k;
    for (;;) {
        size_t c = 0;
        for (size_t i = 0; i < n; i++) {
            uint32_t a = root(parent, rec[i].a), b = root(parent, rec[i].b);
            if (a != b)
                cur[c++] = (border){a < b ? a : b, a < b ? b : a, rec[i].len, rec[i].conc};
        }
        c = aggregate(cur, c);
        size_t best = c;
        for (size_t i = 0; i < c; i++) {
            if (!(cur[i].len > 0 && cur[i].conc / cur[i].len < max_conc))
                continue;
            double ci = cur[i].conc / cur[i].len, cb = best < c ? cur[best].conc / cur[best].len : INFINITY;
            if (ci < cb || (ci == cb && pair_before(first, &cur[i], &cur[best])))
                best = i;
        }
        if (best == c)
            break;
        uint32_t a = cur[best].a, b = cur[best].b;
        uint32_t big = area[a] > area[b] || (area[a] == area[b] && first[a] < first[b]) ? a : b;
        uint32_t small = big == a ? b : a;
        uint32_t L = lab[big];
        parent[small] = big, area[big] += area[small];
        first[big] = first[small] < first[big] ? first[small] : first[big];
        /* the relabelled piece now touches big's other same-label neighbours: they are one segment */
        for (size_t i = 0; i < c; i++) {
            uint32_t x = cur[i].a == small ? cur[i].b : cur[i].b == small ? cur[i].a : UINT32_MAX;
            if (x == UINT32_MAX || x == big)
                continue;
            uint32_t rx = root(parent, x);
            if (rx != big && lab[rx] == L) {
                parent[rx] = big, area[big] += area[rx];
                first[big] = first[rx] < first[big] ? first[rx] : first[big];
            }
        }
    }
    for (size_t f = 0; f < nf; f++)
        labels[f] = lab[root(parent, seg[f])];
    free(seg), free(rec), free(cur), free(area), free(lab), free(parent), free(first);
    return PS_OK;
}
