/* marching_tets.c — grid sampling (parallel over z-slabs), then a serial sweep over cubes so triangle and
 * vertex order are fixed. Surface vertices live on tetrahedron edges and are shared through a hash map
 * keyed by the edge's two grid vertices. */
#include "marching_tets.h"
#include "../parallel.h"
#include "../vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct grid {
    size_t nx, ny, nz;
    double lo[3], h;
    double *val;
    ps_field_fn f;
    const void *ctx;
} grid;

static void sample_slabs(void *ctx, size_t begin, size_t end, int worker)
{
    (void)worker;
    grid *g = ctx;
    double eps = 1e-3 * g->h;
    for (size_t k = begin; k < end; k++)
        for (size_t j = 0; j < g->ny; j++)
            for (size_t i = 0; i < g->nx; i++) {
                double p[3] = {g->lo[0] + (double)i * g->h, g->lo[1] + (double)j * g->h, g->lo[2] + (double)k * g->h};
                double v = g->f(g->ctx, p);
                if (fabs(v) < eps)
                    v = v < 0 ? -eps : eps;
                g->val[(k * g->ny + j) * g->nx + i] = v;
            }
}

typedef struct emap {
    uint64_t *key;
    uint32_t *val;
    size_t cap, n;
} emap;

static int emap_grow(emap *m)
{
    size_t cap = m->cap ? m->cap * 2 : 1 << 16;
    uint64_t *k = malloc(cap * sizeof *k);
    uint32_t *v = malloc(cap * sizeof *v);
    if (!k || !v) {
        free(k), free(v);
        return 0;
    }
    memset(k, 0xFF, cap * sizeof *k);
    for (size_t i = 0; i < m->cap; i++) {
        if (m->key[i] == UINT64_MAX)
            continue;
        size_t s = (size_t)(m->key[i] * 0x9E3779B97F4A7C15ull >> 20) & (cap - 1);
        while (k[s] != UINT64_MAX)
            s = (s + 1) & (cap - 1);
        k[s] = m->key[i];
        v[s] = m->val[i];
    }
    free(m->key), free(m->val);
    m->key = k, m->val = v, m->cap = cap;
    return 1;
}

/* Returns the slot for key (inserting it with value UINT32_MAX if new), or NULL when out of memory. */
static uint32_t *emap_slot(emap *m, uint64_t key)
{
    if (2 * (m->n + 1) > m->cap && !emap_grow(m))
        return NULL;
    size_t s = (size_t)(key * 0x9E3779B97F4A7C15ull >> 20) & (m->cap - 1);
    while (m->key[s] != UINT64_MAX && m->key[s] != key)
        s = (s + 1) & (m->cap - 1);
    if (m->key[s] == UINT64_MAX) {
        m->key[s] = key;
        m->val[s] = UINT32_MAX;
        m->n++;
    }
    return &m->val[s];
}

typedef struct build {
    grid *g;
    emap map;
    double *v;
    size_t nv, vcap;
    uint32_t *t;
    size_t nt, tcap;
    int oom;
} build;

static void gpos(const grid *g, size_t id, double p[3])
{
    size_t i = id % g->nx, j = id / g->nx % g->ny, k = id / (g->nx * g->ny);
    p[0] = g->lo[0] + (double)i * g->h;
    p[1] = g->lo[1] + (double)j * g->h;
    p[2] = g->lo[2] + (double)k * g->h;
}

static uint32_t edge_vertex(build *b, size_t ia, size_t ib)
{
    size_t lo = ia < ib ? ia : ib, hi = ia < ib ? ib : ia;
    uint32_t *slot = emap_slot(&b->map, (uint64_t)lo << 32 | hi);
    if (!slot) {
        b->oom = 1;
        return 0;
    }
    if (*slot != UINT32_MAX)
        return *slot;
    if (b->nv == b->vcap) {
        size_t c = b->vcap ? 2 * b->vcap : 4096;
        double *nv = realloc(b->v, 3 * c * sizeof *nv);
        if (!nv) {
            b->oom = 1;
            return 0;
        }
        b->v = nv, b->vcap = c;
    }
    double pa[3], pb[3], fa = b->g->val[lo], fb = b->g->val[hi];
    gpos(b->g, lo, pa);
    gpos(b->g, hi, pb);
    double s = fa / (fa - fb);
    for (int k = 0; k < 3; k++)
        b->v[3 * b->nv + k] = pa[k] + s * (pb[k] - pa[k]);
    *slot = (uint32_t)b->nv;
    return (uint32_t)b->nv++;
}

static void emit(build *b, uint32_t x, uint32_t y, uint32_t z, const double *dir)
{
    if (b->nt == b->tcap) {
        size_t c = b->tcap ? 2 * b->tcap : 8192;
        uint32_t *nt = realloc(b->t, 3 * c * sizeof *nt);
        if (!nt) {
            b->oom = 1;
            return;
        }
        b->t = nt, b->tcap = c;
    }
    double e1[3], e2[3], n[3];
    v3_sub(b->v + 3 * (size_t)y, b->v + 3 * (size_t)x, e1);
    v3_sub(b->v + 3 * (size_t)z, b->v + 3 * (size_t)x, e2);
    v3_cross(e1, e2, n);
    uint32_t *t = b->t + 3 * b->nt++;
    t[0] = x;
    if (v3_dot(n, dir) >= 0)
        t[1] = y, t[2] = z;
    else
        t[1] = z, t[2] = y;
}

