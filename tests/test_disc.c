/* test_disc.c — averages over geodesic discs against brute force (all-pairs dual-graph distances and the
 * weighted sums written out), their invariances, and Gaussian curvature read at a scale: constant on a
 * sphere, signed as the surface on a torus. */
#include "shapes.h"
#include "testlib.h"

#include "../core/disc_average.h"
#include "../core/dual_dijkstra.h"
#include "../core/features/gc.h"

#include <string.h>

static void brute_force(void)
{
    ps_mesh m;
    ps_shape s;
    ps_error e;
    ps_error_clear(&e);
    shape_torus(&m, 2.0, 0.7, 24, 12); /* 576 triangles, all of them inside the cap */
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    size_t nt = s.mesh.nt, dim = 2;
    double *val = malloc(nt * dim * sizeof *val), *out = malloc(nt * dim * sizeof *out), *w = NULL;
    double *dist = malloc(nt * sizeof *dist);
    uint32_t *vis = malloc(nt * sizeof *vis);
    for (size_t t = 0; t < nt; t++)
        val[2 * t] = sin(0.37 * (double)t), val[2 * t + 1] = s.geom.centroid[3 * t + 2];
    double radius = 1.1, sigma = radius / 2;
    CHECK_OK(ps_disc_average(&s, radius, 1, val, dim, out, &e), &e);
    CHECK_OK(ps_dual_weights(&s, &w, &e), &e);
    ps_heap h;
    CHECK(ps_heap_init(&h, 64));
    double worst = 0;
    size_t smallest = nt, largest = 0;
    for (size_t f = 0; f < nt; f++) {
        for (size_t u = 0; u < nt; u++)
            dist[u] = INFINITY;
        ps_dual_dijkstra(&s.topo, w, (uint32_t)f, dist, vis, &h);
        double acc[2] = {0, 0}, ws = 0;
        size_t in = 0;
        for (size_t u = 0; u < nt; u++)
            if (dist[u] <= radius) {
                double wt = s.geom.area[u] * exp(-dist[u] * dist[u] / (2 * sigma * sigma));
                acc[0] += wt * val[2 * u], acc[1] += wt * val[2 * u + 1], ws += wt, in++;
            }
        smallest = in < smallest ? in : smallest, largest = in > largest ? in : largest;
        for (int k = 0; k < 2; k++)
            worst = fmax(worst, fabs(out[2 * f + k] - acc[k] / ws));
    }
    CHECK(worst < 1e-12);
    CHECK(smallest > 10 && largest < nt / 2); /* the discs are neither trivial nor the whole torus */
    /* any thread count gives the same bits; radius 0 keeps every value */
    double *out3 = malloc(nt * dim * sizeof *out3);
    CHECK_OK(ps_disc_average(&s, radius, 3, val, dim, out3, &e), &e);
    CHECK(memcmp(out, out3, nt * dim * sizeof *out) == 0);
    CHECK_OK(ps_disc_average(&s, 0, 2, val, dim, out3, &e), &e);
    CHECK(memcmp(val, out3, nt * dim * sizeof *out) == 0);
    ps_heap_free(&h);
    free(val), free(out), free(out3), free(w), free(dist), free(vis);
    ps_shape_free(&s);
}

static void constant_stays(void)
{
    ps_mesh m;
    ps_shape s;
    ps_error e;
    ps_error_clear(&e);
    shape_box_grid(&m, 1, 2, 3, 6);
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    size_t nt = s.mesh.nt;
    double *val = malloc(nt * sizeof *val), *out = malloc(nt * sizeof *out), worst = 0;
    for (size_t t = 0; t < nt; t++)
        val[t] = 0.625;
    CHECK_OK(ps_disc_average(&s, 0.8, 2, val, 1, out, &e), &e);
    for (size_t t = 0; t < nt; t++)
        worst = fmax(worst, fabs(out[t] - 0.625));
    CHECK(worst < 1e-14);
    free(val), free(out);
    ps_shape_free(&s);
}

static void make_shape(ps_mesh *m, ps_shape *s)
{
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_shape_from_mesh(m, s, &e), &e);
}

static double *gc_at(const ps_shape *s, double scale)
{
    ps_error e;
    ps_error_clear(&e);
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.gc_scale = scale;
    double *K = malloc(s->mesh.nt * sizeof *K);
    CHECK_OK(ps_gc_compute(s, &p, K, &e), &e);
    return K;
}

static void gc_sphere(void)
{
    /* K = 1 / r^2 everywhere: an average of it is the same, however wide */
    double r = 1.3;
    ps_mesh m;
    ps_shape s;
    shape_icosphere(&m, r, 4);
    make_shape(&m, &s);
    double *K = gc_at(&s, 0.1), worst = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        worst = fmax(worst, fabs(K[t] * r * r - 1));
    CHECK(worst < 0.02);
    free(K);
    ps_shape_free(&s);
}

