/* geometry.c — the per-triangle quantities every feature and the renderer share. Convexity of a shared
 * edge is decided by which side of one triangle's plane the other's far vertex lies on, so the sign is
 * right even for near-flat creases where the normals barely differ. */
#include "geometry.h"
#include "vec3.h"

#include <stdlib.h>
#include <string.h>

void ps_geometry_free(ps_geometry *g)
{
    if (!g)
        return;
    free(g->normal);
    free(g->area);
    free(g->centroid);
    free(g->dihedral);
    memset(g, 0, sizeof *g);
}

int ps_geometry_build(const ps_mesh *m, const ps_topology *topo, ps_geometry *g, ps_error *err)
{
    memset(g, 0, sizeof *g);
    size_t nt = m->nt, na = topo->adj_start[nt];
    g->normal = malloc((3 * nt + 1) * sizeof *g->normal);
    g->area = malloc((nt + 1) * sizeof *g->area);
    g->centroid = malloc((3 * nt + 1) * sizeof *g->centroid);
    g->dihedral = malloc((na + 1) * sizeof *g->dihedral);
    if (!g->normal || !g->area || !g->centroid || !g->dihedral) {
        ps_geometry_free(g);
        return ps_fail(err, PS_EFAIL, "out of memory for the geometry of %zu triangles", nt);
    }
    double diag = ps_mesh_diag(m), eps = PS_DEGENERATE_REL_AREA * diag * diag;
    for (size_t t = 0; t < nt; t++) {
        const double *a = m->v + 3 * (size_t)m->tri[3 * t], *b = m->v + 3 * (size_t)m->tri[3 * t + 1],
                     *c = m->v + 3 * (size_t)m->tri[3 * t + 2];
        double u[3], w[3], n[3];
        v3_sub(b, a, u);
        v3_sub(c, a, w);
        v3_cross(u, w, n);
        double len = v3_norm(n);
        g->area[t] = 0.5 * len;
        if (g->area[t] > eps) {
            for (int k = 0; k < 3; k++)
                g->normal[3 * t + k] = n[k] / len;
        } else {
            g->area[t] = 0.0; /* treated as zero: its features come from its neighbours */
            g->n_degenerate++;
            g->normal[3 * t] = g->normal[3 * t + 1] = g->normal[3 * t + 2] = 0.0;
        }
        for (int k = 0; k < 3; k++)
            g->centroid[3 * t + k] = (a[k] + b[k] + c[k]) / 3.0;
        g->total_area += g->area[t];
    }
    for (size_t t = 0; t < nt; t++) {
        for (uint32_t j = topo->adj_start[t]; j < topo->adj_start[t + 1]; j++) {
            uint32_t n = topo->adj_tri[j];
            const double *nt_ = g->normal + 3 * t, *nn = g->normal + 3 * (size_t)n;
            if (g->area[t] == 0.0 || g->area[n] == 0.0) {
                g->dihedral[j] = 0.0;
                continue;
            }
            double ang = v3_angle(nt_, nn);
            /* far vertex of n: the one not on the shared edge */
            uint32_t e = topo->adj_edge[j], ea = topo->edge_v[2 * e], eb = topo->edge_v[2 * e + 1], far = 0;
            for (int k = 0; k < 3; k++) {
                uint32_t vtx = m->tri[3 * (size_t)n + k];
                if (vtx != ea && vtx != eb)
                    far = vtx;
            }
            double d[3];
            v3_sub(m->v + 3 * (size_t)far, m->v + 3 * (size_t)ea, d);
            g->dihedral[j] = v3_dot(d, nt_) <= 0 ? ang : -ang;
        }
    }
    return PS_OK;
}
