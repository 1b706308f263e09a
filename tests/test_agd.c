/* test_agd.c — AGD against its exact all-pairs value on the same dual graph, and its shape on a long box
 * (smallest in the middle, largest at the ends). */
#include "shapes.h"
#include "testlib.h"

#include "../core/demo/creature.h"
#include "../core/features/agd.h"

static void compare_exact(ps_mesh *m, const char *what, double tol)
{
    ps_error e;
    ps_error_clear(&e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(m, &s, &e), &e);
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.threads = 2;
    size_t nt = s.mesh.nt;
    double *ap = malloc(nt * sizeof *ap), *ex = malloc(nt * sizeof *ex);
    CHECK_OK(ps_agd_compute(&s, &p, ap, &e), &e);
    CHECK_OK(ps_agd_exact(&s, 2, ex, &e), &e);
    double err = 0, worst = 0;
    for (size_t t = 0; t < nt; t++) {
        double r = fabs(ap[t] - ex[t]) / ex[t];
        err += r / (double)nt;
        if (r > worst)
            worst = r;
    }
    printf("  %s: %zu faces, mean relative error %.4f%%, worst %.4f%%\n", what, nt, 100 * err, 100 * worst);
    CHECK(err <= tol);
    free(ap), free(ex);
    ps_shape_free(&s);
}

static void against_exact(void)
{
    ps_mesh m;
    shape_icosphere(&m, 1.0, 3);
    compare_exact(&m, "icosphere", 0.02);
    shape_box_grid(&m, 4, 1, 1, 6);
    compare_exact(&m, "long box", 0.02);
    ps_creature c;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_creature_make(7, 0, 5000, 2, &c, &e), &e);
    compare_exact(&c.mesh, "creature", 0.02);
    ps_creature_free(&c);
}

static void long_box(void)
{
    ps_mesh m;
    shape_box_grid(&m, 6, 1, 1, 8);
    ps_error e;
    ps_error_clear(&e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    ps_feature_params p;
    ps_feature_params_default(&p);
    double *a = malloc(s.mesh.nt * sizeof *a);
    CHECK_OK(ps_agd_compute(&s, &p, a, &e), &e);
    size_t lo = 0, hi = 0;
    for (size_t t = 1; t < s.mesh.nt; t++) {
        if (a[t] < a[lo])
            lo = t;
        if (a[t] > a[hi])
            hi = t;
    }
    printf("  %zu components, %zu boundary edges\n", s.topo.ncomp, s.topo.n_boundary_edges);
    printf("  min AGD at x = %.3f, max at x = %.3f\n", s.geom.centroid[3 * lo], s.geom.centroid[3 * hi]);
    CHECK(fabs(s.geom.centroid[3 * lo] - 3.0) < 0.6);
    CHECK(s.geom.centroid[3 * hi] < 0.2 || s.geom.centroid[3 * hi] > 5.8); /* at an end */
    /* symmetric: AGD at x and 6 - x agree; compare the two end caps' means */
    double e0 = 0, e1 = 0;
    for (size_t t = 0; t < s.mesh.nt; t++) {
        if (s.geom.centroid[3 * t] < 1e-9)
            e0 += a[t];
        if (s.geom.centroid[3 * t] > 6 - 1e-9)
            e1 += a[t];
    }
    CHECK_NEAR(e0, e1, 0.02 * e0);
    free(a);
    ps_shape_free(&s);
}

static void components(void)
{
    /* two cubes: each triangle averages over its own cube only, so both cubes read alike */
    ps_mesh m;
    shape_two_cubes(&m);
    ps_error e;
    ps_error_clear(&e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.agd_sources = 1;
    double *a = malloc(24 * sizeof *a), *x = malloc(24 * sizeof *x);
    CHECK_OK(ps_agd_compute(&s, &p, a, &e), &e);
    CHECK_OK(ps_agd_exact(&s, 1, x, &e), &e);
    for (size_t t = 0; t < 24; t++)
        CHECK(isfinite(a[t]) && a[t] >= 0); /* a source triangle itself reads 0 with one source */
    double s0 = 0, s1 = 0;
    for (size_t t = 0; t < 12; t++)
        s0 += x[t], s1 += x[t + 12];
    CHECK_NEAR(s0, s1, 1e-9);
    free(a), free(x);
    ps_shape_free(&s);
}

int main(void)
{
    RUN(against_exact);
    RUN(long_box);
    RUN(components);
    TEST_END();
}
