/* test_split.c — the crease split. A small cube standing on a large one (quad faces, so a file face has two
 * triangles) meets it along a closed 90-degree concave loop: it must come off as one new label at any
 * threshold below 90 degrees and stay at any above; an L-shaped prism's concave edge is not closed and must
 * cut nothing. On a bumpy sphere with random regions the pieces must equal a breadth-first oracle's, and
 * the partition must not depend on how the labels are numbered. The finished labelling's labels
 * (ps_finish_labels' semantic) must be the input's: a split piece keeps the label it came from. */
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/metrics.h"
#include "../core/segmenter.h"
#include "../core/shape.h"
#include "../core/split_creases.h"
#include "shapes.h"

/* quads (a, b, c, d) over vertex rows v[nv*3]; the shape loader makes the winding consistent and outward */
static void soup_mesh(const double *v, size_t nv, const int (*q)[4], size_t nq, ps_mesh *m)
{
    ps_polysoup s = {0};
    s.nv = nv, s.v = malloc(3 * nv * sizeof *s.v);
    memcpy(s.v, v, 3 * nv * sizeof *s.v);
    s.nf = nq, s.fstart = malloc((nq + 1) * sizeof *s.fstart), s.fidx = malloc(4 * nq * sizeof *s.fidx);
    for (size_t f = 0; f < nq; f++) {
        s.fstart[f] = 4 * f;
        for (int k = 0; k < 4; k++)
            s.fidx[4 * f + (size_t)k] = q[f][k];
    }
    s.fstart[nq] = 4 * nq;
    ps_error e;
    CHECK_OK(ps_mesh_from_polysoup(&s, "test", m, &e), &e);
    ps_polysoup_free(&s);
}

/* a 2x2x1 box with a 1x1x1 cube on its top face: 17 quads */
static void stepped_cube(ps_mesh *m)
{
    static const double v[] = {
        0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0,                 /* 0-3 bottom */
        0, 0, 1, 2, 0, 1, 2, 2, 1, 0, 2, 1,                 /* 4-7 box top, outer */
        0.5, 0.5, 1, 1.5, 0.5, 1, 1.5, 1.5, 1, 0.5, 1.5, 1, /* 8-11 box top, inner */
        0.5, 0.5, 2, 1.5, 0.5, 2, 1.5, 1.5, 2, 0.5, 1.5, 2, /* 12-15 small cube top */
    };
    static const int q[][4] = {
        {0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7},        /* box */
        {4, 5, 9, 8}, {5, 6, 10, 9}, {6, 7, 11, 10}, {7, 4, 8, 11},                  /* ring of its top */
        {8, 9, 13, 12}, {9, 10, 14, 13}, {10, 11, 15, 14}, {11, 8, 12, 15},          /* small cube's sides */
        {12, 13, 14, 15},                                                            /* its top */
    };
    soup_mesh(v, sizeof v / sizeof v[0] / 3, q, sizeof q / sizeof q[0], m);
}

/* an L-shaped prism: the inner corner is a concave edge from one end cap to the other */
static void l_prism(ps_mesh *m)
{
    static const double v[] = {
        0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0, /* 0-5 the L at z = 0 */
        0, 0, 1, 2, 0, 1, 2, 1, 1, 1, 1, 1, 1, 2, 1, 0, 2, 1, /* 6-11 at z = 1 */
    };
    static const int q[][4] = {
        {0, 1, 2, 3}, {0, 3, 4, 5}, {6, 9, 8, 7}, {6, 11, 10, 9}, /* caps (each L as two quads) */
        {0, 6, 7, 1}, {1, 7, 8, 2}, {2, 8, 9, 3}, {3, 9, 10, 4}, {4, 10, 11, 5}, {5, 11, 6, 0},
    };
    soup_mesh(v, sizeof v / sizeof v[0] / 3, q, sizeof q / sizeof q[0], m);
}

static size_t distinct(const uint32_t *l, size_t n)
{
    size_t c = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = 0;
        while (j < i && l[j] != l[i])
            j++;
        c += j == i;
    }
    return c;
}

static void stepped_cube_splits_at_its_loop(void)
{
    double thr[] = {10, 45, 89, 91, 120};
    for (int t = 0; t < 5; t++) {
        ps_mesh m;
        stepped_cube(&m);
        ps_shape s;
        ps_error e;
        CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
        size_t nf = s.mesh.nf, added = 99;
        CHECK(nf == 14 && s.mesh.nt == 28);
        uint32_t *l = calloc(nf, sizeof *l);
        CHECK_OK(ps_split_creases(&s, l, thr[t] * M_PI / 180, &added, &e), &e);
        if (thr[t] < 90) {
            CHECK(added == 1);
            for (size_t f = 0; f < nf; f++) /* the box keeps label 0 (5.75 of area), the cube gets 1 (2.25) */
                CHECK(l[f] == (f >= 9 ? 1u : 0u));
        } else {
            CHECK(added == 0);
            CHECK(distinct(l, nf) == 1 && l[0] == 0);
        }
        free(l);
        ps_shape_free(&s);
    }
}

