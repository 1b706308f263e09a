/* features.c — the descriptor table and the generic parts: filling degenerate triangles from their
 * neighbours and aggregating triangles back to the file's faces. */
#include "features.h"
#include "agd.h"
#include "gc.h"
#include "sdf.h"
#include "tube.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const ps_descriptor ps_descriptors[] = {
    {"agd", "average geodesic distance to the surface (farthest-point sources, dual graph)", ps_agd_compute,
     ps_normalize_minmax, NULL, 0, -1},
    {"sdf", "shape diameter function (Embree rays in a cone about the inward normal)", ps_sdf_compute,
     ps_sdf_normalize, ps_sdf_pair_compute, PS_DESC_ANISO, -1},
    {"gc", "Gaussian curvature (angle defect over mixed Voronoi area)", ps_gc_compute, ps_gc_normalize,
     ps_gc_pair_compute, PS_DESC_TUBE, -1},
    {"aniso", "anisotropy of the SDF rays' thickness about the normal: a tube's, a slab's or a ball's",
     ps_sdf_aniso_compute, ps_aniso_normalize, NULL, 0, -1},
    {"tube", "mean curvature times SDF: about 1 on a tube, 0 on a slab, whatever their thickness",
     ps_mean_curvature_compute, ps_tube_normalize, NULL, 0, PS_DESC_SDF},
};
_Static_assert(sizeof ps_descriptors / sizeof ps_descriptors[0] == PS_N_DESCRIPTORS, "one entry per descriptor");
const size_t ps_n_descriptors = sizeof ps_descriptors / sizeof ps_descriptors[0];

void ps_feature_params_default(ps_feature_params *p)
{
    p->threads = 1;
    p->raw = 0;
    p->sdf_cone_deg = 120.0;
    p->sdf_rays = 30;
    p->agd_sources = 64;
    p->sdf_clip = 0;
    p->gc_scale = 0;
}

/* Triangles the dual graph cannot reach (collapsed ones, isolated slivers) take the mean of the valid
 * triangles around their vertices; failing that, 0. */
static void fill_by_vertices(const ps_shape *s, double *vals, unsigned char *valid, const uint32_t *todo, size_t n)
{
    size_t nv = s->mesh.nv;
    double *sum = calloc(nv + 1, sizeof *sum);
    unsigned *cnt = calloc(nv + 1, sizeof *cnt);
    for (size_t k = 0; k < n; k++)
        vals[todo[k]] = 0.0;
    if (!sum || !cnt) {
        free(sum), free(cnt);
        return;
    }
    for (size_t t = 0; t < s->mesh.nt; t++)
        if (valid[t] == 1)
            for (int c = 0; c < 3; c++) {
                sum[s->mesh.tri[3 * t + c]] += vals[t];
                cnt[s->mesh.tri[3 * t + c]]++;
            }
    for (size_t k = 0; k < n; k++) {
        double acc = 0;
        unsigned m = 0;
        for (int c = 0; c < 3; c++) {
            uint32_t v = s->mesh.tri[3 * (size_t)todo[k] + c];
            acc += sum[v];
            m += cnt[v];
        }
        vals[todo[k]] = m ? acc / m : 0.0;
    }
    free(sum), free(cnt);
}

void ps_fill_from_neighbours(const ps_shape *s, double *vals, unsigned char *valid)
{
    size_t nt = s->mesh.nt;
    uint32_t *front = malloc((nt + 1) * sizeof *front), *next = malloc((nt + 1) * sizeof *next);
    if (!front || !next) {
        free(front);
        free(next);
        return;
    }
    const ps_topology *t = &s->topo;
    size_t nf = 0;
    for (size_t i = 0; i < nt; i++)
        if (!valid[i])
            front[nf++] = (uint32_t)i;
    /* rounds: a triangle is filled from neighbours valid before the round, so the result does not
     * depend on the order triangles are visited */
    while (nf) {
        size_t nn = 0, filled = 0;
        double *tmp = malloc((nf + 1) * sizeof *tmp);
        if (!tmp)
            break;
        for (size_t k = 0; k < nf; k++) {
            uint32_t f = front[k];
            double sum = 0;
            int cnt = 0;
            for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++)
                if (valid[t->adj_tri[j]] == 1)
                    sum += vals[t->adj_tri[j]], cnt++;
            tmp[k] = cnt ? sum / cnt : 0.0;
            if (cnt)
                filled++;
        }
        for (size_t k = 0; k < nf; k++) {
            uint32_t f = front[k];
            int has = 0;
            for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1] && !has; j++)
                has = valid[t->adj_tri[j]] == 1;
            if (has) {
                vals[f] = tmp[k];
                valid[f] = 2; /* valid from the next round on */
            } else {
                next[nn++] = f;
            }
        }
        free(tmp);
        for (size_t k = 0; k < nt; k++)
            if (valid[k] == 2)
                valid[k] = 1;
        if (!filled) {
            fill_by_vertices(s, vals, valid, next, nn);
            break;
        }
        uint32_t *sw = front;
        front = next;
        next = sw;
        nf = nn;
    }
    free(front);
    free(next);
}

