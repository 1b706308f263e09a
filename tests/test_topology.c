/* test_topology.c — counts of polyhedra with known answers, orientation repair, dihedral signs. */
#include "shapes.h"
#include <string.h>
#include "testlib.h"

#include "../core/shape.h"

static void prepare(ps_mesh *m, ps_shape *s)
{
    ps_error e;
    ps_error_clear(&e);
    int rc = ps_shape_from_mesh(m, s, &e);
    CHECK_OK(rc, &e);
}

static void tetrahedron(void)
{
    ps_mesh m;
    ps_shape s;
    shape_tetrahedron(&m);
    prepare(&m, &s);
    CHECK(s.mesh.nv == 4 && s.topo.ne == 6 && s.mesh.nt == 4);
    CHECK(s.topo.ncomp == 1 && s.topo.n_boundary_edges == 0 && s.topo.n_nonmanifold_edges == 0);
    CHECK(s.orient.tris_flipped == 0);
    for (size_t t = 0; t < 4; t++)
        CHECK(s.topo.adj_start[t + 1] - s.topo.adj_start[t] == 3);
    /* every edge of a tetrahedron is convex with turning angle pi - acos(1/3) */
    for (size_t j = 0; j < s.topo.adj_start[4]; j++)
        CHECK_NEAR(s.geom.dihedral[j], M_PI - acos(1.0 / 3.0), 1e-12);
    ps_shape_free(&s);
}

static void cube(void)
{
    ps_mesh m;
    ps_shape s;
    shape_cube(&m, 0, 0, 0);
    prepare(&m, &s);
    CHECK(s.mesh.nv == 8 && s.topo.ne == 18 && s.mesh.nt == 12 && s.topo.ncomp == 1);
    CHECK(s.topo.n_boundary_edges == 0 && s.orient.tris_flipped == 0 && s.orient.comps_inverted == 0);
    CHECK_NEAR(s.geom.total_area, 6.0, 1e-12);
    size_t flat = 0, right = 0;
    for (size_t j = 0; j < s.topo.adj_start[12]; j++) {
        flat += fabs(s.geom.dihedral[j]) < 1e-12;
        right += fabs(s.geom.dihedral[j] - M_PI / 2) < 1e-12;
    }
    CHECK(flat == 12 && right == 24); /* 6 diagonals and 12 cube edges, each seen from both sides */
    ps_shape_free(&s);
}

static void open_box(void)
{
    ps_mesh m;
    ps_shape s;
    shape_open_box(&m);
    prepare(&m, &s);
    CHECK(s.mesh.nt == 10 && s.topo.ne == 17 && s.topo.n_boundary_edges == 4 && s.topo.ncomp == 1);
    CHECK(s.orient.comps_open == 1);
    ps_shape_free(&s);
}

static void two_cubes(void)
{
    ps_mesh m;
    ps_shape s;
    shape_two_cubes(&m);
    prepare(&m, &s);
    CHECK(s.topo.ncomp == 2 && s.topo.ne == 36);
    for (size_t t = 0; t < 24; t++)
        CHECK(s.topo.comp[t] == (t < 12 ? 0u : 1u));
    ps_shape_free(&s);
}

static void repair_orientation(void)
{
    ps_mesh m;
    ps_shape s;
    shape_cube(&m, 0, 0, 0);
    shape_flip(&m, 3);
    shape_flip(&m, 7);
    prepare(&m, &s);
    CHECK(s.orient.tris_flipped == 2 && s.orient.comps_inverted == 0);
    ps_shape_free(&s);
    /* the whole cube inside out: every triangle flipped back */
    shape_cube(&m, 0, 0, 0);
    for (size_t t = 0; t < 12; t++)
        shape_flip(&m, t);
    prepare(&m, &s);
    CHECK(s.orient.comps_inverted == 1 && s.orient.tris_flipped == 12);
    for (size_t t = 0; t < 12; t++) { /* normals point away from the centre */
        double d = 0;
        for (int k = 0; k < 3; k++)
            d += s.geom.normal[3 * t + k] * (s.geom.centroid[3 * t + k] - 0.5);
        CHECK(d > 0);
    }
    ps_shape_free(&s);
}