static void gc_torus(void)
{
    /* K = cos v / (r (R + r cos v)): positive outside, negative inside; at a scale below the tube's size
     * the outer equator still reads near its value (1 / (r (R + r))) and the inner near its own */
    double R = 2.0, r = 0.7;
    ps_mesh m;
    ps_shape s;
    shape_torus(&m, R, r, 96, 48);
    make_shape(&m, &s);
    double *raw = gc_at(&s, 0), *K = gc_at(&s, 0.02);
    double out_k = 1 / (r * (R + r)), in_k = -1 / (r * (R - r));
    int outer = 0, inner = 0, bad = 0;
    double dev_raw = 0, dev_avg = 0;
    for (size_t t = 0; t < s.mesh.nt; t++) {
        const double *c = s.geom.centroid + 3 * t;
        double rho = hypot(c[0], c[1]), cosv = (rho - R) / r, exact = cosv / (r * (R + r * cosv));
        if (rho > R + 0.95 * r) {
            outer++;
            bad += !(K[t] > 0.8 * out_k && K[t] < 1.2 * out_k);
        }
        if (rho < R - 0.95 * r) {
            inner++;
            bad += !(K[t] < 0.8 * in_k && K[t] > 1.2 * in_k);
        }
        dev_raw += fabs(raw[t] - exact) / (double)s.mesh.nt, dev_avg += fabs(K[t] - exact) / (double)s.mesh.nt;
    }
    CHECK(bad == 0);
    CHECK(outer > 50 && inner > 50);
    /* at this scale the average stays close to the exact curvature (a small blur, no bias to speak of) */
    CHECK(dev_avg < 0.05 && dev_raw < 0.05);
    free(K), free(raw);
    ps_shape_free(&s);
}

/* The sampled average (fine meshes) against the exact one on a torus of 36,864 triangles, 190 to a disc.
 * A smooth field (height) comes out within 2 % of its range everywhere. Noise (sin of the index, in
 * [-1, 1]) averages to a field still rough from triangle to triangle, which centres r/6 apart cannot
 * follow: it is judged against the input's range, within 1.5 % everywhere and 0.3 % on average. A
 * constant is kept, the bits are the same for any thread count, and ps_disc_average switches to it past
 * PS_DISC_EXACT_MAX triangles a disc. */
static void sampled(void)
{
    ps_mesh m;
    ps_shape s;
    ps_error e;
    shape_torus(&m, 2.0, 0.7, 192, 96);
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    size_t nt = s.mesh.nt;
    double *val = malloc(nt * 2 * sizeof *val), *ex = malloc(nt * 2 * sizeof *ex), *sa = malloc(nt * 2 * sizeof *sa);
    double *sb = malloc(nt * 2 * sizeof *sb);
    for (size_t t = 0; t < nt; t++) /* noise, and a smooth field */
        val[2 * t] = sin(0.37 * (double)t), val[2 * t + 1] = s.geom.centroid[3 * t + 2];
    double radius = 0.6;
    CHECK_OK(ps_disc_average(&s, radius, 2, val, 2, ex, &e), &e); /* exact: 190 triangles a disc */
    CHECK_OK(ps_disc_average_sampled(&s, radius, radius / PS_DISC_SPACING_DIV, 1, val, 2, sa, &e), &e);
    CHECK_OK(ps_disc_average_sampled(&s, radius, radius / PS_DISC_SPACING_DIV, 3, val, 2, sb, &e), &e);
    CHECK(memcmp(sa, sb, nt * 2 * sizeof *sa) == 0);
    for (int k = 0; k < 2; k++) {
        double lo = INFINITY, hi = -INFINITY, worst = 0, mean = 0;
        for (size_t t = 0; t < nt; t++) {
            lo = fmin(lo, ex[2 * t + k]), hi = fmax(hi, ex[2 * t + k]);
            worst = fmax(worst, fabs(sa[2 * t + k] - ex[2 * t + k]));
            mean += fabs(sa[2 * t + k] - ex[2 * t + k]) / (double)nt;
        }
        printf("  %s field: exact range %.4f, sampled off by %.4f at most, %.5f on average\n", k ? "smooth" : "noise",
               hi - lo, worst, mean);
        if (k)
            CHECK(worst < 0.02 * (hi - lo) && mean < 0.003 * (hi - lo));
        else
            CHECK(worst < 0.015 * 2 && mean < 0.003 * 2);
    }
    for (size_t t = 0; t < nt; t++)
        val[2 * t] = val[2 * t + 1] = 0.3;
    CHECK_OK(ps_disc_average_sampled(&s, radius, radius / PS_DISC_SPACING_DIV, 2, val, 2, sa, &e), &e);
    double off = 0;
    for (size_t t = 0; t < 2 * nt; t++)
        off = fmax(off, fabs(sa[t] - 0.3));
    CHECK(off < 1e-14);
    /* past the switch, ps_disc_average is the sampled average */
    double big = 1.2 * sqrt(PS_DISC_EXACT_MAX * s.geom.total_area / (M_PI * (double)nt));
    for (size_t t = 0; t < nt; t++)
        val[2 * t] = sin(0.37 * (double)t), val[2 * t + 1] = s.geom.centroid[3 * t + 2];
    CHECK_OK(ps_disc_average(&s, big, 2, val, 2, ex, &e), &e);
    CHECK_OK(ps_disc_average_sampled(&s, big, big / PS_DISC_SPACING_DIV, 2, val, 2, sa, &e), &e);
    CHECK(memcmp(ex, sa, nt * 2 * sizeof *sa) == 0);
    free(val), free(ex), free(sa), free(sb);
    ps_shape_free(&s);
}

int main(void)
{
    RUN(brute_force);
    RUN(sampled);
    RUN(constant_stays);
    RUN(gc_sphere);
    RUN(gc_torus);
    TEST_END();
}
