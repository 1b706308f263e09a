/* split_creases.c — one union-find pass over the dual graph: triangles join across an edge when they carry
 * the same label and the edge is not a sharp concave crease, and always when they belong to the same file
 * face (a face keeps one label). The pieces are then numbered in triangle order. */
#include "split_creases.h"
#include "metrics.h"

#include <stdlib.h>

static uint32_t root(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
    return x;
}

static void join(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = root(parent, a), b = root(parent, b);
    if (a != b)
        parent[a > b ? a : b] = a < b ? a : b; /* the lower index is the root: pieces keep mesh order */
}

int ps_crease_pieces(const ps_shape *s, const uint32_t *key, double min_turn, uint32_t *parent, ps_error *err)
{
    const ps_mesh *m = &s->mesh;
    const ps_topology *t = &s->topo;
    size_t nt = m->nt;
    uint32_t *face_tri = malloc((m->nf + 1) * sizeof *face_tri); /* a face's first triangle */
    if (!face_tri)
        return ps_fail(err, PS_EFAIL, "out of memory splitting segments at creases");
    for (size_t f = 0; f < m->nf; f++)
        face_tri[f] = UINT32_MAX;
    for (size_t f = 0; f < nt; f++)
        parent[f] = (uint32_t)f;
    for (size_t f = 0; f < nt; f++) {
        uint32_t ff = m->tri_face[f];
        if (face_tri[ff] == UINT32_MAX)
            face_tri[ff] = (uint32_t)f;
        else
            join(parent, face_tri[ff], (uint32_t)f);
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++) {
            uint32_t u = t->adj_tri[j];
            if (u > f && key[u] == key[f] && !(-s->geom.dihedral[j] > min_turn))
                join(parent, (uint32_t)f, u);
        }
    }
    for (size_t f = 0; f < nt; f++) /* in index order: a parent, lower, already points at its root */
        parent[f] = parent[parent[f]];
    free(face_tri);
    return PS_OK;
}

int ps_split_creases(const ps_shape *s, uint32_t *labels, double min_turn, size_t *added, ps_error *err)
{
    const ps_mesh *m = &s->mesh;
    size_t nf = m->nf, nt = m->nt;
    if (added)
        *added = 0;
    uint32_t *parent = malloc((nt + 1) * sizeof *parent), *seg = malloc((nf + 1) * sizeof *seg);
    uint32_t *key = malloc((nt + 1) * sizeof *key);   /* each triangle's label */
    uint32_t *best = malloc((nf + 1) * sizeof *best); /* per segment: its largest piece's root */
    uint32_t *newlab = malloc((nt + 1) * sizeof *newlab);
    double *area = calloc(nt + 1, sizeof *area);
    int rc = PS_OK;
    if (!parent || !seg || !key || !best || !newlab || !area) {
        rc = ps_fail(err, PS_EFAIL, "out of memory splitting segments at creases");
        goto out;
    }
    size_t ns = ps_segments_from_labels(s, labels, seg);
    uint32_t top = 0;
    for (size_t f = 0; f < nf; f++)
        top = labels[f] > top ? labels[f] : top;
    if ((uint64_t)top + nt >= UINT32_MAX) { /* no room for the new ids (at most one per triangle) */
        rc = ps_fail(err, PS_EINPUT, "label ids up to %u leave no room for the pieces of a crease split", top);
        goto out;
    }
    for (size_t f = 0; f < nt; f++)
        key[f] = labels[m->tri_face[f]];
    if ((rc = ps_crease_pieces(s, key, min_turn, parent, err)))
        goto out;
    for (size_t f = 0; f < nt; f++)
        area[parent[f]] += s->geom.area[f];
    for (size_t k = 0; k < ns; k++)
        best[k] = UINT32_MAX;
    for (size_t f = 0; f < nt; f++) { /* roots are their pieces' first triangles: ties go to the earlier */
        if (parent[f] != f)
            continue;
        uint32_t k = seg[m->tri_face[f]];
        if (best[k] == UINT32_MAX || area[f] > area[best[k]])
            best[k] = (uint32_t)f;
    }
    size_t n_new = 0;
    for (size_t f = 0; f < nt; f++)
        if (parent[f] == f)
            newlab[f] = best[seg[m->tri_face[f]]] == f ? UINT32_MAX : top + 1 + (uint32_t)n_new++;
    for (size_t f = 0; f < nt; f++)
        if (newlab[parent[f]] != UINT32_MAX)
            labels[m->tri_face[f]] = newlab[parent[f]];
    if (added)
        *added = n_new;
out:
    free(parent), free(seg), free(key), free(best), free(newlab), free(area);
    return rc;
}
