/* test_tube.c — the mean curvature from the edges' turning angles against a sphere's 1/r and a cylinder's
 * 1/2r, its integral against 4 pi r and a box's exact pi/4 per unit of edge, the tube descriptor as the
 * product it is documented to be (about 1 on a tube at any radius), GC's bits unchanged by sharing its disc
 * pass, and the map to [0, 1]. */
#include "shapes.h"
#include "testlib.h"

#include "../core/features/gc.h"
#include "../core/features/sdf.h"
#include "../core/features/tube.h"

#include <string.h>

static void params(ps_feature_params *p, double gc_scale)
{
    ps_feature_params_default(p);
    p->threads = 2;
    p->gc_scale = gc_scale;
}

static double *mean_of(ps_mesh *m, ps_shape *s, double gc_scale)
{
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_shape_from_mesh(m, s, &e), &e);
    ps_feature_params p;
    params(&p, gc_scale);
    double *h = malloc(s->mesh.nt * sizeof *h);
    CHECK_OK(ps_mean_curvature_compute(s, &p, h, &e), &e);
    return h;
}

static void sphere(void)
{
    double r = 2.0;
    ps_mesh m;
    ps_shape s;
    shape_icosphere(&m, r, 4);
    double *h = mean_of(&m, &s, 0), total = 0, lo = INFINITY, hi = -INFINITY;
    for (size_t t = 0; t < s.mesh.nt; t++) {
        total += h[t] * s.geom.area[t];
        lo = h[t] < lo ? h[t] : lo, hi = h[t] > hi ? h[t] : hi;
    }
    /* integral of H over the sphere: 4 pi r^2 / r; each triangle near 1/r */
    CHECK_NEAR(total, 4 * M_PI * r, 0.01 * 4 * M_PI * r);
    CHECK(lo > 0.85 / r && hi < 1.15 / r); /* [0.89, 1.08] on this mesh */
    free(h);
    ps_shape_free(&s);
    /* over discs the values average, they do not move: still 1/r */
    shape_icosphere(&m, r, 4);
    h = mean_of(&m, &s, 0.1);
    CHECK(s.mesh.nt == 5120);
    for (size_t t = 0; t < s.mesh.nt; t += 7)
        CHECK_NEAR(h[t], 1 / r, 0.03 / r);
    free(h);
    ps_shape_free(&s);
}

/* tube = H * SDF at two radii: the same reading, about 1, on the side away from the caps */
static void cylinder(void)
{
    for (int k = 0; k < 2; k++) {
        double r = k ? 2.0 : 0.5, len = 24 * r;
        ps_mesh m;
        ps_shape s;
        ps_error e;
        ps_error_clear(&e);
        shape_cylinder(&m, r, len, 64, 120);
        CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
        ps_feature_params p;
        params(&p, 0.02);
        p.raw = 1;
        size_t nt = s.mesh.nt;
        double *f = malloc(nt * PS_N_DESCRIPTORS * sizeof *f), *h = malloc(nt * sizeof *h),
               *sdf = malloc(nt * sizeof *sdf);
        CHECK_OK(ps_features_compute(&s, &p, f, &e), &e);
        CHECK_OK(ps_mean_curvature_compute(&s, &p, h, &e), &e);
        CHECK_OK(ps_sdf_compute(&s, &p, sdf, &e), &e);
        double mh = 0, mt = 0;
        size_t n = 0;
        for (size_t t = 0; t < nt; t++) {
            double x = s.geom.centroid[3 * t];
            /* the table's raw tube is exactly the product of the two raw descriptors (none is degenerate) */
            CHECK(f[t * PS_N_DESCRIPTORS + PS_DESC_TUBE] == h[t] * sdf[t]);
            if (x > len / 4 && x < 3 * len / 4 && fabs(s.geom.normal[3 * t]) < 0.1)
                mh += h[t], mt += f[t * PS_N_DESCRIPTORS + PS_DESC_TUBE], n++;
        }
        CHECK(n > 1000);
        CHECK_NEAR(mh / (double)n, 1 / (2 * r), 0.01 / (2 * r));
        CHECK_NEAR(mt / (double)n, 1.0, 0.07);
        free(f), free(h), free(sdf);
        ps_shape_free(&s);
    }
}