void ps_aniso_normalize(const ps_shape *s, const ps_feature_params *p, double *vals)
{
    if (ps_normalize_quantile(s, vals, 0.01) != 0)
        ps_normalize_minmax(s, p, vals);
}

void ps_normalize_minmax(const ps_shape *s, const ps_feature_params *p, double *vals)
{
    (void)p;
    size_t nt = s->mesh.nt;
    double lo = vals[0], hi = vals[0];
    for (size_t i = 1; i < nt; i++) {
        if (vals[i] < lo)
            lo = vals[i];
        if (vals[i] > hi)
            hi = vals[i];
    }
    double r = hi - lo;
    for (size_t i = 0; i < nt; i++)
        vals[i] = r > 0 ? (vals[i] - lo) / r : 0.0;
}

typedef struct weighted {
    double v, w;
} weighted;

static int cmp_weighted(const void *a, const void *b)
{
    double x = ((const weighted *)a)->v, y = ((const weighted *)b)->v;
    return (x > y) - (x < y);
}

int ps_normalize_quantile(const ps_shape *s, double *vals, double q)
{
    size_t nt = s->mesh.nt;
    if (!nt)
        return 0;
    weighted *a = malloc(nt * sizeof *a);
    if (!a)
        return -1;
    double total = 0;
    for (size_t i = 0; i < nt; i++)
        a[i].v = vals[i], a[i].w = s->geom.area[i], total += a[i].w;
    qsort(a, nt, sizeof *a, cmp_weighted);
    /* lo: the first value at which the cumulative area reaches q; hi: the first at which it reaches 1 - q */
    double lo = a[0].v, hi = a[nt - 1].v, c = 0;
    if (q > 0 && total > 0) {
        size_t i = 0;
        while (i + 1 < nt && c + a[i].w < q * total)
            c += a[i].w, i++;
        lo = a[i].v;
        while (i + 1 < nt && c + a[i].w < (1 - q) * total)
            c += a[i].w, i++;
        hi = a[i].v;
    }
    free(a);
    double r = hi - lo;
    for (size_t i = 0; i < nt; i++) {
        double x = r > 0 ? (vals[i] - lo) / r : 0.0;
        vals[i] = x < 0 ? 0 : x > 1 ? 1 : x;
    }
    return 0;
}

int ps_features_compute(const ps_shape *s, const ps_feature_params *p, double *out, ps_error *err)
{
    size_t nt = s->mesh.nt, nd = ps_n_descriptors;
    /* every descriptor's raw column, kept until the end: a pass may fill a later one's (pair), and a
     * descriptor may be a product with an earlier one's raw values (times) */
    double *raw = malloc((nd * nt + 1) * sizeof *raw), *col = malloc((nt + 1) * sizeof *col);
    unsigned char *valid = malloc(nt + 1), have[PS_N_DESCRIPTORS] = {0};
    if (!raw || !col || !valid) {
        free(raw), free(col), free(valid);
        return ps_fail(err, PS_EFAIL, "out of memory for features of %zu triangles", nt);
    }
    int rc = PS_OK;
    for (size_t d = 0; d < nd && !rc; d++) {
        const ps_descriptor *ds = &ps_descriptors[d];
        double *r = raw + d * nt;
        if (!have[d] && ds->compute_pair && (size_t)ds->pair > d && (size_t)ds->pair < nd) {
            rc = ds->compute_pair(s, p, r, raw + (size_t)ds->pair * nt, err);
            have[ds->pair] = 1;
        } else if (!have[d]) {
            rc = ds->compute(s, p, r, err);
        }
        if (rc)
            break;
        for (size_t i = 0; i < nt; i++)
            valid[i] = s->geom.area[i] > 0.0 && isfinite(r[i]);
        ps_fill_from_neighbours(s, r, valid);
        if (ds->times >= 0 && (size_t)ds->times < d)
            for (size_t i = 0; i < nt; i++)
                r[i] *= raw[(size_t)ds->times * nt + i];
        memcpy(col, r, nt * sizeof *col);
        if (!p->raw)
            ds->normalize(s, p, col);
        for (size_t i = 0; i < nt; i++)
            out[i * nd + d] = col[i];
    }
    free(raw), free(col), free(valid);
    return rc;
}

void ps_features_per_face(const ps_shape *s, const double *tri_vals, size_t dims, double *out)
{
    const ps_mesh *m = &s->mesh;
    memset(out, 0, m->nf * dims * sizeof *out);
    size_t t = 0;
    while (t < m->nt) {
        uint32_t f = m->tri_face[t];
        size_t b = t;
        double wsum = 0;
        for (; t < m->nt && m->tri_face[t] == f; t++)
            wsum += s->geom.area[t];
        for (size_t k = b; k < t; k++) {
            double w = wsum > 0 ? s->geom.area[k] / wsum : 1.0 / (double)(t - b);
            for (size_t d = 0; d < dims; d++)
                out[f * dims + d] += w * tri_vals[k * dims + d];
        }
    }
}
