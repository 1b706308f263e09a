/* merge_small.c — segments as union-find sets with their area, label, first triangle (the order segment
 * ids follow) and outgoing border crossings; merging small into best also absorbs small's neighbours of
 * best's label, which the relabelling connects. Each round is then proportional to the segments, not to
 * the mesh: the workstation runs this on every box move, the clean-up tuner at every threshold. Equal to
 * recomputing segments every round (tested against that, in tests/test_merge.c). */
#include "merge_small.h"

#include <stdlib.h>
#include <string.h>

#include "metrics.h"
#include "vec3.h"

void ps_seg_graph_free(ps_seg_graph *g)
{
    if (!g)
        return;
    free(g->seg), free(g->area), free(g->lab), free(g->first), free(g->nb_start), free(g->nb);
    memset(g, 0, sizeof *g);
}

int ps_seg_graph_build(const ps_shape *s, const uint32_t *labels, ps_seg_graph *g, ps_error *err)
{
    const ps_mesh *m = &s->mesh;
    const ps_topology *t = &s->topo;
    size_t nf = m->nf, nt = m->nt;
    memset(g, 0, sizeof *g);
    g->nf = nf;
    if (!(g->seg = malloc((nf + 1) * sizeof *g->seg)))
        return ps_fail(err, PS_EFAIL, "out of memory");
    size_t ns = g->ns = ps_segments_from_labels(s, labels, g->seg);
    g->area = calloc(ns + 1, sizeof *g->area), g->lab = malloc((ns + 1) * sizeof *g->lab);
    g->first = malloc((ns + 1) * sizeof *g->first), g->nb_start = calloc(ns + 2, sizeof *g->nb_start);
    if ((nf && !ns) || !g->area || !g->lab || !g->first || !g->nb_start) {
        ps_seg_graph_free(g);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t k = 0; k < ns; k++)
        g->first[k] = UINT32_MAX, g->lab[k] = UINT32_MAX;
    /* counts, then the crossings in triangle order: the order the merge's border sums take them in */
    for (size_t tr = 0; tr < nt; tr++) {
        uint32_t k = g->seg[m->tri_face[tr]];
        for (uint32_t j = t->adj_start[tr]; j < t->adj_start[tr + 1]; j++)
            g->nb_start[k + 2] += g->seg[m->tri_face[t->adj_tri[j]]] != k;
    }
    for (size_t k = 0; k < ns; k++)
        g->nb_start[k + 2] += g->nb_start[k + 1];
    if (!(g->nb = malloc((g->nb_start[ns + 1] + 1) * sizeof *g->nb))) {
        ps_seg_graph_free(g);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t tr = 0; tr < nt; tr++) {
        uint32_t k = g->seg[m->tri_face[tr]];
        g->area[k] += s->geom.area[tr];
        g->lab[k] = labels[m->tri_face[tr]];
        if (g->first[k] == UINT32_MAX)
            g->first[k] = (uint32_t)tr;
        for (uint32_t j = t->adj_start[tr]; j < t->adj_start[tr + 1]; j++) {
            uint32_t u = g->seg[m->tri_face[t->adj_tri[j]]];
            if (u != k) {
                uint32_t e = t->adj_edge[j];
                double len = v3_dist(m->v + 3 * (size_t)t->edge_v[2 * e], m->v + 3 * (size_t)t->edge_v[2 * e + 1]);
                g->nb[g->nb_start[k + 1]++] = (ps_seg_nb){u, len};
            }
        }
    }
    return PS_OK;
}

/* A piece's crossings: borrowed from the graph (cap 0) until the piece first grows, then its own. */
typedef struct seg_set {
    ps_seg_nb *nb;
    size_t n, cap;
} seg_set;

static uint32_t seg_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
    return x;
}

