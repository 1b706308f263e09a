/* test_merge.c — the small-segment merge against a brute-force oracle: recompute the segments every round,
 * merge the smallest piece under the threshold into the neighbour it shares the longest border with whose
 * label does not join two large pieces, until none is left (isolated pieces, and pieces with no such
 * border, stay). Random labellings with many tiny pieces on a sphere and on two separate components, and a
 * tube's ring between two halves of one label; the results must be identical, and a piece may stay under
 * the threshold only alone on its component or between large pieces of each neighbour's label. One merge
 * through rising thresholds gives each threshold's result. */
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/merge_flat.h"
#include "../core/merge_small.h"
#include "../core/metrics.h"
#include "../core/segmenter.h"
#include "../core/shape.h"
#include "../core/vec3.h"
#include "shapes.h"

static void reference(const ps_shape *s, uint32_t *labels, double min_share)
{
    const ps_mesh *m = &s->mesh;
    size_t nf = m->nf, nt = m->nt;
    double guard = PS_MERGE_APART_SHARE * s->geom.total_area;
    uint32_t *seg = malloc(nf * sizeof *seg);
    unsigned char *skip = calloc(nt + 1, 1); /* by first triangle: isolated pieces */
    for (;;) {
        size_t ns = ps_segments_from_labels(s, labels, seg);
        double *area = calloc(ns, sizeof *area), *border = calloc(ns, sizeof *border);
        uint32_t *lab = malloc(ns * sizeof *lab), *first = malloc(ns * sizeof *first);
        unsigned char *tried = calloc(ns, 1);
        for (size_t k = 0; k < ns; k++)
            first[k] = UINT32_MAX;
        for (size_t t = 0; t < nt; t++) {
            uint32_t k = seg[m->tri_face[t]];
            area[k] += s->geom.area[t], lab[k] = labels[m->tri_face[t]];
            if (first[k] == UINT32_MAX)
                first[k] = (uint32_t)t;
        }
        /* the pieces under the threshold from the smallest up; the first that has a border to take (one
         * whose label does not join two large pieces) takes it, and the segments are counted again */
        int merged = 0;
        while (!merged && ns >= 2) {
            size_t small = ns;
            for (size_t k = 0; k < ns; k++)
                if (!tried[k] && !skip[first[k]] && area[k] < min_share * s->geom.total_area &&
                    (small == ns || area[k] < area[small]))
                    small = k;
            if (small == ns)
                break;
            tried[small] = 1;
            memset(border, 0, ns * sizeof *border);
            for (size_t t = 0; t < nt; t++)
                if (seg[m->tri_face[t]] == small)
                    for (uint32_t j = s->topo.adj_start[t]; j < s->topo.adj_start[t + 1]; j++) {
                        uint32_t u = seg[m->tri_face[s->topo.adj_tri[j]]], e = s->topo.adj_edge[j];
                        if (u != small)
                            border[u] += v3_dist(m->v + 3 * (size_t)s->topo.edge_v[2 * e], m->v + 3 * (size_t)s->topo.edge_v[2 * e + 1]);
                    }
            size_t best = ns, any = 0;
            for (size_t k = 0; k < ns; k++) {
                if (!(border[k] > 0))
                    continue;
                any = 1;
                size_t large = 0;
                for (size_t z = 0; z < ns; z++)
                    large += border[z] > 0 && lab[z] == lab[k] && area[z] >= guard;
                if (large < 2 && (best == ns || border[k] > border[best]))
                    best = k;
            }
            if (!any)
                skip[first[small]] = 1;
            else if (best < ns) {
                for (size_t f = 0; f < nf; f++)
                    if (seg[f] == small)
                        labels[f] = lab[best];
                merged = 1;
            }
        }
        free(area), free(border), free(lab), free(first), free(tried);
        if (!merged)
            break;
    }
    free(seg), free(skip);
}

