/* dual_dijkstra.c — lazy-deletion heaps (stale entries skipped on pop), which beat decrease-key bookkeeping
 * on graphs of degree 3: the binary ps_heap for callers, a 4-ary one inside the full searches. */
#include "dual_dijkstra.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>

int ps_dual_weights(const ps_shape *s, double **wout, ps_error *err)
{
    const ps_topology *t = &s->topo;
    size_t na = t->adj_start[t->nt];
    double *w = malloc((na + 1) * sizeof *w);
    if (!w)
        return ps_fail(err, PS_EFAIL, "out of memory for dual-graph weights");
    for (size_t a = 0; a < t->nt; a++)
        for (uint32_t j = t->adj_start[a]; j < t->adj_start[a + 1]; j++) {
            uint32_t e = t->adj_edge[j];
            const double *p = s->mesh.v + 3 * (size_t)t->edge_v[2 * e], *q = s->mesh.v + 3 * (size_t)t->edge_v[2 * e + 1];
            double mid[3] = {0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])};
            w[j] = v3_dist(s->geom.centroid + 3 * a, mid) + v3_dist(mid, s->geom.centroid + 3 * (size_t)t->adj_tri[j]);
        }
    *wout = w;
    return PS_OK;
}

int ps_heap_init(ps_heap *h, size_t cap)
{
    h->n = cap + 1;
    h->size = 0;
    h->node = malloc(h->n * sizeof *h->node);
    h->key = malloc(h->n * sizeof *h->key);
    return h->node && h->key;
}

void ps_heap_free(ps_heap *h)
{
    free(h->node);
    free(h->key);
    h->node = NULL;
    h->key = NULL;
}

/* One d-ary heap for both arities: the binary ps_heap for callers (disc averaging sums in settling order,
 * so its order of equal keys must stay as it is), a 4-ary one inside the full searches (half the levels,
 * the children's keys side by side). Among equal children the first is taken, so d = 2 is exactly the
 * classic binary heap. Which of two equal keys comes out first differs between the arities, but a
 * Dijkstra's distances do not depend on it (each is the minimum over its settled neighbours), and the two
 * searches keep nothing else of the order. */
static inline int heap_push_d(ps_heap *h, uint32_t v, double k, size_t d)
{
    if (h->size == h->n) {
        size_t n = h->n * 2;
        uint32_t *a = realloc(h->node, n * sizeof *a);
        if (!a)
            return 0;
        h->node = a;
        double *b = realloc(h->key, n * sizeof *b);
        if (!b)
            return 0;
        h->key = b;
        h->n = n;
    }
    size_t i = h->size++;
    while (i > 0) {
        size_t p = (i - 1) / d;
        if (h->key[p] <= k)
            break;
        h->node[i] = h->node[p];
        h->key[i] = h->key[p];
        i = p;
    }
    h->node[i] = v;
    h->key[i] = k;
    return 1;
}

static inline void heap_pop_d(ps_heap *h, uint32_t *v, double *k, size_t d)
{
    *v = h->node[0];
    *k = h->key[0];
    size_t n = --h->size;
    uint32_t lv = h->node[n];
    double lk = h->key[n];
    size_t i = 0;
    for (;;) {
        size_t c = d * i + 1;
        if (c >= n)
            break;
        size_t e = c + d < n ? c + d : n, best = c;
        for (size_t q = c + 1; q < e; q++)
            if (h->key[q] < h->key[best])
                best = q;
        if (h->key[best] >= lk)
            break;
        h->node[i] = h->node[best];
        h->key[i] = h->key[best];
        i = best;
    }
    h->node[i] = lv;
    h->key[i] = lk;
}

int ps_heap_push(ps_heap *h, uint32_t v, double k) { return heap_push_d(h, v, k, 2); }
void ps_heap_pop(ps_heap *h, uint32_t *v, double *k) { heap_pop_d(h, v, k, 2); }
static int heap4_push(ps_heap *h, uint32_t v, double k) { return heap_push_d(h, v, k, 4); }
static void heap4_pop(ps_heap *h, uint32_t *v, double *k) { heap_pop_d(h, v, k, 4); }

size_t ps_dual_dijkstra(const ps_topology *t, const double *w, uint32_t src, double *dist, uint32_t *visited,
                        ps_heap *h)
{
    size_t nvis = 0;
    h->size = 0;
    dist[src] = 0;
    heap4_push(h, src, 0);
    while (h->size) {
        uint32_t u;
        double d;
        heap4_pop(h, &u, &d);
        if (d > dist[u])
            continue;
        visited[nvis++] = u;
        for (uint32_t j = t->adj_start[u]; j < t->adj_start[u + 1]; j++) {
            uint32_t v = t->adj_tri[j];
            double nd = d + w[j];
            if (nd < dist[v]) {
                dist[v] = nd;
                if (!heap4_push(h, v, nd))
                    return 0;
            }
        }
    }
    return nvis;
}

void ps_dual_dijkstra_improve(const ps_topology *t, const double *w, uint32_t src, double *mindist, uint32_t *owner,
                              ps_heap *h)
{
    h->size = 0;
    mindist[src] = 0;
    owner[src] = src;
    heap4_push(h, src, 0);
    while (h->size) {
        uint32_t u;
        double d;
        heap4_pop(h, &u, &d);
        if (d > mindist[u])
            continue;
        for (uint32_t j = t->adj_start[u]; j < t->adj_start[u + 1]; j++) {
            uint32_t v = t->adj_tri[j];
            double nd = d + w[j];
            if (nd < mindist[v]) {
                mindist[v] = nd;
                owner[v] = src;
                if (!heap4_push(h, v, nd))
                    return;
            }
        }
    }
}
