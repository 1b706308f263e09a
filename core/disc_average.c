/* disc_average.c — see disc_average.h. Each disc is a Dijkstra cut off at the radius (lazy deletion, as in
 * dual_dijkstra.c), so the cost is the disc's size per triangle; each worker resets only what its disc
 * touched. */
#include "disc_average.h"
#include "dual_dijkstra.h"
#include "parallel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct disc_ws {
    double *dist; /* INFINITY: untouched; >= 0: queued; < 0: settled (at -1 - distance) */
    uint32_t *visited;
    double *acc;
    ps_heap heap;
    int oom;
} disc_ws;

typedef struct disc_job {
    const ps_shape *s;
    const double *w, *val;
    size_t dim;
    double radius, inv2s2;
    double *out;
    disc_ws *ws;
} disc_job;

static void disc_range(void *ctx, size_t b, size_t e, int worker)
{
    disc_job *j = ctx;
    disc_ws *ws = &j->ws[worker];
    const ps_topology *t = &j->s->topo;
    const double *area = j->s->geom.area;
    size_t dim = j->dim;
    for (size_t f = b; f < e; f++) {
        double wsum = 0;
        for (size_t k = 0; k < dim; k++)
            ws->acc[k] = 0;
        size_t nv = 0;
        ws->heap.size = 0;
        ws->dist[f] = 0;
        if (!ps_heap_push(&ws->heap, (uint32_t)f, 0))
            ws->oom = 1;
        while (ws->heap.size && nv < PS_DISC_MAX_FACES) {
            uint32_t u;
            double d;
            ps_heap_pop(&ws->heap, &u, &d);
            if (d > ws->dist[u])
                continue; /* stale, or settled already (negative) */
            ws->visited[nv++] = u;
            double wt = area[u] * exp(-d * d * j->inv2s2);
            if (wt > 0) { /* a degenerate triangle's value may be anything: it has no weight */
                wsum += wt;
                for (size_t k = 0; k < dim; k++)
                    ws->acc[k] += wt * j->val[(size_t)u * dim + k];
            }
            ws->dist[u] = -1 - d;
            for (uint32_t q = t->adj_start[u]; q < t->adj_start[u + 1]; q++) {
                uint32_t v = t->adj_tri[q];
                double nd = d + j->w[q];
                if (nd <= j->radius && ws->dist[v] >= 0 && nd < ws->dist[v]) {
                    ws->dist[v] = nd;
                    if (!ps_heap_push(&ws->heap, v, nd))
                        ws->oom = 1;
                }
            }
        }
        for (size_t i = 0; i < nv; i++)
            ws->dist[ws->visited[i]] = INFINITY;
        for (size_t i = 0; i < ws->heap.size; i++) /* queued, never settled */
            ws->dist[ws->heap.node[i]] = INFINITY;
        for (size_t k = 0; k < dim; k++)
            j->out[f * dim + k] = wsum > 0 ? ws->acc[k] / wsum : j->val[f * dim + k];
    }
}

int ps_disc_average(const ps_shape *s, double radius, int threads, const double *val, size_t dim, double *out,
                    ps_error *err)
{
    size_t nt = s->topo.nt;
    if (threads < 1)
        threads = 1;
    if (!(radius > 0)) { /* each disc is its triangle alone */
        memcpy(out, val, nt * dim * sizeof *out);
        return PS_OK;
    }
    double *w = NULL;
    int rc = ps_dual_weights(s, &w, err);
    if (rc)
        return rc;
    double sigma = radius / 2;
    disc_job j = {s, w, val, dim, radius, 1 / (2 * sigma * sigma), out,
                  calloc((size_t)threads, sizeof(disc_ws))};
    int ok = j.ws != NULL;
    for (int i = 0; ok && i < threads; i++) {
        disc_ws *ws = &j.ws[i];
        ws->dist = malloc((nt + 1) * sizeof *ws->dist);
        ws->visited = malloc((PS_DISC_MAX_FACES + 1) * sizeof *ws->visited);
        ws->acc = malloc((dim + 1) * sizeof *ws->acc);
        ok = ws->dist && ws->visited && ws->acc && ps_heap_init(&ws->heap, 64);
        for (size_t f = 0; ok && f < nt; f++)
            ws->dist[f] = INFINITY;
    }
    if (ok)
        ps_parallel_for(threads, nt, 256, disc_range, &j);
    for (int i = 0; ok && i < threads; i++)
        ok = !j.ws[i].oom;
    for (int i = 0; j.ws && i < threads; i++)
        free(j.ws[i].dist), free(j.ws[i].visited), free(j.ws[i].acc), ps_heap_free(&j.ws[i].heap);
    free(j.ws), free(w);
    return ok ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory averaging over discs of %zu triangles", nt);
}
