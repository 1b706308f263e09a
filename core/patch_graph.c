/* patch_graph.c — patch features, areas and borders from one pass over the dual graph. */
#include "patch_graph.h"
#include "overseg.h"
#include "radix_sort.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double ps_crease_cost(double turn)
{
    double w = turn < 0 ? 1.0 : 0.1, x = w * fabs(turn) / M_PI;
    if (x < 1e-3)
        x = 1e-3; /* a flat edge costs -log(1e-3) = 6.9, not infinity */
    return x >= 1 ? 0 : -log(x);
}

void ps_patch_graph_free(ps_patch_graph *g)
{
    if (!g)
        return;
    free(g->patch), free(g->feat), free(g->ctx), free(g->area), free(g->edge), free(g->border), free(g->smooth);
    memset(g, 0, sizeof *g);
}

int ps_patch_graph_build(const ps_shape *s, const double *tf, size_t dim, size_t npatch, ps_patch_rep rep,
                         ps_patch_graph *g, ps_error *err)
{
    size_t nt = s->mesh.nt, np = 0;
    uint32_t *patch = malloc((nt + 1) * sizeof *patch);
    if (!patch) {
        memset(g, 0, sizeof *g);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    int rc = ps_overseg(s, npatch, patch, &np, err);
    if (rc) {
        free(patch);
        memset(g, 0, sizeof *g);
        return rc;
    }
    return ps_patch_graph_from_patches(s, tf, dim, patch, np, rep, g, err);
}

int ps_patch_graph_from_patches(const ps_shape *s, const double *tf, size_t dim, uint32_t *patch, size_t np,
                                ps_patch_rep rep, ps_patch_graph *g, ps_error *err)
{
    memset(g, 0, sizeof *g);
    size_t nt = s->mesh.nt;
    g->patch = patch;
    g->np = np;
    for (size_t t = 0; t < nt; t++)
        if (patch[t] >= np) {
            ps_patch_graph_free(g);
            return ps_fail(err, PS_EINPUT, "triangle %zu is in patch %u of %zu", t, patch[t], np);
        }
    g->dim = dim;
    g->feat = calloc(np * dim + 1, sizeof *g->feat);
    g->area = calloc(np + 1, sizeof *g->area);
    double *best = malloc((np + 1) * sizeof *best);
    size_t na = s->topo.adj_start[nt];
    ps_keyval *kv = malloc((na + 1) * sizeof *kv), *tmp = malloc((na + 1) * sizeof *tmp);
    if (!g->feat || !g->area || !best || !kv || !tmp) {
        free(best), free(kv), free(tmp);
        ps_patch_graph_free(g);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    /* area-weighted mean feature per patch */
    for (size_t t = 0; t < nt; t++) {
        uint32_t p = g->patch[t];
        double a = s->geom.area[t] > 0 ? s->geom.area[t] : 1e-30;
        g->area[p] += a;
        for (size_t d = 0; d < dim; d++)
            g->feat[p * dim + d] += a * tf[t * dim + d];
    }
    for (size_t p = 0; p < np; p++)
        for (size_t d = 0; d < dim; d++)
            g->feat[p * dim + d] /= g->area[p];
    if (rep == PS_REP_CLOSEST_TO_MEAN) { /* the paper's choice: the face nearest that mean */
        double *pick = malloc((np * dim + 1) * sizeof *pick);
        if (pick) {
            for (size_t p = 0; p < np; p++)
                best[p] = INFINITY;
            for (size_t t = 0; t < nt; t++) {
                uint32_t p = g->patch[t];
                double d2 = 0;
                for (size_t d = 0; d < dim; d++)
                    d2 += (tf[t * dim + d] - g->feat[p * dim + d]) * (tf[t * dim + d] - g->feat[p * dim + d]);
                if (d2 < best[p]) {
                    best[p] = d2;
                    memcpy(pick + p * dim, tf + t * dim, dim * sizeof *pick);
                }
            }
            memcpy(g->feat, pick, np * dim * sizeof *pick);
            free(pick);
        }
    }
    double total = 0;
    for (size_t p = 0; p < np; p++)
        total += g->area[p];
    for (size_t p = 0; p < np; p++)
        g->area[p] *= (double)np / total;
    /* borders: each dual edge between patches, grouped by patch pair */
    size_t nk = 0;
    for (size_t t = 0; t < nt; t++)
        for (uint32_t j = s->topo.adj_start[t]; j < s->topo.adj_start[t + 1]; j++) {
            uint32_t u = s->topo.adj_tri[j];
            uint32_t a = g->patch[t], b = g->patch[u];
            if (a < b) /* each mesh edge once: from the lower patch's side */
                kv[nk].key = (uint64_t)a << 32 | b, kv[nk].val = j, nk++;
        }
    ps_radix_sort(kv, tmp, nk, 64);
    size_t ne = 0;
    for (size_t i = 0; i < nk; i++)
        ne += i == 0 || kv[i].key != kv[i - 1].key;
    g->ne = ne;
    g->edge = malloc((2 * ne + 1) * sizeof *g->edge);
    g->border = calloc(ne + 1, sizeof *g->border);
    g->smooth = calloc(ne + 1, sizeof *g->smooth);
    if (!g->edge || !g->border || !g->smooth) {
        free(best), free(kv), free(tmp);
        ps_patch_graph_free(g);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    size_t e = (size_t)-1;
    for (size_t i = 0; i < nk; i++) {
        if (i == 0 || kv[i].key != kv[i - 1].key) {
            e++;
            g->edge[2 * e] = (uint32_t)(kv[i].key >> 32), g->edge[2 * e + 1] = (uint32_t)kv[i].key;
        }
        uint32_t j = kv[i].val, me = s->topo.adj_edge[j];
        double len = v3_dist(s->mesh.v + 3 * (size_t)s->topo.edge_v[2 * me], s->mesh.v + 3 * (size_t)s->topo.edge_v[2 * me + 1]);
        g->border[e] += len;
        g->smooth[e] += len * ps_crease_cost(s->geom.dihedral[j]);
    }
    double mb = 0;
    for (size_t k = 0; k < ne; k++) {
        g->smooth[k] /= g->border[k] > 0 ? g->border[k] : 1;
        mb += g->border[k];
    }
    mb /= (double)(ne ? ne : 1);
    for (size_t k = 0; k < ne; k++)
        g->border[k] /= mb > 0 ? mb : 1;
    g->ctx = calloc(np * dim + 1, sizeof *g->ctx);
    double *wsum = calloc(np + 1, sizeof *wsum);
    if (!g->ctx || !wsum) {
        free(wsum), free(best), free(kv), free(tmp);
        ps_patch_graph_free(g);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t k = 0; k < ne; k++)
        for (int side = 0; side < 2; side++) {
            uint32_t a = g->edge[2 * k + side], b = g->edge[2 * k + 1 - side];
            wsum[a] += g->border[k];
            for (size_t d = 0; d < dim; d++)
                g->ctx[a * dim + d] += g->border[k] * g->feat[b * dim + d];
        }
    for (size_t q = 0; q < np; q++)
        for (size_t d = 0; d < dim; d++) /* an isolated patch is its own context */
            g->ctx[q * dim + d] = wsum[q] > 0 ? g->ctx[q * dim + d] / wsum[q] : g->feat[q * dim + d];
    free(wsum);
    free(best), free(kv), free(tmp);
    return PS_OK;
}
