/* disc_average.c — see disc_average.h. Each disc is a Dijkstra cut off at the radius (near()), so the cost
 * is the disc's size per triangle, and each worker resets only what its disc touched; on a fine mesh the
 * discs are taken at centres only, and the same search spreads them to the triangles around. */
#include "disc_average.h"
#include "dual_dijkstra.h"
#include "parallel.h"

#include <math.h>
#include <stdint.h>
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
    double *out;      /* row i for the i-th disc */
    disc_ws *ws;
    const uint32_t *centre; /* the triangles whose discs are taken, or NULL: every triangle, in order */
    size_t cap;       /* triangles a disc may hold */
} disc_job;

/* The triangles within `reach` of src along the dual graph, nearest first and at most cap of them, each
 * passed to fn with its distance (a Dijkstra cut off there, lazy deletion as in dual_dijkstra.c). dist[]
 * is INFINITY everywhere on entry and on return; seen[] holds up to cap triangles. Returns 0 when the
 * heap could not grow (the search is then partial). */
static int near(const ps_topology *t, const double *w, uint32_t src, double reach, size_t cap, double *dist,
                uint32_t *seen, ps_heap *h, void (*fn)(void *, uint32_t, double), void *ctx)
{
    size_t ns = 0;
    int ok = 1;
    h->size = 0;
    dist[src] = 0;
    ok &= ps_heap_push(h, src, 0);
    while (h->size && ns < cap) {
        uint32_t u;
        double d;
        ps_heap_pop(h, &u, &d);
        if (d > dist[u])
            continue; /* stale, or settled already (negative) */
        seen[ns++] = u;
        dist[u] = -1 - d;
        fn(ctx, u, d);
        for (uint32_t q = t->adj_start[u]; q < t->adj_start[u + 1]; q++) {
            uint32_t v = t->adj_tri[q];
            double nd = d + w[q];
            if (nd <= reach && dist[v] >= 0 && nd < dist[v])
                dist[v] = nd, ok &= ps_heap_push(h, v, nd);
        }
    }
    for (size_t i = 0; i < ns; i++)
        dist[seen[i]] = INFINITY;
    for (size_t i = 0; i < h->size; i++) /* queued, never settled (the cap stopped the search) */
        dist[h->node[i]] = INFINITY;
    return ok;
}

typedef struct disc_sum {
    const double *area, *val;
    size_t dim;
    double inv2s2, wsum, *acc;
} disc_sum;

static void add_to_disc(void *ctx, uint32_t u, double d)
{
    disc_sum *a = ctx;
    double wt = a->area[u] * exp(-d * d * a->inv2s2);
    if (wt > 0) { /* a degenerate triangle's value may be anything: it has no weight */
        a->wsum += wt;
        for (size_t k = 0; k < a->dim; k++)
            a->acc[k] += wt * a->val[(size_t)u * a->dim + k];
    }
}

static void disc_range(void *ctx, size_t b, size_t e, int worker)
{
    disc_job *j = ctx;
    disc_ws *ws = &j->ws[worker];
    size_t dim = j->dim;
    for (size_t i = b; i < e; i++) {
        size_t f = j->centre ? j->centre[i] : i;
        disc_sum a = {j->s->geom.area, j->val, dim, j->inv2s2, 0, ws->acc};
        for (size_t k = 0; k < dim; k++)
            ws->acc[k] = 0;
        if (!near(&j->s->topo, j->w, (uint32_t)f, j->radius, j->cap, ws->dist, ws->visited, &ws->heap, add_to_disc, &a))
            ws->oom = 1;
        for (size_t k = 0; k < dim; k++)
            j->out[i * dim + k] = a.wsum > 0 ? ws->acc[k] / a.wsum : j->val[f * dim + k];
    }
}

static void mark_covered(void *ctx, uint32_t u, double d)
{
    (void)d;
    ((unsigned char *)ctx)[u] = 1;
}

typedef struct blend_ctx {
    const double *cval; /* this centre's average, dim */
    size_t dim;
    double inv2s2;
    double *acc, *wsum; /* per triangle: dim, 1 */
} blend_ctx;

static void blend(void *ctx, uint32_t u, double d)
{
    blend_ctx *b = ctx;
    double wt = exp(-d * d * b->inv2s2);
    b->wsum[u] += wt;
    for (size_t k = 0; k < b->dim; k++)
        b->acc[(size_t)u * b->dim + k] += wt * b->cval[k];
}

static void ws_free(disc_ws *ws, int threads)
{
    for (int i = 0; ws && i < threads; i++)
        free(ws[i].dist), free(ws[i].visited), free(ws[i].acc), ps_heap_free(&ws[i].heap);
    free(ws);
}

