/* test_patch_rand.c — the patch-level Rand index against the face-level oracle (segments of the faces'
 * labels, then ps_rand_index) on random patch labellings of METIS patches: a sphere, a torus and two
 * separate cubes (segments must not cross components), with references of a few regions and of noise. */
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/metrics.h"
#include "../core/patch_rand.h"
#include "../core/shape.h"
#include "shapes.h"

static uint64_t rs = 7;
static uint32_t rnd(uint32_t n)
{
    rs = rs * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)((rs >> 33) % n);
}

static void check_mesh(ps_mesh *mesh, size_t npatch)
{
    ps_shape s;
    ps_error e;
    CHECK_OK(ps_shape_from_mesh(mesh, &s, &e), &e);
    size_t nf = s.mesh.nf, nt = s.mesh.nt;
    double *feat = calloc(nt * 3, sizeof *feat);
    for (size_t t = 0; t < nt; t++) /* any features: the patches do not depend on them */
        feat[3 * t] = s.geom.centroid[3 * t];
    ps_patch_graph g;
    CHECK_OK(ps_patch_graph_build(&s, feat, 3, npatch, PS_REP_AREA_MEAN, &g, &e), &e);
    uint32_t *ref = malloc(nf * sizeof *ref), *pl = malloc(g.np * sizeof *pl), *fl = malloc(nf * sizeof *fl);
    uint32_t *sg = malloc(nf * sizeof *sg);
    for (int mode = 0; mode < 2; mode++) {
        for (size_t f = 0; f < nf; f++) /* a few large regions by face order, or noise */
            ref[f] = mode == 0 ? (uint32_t)(f * 5 / nf) * 7 + 3 : rnd(1000);
        ps_patch_rand r;
        CHECK_OK(ps_patch_rand_init(&r, &s, &g, ref, &e), &e);
        for (int round = 0; round < 20; round++) {
            uint32_t k = 1 + (uint32_t)round % 6;
            for (size_t p = 0; p < g.np; p++)
                pl[p] = rnd(k);
            for (size_t t = 0; t < nt; t++)
                fl[s.mesh.tri_face[t]] = pl[g.patch[t]];
            size_t ns_face = ps_segments_from_labels(&s, fl, sg), ns_patch = 0;
            double want = ps_rand_index(nf, sg, ref), got = ps_patch_rand_score(&r, pl, &ns_patch);
            CHECK_NEAR(got, want, 1e-12);
            CHECK(ns_patch == ns_face);
        }
        ps_patch_rand_free(&r);
    }
    free(ref), free(pl), free(fl), free(sg), free(feat);
    ps_patch_graph_free(&g);
    ps_shape_free(&s);
}

static void equals_face_level(void)
{
    ps_mesh m;
    shape_icosphere(&m, 1.0, 4); /* 5120 triangles */
    check_mesh(&m, 120);
    shape_torus(&m, 1.0, 0.3, 60, 20);
    check_mesh(&m, 60);
    shape_two_cubes(&m);
    check_mesh(&m, 6);
    shape_box_grid(&m, 2, 1, 1, 6);
    check_mesh(&m, 500); /* more patches asked than sensible: still one or more faces each */
}

int main(void)
{
    RUN(equals_face_level);
    TEST_END();
}
