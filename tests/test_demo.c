/* test_demo.c — the generated category: closed, manifold, one component, outward, 5K-30K faces; ground
 * truth covers every face with connected segments; deterministic per seed. */
#include "testlib.h"

#include <string.h>

#include "../core/demo/creature.h"
#include "../core/shape.h"

static void creatures(void)
{
    for (int i = 0; i < 4; i++) {
        ps_creature c;
        ps_error e;
        ps_error_clear(&e);
        CHECK_OK(ps_creature_make(1, i, 8000 + 4000 * i, 2, &c, &e), &e);
        size_t nt = c.mesh.nt, nseg = c.nseg;
        CHECK(nt >= 5000 && nt <= 30000);
        uint32_t *seg = malloc(nt * sizeof *seg), *part = malloc(nt * sizeof *part);
        memcpy(seg, c.segment, nt * sizeof *seg);
        memcpy(part, c.part, nt * sizeof *part);
        int legs = c.nlegs;
        ps_mesh m = c.mesh;
        c.mesh.v = NULL, c.mesh.tri = NULL, c.mesh.tri_face = NULL;
        ps_shape s;
        CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
        CHECK(s.topo.n_boundary_edges == 0 && s.topo.n_nonmanifold_edges == 0 && s.topo.ncomp == 1);
        CHECK(s.orient.tris_flipped == 0 && s.geom.n_degenerate == 0);
        CHECK((long)s.mesh.nv - (long)s.topo.ne + (long)s.mesh.nt == 2); /* genus 0 */
        CHECK(legs >= 4 && legs <= 8);
        /* every face labelled; every segment present and one connected piece */
        size_t *count = calloc(nseg, sizeof *count);
        for (size_t t = 0; t < nt; t++) {
            CHECK(seg[t] < nseg && part[t] < PS_PART_COUNT);
            if (seg[t] < nseg)
                count[seg[t]]++;
        }
        size_t legsegs = 0;
        for (size_t k = 0; k < nseg; k++)
            CHECK(count[k] > 0);
        unsigned char *seen = calloc(nt, 1);
        uint32_t *stack = malloc(nt * sizeof *stack);
        size_t pieces = 0;
        for (size_t t = 0; t < nt; t++) {
            if (seen[t])
                continue;
            pieces++;
            size_t sp = 0;
            stack[sp++] = (uint32_t)t;
            seen[t] = 1;
            while (sp) {
                uint32_t u = stack[--sp];
                for (uint32_t j = s.topo.adj_start[u]; j < s.topo.adj_start[u + 1]; j++) {
                    uint32_t v = s.topo.adj_tri[j];
                    if (!seen[v] && seg[v] == seg[u])
                        seen[v] = 1, stack[sp++] = v;
                }
            }
        }
        CHECK(pieces == nseg);
        for (size_t t = 0; t < nt; t++)
            if (part[t] == PS_PART_LEG)
                seen[seg[t]] = 2;
        for (size_t k = 0; k < nseg; k++)
            legsegs += seen[k] == 2;
        CHECK(legsegs == (size_t)legs);
        free(count), free(seen), free(stack), free(seg), free(part);
        ps_creature_free(&c);
        ps_shape_free(&s);
    }
}

static void deterministic(void)
{
    ps_creature a, b, d;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_creature_make(42, 3, 9000, 1, &a, &e), &e);
    CHECK_OK(ps_creature_make(42, 3, 9000, 2, &b, &e), &e);
    CHECK_OK(ps_creature_make(43, 3, 9000, 2, &d, &e), &e);
    CHECK(a.mesh.nv == b.mesh.nv && a.mesh.nt == b.mesh.nt);
    if (a.mesh.nv == b.mesh.nv && a.mesh.nt == b.mesh.nt) {
        CHECK(memcmp(a.mesh.v, b.mesh.v, 3 * a.mesh.nv * sizeof(double)) == 0);
        CHECK(memcmp(a.mesh.tri, b.mesh.tri, 3 * a.mesh.nt * sizeof(uint32_t)) == 0);
        CHECK(memcmp(a.segment, b.segment, a.mesh.nt * sizeof(uint32_t)) == 0);
    }
    CHECK(a.mesh.nv != d.mesh.nv || memcmp(a.mesh.v, d.mesh.v, 3 * a.mesh.nv * sizeof(double)) != 0);
    ps_creature_free(&a), ps_creature_free(&b), ps_creature_free(&d);
}

int main(void)
{
    RUN(creatures);
    RUN(deterministic);
    TEST_END();
}
