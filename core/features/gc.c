/* gc.c — angle defects and mixed Voronoi areas. For a non-obtuse triangle each corner gets its Voronoi
 * share (|PR|^2 cot Q + |PQ|^2 cot R) / 8; an obtuse triangle gives half its area to the obtuse corner
 * and a quarter to each other, so the areas tile the surface exactly. */
#include "gc.h"
#include "../disc_average.h"
#include "../vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ps_gc_vertex(const ps_shape *s, double *defect_out, double *area_out, ps_error *err)
{
    const ps_mesh *m = &s->mesh;
    size_t nv = m->nv;
    double *angle = calloc(nv + 1, sizeof *angle), *area = calloc(nv + 1, sizeof *area);
    unsigned char *boundary = calloc(nv + 1, 1), *used = calloc(nv + 1, 1);
    if (!angle || !area || !boundary || !used) {
        free(angle), free(area), free(boundary), free(used);
        return ps_fail(err, PS_EFAIL, "out of memory for curvature of %zu vertices", nv);
    }
    for (size_t e = 0; e < s->topo.ne; e++)
        if (ps_edge_valence(&s->topo, e) == 1)
            boundary[s->topo.edge_v[2 * e]] = boundary[s->topo.edge_v[2 * e + 1]] = 1;
    for (size_t t = 0; t < m->nt; t++) {
        const uint32_t *v = m->tri + 3 * t;
        for (int k = 0; k < 3; k++)
            used[v[k]] = 1;
        if (s->geom.area[t] == 0.0)
            continue;
        double ang[3], len2[3];
        for (int k = 0; k < 3; k++) {
            const double *p = m->v + 3 * (size_t)v[k], *q = m->v + 3 * (size_t)v[(k + 1) % 3],
                         *r = m->v + 3 * (size_t)v[(k + 2) % 3];
            double a[3], b[3];
            v3_sub(q, p, a);
            v3_sub(r, p, b);
            ang[k] = v3_angle(a, b);
            len2[k] = v3_dot(a, a); /* edge k -> k+1 */
        }
        double A = s->geom.area[t];
        int obtuse = -1;
        for (int k = 0; k < 3; k++)
            if (ang[k] > M_PI / 2)
                obtuse = k;
        for (int k = 0; k < 3; k++) {
            angle[v[k]] += ang[k];
            if (obtuse < 0) {
                /* corner k: edges to k+1 (opposite corner k+2) and to k+2 (opposite corner k+1) */
                double e_next = len2[k], e_prev = len2[(k + 2) % 3];
                area[v[k]] += (e_next / tan(ang[(k + 2) % 3]) + e_prev / tan(ang[(k + 1) % 3])) / 8.0;
            } else {
                area[v[k]] += obtuse == k ? A / 2 : A / 4;
            }
        }
    }
    for (size_t i = 0; i < nv; i++) {
        double full = boundary[i] ? M_PI : 2 * M_PI;
        if (defect_out)
            defect_out[i] = used[i] ? full - angle[i] : 0.0;
        if (area_out)
            area_out[i] = area[i];
    }
    free(angle), free(area), free(boundary), free(used);
    return PS_OK;
}

/* Per triangle: its share of the integrated mean curvature (a quarter of |e| * turning angle from each of its
 * manifold edges, so an edge's half |e| theta is split between its two triangles), over its area. */
static void mean_curvature_density(const ps_shape *s, double *h)
{
    const ps_mesh *m = &s->mesh;
    const ps_topology *tp = &s->topo;
    for (size_t t = 0; t < m->nt; t++) {
        double acc = 0;
        for (uint32_t j = tp->adj_start[t]; j < tp->adj_start[t + 1]; j++) {
            uint32_t e = tp->adj_edge[j];
            double d[3];
            v3_sub(m->v + 3 * (size_t)tp->edge_v[2 * e + 1], m->v + 3 * (size_t)tp->edge_v[2 * e], d);
            acc += 0.25 * sqrt(v3_dot(d, d)) * s->geom.dihedral[j];
        }
        h[t] = s->geom.area[t] > 0 ? acc / s->geom.area[t] : NAN;
    }
}

int ps_gc_pair_compute(const ps_shape *s, const ps_feature_params *p, double *raw, double *mean, ps_error *err)
{
    size_t nv = s->mesh.nv, nt = s->mesh.nt, dim = mean ? 2 : 1;
    double *def = malloc((nv + 1) * sizeof *def), *area = malloc((nv + 1) * sizeof *area),
           *val = malloc((dim * nt + 1) * sizeof *val), *avg = malloc((dim * nt + 1) * sizeof *avg);
    if (!def || !area || !val || !avg) {
        free(def), free(area), free(val), free(avg);
        return ps_fail(err, PS_EFAIL, "out of memory for curvature");
    }
    int rc = ps_gc_vertex(s, def, area, err);
    for (size_t t = 0; !rc && t < nt; t++) {
        double k = 0;
        for (int c = 0; c < 3; c++) {
            uint32_t v = s->mesh.tri[3 * t + c];
            k += area[v] > 0 ? def[v] / area[v] : 0.0;
        }
        val[dim * t] = k / 3.0;
    }
    if (!rc && mean) {
        mean_curvature_density(s, avg);
        for (size_t t = 0; t < nt; t++) /* a degenerate triangle has no weight in a disc */
            val[2 * t + 1] = isfinite(avg[t]) ? avg[t] : 0.0;
    }
    /* the curvatures integrated over a disc, per unit area: per vertex the mesh's own bumps dominate (on
     * PSB Hand 189 the palm and every finger have the same mean and spread), over a disc a palm reads flat
     * and a finger's root a saddle; one pass serves both curvatures, each summed as it would be alone */
    if (!rc)
        rc = ps_disc_average(s, p->gc_scale * sqrt(s->geom.total_area), p->threads, val, dim, avg, err);
    for (size_t t = 0; !rc && t < nt; t++) {
        if (raw)
            raw[t] = avg[dim * t];
        if (mean)
            mean[t] = s->geom.area[t] > 0 ? avg[2 * t + 1] : NAN;
    }
    free(def), free(area), free(val), free(avg);
    return rc;
}

int ps_gc_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err)
{
    return ps_gc_pair_compute(s, p, raw, NULL, err);
}

int ps_mean_curvature_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err)
{
    return ps_gc_pair_compute(s, p, NULL, raw, err);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void ps_gc_normalize(const ps_shape *s, const ps_feature_params *p, double *vals)
{
    (void)p;
    size_t nt = s->mesh.nt;
    double scale = s->geom.total_area / (4 * M_PI);
    for (size_t i = 0; i < nt; i++)
        vals[i] = asinh(vals[i] * scale);
    double *sorted = malloc((nt + 1) * sizeof *sorted);
    if (!sorted)
        return;
    memcpy(sorted, vals, nt * sizeof *sorted);
    qsort(sorted, nt, sizeof *sorted, cmp_double);
    double lo = sorted[(size_t)(0.01 * (double)(nt - 1))], hi = sorted[(size_t)(0.99 * (double)(nt - 1))];
    free(sorted);
    double r = hi - lo;
    for (size_t i = 0; i < nt; i++) {
        double x = r > 0 ? (vals[i] - lo) / r : 0.5;
        vals[i] = x < 0 ? 0 : x > 1 ? 1 : x;
    }
}