static int seg_own(seg_set *s, size_t need)
{
    if (s->cap >= need && s->cap > 0)
        return 0;
    size_t c = s->cap ? 2 * s->cap : 4;
    while (c < need)
        c *= 2;
    ps_seg_nb *p = s->cap ? realloc(s->nb, c * sizeof *p) : malloc(c * sizeof *p);
    if (!p)
        return -1;
    if (!s->cap && s->n)
        memcpy(p, s->nb, s->n * sizeof *p);
    s->nb = p, s->cap = c;
    return 0;
}

int ps_seg_graph_merge(const ps_seg_graph *g, double min_share, double total_area, uint32_t *root, uint32_t *lab,
                       ps_error *err)
{
    return ps_seg_graph_merge_levels(g, &min_share, 1, total_area, root, lab, err);
}

int ps_seg_graph_merge_levels(const ps_seg_graph *g, const double *shares, size_t nl, double total_area, uint32_t *root,
                              uint32_t *lab, ps_error *err)
{
    for (size_t l = 1; l < nl; l++)
        if (!(shares[l] >= shares[l - 1]))
            return ps_fail(err, PS_EUSAGE, "merge thresholds must not decrease (%g after %g)", shares[l], shares[l - 1]);
    size_t ns = g->ns;
    uint32_t *parent = malloc((ns + 1) * sizeof *parent);
    double *area = malloc((ns + 1) * sizeof *area), *acc = calloc(ns + 1, sizeof *acc);
    uint32_t *first = malloc((ns + 1) * sizeof *first), *touched = malloc((ns + 1) * sizeof *touched);
    unsigned char *done = calloc(ns + 1, 1), *seen = calloc(ns + 1, 1);
    seg_set *set = calloc(ns + 1, sizeof *set);
    size_t waiting = 0; /* pieces with done 2: every merge open to them would join two large pieces */
    int rc = PS_OK;
    if (!parent || !area || !acc || !first || !touched || !done || !seen || !set) {
        rc = ps_fail(err, PS_EFAIL, "out of memory");
        goto out;
    }
    memcpy(area, g->area, ns * sizeof *area), memcpy(first, g->first, ns * sizeof *first);
    for (size_t k = 0; k < ns; k++) {
        parent[k] = (uint32_t)k;
        set[k] = (seg_set){g->nb + g->nb_start[k], g->nb_start[k + 1] - g->nb_start[k], 0};
    }
    size_t live = ns;
    const double guard = PS_MERGE_APART_SHARE * total_area;
    /* a higher threshold only continues the merges of a lower one (smallest first), so each level
     * starts where the one below stopped: what a piece does depends on the pieces, never on the level */
    for (size_t lv = 0; lv < nl; lv++) {
        double thr = shares[lv] * total_area;
        for (;;) {
            /* the smallest live piece under the threshold (ties: the first in mesh order) not waiting */
            size_t small = ns;
            for (size_t k = 0; k < ns; k++)
                if (parent[k] == k && !done[k] && first[k] != UINT32_MAX && area[k] < thr &&
                    (small == ns || area[k] < area[small] || (area[k] == area[small] && first[k] < first[small])))
                    small = k;
            if (small == ns || live < 2)
                break;
            /* its neighbours by shared border length (each listed once, even across zero-length edges) */
            size_t nt_ = 0;
            for (size_t q = 0; q < set[small].n; q++) {
                uint32_t r = seg_find(parent, set[small].nb[q].to);
                if (r == small)
                    continue;
                if (!seen[r])
                    seen[r] = 1, touched[nt_++] = r;
                acc[r] += set[small].nb[q].len;
            }
            /* the longest border whose label does not join two large pieces through small: a crumb between
             * a seat and a back of one label is all that keeps them two segments */
            size_t best = ns, any = 0, nbig = 0;
            uint32_t big_lab[64]; /* the large neighbours' labels: at most 1 / PS_MERGE_APART_SHARE of them */
            for (size_t q = 0; q < nt_; q++)
                if (area[touched[q]] >= guard && nbig < sizeof big_lab / sizeof *big_lab)
                    big_lab[nbig++] = g->lab[touched[q]];
            for (size_t q = 0; q < nt_; q++) {
                uint32_t r = touched[q];
                if (!(acc[r] > 0))
                    continue;
                any = 1;
                size_t large = 0;
                for (size_t z = 0; z < nbig; z++)
                    large += big_lab[z] == g->lab[r];
                if (large < 2 && (best == ns || acc[r] > acc[best] || (acc[r] == acc[best] && first[r] < first[best])))
                    best = r;
            }
            if (best == ns) { /* isolated for good, or waiting until a merge changes the pieces about it */
                done[small] = any ? 2 : 1;
                waiting += any;
                for (size_t q = 0; q < nt_; q++)
                    acc[touched[q]] = 0, seen[touched[q]] = 0;
                continue;
            }
            /* small takes best's label; it then also joins its other neighbours of that label */
            uint32_t L = g->lab[best]; /* a piece keeps its root's label: labels never change here */
            for (size_t q = 0; q <= nt_; q++) {
                uint32_t x = q < nt_ ? touched[q] : (uint32_t)small;
                if (x == best || (q < nt_ && g->lab[x] != L))
                    continue;
                parent[x] = (uint32_t)best;
                area[best] += area[x];
                first[best] = first[x] < first[best] ? first[x] : first[best];
                if (set[x].n) {
                    if (seg_own(&set[best], set[best].n + set[x].n)) {
                        rc = ps_fail(err, PS_EFAIL, "out of memory");
                        goto out;
                    }
                    memcpy(set[best].nb + set[best].n, set[x].nb, set[x].n * sizeof *set[x].nb);
                    set[best].n += set[x].n;
                }
                if (set[x].cap)
                    free(set[x].nb);
                set[x] = (seg_set){NULL, 0, 0};
                live--;
            }
            for (size_t q = 0; q < nt_; q++)
                acc[touched[q]] = 0, seen[touched[q]] = 0;
            /* drop best's entries that became internal, so lists stay as short as the borders */
            if (seg_own(&set[best], set[best].n)) {
                rc = ps_fail(err, PS_EFAIL, "out of memory");
                goto out;
            }
            size_t w = 0;
            for (size_t z = 0; z < set[best].n; z++)
                if (seg_find(parent, set[best].nb[z].to) != best)
                    set[best].nb[w++] = set[best].nb[z];
            set[best].n = w;
            done[best] = 0;
            if (waiting) { /* the pieces about the waiting ones may have changed: they are looked at again */
                for (size_t k = 0; k < ns; k++)
                    done[k] = done[k] == 2 ? 0 : done[k];
                waiting = 0;
            }
        }
        for (size_t k = 0; k < ns; k++)
            root[lv * ns + k] = seg_find(parent, (uint32_t)k);
    }
    for (size_t k = 0; lab && k < ns; k++)
        lab[k] = g->lab[root[(nl - 1) * ns + k]];
out:
    for (size_t k = 0; set && k < ns; k++)
        if (set[k].cap)
            free(set[k].nb);
    free(set), free(done), free(seen), free(touched), free(first), free(acc), free(area), free(parent);
    return rc;
}

int ps_merge_small_segments(const ps_shape *s, uint32_t *labels, double min_share, ps_error *err)
{
    ps_seg_graph g;
    int rc = ps_seg_graph_build(s, labels, &g, err);
    if (rc)
        return rc;
    uint32_t *root = malloc((g.ns + 1) * sizeof *root), *lab = malloc((g.ns + 1) * sizeof *lab);
    if (!root || !lab)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    else if ((rc = ps_seg_graph_merge(&g, min_share, s->geom.total_area, root, lab, err)) == PS_OK)
        for (size_t f = 0; f < g.nf; f++)
            if (g.seg[f] < g.ns)
                labels[f] = lab[g.seg[f]];
    free(root), free(lab);
    ps_seg_graph_free(&g);
    return rc;
}
