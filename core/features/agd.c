/* agd.c — sources by farthest-point sampling (each step an "improve" Dijkstra that only walks where the new
 * source is nearer, so the whole sampling costs little more than one full pass), then one full Dijkstra
 * per source. Sources are summed in fixed groups of 8, in source order, so the sum is bit-identical for
 * any thread count. */
#include "agd.h"
#include "../dual_dijkstra.h"
#include "../parallel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define GROUP 8

int ps_agd_sources(const ps_shape *s, const double *w, int k, uint32_t *src, size_t cap, size_t *nout, double *cell_area,
                   ps_error *err)
{
    size_t nt = s->mesh.nt;
    double *mind = malloc((nt + 1) * sizeof *mind);
    uint32_t *owner = malloc((nt + 1) * sizeof *owner);
    ps_heap h;
    if (!mind || !owner || !ps_heap_init(&h, s->topo.adj_start[nt] + 1)) {
        free(mind), free(owner);
        return ps_fail(err, PS_EFAIL, "out of memory for AGD sources");
    }
    for (size_t i = 0; i < nt; i++)
        mind[i] = INFINITY, owner[i] = UINT32_MAX;
    /* Start from the triangle farthest from triangle 0 (a diameter end), as farthest-point sampling
     * usually does, so the first source does not depend on the file's face order more than necessary. */
    ps_dual_dijkstra_improve(&s->topo, w, 0, mind, owner, &h);
    uint32_t first = 0;
    for (size_t i = 0; i < nt; i++)
        if (isfinite(mind[i]) && mind[i] > mind[first])
            first = (uint32_t)i;
    for (size_t i = 0; i < nt; i++)
        mind[i] = INFINITY, owner[i] = UINT32_MAX;
    size_t n = 0;
    uint32_t next = first;
    while (n < cap) {
        src[n++] = next;
        ps_dual_dijkstra_improve(&s->topo, w, next, mind, owner, &h);
        /* next: an unreached component first (infinite distance), then the farthest triangle */
        size_t best = 0;
        for (size_t i = 1; i < nt; i++)
            if (mind[i] > mind[best])
                best = i;
        if (mind[best] == 0.0 || (n >= (size_t)k && isfinite(mind[best])))
            break;
        next = (uint32_t)best;
    }
    if (cell_area) {
        for (size_t i = 0; i < n; i++)
            cell_area[i] = 0;
        /* owner holds a triangle index; map it to its source slot */
        uint32_t *slot = malloc((nt + 1) * sizeof *slot);
        if (slot) {
            for (size_t i = 0; i < n; i++)
                slot[src[i]] = (uint32_t)i;
            for (size_t i = 0; i < nt; i++)
                if (owner[i] != UINT32_MAX)
                    cell_area[slot[owner[i]]] += s->geom.area[i];
            free(slot);
        }
    }
    *nout = n;
    free(mind), free(owner);
    ps_heap_free(&h);
    return PS_OK;
}

typedef struct agd_job {
    const ps_shape *s;
    const double *w;
    const uint32_t *src;
    const double *weight; /* per source: cell area (approximate) or triangle area (exact) */
    size_t nsrc;
    double *acc; /* one nt row per group */
    int oom;
} agd_job;

static void agd_groups(void *ctx, size_t begin, size_t end, int worker)
{
    (void)worker;
    agd_job *j = ctx;
    size_t nt = j->s->mesh.nt;
    double *dist = malloc((nt + 1) * sizeof *dist);
    uint32_t *vis = malloc((nt + 1) * sizeof *vis);
    ps_heap h;
    if (!dist || !vis || !ps_heap_init(&h, j->s->topo.adj_start[nt] + 1)) {
        free(dist), free(vis);
        j->oom = 1;
        return;
    }
    for (size_t i = 0; i < nt; i++)
        dist[i] = INFINITY;
    for (size_t g = begin; g < end; g++) {
        double *acc = j->acc + g * nt;
        memset(acc, 0, nt * sizeof *acc);
        for (size_t k = g * GROUP; k < (g + 1) * GROUP && k < j->nsrc; k++) {
            size_t nv = ps_dual_dijkstra(&j->s->topo, j->w, j->src[k], dist, vis, &h);
            if (nv == 0)
                j->oom = 1;
            for (size_t i = 0; i < nv; i++) {
                acc[vis[i]] += j->weight[k] * dist[vis[i]];
                dist[vis[i]] = INFINITY;
            }
        }
    }
    free(dist), free(vis);
    ps_heap_free(&h);
}

/* Runs the weighted sum over sources and divides by each triangle's component area. */
static int agd_sum(const ps_shape *s, const double *w, const uint32_t *src, const double *weight, size_t nsrc, int threads,
                   double *out, ps_error *err)
{
    size_t nt = s->mesh.nt, ngroups = (nsrc + GROUP - 1) / GROUP;
    agd_job j = {s, w, src, weight, nsrc, malloc((ngroups * nt + 1) * sizeof(double)), 0};
    double *carea = calloc(s->topo.ncomp + 1, sizeof *carea);
    if (!j.acc || !carea) {
        free(j.acc), free(carea);
        return ps_fail(err, PS_EFAIL, "out of memory for AGD (%zu sources)", nsrc);
    }
    ps_parallel_for(threads, ngroups, 1, agd_groups, &j);
    if (j.oom) {
        free(j.acc), free(carea);
        return ps_fail(err, PS_EFAIL, "out of memory during AGD");
    }
    for (size_t i = 0; i < nt; i++)
        carea[s->topo.comp[i]] += s->geom.area[i];
    for (size_t i = 0; i < nt; i++) {
        double sum = 0;
        for (size_t g = 0; g < ngroups; g++)
            sum += j.acc[g * nt + i];
        double a = carea[s->topo.comp[i]];
        out[i] = a > 0 ? sum / a : 0.0;
    }
    free(j.acc), free(carea);
    return PS_OK;
}

int ps_agd_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err)
{
    size_t nt = s->mesh.nt;
    if (p->agd_sources < 1)
        return ps_fail(err, PS_EUSAGE, "AGD needs at least one source (got %d)", p->agd_sources);
    double *w;
    int rc = ps_dual_weights(s, &w, err);
    if (rc)
        return rc;
    size_t cap = (size_t)p->agd_sources + s->topo.ncomp;
    if (cap > nt)
        cap = nt;
    uint32_t *src = malloc((cap + 1) * sizeof *src);
    double *cell = malloc((cap + 1) * sizeof *cell);
    size_t n = 0;
    if (!src || !cell)
        rc = ps_fail(err, PS_EFAIL, "out of memory for AGD sources");
    if (!rc)
        rc = ps_agd_sources(s, w, p->agd_sources, src, cap, &n, cell, err);
    if (!rc)
        rc = agd_sum(s, w, src, cell, n, p->threads, raw, err);
    free(src), free(cell), free(w);
    return rc;
}

int ps_agd_exact(const ps_shape *s, int threads, double *out, ps_error *err)
{
    size_t nt = s->mesh.nt;
    double *w;
    int rc = ps_dual_weights(s, &w, err);
    if (rc)
        return rc;
    uint32_t *src = malloc((nt + 1) * sizeof *src);
    if (!src) {
        free(w);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t i = 0; i < nt; i++)
        src[i] = (uint32_t)i;
    /* by symmetry of distances, summing area-weighted distances from every source gives each target's
     * all-pairs sum; group memory is nt/8 rows of nt, fine for the few-thousand-face meshes this is for */
    rc = agd_sum(s, w, src, s->geom.area, nt, threads, out, err);
    free(src), free(w);
    return rc;
}