static void concave_dent(void)
{
    /* a cube whose top is four triangles around a centre pushed down: the four edges to the centre are
     * valleys (concave), the rim stays convex */
    ps_mesh m;
    shape_cube(&m, 0, 0, 0);
    size_t nt = 10;
    uint32_t *tri = malloc(3 * 14 * sizeof *tri);
    double *v = malloc(3 * 9 * sizeof *v);
    memcpy(v, m.v, 3 * 8 * sizeof *v);
    v[24] = 0.5, v[25] = 0.5, v[26] = 0.7;
    size_t k = 0;
    for (size_t t = 0; t < 12; t++)
        if (t != 2 && t != 3) /* drop the top face's two triangles */
            memcpy(tri + 3 * k++, m.tri + 3 * t, 3 * sizeof *tri);
    uint32_t ring[4] = {4, 5, 7, 6};
    for (int i = 0; i < 4; i++) {
        tri[3 * k] = ring[i], tri[3 * k + 1] = ring[(i + 1) % 4], tri[3 * k + 2] = 8;
        k++;
    }
    nt = k;
    free(m.v), free(m.tri), free(m.tri_face);
    m.v = v, m.nv = 9, m.tri = tri, m.nt = nt, m.nf = nt;
    m.tri_face = malloc(nt * sizeof *m.tri_face);
    for (size_t t = 0; t < nt; t++)
        m.tri_face[t] = (uint32_t)t;
    ps_shape s;
    prepare(&m, &s);
    CHECK(s.topo.n_boundary_edges == 0 && s.orient.tris_flipped == 0);
    size_t concave = 0;
    for (size_t t = 0; t < s.mesh.nt; t++)
        for (uint32_t j = s.topo.adj_start[t]; j < s.topo.adj_start[t + 1]; j++) {
            uint32_t e = s.topo.adj_edge[j];
            int to_centre = s.topo.edge_v[2 * e + 1] == 8;
            if (to_centre) {
                CHECK(s.geom.dihedral[j] < 0);
                concave++;
            } else {
                CHECK(s.geom.dihedral[j] >= -1e-12);
            }
        }
    CHECK(concave == 8);
    ps_shape_free(&s);
}

static void nonmanifold_edge(void)
{
    /* three triangles on one edge (0,1): the edge stays one edge, joins nothing, and is reported */
    ps_mesh m = {0};
    double v[] = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1};
    uint32_t t[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    m.v = malloc(sizeof v), m.tri = malloc(sizeof t), m.tri_face = malloc(3 * sizeof *m.tri_face);
    memcpy(m.v, v, sizeof v), memcpy(m.tri, t, sizeof t);
    m.nv = 5, m.nt = m.nf = 3;
    for (int i = 0; i < 3; i++)
        m.tri_face[i] = (uint32_t)i;
    ps_shape s;
    prepare(&m, &s);
    CHECK(s.topo.n_nonmanifold_edges == 1 && s.topo.ne == 7 && s.topo.n_boundary_edges == 6);
    CHECK(s.topo.adj_start[3] == 0 && s.topo.ncomp == 3);
    ps_shape_free(&s);
}

static void degenerate_triangle(void)
{
    /* a triangle with a repeated vertex: zero area, no self-adjacency */
    ps_mesh m;
    shape_tetrahedron(&m);
    m.tri = realloc(m.tri, 15 * sizeof *m.tri);
    m.tri_face = realloc(m.tri_face, 5 * sizeof *m.tri_face);
    m.tri[12] = 0, m.tri[13] = 0, m.tri[14] = 1;
    m.tri_face[4] = 4;
    m.nt = m.nf = 5;
    ps_shape s;
    prepare(&m, &s);
    CHECK(s.geom.n_degenerate == 1 && s.geom.area[4] == 0.0 && s.topo.n_nonmanifold_edges == 0);
    CHECK(s.topo.ne == 6 && s.topo.ncomp == 2);
    for (uint32_t j = s.topo.adj_start[4]; j < s.topo.adj_start[5]; j++)
        CHECK(s.topo.adj_tri[j] != 4);
    CHECK(ps_shape_degenerate_faces(&s) == 1);
    ps_shape_free(&s);
}

int main(void)
{
    RUN(tetrahedron);
    RUN(cube);
    RUN(open_box);
    RUN(two_cubes);
    RUN(repair_orientation);
    RUN(concave_dent);
    RUN(nonmanifold_edge);
    RUN(degenerate_triangle);
    TEST_END();
}
