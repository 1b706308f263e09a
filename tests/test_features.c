/* test_features.c — the descriptor table as a whole: identical output for any thread count, values
 * normalised to [0, 1], per-face aggregation of triangulated polygons, degenerate faces filled, SDF's range
 * clipped at area quantiles. */
#include "shapes.h"
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/demo/creature.h"
#include "../core/features/features.h"
#include "../core/features/sdf.h"

static void thread_invariance(void)
{
    ps_creature c;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_creature_make(5, 1, 9000, 2, &c, &e), &e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&c.mesh, &s, &e), &e);
    size_t n = s.mesh.nt * ps_n_descriptors;
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.threads = 1;
    CHECK_OK(ps_features_compute(&s, &p, a, &e), &e);
    p.threads = 2;
    CHECK_OK(ps_features_compute(&s, &p, b, &e), &e);
    CHECK(memcmp(a, b, n * sizeof *a) == 0);
    for (size_t i = 0; i < n; i++)
        CHECK(a[i] >= 0.0 && a[i] <= 1.0);
    /* every descriptor varies over a creature (none is constant or broken) */
    for (size_t d = 0; d < ps_n_descriptors; d++) {
        double lo = 1, hi = 0;
        for (size_t t = 0; t < s.mesh.nt; t++) {
            double v = a[t * ps_n_descriptors + d];
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        CHECK(hi - lo > 0.5);
    }
    free(a), free(b);
    ps_shape_free(&s);
    ps_creature_free(&c);
}

static void polygon_faces(void)
{
    /* a cube of 6 quads: 12 triangles, 6 faces, per-face values are area-weighted means */
    ps_mesh m;
    shape_cube(&m, 0, 0, 0);
    for (size_t t = 0; t < 12; t++)
        m.tri_face[t] = (uint32_t)(t / 2);
    m.nf = 6;
    ps_error e;
    ps_error_clear(&e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    double tri[12], face[6];
    for (int t = 0; t < 12; t++)
        tri[t] = t;
    ps_features_per_face(&s, tri, 1, face);
    for (int f = 0; f < 6; f++)
        CHECK_NEAR(face[f], 2 * f + 0.5, 1e-12);
    ps_shape_free(&s);
}

static void degenerate_filled(void)
{
    /* an icosphere with one sliver (collinear) and one collapsed triangle appended: both get values
     * close to their surroundings, not 0 or NaN */
    ps_mesh m;
    shape_icosphere(&m, 1.0, 2);
    size_t nt = m.nt;
    m.tri = realloc(m.tri, 3 * (nt + 1) * sizeof *m.tri);
    m.tri_face = realloc(m.tri_face, (nt + 1) * sizeof *m.tri_face);
    m.tri[3 * nt] = m.tri[0], m.tri[3 * nt + 1] = m.tri[0], m.tri[3 * nt + 2] = m.tri[1];
    m.tri_face[nt] = (uint32_t)nt;
    m.nt = m.nf = nt + 1;
    ps_error e;
    ps_error_clear(&e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    CHECK(s.geom.n_degenerate == 1);
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.raw = 1;
    double *f = malloc(s.mesh.nt * ps_n_descriptors * sizeof *f);
    CHECK_OK(ps_features_compute(&s, &p, f, &e), &e);
    for (size_t d = 0; d < ps_n_descriptors; d++) {
        double v = f[nt * ps_n_descriptors + d], ref = f[0 * ps_n_descriptors + d];
        CHECK(isfinite(v));
        CHECK_NEAR(v, ref, 0.05 * fabs(ref) + 1e-9);
    }
    free(f);
    ps_shape_free(&s);
}

/* The lowest value at which the area of values <= it reaches share t of the total, by brute force. */
static double area_quantile(const double *v, const double *area, size_t n, double t)
{
    double total = 0, best = INFINITY;
    for (size_t i = 0; i < n; i++)
        total += area[i];
    for (size_t i = 0; i < n; i++) {
        double below = 0;
        for (size_t j = 0; j < n; j++)
            below += v[j] <= v[i] ? area[j] : 0;
        if (below >= t * total && v[i] < best)
            best = v[i];
    }
    return best;
}

/* SDF's clipped range: its ends are the area quantiles, values outside clamp to 0 and 1, extreme values on
 * less than the clipped share of the area do not move anyone else's value, and q = 0 is the min-max. */
static void quantile_normalisation(void)
{
    ps_creature c;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_creature_make(3, 1, 3000, 2, &c, &e), &e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&c.mesh, &s, &e), &e);
    size_t nt = s.mesh.nt;
    double *raw = malloc(nt * sizeof *raw), *a = malloc(nt * sizeof *a), *b = malloc(nt * sizeof *b);
    double total = 0;
    for (size_t t = 0; t < nt; t++)
        raw[t] = sin(0.37 * (double)t) + 0.001 * (double)(t % 7), total += s.geom.area[t];
    const double q = 0.05;
    memcpy(a, raw, nt * sizeof *a);
    CHECK(ps_normalize_quantile(&s, a, q) == 0);
    double lo = area_quantile(raw, s.geom.area, nt, q), hi = area_quantile(raw, s.geom.area, nt, 1 - q);
    CHECK(lo < hi);
    for (size_t t = 0; t < nt; t++) {
        double x = (raw[t] - lo) / (hi - lo);
        CHECK_NEAR(a[t], x < 0 ? 0 : x > 1 ? 1 : x, 1e-12);
    }
    /* outliers: the largest values, on less than q of the area between them, become huge */
    memcpy(b, raw, nt * sizeof *b);
    double moved = 0;
    for (size_t t = 0; t < nt && moved + s.geom.area[t] < 0.5 * q * total; t++)
        if (raw[t] > hi)
            b[t] = 1e6, moved += s.geom.area[t];
    CHECK(moved > 0);
    CHECK(ps_normalize_quantile(&s, b, q) == 0);
    for (size_t t = 0; t < nt; t++)
        CHECK_NEAR(b[t], a[t], 1e-12);
    /* q = 0: min and max */
    memcpy(a, raw, nt * sizeof *a), memcpy(b, raw, nt * sizeof *b);
    ps_feature_params p;
    ps_feature_params_default(&p);
    CHECK(ps_normalize_quantile(&s, a, 0) == 0);
    ps_normalize_minmax(&s, &p, b);
    for (size_t t = 0; t < nt; t++)
        CHECK_NEAR(a[t], b[t], 1e-15);
    /* the SDF's default (no clip) is Shapira's plain log scale */
    CHECK(p.sdf_clip == 0);
    memcpy(a, raw, nt * sizeof *a);
    ps_sdf_normalize(&s, &p, a);
    double mn = raw[0], mx = raw[0];
    for (size_t t = 0; t < nt; t++)
        mn = fmin(mn, raw[t]), mx = fmax(mx, raw[t]);
    for (size_t t = 0; t < nt; t++)
        CHECK_NEAR(a[t], log(4 * (raw[t] - mn) / (mx - mn) + 1) / log(5), 1e-12);
    free(raw), free(a), free(b);
    ps_shape_free(&s);
    ps_creature_free(&c);
}

int main(void)
{
    RUN(thread_invariance);
    RUN(polygon_faces);
    RUN(degenerate_filled);
    RUN(quantile_normalisation);
    TEST_END();
}