/* label ids near UINT32_MAX leave no room for new ones: refused, labels unchanged */
static void no_room_for_new_ids(void)
{
    ps_mesh m;
    stepped_cube(&m);
    ps_shape s;
    ps_error e;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    size_t nf = s.mesh.nf;
    uint32_t *l = malloc(nf * sizeof *l);
    for (size_t f = 0; f < nf; f++)
        l[f] = UINT32_MAX - 5;
    CHECK(ps_split_creases(&s, l, 45 * M_PI / 180, NULL, &e) == PS_EINPUT);
    for (size_t f = 0; f < nf; f++)
        CHECK(l[f] == UINT32_MAX - 5);
    free(l);
    ps_shape_free(&s);
}

static void open_crease_cuts_nothing(void)
{
    ps_mesh m;
    l_prism(&m);
    ps_shape s;
    ps_error e;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    size_t nf = s.mesh.nf, added = 99, concave = 0;
    for (size_t j = 0; j < s.topo.adj_start[s.mesh.nt]; j++)
        concave += s.geom.dihedral[j] < -1.0; /* the inner corner, seen from both of its triangles */
    CHECK(concave == 2);
    uint32_t *l = calloc(nf, sizeof *l);
    CHECK_OK(ps_split_creases(&s, l, 10 * M_PI / 180, &added, &e), &e);
    CHECK(added == 0 && distinct(l, nf) == 1);
    free(l);
    ps_shape_free(&s);
}

static uint64_t rs = 7;
static uint32_t rnd(uint32_t n)
{
    rs = rs * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)((rs >> 33) % n);
}

/* pieces by breadth-first search over triangles: same label, not across an edge sharper than thr, and
 * every triangle of a file face together; piece[t] = the piece's index */
static size_t oracle(const ps_shape *s, const uint32_t *labels, double thr, uint32_t *piece)
{
    const ps_mesh *m = &s->mesh;
    size_t nt = m->nt, np = 0;
    uint32_t *q = malloc(nt * sizeof *q);
    for (size_t t = 0; t < nt; t++)
        piece[t] = UINT32_MAX;
    for (size_t t0 = 0; t0 < nt; t0++) {
        if (piece[t0] != UINT32_MAX)
            continue;
        size_t h = 0, n = 0;
        q[n++] = (uint32_t)t0, piece[t0] = (uint32_t)np;
        while (h < n) {
            uint32_t t = q[h++];
            for (size_t u = 0; u < nt; u++) /* same file face: brute force */
                if (piece[u] == UINT32_MAX && m->tri_face[u] == m->tri_face[t])
                    q[n++] = (uint32_t)u, piece[u] = (uint32_t)np;
            for (uint32_t j = s->topo.adj_start[t]; j < s->topo.adj_start[t + 1]; j++) {
                uint32_t u = s->topo.adj_tri[j];
                if (piece[u] == UINT32_MAX && labels[m->tri_face[u]] == labels[m->tri_face[t]] &&
                    !(-s->geom.dihedral[j] > thr))
                    q[n++] = u, piece[u] = (uint32_t)np;
            }
        }
        np++;
    }
    free(q);
    return np;
}

/* an icosphere with radial bumps: concave edges everywhere, some loops of them closed */
static void bumpy_sphere(ps_shape *s)
{
    ps_mesh m;
    shape_icosphere(&m, 1.0, 3);
    for (size_t i = 0; i < m.nv; i++) {
        double r = 1 + 0.04 * (double)rnd(1000) / 1000;
        for (int k = 0; k < 3; k++)
            m.v[3 * i + (size_t)k] *= r;
    }
    ps_error e;
    CHECK_OK(ps_shape_from_mesh(&m, s, &e), &e);
}

