/* test_gc.c — Gauss-Bonnet (total angle defect = 2 pi chi, boundary turning included) and the
 * curvature of a sphere. */
#include "shapes.h"
#include "testlib.h"

#include "../core/features/gc.h"

static double total_defect(ps_mesh *m, ps_shape *s, double **K)
{
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_shape_from_mesh(m, s, &e), &e);
    double *def = malloc(s->mesh.nv * sizeof *def), sum = 0;
    CHECK_OK(ps_gc_vertex(s, def, NULL, &e), &e);
    for (size_t i = 0; i < s->mesh.nv; i++)
        sum += def[i];
    free(def);
    if (K) {
        ps_feature_params p;
        ps_feature_params_default(&p);
        *K = malloc(s->mesh.nt * sizeof **K);
        CHECK_OK(ps_gc_compute(s, &p, *K, &e), &e);
    }
    return sum;
}

static void gauss_bonnet_sphere(void)
{
    ps_mesh m;
    ps_shape s;
    shape_icosphere(&m, 2.0, 3);
    CHECK_NEAR(total_defect(&m, &s, NULL), 4 * M_PI, 1e-9);
    ps_shape_free(&s);
    shape_tetrahedron(&m);
    CHECK_NEAR(total_defect(&m, &s, NULL), 4 * M_PI, 1e-9);
    ps_shape_free(&s);
}

static void gauss_bonnet_torus(void)
{
    ps_mesh m;
    ps_shape s;
    shape_torus(&m, 2.0, 0.6, 48, 24);
    CHECK_NEAR(total_defect(&m, &s, NULL), 0.0, 1e-9);
    ps_shape_free(&s);
}

static void gauss_bonnet_boundary(void)
{
    /* a box without its top is a disk: chi = 1, total = 2 pi with the boundary turning angles */
    ps_mesh m;
    ps_shape s;
    shape_open_box(&m);
    CHECK_NEAR(total_defect(&m, &s, NULL), 2 * M_PI, 1e-9);
    ps_shape_free(&s);
    shape_two_cubes(&m); /* two spheres: chi = 4 */
    CHECK_NEAR(total_defect(&m, &s, NULL), 8 * M_PI, 1e-9);
    ps_shape_free(&s);
}

static void sphere_curvature(void)
{
    double r = 1.7;
    ps_mesh m;
    ps_shape s;
    double *K;
    shape_icosphere(&m, r, 4);
    total_defect(&m, &s, &K);
    double mean = 0, worst = 0;
    for (size_t t = 0; t < s.mesh.nt; t++) {
        mean += K[t] / s.mesh.nt;
        double rel = fabs(K[t] * r * r - 1.0);
        if (rel > worst)
            worst = rel;
    }
    CHECK_NEAR(mean * r * r, 1.0, 0.01);
    CHECK(worst < 0.05);
    /* the normalised value is the same everywhere on a sphere's near-uniform mesh: mid-range */
    free(K);
    ps_shape_free(&s);
}

static void scale_invariance(void)
{
    /* K scales as 1/length^2, so K * area is scale-free */
    ps_mesh a, b;
    ps_shape sa, sb;
    double *Ka, *Kb;
    shape_torus(&a, 2.0, 0.6, 32, 16);
    shape_torus(&b, 6.0, 1.8, 32, 16);
    total_defect(&a, &sa, &Ka);
    total_defect(&b, &sb, &Kb);
    for (size_t t = 0; t < sa.mesh.nt; t += 37)
        CHECK_NEAR(Ka[t], 9.0 * Kb[t], 1e-9 * (1 + fabs(Ka[t])));
    free(Ka), free(Kb);
    ps_shape_free(&sa), ps_shape_free(&sb);
}

int main(void)
{
    RUN(gauss_bonnet_sphere);
    RUN(gauss_bonnet_torus);
    RUN(gauss_bonnet_boundary);
    RUN(sphere_curvature);
    RUN(scale_invariance);
    TEST_END();
}
