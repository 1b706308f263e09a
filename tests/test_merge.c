/* test_merge.c — the small-segment merge against a brute-force oracle: recompute the segments every round,
 * merge the smallest piece under the threshold into the neighbour it shares the longest border with, until
 * none is left (isolated pieces stay). Random labellings with many tiny pieces on a sphere and on two
 * separate components; the results must be identical, and no piece may stay under the threshold unless it
 * is alone on its component. */
#include "testlib.h"

#include <string.h>

#include "../core/metrics.h"
#include "../core/segmenter.h"
#include "../core/shape.h"
#include "../core/vec3.h"
#include "shapes.h"

static void reference(const ps_shape *s, uint32_t *labels, double min_share)
{
    const ps_mesh *m = &s->mesh;
    size_t nf = m->nf, nt = m->nt;
    uint32_t *seg = malloc(nf * sizeof *seg);
    unsigned char *skip = calloc(nt + 1, 1); /* by first triangle: isolated pieces */
    for (;;) {
        size_t ns = ps_segments_from_labels(s, labels, seg);
        double *area = calloc(ns, sizeof *area), *border = calloc(ns, sizeof *border);
        uint32_t *lab = malloc(ns * sizeof *lab), *first = malloc(ns * sizeof *first);
        for (size_t k = 0; k < ns; k++)
            first[k] = UINT32_MAX;
        for (size_t t = 0; t < nt; t++) {
            uint32_t k = seg[m->tri_face[t]];
            area[k] += s->geom.area[t], lab[k] = labels[m->tri_face[t]];
            if (first[k] == UINT32_MAX)
                first[k] = (uint32_t)t;
        }
        size_t small = ns;
        for (size_t k = 0; k < ns; k++)
            if (!skip[first[k]] && area[k] < min_share * s->geom.total_area && (small == ns || area[k] < area[small]))
                small = k;
        int stop = small == ns || ns < 2;
        if (!stop) {
            for (size_t t = 0; t < nt; t++)
                if (seg[m->tri_face[t]] == small)
                    for (uint32_t j = s->topo.adj_start[t]; j < s->topo.adj_start[t + 1]; j++) {
                        uint32_t u = seg[m->tri_face[s->topo.adj_tri[j]]], e = s->topo.adj_edge[j];
                        if (u != small)
                            border[u] += v3_dist(m->v + 3 * (size_t)s->topo.edge_v[2 * e], m->v + 3 * (size_t)s->topo.edge_v[2 * e + 1]);
                    }
            size_t best = ns;
            for (size_t k = 0; k < ns; k++)
                if (border[k] > 0 && (best == ns || border[k] > border[best]))
                    best = k;
            if (best == ns)
                skip[first[small]] = 1;
            else
                for (size_t f = 0; f < nf; f++)
                    if (seg[f] == small)
                        labels[f] = lab[best];
        }
        free(area), free(border), free(lab), free(first);
        if (stop)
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
    /* afterwards no piece is under the threshold, except one alone on its component */
    size_t ns = ps_segments_from_labels(&s, b, sg);
    double *area = calloc(ns, sizeof *area);
    for (size_t t = 0; t < s.mesh.nt; t++)
        area[sg[s.mesh.tri_face[t]]] += s.geom.area[t];
    size_t under = 0;
    for (size_t k = 0; k < ns; k++)
        under += area[k] < share * s.geom.total_area;
    CHECK(under <= s.topo.ncomp);
    free(area), free(orig);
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

int main(void)
{
    RUN(merge_equals_reference);
    TEST_END();
}
