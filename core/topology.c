/* topology.c — edges by radix-sorting vertex pairs, then the dual graph and components (union-find).
 * Everything is keyed on vertex indices, never on positions: duplicate vertices are reported elsewhere,
 * not merged, because merging would change which faces the file's .seg lines refer to. */
#include "topology.h"
#include "radix_sort.h"

#include <stdlib.h>
#include <string.h>

void ps_topology_free(ps_topology *t)
{
    if (!t)
        return;
    free(t->edge_v);
    free(t->edge_tstart);
    free(t->edge_t);
    free(t->tri_edge);
    free(t->adj_start);
    free(t->adj_tri);
    free(t->adj_edge);
    free(t->comp);
    memset(t, 0, sizeof *t);
}

static uint32_t uf_find(uint32_t *p, uint32_t x)
{
    while (p[x] != x) {
        p[x] = p[p[x]];
        x = p[x];
    }
    return x;
}

int ps_topology_build(const ps_mesh *m, ps_topology *t, ps_error *err)
{
    memset(t, 0, sizeof *t);
    size_t nt = m->nt, ns = 3 * nt;
    int vbits = 1;
    while (vbits < 32 && ((size_t)1 << vbits) < m->nv)
        vbits++;
    ps_keyval *kv = malloc((ns + 1) * sizeof *kv), *tmp = malloc((ns + 1) * sizeof *tmp);
    t->tri_edge = malloc((ns + 1) * sizeof *t->tri_edge);
    if (!kv || !tmp || !t->tri_edge)
        goto oom;
    size_t nk = 0;
    for (size_t s = 0; s < ns; s++) {
        const uint32_t *tv = m->tri + (s - s % 3);
        uint32_t a = m->tri[s], b = tv[(s % 3 + 1) % 3];
        t->tri_edge[s] = PS_NO_EDGE;
        /* a triangle with a repeated vertex is collapsed: giving it edges would make its neighbours'
         * edges non-manifold and cut the surface there */
        if (tv[0] == tv[1] || tv[1] == tv[2] || tv[0] == tv[2])
            continue;
        uint64_t lo = a < b ? a : b, hi = a < b ? b : a;
        kv[nk].key = lo << vbits | hi;
        kv[nk].val = (uint32_t)s;
        nk++;
    }
    ps_radix_sort(kv, tmp, nk, 2 * vbits);
    free(tmp);
    tmp = NULL;
    size_t ne = 0;
    for (size_t i = 0; i < nk; i++)
        if (i == 0 || kv[i].key != kv[i - 1].key)
            ne++;
    t->ne = ne;
    t->edge_v = malloc((2 * ne + 1) * sizeof *t->edge_v);
    t->edge_tstart = malloc((ne + 1) * sizeof *t->edge_tstart);
    t->edge_t = malloc((nk + 1) * sizeof *t->edge_t);
    if (!t->edge_v || !t->edge_tstart || !t->edge_t)
        goto oom;
    size_t e = 0, nin = 0;
    uint64_t vmask = ((uint64_t)1 << vbits) - 1;
    for (size_t i = 0; i < nk;) {
        size_t j = i;
        t->edge_tstart[e] = (uint32_t)nin;
        t->edge_v[2 * e] = (uint32_t)(kv[i].key >> vbits);
        t->edge_v[2 * e + 1] = (uint32_t)(kv[i].key & vmask);
        for (; j < nk && kv[j].key == kv[i].key; j++) {
            uint32_t tri = kv[j].val / 3;
            t->tri_edge[kv[j].val] = (uint32_t)e;
            t->edge_t[nin++] = tri;
        }
        e++;
        i = j;
    }
    t->edge_tstart[ne] = (uint32_t)nin;
    free(kv);
    kv = NULL;

    t->adj_start = calloc(nt + 1, sizeof *t->adj_start);
    t->comp = malloc((nt + 1) * sizeof *t->comp);
    if (!t->adj_start || !t->comp)
        goto oom;
    for (size_t k = 0; k < ne; k++) {
        uint32_t val = ps_edge_valence(t, k);
        if (val == 1)
            t->n_boundary_edges++;
        else if (val > 2)
            t->n_nonmanifold_edges++;
        else if (val == 2) {
            t->adj_start[t->edge_t[t->edge_tstart[k]] + 1]++;
            t->adj_start[t->edge_t[t->edge_tstart[k] + 1] + 1]++;
        }
    }
    for (size_t k = 0; k < nt; k++)
        t->adj_start[k + 1] += t->adj_start[k];
    size_t na = t->adj_start[nt];
    t->adj_tri = malloc((na + 1) * sizeof *t->adj_tri);
    t->adj_edge = malloc((na + 1) * sizeof *t->adj_edge);
    uint32_t *fill = malloc((nt + 1) * sizeof *fill);
    if (!t->adj_tri || !t->adj_edge || !fill) {
        free(fill);
        goto oom;
    }
    memcpy(fill, t->adj_start, nt * sizeof *fill);
    for (size_t k = 0; k < ne; k++) {
        if (ps_edge_valence(t, k) != 2)
            continue;
        uint32_t a = t->edge_t[t->edge_tstart[k]], b = t->edge_t[t->edge_tstart[k] + 1];
        t->adj_tri[fill[a]] = b;
        t->adj_edge[fill[a]++] = (uint32_t)k;
        t->adj_tri[fill[b]] = a;
        t->adj_edge[fill[b]++] = (uint32_t)k;
    }
    /* components: union-find, then renumber by first triangle so ids are stable */
    for (size_t k = 0; k < nt; k++)
        fill[k] = (uint32_t)k;
    for (size_t k = 0; k < nt; k++)
        for (uint32_t j = t->adj_start[k]; j < t->adj_start[k + 1]; j++) {
            uint32_t ra = uf_find(fill, (uint32_t)k), rb = uf_find(fill, t->adj_tri[j]);
            if (ra != rb)
                fill[ra > rb ? ra : rb] = ra < rb ? ra : rb;
        }
    for (size_t k = 0; k < nt; k++)
        t->comp[k] = UINT32_MAX;
    size_t nc = 0;
    for (size_t k = 0; k < nt; k++) {
        uint32_t r = uf_find(fill, (uint32_t)k);
        if (t->comp[r] == UINT32_MAX)
            t->comp[r] = (uint32_t)nc++;
        t->comp[k] = t->comp[r];
    }
    t->ncomp = nc;
    t->nt = nt;
    free(fill);
    return PS_OK;
oom:
    free(kv);
    free(tmp);
    ps_topology_free(t);
    return ps_fail(err, PS_EFAIL, "out of memory building the topology of %zu triangles", nt);
}

size_t ps_topology_isolated_vertices(const ps_mesh *m)
{
    unsigned char *used = calloc(m->nv + 1, 1);
    if (!used)
        return 0;
    for (size_t i = 0; i < 3 * m->nt; i++)
        used[m->tri[i]] = 1;
    size_t n = 0;
    for (size_t i = 0; i < m->nv; i++)
        n += !used[i];
    free(used);
    return n;
}
