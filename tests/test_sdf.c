/* test_sdf.c — the SDF against geometry: on a sphere every ray in the cone is a chord of length
 * 2 r cos(phi), so the estimator's exact answer is known; a narrow cone reads the diameter itself; on a
 * long cylinder the rays averaged around the axis read the diameter. The rays' anisotropy against the
 * exact chord lengths of a slab, a ball and a tube, and on meshes of each. Lengths are double precision:
 * a thin plate far from the origin reads its thickness to 1e-9. */
#include "shapes.h"
#include "testlib.h"

#include "../core/features/sdf.h"

#include <string.h>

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
    for (size_t t = 0; t < sa.mesh.nt; t += 13) /* the same triangles hit, lengths in double */
        CHECK_NEAR(vb[t], 10 * va[t], 1e-12 * vb[t]);
    free(va), free(vb);
    ps_shape_free(&sa), ps_shape_free(&sb);
}

/* A 20 x 20 plate 0.01 thick: every ray from a big face meets the other face at 0.01 / cos(theta), so the
 * SDF there is known. To 1e-9 it holds only with lengths computed in double: Embree's float distance from
 * a ray origin 10 units out is off by about 1e-4 of the thickness. */
static void thin_plate(void)
{
    ps_mesh m;
    ps_shape s;
    shape_cube(&m, 0, 0, 0);
    for (size_t i = 0; i < m.nv; i++)
        m.v[3 * i] *= 20, m.v[3 * i + 1] *= 20, m.v[3 * i + 2] *= 0.01;
    double *v = sdf_of(&m, &s, 120, 30);
    double d[3 * 30], len[30], cw[30];
    ps_sdf_cone_dirs(120, 30, d);
    for (int i = 0; i < 30; i++)
        len[i] = 0.01 / d[3 * i + 2], cw[i] = d[3 * i + 2];
    double want = ps_sdf_combine(len, cw, 30);
    int big = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        if (fabs(s.geom.normal[3 * t + 2]) > 0.5) {
            CHECK_NEAR(v[t], want, 1e-9 * want);
            big++;
        }
    CHECK(big == 4);
    free(v);
    ps_shape_free(&s);
}

static double *aniso_of(ps_mesh *m, ps_shape *s)
{
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_shape_from_mesh(m, s, &e), &e);
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.threads = 2;
    double *v = malloc(s->mesh.nt * sizeof *v);
    CHECK_OK(ps_sdf_aniso_compute(s, &p, v, &e), &e);
    return v;
}

/* The anisotropy of the cone's own rays against the exact lengths: a slab of thickness t gives
 * t / cos(theta) (every ray measures t: exactly 0), a ball 2 r cos(theta) (azimuth-free: near 0), a tube of
 * diameter d whose axis lies at angle a in the tangent plane d cos(theta) / (cos^2 + (the ray's
 * component across the axis)^2): large, and the same whichever way the axis lies. */
static void anisotropy(void)
{
    enum { N = 30 };
    double d[3 * N], len[N];
    ps_sdf_cone_dirs(120, N, d);
    for (int i = 0; i < N; i++)
        len[i] = 0.7 / d[3 * i + 2];
    CHECK(ps_sdf_anisotropy(len, d, N) < 1e-12);
    for (int i = 0; i < N; i++)
        len[i] = 2 * 1.3 * d[3 * i + 2];
    double ball = ps_sdf_anisotropy(len, d, N), tube[4];
    for (int k = 0; k < 4; k++) {
        double a = k * M_PI / 7, ca = cos(a), sa = sin(a);
        for (int i = 0; i < N; i++) {
            double x = d[3 * i], y = d[3 * i + 1], z = d[3 * i + 2], across = -x * sa + y * ca;
            len[i] = 1.0 * z / (z * z + across * across);
        }
        tube[k] = ps_sdf_anisotropy(len, d, N);
    }
    printf("  ball %.4f tube %.4f %.4f %.4f %.4f\n", ball, tube[0], tube[1], tube[2], tube[3]);
    CHECK(ball < 0.05);
    for (int k = 0; k < 4; k++)
        CHECK(tube[k] > 5 * ball && fabs(tube[k] - tube[0]) < 0.1 * tube[0]);
    /* scale-free: every length doubled */
    for (int i = 0; i < N; i++)
        len[i] *= 2;
    CHECK_NEAR(ps_sdf_anisotropy(len, d, N), tube[3], 1e-12);
    CHECK(isnan(ps_sdf_anisotropy(len, d, 0)));
    /* the same on meshes: a long cylinder's side against a thin slab's faces and a sphere */
    ps_mesh m;
    ps_shape s;
    shape_cylinder(&m, 0.5, 12, 64, 120);
    double *v = aniso_of(&m, &s), cyl = 0;
    size_t n = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        if (s.geom.centroid[3 * t] > 3 && s.geom.centroid[3 * t] < 9 && fabs(s.geom.normal[3 * t]) < 0.1)
            cyl += v[t], n++;
    cyl /= (double)n;
    /* one cast for both gives each exactly */
    {
        ps_feature_params p;
        ps_feature_params_default(&p);
        p.threads = 2;
        ps_error e;
        double *a = malloc(s.mesh.nt * sizeof *a), *b = malloc(s.mesh.nt * sizeof *b), *c = malloc(s.mesh.nt * sizeof *c);
        CHECK_OK(ps_sdf_pair_compute(&s, &p, a, b, &e), &e);
        CHECK_OK(ps_sdf_compute(&s, &p, c, &e), &e);
        CHECK(memcmp(a, c, s.mesh.nt * sizeof *a) == 0 && memcmp(b, v, s.mesh.nt * sizeof *b) == 0);
        free(a), free(b), free(c);
    }
    free(v), ps_shape_free(&s);
    shape_box_grid(&m, 8, 8, 0.5, 4);
    v = aniso_of(&m, &s);
    double slab = 0;
    n = 0;
    for (size_t t = 0; t < s.mesh.nt; t++) {
        const double *c = s.geom.centroid + 3 * t;
        if (fabs(s.geom.normal[3 * t + 2]) > 0.9 && c[0] > 2 && c[0] < 6 && c[1] > 2 && c[1] < 6)
            slab += v[t], n++;
    }
    slab /= (double)n;
    free(v), ps_shape_free(&s);
    shape_icosphere(&m, 1.0, 4);
    v = aniso_of(&m, &s);
    double sph = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        sph += v[t] / (double)s.mesh.nt;
    free(v), ps_shape_free(&s);
    printf("  meshes: cylinder %.4f slab %.4f sphere %.4f\n", cyl, slab, sph);
    CHECK_NEAR(cyl, tube[0], 0.15 * tube[0]);
    CHECK(slab < 0.02 && sph < 0.1);
}

int main(void)
{
    RUN(anisotropy);
    RUN(combine);
    RUN(sphere);
    RUN(cylinder);
    RUN(scale);
    RUN(thin_plate);
    TEST_END();
}
