/* test_sdf.c — the SDF against geometry: on a sphere every ray in the cone is a chord of length
 * 2 r cos(phi), so the estimator's exact answer is known; a narrow cone reads the diameter itself; on a
 * long cylinder the rays averaged around the axis read the diameter. */
#include "shapes.h"
#include "testlib.h"

#include "../core/features/sdf.h"

static double *sdf_of(ps_mesh *m, ps_shape *s, double cone, int rays)
{
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_shape_from_mesh(m, s, &e), &e);
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.sdf_cone_deg = cone;
    p.sdf_rays = rays;
    p.threads = 2;
    double *v = malloc(s->mesh.nt * sizeof *v);
    CHECK_OK(ps_sdf_compute(s, &p, v, &e), &e);
    return v;
}

/* What the estimator gives for a perfect sphere: chords 2 r cos(phi) of the cone's own rays. */
static double sphere_oracle(double r, double cone, int rays)
{
    double *d = malloc(3 * (size_t)rays * sizeof *d), len[512], cw[512];
    ps_sdf_cone_dirs(cone, rays, d);
    for (int i = 0; i < rays; i++) {
        len[i] = 2 * r * d[3 * i + 2];
        cw[i] = d[3 * i + 2];
    }
    free(d);
    return ps_sdf_combine(len, cw, rays);
}

static void sphere(void)
{
    double r = 1.3;
    ps_mesh m;
    ps_shape s;
    shape_icosphere(&m, r, 4);
    double *v = sdf_of(&m, &s, 120, 30);
    double expect = sphere_oracle(r, 120, 30), mean = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        mean += v[t] / s.mesh.nt;
    CHECK_NEAR(mean, expect, 0.01 * expect);
    CHECK(expect > 0.7 * 2 * r && expect < 2 * r);
    free(v);
    ps_shape_free(&s);
    /* a 10-degree cone: within 1% of the diameter */
    shape_icosphere(&m, r, 4);
    v = sdf_of(&m, &s, 10, 30);
    mean = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        mean += v[t] / s.mesh.nt;
    CHECK_NEAR(mean, 2 * r, 0.01 * 2 * r);
    free(v);
    ps_shape_free(&s);
}

static void cylinder(void)
{
    double r = 0.5, len = 12;
    ps_mesh m;
    ps_shape s;
    shape_cylinder(&m, r, len, 64, 120);
    double *v = sdf_of(&m, &s, 120, 30);
    double mean = 0;
    size_t n = 0;
    for (size_t t = 0; t < s.mesh.nt; t++) {
        double x = s.geom.centroid[3 * t];
        if (x > 3 && x < len - 3 && fabs(s.geom.normal[3 * t]) < 0.1) {
            mean += v[t];
            n++;
        }
    }
    mean /= (double)n;
    CHECK(n > 1000);
    CHECK_NEAR(mean, 2 * r, 0.06 * 2 * r);
    free(v);
    ps_shape_free(&s);
}

static void combine(void)
{
    /* median 2, MAD 0 for the first three: the outlier 100 is dropped, weights apply to the rest */
    double len[4] = {2, 100, 2, 2}, cw[4] = {1, 1, 0.5, 0.25};
    CHECK_NEAR(ps_sdf_combine(len, cw, 4), 2.0, 1e-12);
    double l2[5] = {1, 2, 3, 4, 50}, c2[5] = {1, 1, 1, 1, 1};
    /* median 3, deviations 2 1 0 1 47 -> MAD 1: keep 2, 3, 4 */
    CHECK_NEAR(ps_sdf_combine(l2, c2, 5), 3.0, 1e-12);
    CHECK(isnan(ps_sdf_combine(l2, c2, 0)));
}

static void scale(void)
{
    ps_mesh a, b;
    ps_shape sa, sb;
    shape_icosphere(&a, 1.0, 3);
    shape_icosphere(&b, 10.0, 3);
    double *va = sdf_of(&a, &sa, 120, 30), *vb = sdf_of(&b, &sb, 120, 30);
    for (size_t t = 0; t < sa.mesh.nt; t += 13)
        CHECK_NEAR(vb[t], 10 * va[t], 1e-4 * vb[t]);
    free(va), free(vb);
    ps_shape_free(&sa), ps_shape_free(&sb);
}

int main(void)
{
    RUN(combine);
    RUN(sphere);
    RUN(cylinder);
    RUN(scale);
    TEST_END();
}