static void bumpy_sphere_matches_oracle(void)
{
    for (int round = 0; round < 4; round++) {
        ps_shape s;
        ps_error e;
        bumpy_sphere(&s);
        size_t nf = s.mesh.nf, nt = s.mesh.nt;
        uint32_t *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b), *piece = malloc(nt * sizeof *piece);
        for (size_t f = 0; f < nf; f++) { /* octants, relabelled by a permutation in odd rounds */
            const double *c = s.geom.centroid + 3 * f;
            uint32_t o = (c[0] > 0) + 2 * (c[1] > 0) + 4 * (c[2] > 0);
            a[f] = o, b[f] = round % 2 ? (o * 5 + 3) % 8 + 10 : o;
        }
        double thr = (round < 2 ? 2.0 : 6.0) * M_PI / 180;
        uint32_t *seg = malloc(nf * sizeof *seg);
        size_t np = oracle(&s, a, thr, piece), ns = ps_segments_from_labels(&s, a, seg);
        size_t added_a = 0, added_b = 0;
        CHECK_OK(ps_split_creases(&s, a, thr, &added_a, &e), &e);
        CHECK_OK(ps_split_creases(&s, b, thr, &added_b, &e), &e);
        CHECK(added_a == np - ns && added_a == added_b);
        CHECK(round >= 2 || added_a > 0); /* the test does split something */
        /* adjacent triangles: one piece exactly when one output label, under both numberings */
        for (size_t t = 0; t < nt; t++)
            for (uint32_t j = s.topo.adj_start[t]; j < s.topo.adj_start[t + 1]; j++) {
                uint32_t u = s.topo.adj_tri[j], ft = s.mesh.tri_face[t], fu = s.mesh.tri_face[u];
                CHECK((piece[t] == piece[u]) == (a[ft] == a[fu]));
                CHECK((a[ft] == a[fu]) == (b[ft] == b[fu]));
            }
        free(a), free(b), free(piece), free(seg);
        ps_shape_free(&s);
    }
}

/* The clean-up's two outputs: the segment ids are the same whether or not the labels are asked for; with the
 * split alone the labels are exactly the input's; after the merges too, each segment has one label, from the
 * input's set, and a segment that kept its faces' input label shows it. */
static void finish_keeps_labels(void)
{
    for (int round = 0; round < 4; round++) {
        ps_shape s;
        ps_error e;
        bumpy_sphere(&s);
        size_t nf = s.mesh.nf;
        uint32_t *in = malloc(nf * sizeof *in), *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        uint32_t *sem = malloc(nf * sizeof *sem), *seg = malloc(nf * sizeof *seg);
        for (size_t f = 0; f < nf; f++) { /* octants under two numberings, one with gaps */
            const double *c = s.geom.centroid + 3 * f;
            uint32_t o = (c[0] > 0) + 2 * (c[1] > 0) + 4 * (c[2] > 0);
            in[f] = round % 2 ? (o * 5 + 3) % 8 * 3 : o;
        }
        ps_seg_params p;
        ps_seg_params_default(&p);
        p.split_crease = 2.0 * M_PI / 180, p.merge_flat = round < 2 ? 0 : 1.0 * M_PI / 180;
        p.min_segment = round < 2 ? 0 : 0.01;
        memcpy(a, in, nf * sizeof *a), memcpy(b, in, nf * sizeof *b);
        CHECK_OK(ps_finish_labels(&s, a, &p, NULL, &e), &e);
        CHECK_OK(ps_finish_labels(&s, b, &p, sem, &e), &e);
        CHECK(memcmp(a, b, nf * sizeof *a) == 0);
        uint32_t top = 0, split = 0;
        for (size_t f = 0; f < nf; f++)
            top = in[f] > top ? in[f] : top;
        for (size_t f = 0; f < nf; f++)
            split += b[f] > top;
        CHECK(split > 0); /* the test does split something */
        size_t ns = ps_segments_from_labels(&s, b, seg);
        uint32_t *of = malloc(ns * sizeof *of);
        for (size_t k = 0; k < ns; k++)
            of[k] = UINT32_MAX;
        int same = 1, one = 1, known = 1, kept = 1;
        for (size_t f = 0; f < nf; f++) {
            same &= sem[f] == in[f];
            one &= of[seg[f]] == UINT32_MAX || of[seg[f]] == sem[f];
            of[seg[f]] = sem[f];
            int in_set = 0;
            for (size_t q = 0; q < nf && !in_set; q++)
                in_set = in[q] == sem[f];
            known &= in_set;
            kept &= b[f] > top || b[f] != in[f] || sem[f] == in[f];
        }
        CHECK(one && known && kept);
        CHECK(round >= 2 || same);
        free(of), free(in), free(a), free(b), free(sem), free(seg);
        ps_shape_free(&s);
    }
}

int main(void)
{
    RUN(stepped_cube_splits_at_its_loop);
    RUN(open_crease_cuts_nothing);
    RUN(no_room_for_new_ids);
    RUN(bumpy_sphere_matches_oracle);
    RUN(finish_keeps_labels);
    TEST_END();
}
