/* shape.c — the fixed order of preparation: topology, then orientation (which needs topology and must
 * precede anything that reads normals), then geometry. */
#include "shape.h"

#include <stdlib.h>
#include <string.h>

void ps_shape_free(ps_shape *s)
{
    if (!s)
        return;
    ps_mesh_free(&s->mesh);
    ps_topology_free(&s->topo);
    ps_geometry_free(&s->geom);
    memset(s, 0, sizeof *s);
}

int ps_shape_from_mesh(ps_mesh *m, ps_shape *s, ps_error *err)
{
    memset(s, 0, sizeof *s);
    s->mesh = *m;
    memset(m, 0, sizeof *m);
    int rc = ps_topology_build(&s->mesh, &s->topo, err);
    if (!rc)
        rc = ps_orient(&s->mesh, &s->topo, &s->orient, err);
    if (!rc)
        rc = ps_geometry_build(&s->mesh, &s->topo, &s->geom, err);
    if (rc)
        ps_shape_free(s);
    return rc;
}

int ps_shape_load(const char *path, ps_reader reader, ps_shape *s, ps_error *err)
{
    ps_mesh m;
    memset(s, 0, sizeof *s);
    int rc = ps_mesh_load(path, reader, NULL, &m, err);
    if (rc)
        return rc;
    return ps_shape_from_mesh(&m, s, err);
}

typedef struct vkey {
    double p[3];
} vkey;

static int cmp_vkey(const void *a, const void *b)
{
    const double *p = ((const vkey *)a)->p, *q = ((const vkey *)b)->p;
    for (int k = 0; k < 3; k++)
        if (p[k] != q[k])
            return p[k] < q[k] ? -1 : 1;
    return 0;
}

size_t ps_shape_duplicate_vertices(const ps_mesh *m)
{
    vkey *k = malloc((m->nv + 1) * sizeof *k);
    if (!k)
        return 0;
    memcpy(k, m->v, 3 * m->nv * sizeof(double));
    qsort(k, m->nv, sizeof *k, cmp_vkey);
    size_t dup = 0;
    for (size_t i = 1; i < m->nv; i++)
        dup += cmp_vkey(k + i - 1, k + i) == 0;
    free(k);
    return dup;
}

size_t ps_shape_degenerate_faces(const ps_shape *s)
{
    size_t n = 0, t = 0;
    while (t < s->mesh.nt) {
        uint32_t f = s->mesh.tri_face[t];
        int all = 1;
        for (; t < s->mesh.nt && s->mesh.tri_face[t] == f; t++)
            all &= s->geom.area[t] == 0.0;
        n += all;
    }
    return n;
}