/* One workspace per thread, for discs of up to cap triangles; NULL without memory. */
static disc_ws *ws_new(int threads, size_t nt, size_t dim, size_t cap)
{
    disc_ws *ws = calloc((size_t)threads, sizeof *ws);
    int ok = ws != NULL;
    for (int i = 0; ok && i < threads; i++) {
        ws[i].dist = malloc((nt + 1) * sizeof *ws[i].dist);
        ws[i].visited = malloc((cap + 1) * sizeof *ws[i].visited);
        ws[i].acc = malloc((dim + 1) * sizeof *ws[i].acc);
        ok = ws[i].dist && ws[i].visited && ws[i].acc && ps_heap_init(&ws[i].heap, 64);
        for (size_t f = 0; ok && f < nt; f++)
            ws[i].dist[f] = INFINITY;
    }
    if (!ok)
        ws_free(ws, threads), ws = NULL;
    return ws;
}

static int run_discs(disc_job *j, int threads, size_t n)
{
    if (!j->ws)
        return 0;
    ps_parallel_for(threads, n, 256, disc_range, j);
    int ok = 1;
    for (int i = 0; i < threads; i++)
        ok &= !j->ws[i].oom;
    return ok;
}

int ps_disc_average_sampled(const ps_shape *s, double radius, double spacing, int threads, const double *val,
                            size_t dim, double *out, ps_error *err)
{
    size_t nt = s->topo.nt;
    if (threads < 1)
        threads = 1;
    if (!(radius > 0) || !(spacing > 0)) {
        memcpy(out, val, nt * dim * sizeof *out);
        return PS_OK;
    }
    double *w = NULL;
    int rc = ps_dual_weights(s, &w, err);
    if (rc)
        return rc;
    double *dist = malloc((nt + 1) * sizeof *dist), *acc = calloc(nt * dim + 1, sizeof *acc);
    double *wsum = calloc(nt + 1, sizeof *wsum), *cval = NULL;
    uint32_t *seen = malloc((nt + 1) * sizeof *seen), *centre = malloc((nt + 1) * sizeof *centre);
    unsigned char *covered = calloc(nt + 1, 1);
    ps_heap h = {0};
    int ok = dist && acc && wsum && seen && centre && covered && ps_heap_init(&h, 64);
    for (size_t f = 0; ok && f < nt; f++)
        dist[f] = INFINITY;
    /* centres: in triangle order, each triangle not yet within `spacing` of one becomes one, so every
     * triangle is that close to a centre and no two centres are */
    size_t nc = 0;
    for (size_t f = 0; ok && f < nt; f++)
        if (!covered[f]) {
            centre[nc++] = (uint32_t)f;
            ok = near(&s->topo, w, (uint32_t)f, spacing, SIZE_MAX, dist, seen, &h, mark_covered, covered);
        }
    /* each centre's disc average, exactly (its disc whole: up to PS_DISC_MAX_FACES_SAMPLED triangles) */
    if (ok)
        ok = (cval = malloc((nc * dim + 1) * sizeof *cval)) != NULL;
    if (ok) {
        double sigma = radius / 2;
        disc_job j = {s, w, val, dim, radius, 1 / (2 * sigma * sigma), cval,
                      ws_new(threads, nt, dim, PS_DISC_MAX_FACES_SAMPLED), centre, PS_DISC_MAX_FACES_SAMPLED};
        ok = run_discs(&j, threads, nc);
        ws_free(j.ws, threads);
    }
    /* each triangle: the centres within 2 spacing, Gaussian-weighted (sigma = spacing); in centre order,
     * on one thread, so the sums are the same for any thread count */
    double inv = 1 / (2 * spacing * spacing);
    for (size_t c = 0; ok && c < nc; c++) {
        blend_ctx b = {cval + c * dim, dim, inv, acc, wsum};
        ok = near(&s->topo, w, centre[c], 2 * spacing, SIZE_MAX, dist, seen, &h, blend, &b);
    }
    for (size_t f = 0; ok && f < nt; f++)
        for (size_t k = 0; k < dim; k++)
            out[f * dim + k] = wsum[f] > 0 ? acc[f * dim + k] / wsum[f] : val[f * dim + k];
    free(w), free(dist), free(acc), free(wsum), free(cval), free(seen), free(centre), free(covered);
    ps_heap_free(&h);
    return ok ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory averaging over discs of %zu triangles", nt);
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
    /* a fine mesh's discs hold many triangles: one exact disc a triangle would cost their count per
     * triangle, so discs are taken at centres and blended instead (ps_disc_average_sampled) */
    double area = s->geom.total_area;
    if (area > 0 && (double)nt * M_PI * radius * radius / area > PS_DISC_EXACT_MAX)
        return ps_disc_average_sampled(s, radius, radius / PS_DISC_SPACING_DIV, threads, val, dim, out, err);
    double *w = NULL;
    int rc = ps_dual_weights(s, &w, err);
    if (rc)
        return rc;
    double sigma = radius / 2;
    disc_job j = {s, w, val, dim, radius, 1 / (2 * sigma * sigma), out, ws_new(threads, nt, dim, PS_DISC_MAX_FACES),
                  NULL, PS_DISC_MAX_FACES};
    int ok = run_discs(&j, threads, nt);
    ws_free(j.ws, threads);
    free(w);
    return ok ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory averaging over discs of %zu triangles", nt);
}