static uint64_t rs = 1;
static uint32_t rnd(uint32_t n)
{
    rs = rs * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)((rs >> 33) % n);
}

static void check_case(ps_mesh *mesh, int mode, double share)
{
    ps_shape s;
    ps_error e;
    CHECK_OK(ps_shape_from_mesh(mesh, &s, &e), &e);
    size_t nf = s.mesh.nf;
    uint32_t *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b), *sg = malloc(nf * sizeof *sg);
    for (size_t f = 0; f < nf; f++) /* mode 0: noise everywhere; 1: large regions with sprinkled noise */
        a[f] = mode == 0 ? rnd(4) : (rnd(10) == 0 ? rnd(6) : (uint32_t)(f * 3 / nf));
    memcpy(b, a, nf * sizeof *a);
    uint32_t *orig = malloc(nf * sizeof *orig);
    memcpy(orig, a, nf * sizeof *a);
    reference(&s, a, share);
    CHECK_OK(ps_merge_small_segments(&s, b, share, &e), &e);
    CHECK(memcmp(a, b, nf * sizeof *a) == 0);
    CHECK(mode != 0 || memcmp(orig, b, nf * sizeof *b) != 0); /* the noise did get merged */
    /* afterwards a piece under the threshold is alone on its component, or each of its neighbours' labels
     * would join two large pieces */
    ps_seg_graph rg;
    CHECK_OK(ps_seg_graph_build(&s, b, &rg, &e), &e);
    size_t alone = 0;
    for (size_t k = 0; k < rg.ns; k++) {
        if (!(rg.area[k] < share * s.geom.total_area))
            continue;
        alone += rg.nb_start[k] == rg.nb_start[k + 1];
        for (uint32_t q = rg.nb_start[k]; q < rg.nb_start[k + 1]; q++) {
            size_t large = 0;
            for (uint32_t z = rg.nb_start[k]; z < rg.nb_start[k + 1]; z++) { /* distinct large neighbours */
                uint32_t u = rg.nb[z].to;
                int dup = 0;
                for (uint32_t y = rg.nb_start[k]; y < z; y++)
                    dup |= rg.nb[y].to == u;
                large += !dup && rg.lab[u] == rg.lab[rg.nb[q].to] && rg.area[u] >= PS_MERGE_APART_SHARE * s.geom.total_area;
            }
            CHECK(large >= 2);
        }
    }
    CHECK(alone <= s.topo.ncomp);
    ps_seg_graph_free(&rg);
    /* one merge through rising thresholds: each level is the labelling the reference gives at it, and its
     * pieces are exactly that labelling's segments */
    double lv[3] = {share / 4, share / 2, share};
    ps_seg_graph g;
    CHECK_OK(ps_seg_graph_build(&s, orig, &g, &e), &e);
    uint32_t *root = malloc(3 * g.ns * sizeof *root), *c = malloc(nf * sizeof *c), *pc = malloc(nf * sizeof *pc);
    CHECK_OK(ps_seg_graph_merge_levels(&g, lv, 3, s.geom.total_area, root, NULL, &e), &e);
    for (int l = 0; l < 3; l++) {
        memcpy(c, orig, nf * sizeof *c);
        reference(&s, c, lv[l]);
        int same = 1;
        for (size_t f = 0; f < nf; f++)
            same &= c[f] == g.lab[root[(size_t)l * g.ns + g.seg[f]]];
        CHECK(same);
        for (size_t f = 0; f < nf; f++)
            pc[f] = root[(size_t)l * g.ns + g.seg[f]];
        ps_segments_from_labels(&s, c, sg);
        CHECK(ps_rand_index(nf, sg, pc) == 0);
    }
    double down[2] = {share, share / 2};
    CHECK(ps_seg_graph_merge_levels(&g, down, 2, s.geom.total_area, root, NULL, &e) == PS_EUSAGE);
    free(root), free(c), free(pc);
    ps_seg_graph_free(&g);
    free(orig);
    ps_shape_free(&s);
    free(a), free(b), free(sg);
}