/* One tetrahedron: vertex ids and values; emits 0, 1 or 2 triangles facing the positive side. */
static void tet(build *b, const size_t id[4])
{
    int in[4], nin = 0, ii[4], oo[4], nout = 0;
    for (int k = 0; k < 4; k++) {
        in[k] = b->g->val[id[k]] < 0;
        if (in[k])
            ii[nin++] = k;
        else
            oo[nout++] = k;
    }
    if (nin == 0 || nin == 4)
        return;
    double cin[3] = {0, 0, 0}, cout[3] = {0, 0, 0}, p[3], dir[3];
    for (int k = 0; k < 4; k++) {
        gpos(b->g, id[k], p);
        for (int c = 0; c < 3; c++) {
            if (in[k])
                cin[c] += p[c] / nin;
            else
                cout[c] += p[c] / nout;
        }
    }
    v3_sub(cout, cin, dir);
    if (nin == 1 || nin == 3) {
        const int *one = nin == 1 ? ii : oo, *rest = nin == 1 ? oo : ii;
        uint32_t a = edge_vertex(b, id[one[0]], id[rest[0]]);
        uint32_t c = edge_vertex(b, id[one[0]], id[rest[1]]);
        uint32_t d = edge_vertex(b, id[one[0]], id[rest[2]]);
        if (!b->oom)
            emit(b, a, c, d, dir);
        return;
    }
    /* two in, two out: the quad i0o0, i0o1, i1o1, i1o0 */
    uint32_t q0 = edge_vertex(b, id[ii[0]], id[oo[0]]);
    uint32_t q1 = edge_vertex(b, id[ii[0]], id[oo[1]]);
    uint32_t q2 = edge_vertex(b, id[ii[1]], id[oo[1]]);
    uint32_t q3 = edge_vertex(b, id[ii[1]], id[oo[0]]);
    if (b->oom)
        return;
    emit(b, q0, q1, q2, dir);
    emit(b, q0, q2, q3, dir);
}

int ps_marching_tets(ps_field_fn f, const void *ctx, const double lo[3], const double hi[3], double h, int threads,
                     ps_mesh *out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(h > 0))
        return ps_fail(err, PS_EUSAGE, "grid spacing must be positive");
    grid g = {.h = h, .f = f, .ctx = ctx};
    size_t n[3];
    for (int k = 0; k < 3; k++) {
        g.lo[k] = lo[k] - h;
        double cells = ceil((hi[k] - lo[k]) / h) + 2;
        if (!(cells < 4096))
            return ps_fail(err, PS_EUSAGE, "grid too fine (%g cells along an axis)", cells);
        n[k] = (size_t)cells + 1;
    }
    g.nx = n[0], g.ny = n[1], g.nz = n[2];
    if (g.nx * g.ny * g.nz > ((size_t)1 << 31))
        return ps_fail(err, PS_EUSAGE, "grid of %zu samples is too large", g.nx * g.ny * g.nz);
    g.val = malloc(g.nx * g.ny * g.nz * sizeof *g.val);
    if (!g.val)
        return ps_fail(err, PS_EFAIL, "out of memory for a %zux%zux%zu grid", g.nx, g.ny, g.nz);
    ps_parallel_for(threads, g.nz, 1, sample_slabs, &g);
    /* Kuhn split: six tetrahedra sharing the diagonal 0-6 (cube corners numbered as bits x, y, z) */
    static const int kt[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
    build b = {.g = &g};
    for (size_t k = 0; k + 1 < g.nz && !b.oom; k++)
        for (size_t j = 0; j + 1 < g.ny; j++)
            for (size_t i = 0; i + 1 < g.nx; i++) {
                size_t base = (k * g.ny + j) * g.nx + i, corner[8];
                int any_in = 0, any_out = 0;
                for (int c = 0; c < 8; c++) {
                    corner[c] = base + (size_t)(c & 1) + (size_t)(c >> 1 & 1) * g.nx + (size_t)(c >> 2 & 1) * g.nx * g.ny;
                    if (g.val[corner[c]] < 0)
                        any_in = 1;
                    else
                        any_out = 1;
                }
                if (!any_in || !any_out)
                    continue;
                for (int t = 0; t < 6; t++) {
                    size_t id[4] = {corner[kt[t][0]], corner[kt[t][1]], corner[kt[t][2]], corner[kt[t][3]]};
                    tet(&b, id);
                }
            }
    free(g.val);
    free(b.map.key), free(b.map.val);
    if (b.oom) {
        free(b.v), free(b.t);
        return ps_fail(err, PS_EFAIL, "out of memory polygonising");
    }
    if (b.nt == 0) {
        free(b.v), free(b.t);
        return ps_fail(err, PS_EINPUT, "the implicit surface is empty in the given box");
    }
    out->v = b.v, out->nv = b.nv, out->tri = b.t, out->nt = b.nt, out->nf = b.nt;
    out->tri_face = malloc(b.nt * sizeof *out->tri_face);
    if (!out->tri_face) {
        ps_mesh_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t t = 0; t < b.nt; t++)
        out->tri_face[t] = (uint32_t)t;
    return PS_OK;
}