/* a box: H is 0 on its faces' insides, and its integral is exact, pi/4 times the length of its edges (each a
 * right angle turned); over discs a face's middle still reads 0 and its edges' neighbours more */
static void box(void)
{
    ps_mesh m;
    ps_shape s;
    shape_box_grid(&m, 4, 4, 0.5, 8);
    double *h = mean_of(&m, &s, 0), total = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        total += h[t] * s.geom.area[t];
    CHECK_NEAR(total, M_PI / 4 * (8 * 4 + 4 * 0.5), 1e-9);
    free(h);
    ps_shape_free(&s);
    shape_box_grid(&m, 4, 4, 0.5, 8);
    h = mean_of(&m, &s, 0.02);
    int inner = 0, rim = 0;
    for (size_t t = 0; t < s.mesh.nt; t++) {
        const double *c = s.geom.centroid + 3 * t;
        if (fabs(s.geom.normal[3 * t + 2]) > 0.5 && c[0] > 1 && c[0] < 3 && c[1] > 1 && c[1] < 3) {
            CHECK(h[t] == 0);
            inner++;
        }
        if (fabs(s.geom.normal[3 * t + 2]) < 0.5 && (c[2] < 0.07 || c[2] > 0.43)) {
            CHECK(h[t] > 0);
            rim++;
        }
    }
    CHECK(inner > 100 && rim > 100);
    free(h);
    ps_shape_free(&s);
}

/* GC computed alone and with the mean curvature in one disc pass: the same bits */
static void gc_unchanged(void)
{
    ps_mesh m;
    ps_shape s;
    ps_error e;
    ps_error_clear(&e);
    shape_torus(&m, 2.0, 0.6, 48, 24);
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    ps_feature_params p;
    params(&p, 0.05);
    size_t nt = s.mesh.nt;
    double *a = malloc(nt * sizeof *a), *b = malloc(nt * sizeof *b), *h = malloc(nt * sizeof *h);
    CHECK_OK(ps_gc_compute(&s, &p, a, &e), &e);
    CHECK_OK(ps_gc_pair_compute(&s, &p, b, h, &e), &e);
    CHECK(memcmp(a, b, nt * sizeof *a) == 0);
    /* per triangle: the torus's outer equator is convex both ways, H = (1/r + 1/(R + r)) / 2; its inner one a
     * saddle, H = (1/r - 1/(R - r)) / 2 */
    params(&p, 0);
    CHECK_OK(ps_mean_curvature_compute(&s, &p, h, &e), &e);
    for (size_t t = 0; t < nt; t++) {
        const double *c = s.geom.centroid + 3 * t;
        double rho = sqrt(c[0] * c[0] + c[1] * c[1]);
        if (rho > 2.58)
            CHECK_NEAR(h[t], (1 / 0.6 + 1 / 2.6) / 2, 0.05);
        if (rho < 1.42)
            CHECK_NEAR(h[t], (1 / 0.6 - 1 / 1.4) / 2, 0.05);
    }
    free(a), free(b), free(h);
    ps_shape_free(&s);
}

static void normalise(void)
{
    ps_mesh m;
    ps_shape s;
    ps_error e;
    ps_error_clear(&e);
    shape_tetrahedron(&m);
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    double v[4] = {-2, 0, 1, 5};
    ps_tube_normalize(&s, NULL, v);
    CHECK(v[0] == 0 && v[3] == 1);
    CHECK_NEAR(v[1], 1.0 / 3, 1e-15);
    CHECK_NEAR(v[2], 2.0 / 3, 1e-15);
    ps_shape_free(&s);
}

int main(void)
{
    RUN(sphere);
    RUN(cylinder);
    RUN(box);
    RUN(gc_unchanged);
    RUN(normalise);
    TEST_END();
}