static void merge_equals_reference(void)
{
    for (int round = 0; round < 6; round++) {
        ps_mesh m;
        shape_icosphere(&m, 1.0, 3); /* 1280 triangles */
        check_case(&m, round % 2, round < 2 ? 0.01 : round < 4 ? 0.05 : 0.2);
        shape_two_cubes(&m); /* two components: a piece alone on one must not stop the rest */
        check_case(&m, 0, 0.6);
        shape_torus(&m, 1.0, 0.3, 40, 16);
        check_case(&m, round % 2, 0.03);
    }
}

/* A ring of a tube between two large halves of one label: merging it would make the tube one segment, so it
 * stays; split into two half-rings of two labels, the smaller half takes the other's label (its next longest
 * border), and the ring is still one piece of its own. The reference agrees in both. */
static void ring_between_halves(void)
{
    for (int halves = 0; halves < 2; halves++) {
        ps_mesh mesh;
        shape_cylinder(&mesh, 0.2, 4.0, 16, 40);
        ps_shape s;
        ps_error e;
        CHECK_OK(ps_shape_from_mesh(&mesh, &s, &e), &e);
        size_t nf = s.mesh.nf, nu = 16;
        uint32_t *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b), *sg = malloc(nf * sizeof *sg);
        for (size_t t = 0; t < s.mesh.nt; t++) { /* ring 20's triangles are 2 * 20 * nu .. 2 * 21 * nu - 1 */
            size_t ring = t < 2 * 40 * nu ? t / (2 * nu) : 99, j = t % (2 * nu) / 2;
            a[s.mesh.tri_face[t]] = ring == 20 ? (halves && j < nu / 2 ? 2 : 1) : 0;
        }
        memcpy(b, a, nf * sizeof *a);
        CHECK_OK(ps_merge_small_segments(&s, b, 0.05, &e), &e);
        reference(&s, a, 0.05);
        CHECK(memcmp(a, b, nf * sizeof *a) == 0);
        CHECK(ps_segments_from_labels(&s, b, sg) == 3);
        uint32_t ring_label = b[s.mesh.tri_face[2 * 20 * nu]]; /* with halves, whichever half was smaller went */
        CHECK(ring_label == 1 || (halves && ring_label == 2));
        for (size_t t = 0; t < 2 * 40 * nu; t++)
            CHECK(b[s.mesh.tri_face[t]] == (t / (2 * nu) == 20 ? ring_label : 0u));
        ps_shape_free(&s);
        free(a), free(b), free(sg);
    }
}

/* The flat-border merge recomputed from scratch every round: segments, then every pair's border length and
 * concave length, then the least concave pair under the threshold (ties: lower segment ids, which follow
 * mesh order), the smaller piece relabelled to the larger's label. */
