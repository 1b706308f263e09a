/* subdivide.c — 1-to-4 midpoint subdivision, LEVELS times, to make large test meshes (a 20K-face PSB mesh
 * becomes 1.28M faces at 3 levels). usage: subdivide IN OUT LEVELS */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/io/mesh_write.h"
#include "../core/topology.h"

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: subdivide IN OUT LEVELS\n");
        return 2;
    }
    ps_mesh m;
    ps_error e;
    ps_error_clear(&e);
    if (ps_mesh_load(argv[1], PS_READER_AUTO, NULL, &m, &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return 3;
    }
    for (int level = 0; level < atoi(argv[3]); level++) {
        ps_topology t;
        if (ps_topology_build(&m, &t, &e)) {
            fprintf(stderr, "%s\n", e.msg);
            return 1;
        }
        size_t nv = m.nv + t.ne, nt = 4 * m.nt;
        double *v = malloc(3 * nv * sizeof *v);
        uint32_t *tri = malloc(3 * nt * sizeof *tri), *tf = malloc(nt * sizeof *tf);
        memcpy(v, m.v, 3 * m.nv * sizeof *v);
        for (size_t k = 0; k < t.ne; k++)
            for (int d = 0; d < 3; d++)
                v[3 * (m.nv + k) + d] = 0.5 * (m.v[3 * (size_t)t.edge_v[2 * k] + d] + m.v[3 * (size_t)t.edge_v[2 * k + 1] + d]);
        for (size_t f = 0; f < m.nt; f++) {
            uint32_t a = m.tri[3 * f], b = m.tri[3 * f + 1], c = m.tri[3 * f + 2];
            uint32_t ab = (uint32_t)(m.nv + t.tri_edge[3 * f]), bc = (uint32_t)(m.nv + t.tri_edge[3 * f + 1]),
                     ca = (uint32_t)(m.nv + t.tri_edge[3 * f + 2]);
            uint32_t q[12] = {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca};
            memcpy(tri + 12 * f, q, sizeof q);
            for (int k = 0; k < 4; k++)
                tf[4 * f + (size_t)k] = (uint32_t)(4 * f + (size_t)k);
        }
        ps_topology_free(&t);
        ps_mesh_free(&m);
        m.v = v, m.nv = nv, m.tri = tri, m.nt = nt, m.tri_face = tf, m.nf = nt;
    }
    if (ps_mesh_write(&m, argv[2], &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    printf("%s: %zu vertices, %zu faces\n", argv[2], m.nv, m.nt);
    ps_mesh_free(&m);
    return 0;
}
