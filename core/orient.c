/* orient.c — breadth-first propagation of winding across manifold edges (two triangles must traverse
 * a shared edge in opposite directions), then one signed-volume test per component. */
#include "orient.h"
#include "vec3.h"

#include <stdlib.h>
#include <string.h>

/* +1 if triangle t traverses edge (a, b) as a->b, -1 as b->a. */
static int side_dir(const uint32_t *tri, uint32_t a, uint32_t b)
{
    for (int k = 0; k < 3; k++) {
        if (tri[k] == a && tri[(k + 1) % 3] == b)
            return 1;
        if (tri[k] == b && tri[(k + 1) % 3] == a)
            return -1;
    }
    return 0;
}

static void flip_tri(ps_mesh *m, ps_topology *topo, size_t t)
{
    uint32_t *v = m->tri + 3 * t, *e = topo->tri_edge + 3 * t, x;
    x = v[1];
    v[1] = v[2];
    v[2] = x;
    /* sides were (0->1, 1->2, 2->0); after the swap they are (0->2, 2->1, 1->0) = old (2, 1, 0) */
    x = e[0];
    e[0] = e[2];
    e[2] = x;
}

int ps_orient(ps_mesh *m, ps_topology *topo, ps_orient_report *rep, ps_error *err)
{
    memset(rep, 0, sizeof *rep);
    size_t nt = m->nt, nc = topo->ncomp;
    signed char *flip = calloc(nt + 1, 1), *seen = calloc(nt + 1, 1);
    uint32_t *queue = malloc((nt + 1) * sizeof *queue);
    unsigned char *bad = calloc(nc + 1, 1), *open = calloc(nc + 1, 1);
    double *vol = calloc(nc + 1, sizeof *vol), *cen = calloc(4 * nc + 4, sizeof *cen);
    if (!flip || !seen || !queue || !bad || !open || !vol || !cen) {
        free(flip), free(seen), free(queue), free(bad), free(open), free(vol), free(cen);
        return ps_fail(err, PS_EFAIL, "out of memory orienting %zu triangles", nt);
    }
    for (size_t s = 0; s < nt; s++) {
        if (seen[s])
            continue;
        size_t qh = 0, qt = 0;
        queue[qt++] = (uint32_t)s;
        seen[s] = 1;
        while (qh < qt) {
            uint32_t t = queue[qh++];
            for (uint32_t j = topo->adj_start[t]; j < topo->adj_start[t + 1]; j++) {
                uint32_t n = topo->adj_tri[j], e = topo->adj_edge[j];
                uint32_t a = topo->edge_v[2 * e], b = topo->edge_v[2 * e + 1];
                int dt = side_dir(m->tri + 3 * t, a, b) * (flip[t] ? -1 : 1);
                int dn = side_dir(m->tri + 3 * (size_t)n, a, b);
                int want_flip = dn == dt; /* consistent neighbours run the edge in opposite directions */
                if (!seen[n]) {
                    seen[n] = 1;
                    flip[n] = (signed char)want_flip;
                    queue[qt++] = n;
                } else if (flip[n] != want_flip) {
                    bad[topo->comp[t]] = 1;
                }
            }
        }
    }
    for (size_t e = 0; e < topo->ne; e++)
        if (ps_edge_valence(topo, e) != 2)
            for (uint32_t j = topo->edge_tstart[e]; j < topo->edge_tstart[e + 1]; j++)
                open[topo->comp[topo->edge_t[j]]] = 1;
    for (size_t t = 0; t < nt; t++)
        if (flip[t] && !bad[topo->comp[t]]) {
            flip_tri(m, topo, t);
            rep->tris_flipped++;
        }
    /* signed volume about each component's vertex centroid (translation-invariant when closed) */
    for (size_t t = 0; t < nt; t++) {
        double *c = cen + 4 * topo->comp[t];
        for (int k = 0; k < 3; k++) {
            const double *p = m->v + 3 * (size_t)m->tri[3 * t + k];
            c[0] += p[0], c[1] += p[1], c[2] += p[2];
        }
        c[3] += 3;
    }
    for (size_t t = 0; t < nt; t++) {
        const double *c = cen + 4 * topo->comp[t];
        double o[3] = {c[0] / c[3], c[1] / c[3], c[2] / c[3]}, a[3], b[3], d[3], x[3];
        v3_sub(m->v + 3 * (size_t)m->tri[3 * t], o, a);
        v3_sub(m->v + 3 * (size_t)m->tri[3 * t + 1], o, b);
        v3_sub(m->v + 3 * (size_t)m->tri[3 * t + 2], o, d);
        v3_cross(b, d, x);
        vol[topo->comp[t]] += v3_dot(a, x) / 6.0;
    }
    for (size_t c = 0; c < nc; c++) {
        rep->comps_nonorientable += bad[c];
        rep->comps_open += open[c];
        if (!bad[c] && vol[c] < 0)
            rep->comps_inverted++;
    }
    for (size_t t = 0; t < nt; t++) {
        size_t c = topo->comp[t];
        if (!bad[c] && vol[c] < 0) {
            flip_tri(m, topo, t);
            if (flip[t])
                rep->tris_flipped--; /* flipped twice: back to the file's winding */
            else
                rep->tris_flipped++;
        }
    }
    free(flip), free(seen), free(queue), free(bad), free(open), free(vol), free(cen);
    return PS_OK;
}
