/* test_patch_rand.c — the patch-level Rand index against the face-level oracle (segments of the faces'
 * labels, then ps_rand_index) on random patch labellings of METIS patches: a sphere, a torus and two
 * separate cubes (segments must not cross components), with references of a few regions and of noise;
 * and with a crease split, against ps_split_creases on the faces, on bumpy spheres. */
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/metrics.h"
#include "../core/patch_rand.h"
#include "../core/shape.h"
#include "../core/split_creases.h"
#include "shapes.h"

static uint64_t rs = 7;
static uint32_t rnd(uint32_t n)
{
    rs = rs * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)((rs >> 33) % n);
}

static void check_mesh(ps_mesh *mesh, size_t npatch, double split)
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
    size_t pieces = 0;
    for (int mode = 0; mode < 2; mode++) {
        for (size_t f = 0; f < nf; f++) /* a few large regions by face order, or noise */
            ref[f] = mode == 0 ? (uint32_t)(f * 5 / nf) * 7 + 3 : rnd(1000);
        ps_patch_rand r, c; /* c: a clone, scored alongside and after r is gone */
        CHECK_OK(ps_patch_rand_init(&r, &s, &g, ref, split, &e), &e);
        CHECK_OK(ps_patch_rand_clone(&c, &r, &e), &e);
        double last = 0;
        for (int round = 0; round < 20; round++) {
            uint32_t k = 1 + (uint32_t)round % 6;
            for (size_t p = 0; p < g.np; p++)
                pl[p] = rnd(k);
            for (size_t t = 0; t < nt; t++)
                fl[s.mesh.tri_face[t]] = pl[g.patch[t]];
            size_t added = 0;
            if (split > 0)
                CHECK_OK(ps_split_creases(&s, fl, split, &added, &e), &e);
            pieces += added;
            size_t ns_face = ps_segments_from_labels(&s, fl, sg), ns_patch = 0;
            double want = ps_rand_index(nf, sg, ref), got = ps_patch_rand_score(&r, pl, &ns_patch);
            CHECK_NEAR(got, want, 1e-12);
            CHECK(ns_patch == ns_face);
            size_t ns_clone = 0;
            CHECK(ps_patch_rand_score(&c, pl, &ns_clone) == got && ns_clone == ns_patch);
            last = got;
        }
        ps_patch_rand_free(&r);
        CHECK(ps_patch_rand_score(&c, pl, NULL) == last); /* it owns its arrays */
        ps_patch_rand_free(&c);
    }
    CHECK(split == 0 || pieces > 0); /* the split did cut something */
    free(ref), free(pl), free(fl), free(sg), free(feat);
    ps_patch_graph_free(&g);
    ps_shape_free(&s);
}

static void equals_face_level(void)
{
    ps_mesh m;
    shape_icosphere(&m, 1.0, 4); /* 5120 triangles */
    check_mesh(&m, 120, 0);
    shape_torus(&m, 1.0, 0.3, 60, 20);
    check_mesh(&m, 60, 0);
    shape_two_cubes(&m);
    check_mesh(&m, 6, 0);
    shape_box_grid(&m, 2, 1, 1, 6);
    check_mesh(&m, 500, 0); /* more patches asked than sensible: still one or more faces each */
}

/* With a crease split: the scorer's segments are those ps_split_creases leaves, on a bumpy sphere whose
 * sharp concave edges close loops inside patches and across them. */
static void equals_face_level_split(void)
{
    for (int round = 0; round < 3; round++) {
        ps_mesh m;
        shape_icosphere(&m, 1.0, 4);
        for (size_t i = 0; i < m.nv; i++) {
            double r = 1 + 0.03 * (double)rnd(1000) / 1000;
            for (int k = 0; k < 3; k++)
                m.v[3 * i + (size_t)k] *= r;
        }
        check_mesh(&m, round == 2 ? 400 : 80, (round == 0 ? 2.0 : 5.0) * M_PI / 180);
    }
}

int main(void)
{
    RUN(equals_face_level);
    RUN(equals_face_level_split);
    TEST_END();
}