static void flat_reference(const ps_shape *s, uint32_t *labels, double thr)
{
    const ps_mesh *m = &s->mesh;
    size_t nf = m->nf, nt = m->nt;
    uint32_t *seg = malloc(nf * sizeof *seg);
    for (;;) {
        size_t ns = ps_segments_from_labels(s, labels, seg);
        double *len = calloc(ns * ns, sizeof *len), *conc = calloc(ns * ns, sizeof *conc), *area = calloc(ns, sizeof *area);
        uint32_t *lab = malloc(ns * sizeof *lab);
        for (size_t t = 0; t < nt; t++) {
            uint32_t a = seg[m->tri_face[t]];
            area[a] += s->geom.area[t], lab[a] = labels[m->tri_face[t]];
            for (uint32_t j = s->topo.adj_start[t]; j < s->topo.adj_start[t + 1]; j++) {
                uint32_t u = s->topo.adj_tri[j], b = seg[m->tri_face[u]], e = s->topo.adj_edge[j];
                if (u <= t || a == b)
                    continue;
                double l = v3_dist(m->v + 3 * (size_t)s->topo.edge_v[2 * e], m->v + 3 * (size_t)s->topo.edge_v[2 * e + 1]);
                double turn = s->geom.dihedral[j];
                size_t lo = a < b ? a : b, hi = a < b ? b : a;
                len[lo * ns + hi] += l, conc[lo * ns + hi] += l * (turn < 0 ? -turn : 0);
            }
        }
        size_t ba = ns, bb = ns;
        double bc = INFINITY;
        for (size_t a = 0; a < ns; a++)
            for (size_t b = a + 1; b < ns; b++)
                if (len[a * ns + b] > 0 && conc[a * ns + b] / len[a * ns + b] < thr && conc[a * ns + b] / len[a * ns + b] < bc)
                    bc = conc[a * ns + b] / len[a * ns + b], ba = a, bb = b;
        if (ba < ns) {
            size_t big = area[ba] >= area[bb] ? ba : bb, small = big == ba ? bb : ba;
            for (size_t f = 0; f < nf; f++)
                if (seg[f] == small)
                    labels[f] = lab[big];
        }
        free(len), free(conc), free(area), free(lab);
        if (ba == ns)
            break;
    }
    free(seg);
}

static void flat_case(ps_mesh *mesh, double thr, int mode, int expect)
{
    ps_shape s;
    ps_error e;
    /* jitter the vertices, so no two borders are equally concave but by design (flat ones: exactly 0) */
    for (size_t v = 0; v < 3 * mesh->nv; v++)
        mesh->v[v] += 1e-3 * ((double)rnd(1000) / 1000 - 0.5);
    CHECK_OK(ps_shape_from_mesh(mesh, &s, &e), &e);
    size_t nf = s.mesh.nf;
    uint32_t *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b), *sg = malloc(nf * sizeof *sg);
    for (size_t t = 0; t < s.mesh.nt; t++) { /* slabs across the shape (and noise) */
        const double *c = s.geom.centroid + 3 * t;
        a[s.mesh.tri_face[t]] = mode == 0 ? (uint32_t)(4 + floor(c[0] * 3)) : rnd(20) == 0 ? 9 : (uint32_t)(4 + floor(c[1] * 2));
    }
    memcpy(b, a, nf * sizeof *a);
    size_t before = ps_segments_from_labels(&s, a, sg);
    flat_reference(&s, a, thr);
    CHECK_OK(ps_merge_flat_borders(&s, b, thr, &e), &e);
    CHECK(memcmp(a, b, nf * sizeof *a) == 0);
    size_t after = ps_segments_from_labels(&s, b, sg);
    CHECK(after <= before);
    /* expect: 0 unchanged, 1 one segment left, 2 fewer segments */
    CHECK((expect == 0 ? after == before : expect == 1 ? after == 1 : after < before));
    free(a), free(b), free(sg);
    ps_shape_free(&s);
}

static void flat_merge_equals_reference(void)
{
    ps_mesh m;
    /* a box: its faces meet at convex edges (no concavity), so with any threshold every slab joins */
    shape_box_grid(&m, 3, 2, 1, 4);
    flat_case(&m, 0.05, 0, 1);
    shape_icosphere(&m, 1.0, 3);
    flat_case(&m, 0.05, 1, 1);
    shape_torus(&m, 1.0, 0.4, 40, 16); /* the inner ring is concave: borders there are not flat */
    flat_case(&m, 0.02, 0, 2);
    shape_torus(&m, 1.0, 0.4, 40, 16);
    flat_case(&m, 0.2, 1, 2);
    shape_torus(&m, 1.0, 0.4, 40, 16);
    flat_case(&m, 0, 1, 0); /* nothing is below 0: unchanged */
}

int main(void)
{
    RUN(merge_equals_reference);
    RUN(ring_between_halves);
    RUN(flat_merge_equals_reference);
    TEST_END();
}
