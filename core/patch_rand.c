/* patch_rand.c — segments are found by a flood over patch adjacency (patches are connected, so a segment of
 * patches is a segment of faces); the contingency of one segment is gathered while it is flooded, so no
 * segment-by-label table is ever stored. */
#include "patch_rand.h"
#include "split_creases.h"

#include <stdlib.h>
#include <string.h>

void ps_patch_rand_free(ps_patch_rand *r)
{
    if (!r)
        return;
    free(r->cstart), free(r->cref), free(r->ccount), free(r->psize), free(r->astart), free(r->adj);
    free(r->seen), free(r->stack), free(r->acc), free(r->touched), free(r->upatch), free(r->ulab);
    memset(r, 0, sizeof *r);
}

static double pairs(double x) { return x * (x - 1) / 2; }

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* The pieces of patches between edges turning concavely by more than split (a file face's triangles kept
 * together), as tunit[nt], their patches in r->upatch, and their adjacency across the other edges as
 * sorted unique pairs in *edges (*ne of them). Returns the piece count, 0 when out of memory. */
static size_t split_units(ps_patch_rand *r, const ps_shape *s, const ps_patch_graph *g, double split, uint32_t *tunit,
                          uint32_t **edges, size_t *ne)
{
    const ps_mesh *m = &s->mesh;
    const ps_topology *t = &s->topo;
    size_t nt = m->nt, nu = 0, n = 0;
    uint32_t *parent = malloc((nt + 1) * sizeof *parent);
    uint64_t *pair = malloc((t->adj_start[nt] + 1) * sizeof *pair);
    r->upatch = malloc((nt + 1) * sizeof *r->upatch);
    ps_error e;
    if (!parent || !pair || !r->upatch || ps_crease_pieces(s, g->patch, split, parent, &e)) {
        free(parent), free(pair);
        return 0;
    }
    for (size_t f = 0; f < nt; f++) /* roots are their pieces' first triangles: units in mesh order */
        if (parent[f] == f)
            r->upatch[nu] = g->patch[f], tunit[f] = (uint32_t)nu++;
    for (size_t f = 0; f < nt; f++)
        tunit[f] = tunit[parent[f]];
    for (size_t f = 0; f < nt; f++)
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++) {
            uint32_t u = t->adj_tri[j], a = tunit[f], b = tunit[u];
            if (u > f && a != b && !(-s->geom.dihedral[j] > split))
                pair[n++] = (uint64_t)(a < b ? a : b) << 32 | (a < b ? b : a);
        }
    qsort(pair, n, sizeof *pair, cmp_u64);
    *edges = malloc((2 * n + 1) * sizeof **edges);
    *ne = 0;
    for (size_t i = 0; *edges && i < n; i++)
        if (i == 0 || pair[i] != pair[i - 1])
            (*edges)[2 * *ne] = (uint32_t)(pair[i] >> 32), (*edges)[2 * *ne + 1] = (uint32_t)pair[i], (*ne)++;
    free(parent), free(pair);
    return *edges ? nu : 0;
}

int ps_patch_rand_init(ps_patch_rand *r, const ps_shape *s, const ps_patch_graph *g, const uint32_t *ref, double split,
                       ps_error *err)
{
    memset(r, 0, sizeof *r);
    const ps_mesh *m = &s->mesh;
    size_t nf = m->nf, np = g->np, ne = g->ne;
    const uint32_t *tp = g->patch, *edge = g->edge; /* triangle -> unit, unit pairs */
    uint32_t *tunit = NULL, *uedge = NULL;
    if (split > 0) {
        tunit = malloc((m->nt + 1) * sizeof *tunit);
        if (!tunit || !(np = split_units(r, s, g, split, tunit, &uedge, &ne))) {
            free(tunit), free(uedge), ps_patch_rand_free(r);
            return ps_fail(err, PS_EFAIL, "out of memory");
        }
        tp = tunit, edge = uedge;
    }
    r->np = np, r->nf = nf;
    r->ulab = r->upatch ? malloc((np + 1) * sizeof *r->ulab) : NULL;
    uint32_t *fpatch = malloc((nf + 1) * sizeof *fpatch);
    uint64_t *key = malloc((nf + 1) * sizeof *key);
    uint32_t *rid = malloc((nf + 1) * sizeof *rid);
    r->cstart = calloc(np + 1, sizeof *r->cstart);
    r->psize = calloc(np + 1, sizeof *r->psize);
    r->astart = calloc(np + 1, sizeof *r->astart);
    r->adj = malloc((2 * ne + 1) * sizeof *r->adj);
    r->seen = malloc((np + 1) * sizeof *r->seen), r->stack = malloc((np + 1) * sizeof *r->stack);
    int ok = fpatch && key && rid && r->cstart && r->psize && r->astart && r->adj && r->seen && r->stack &&
             (!r->upatch || r->ulab);
    if (ok) {
        for (size_t t = 0; t < m->nt; t++)
            fpatch[m->tri_face[t]] = tp[t];
        /* compress reference ids: sort (id, face) */
        for (size_t f = 0; f < nf; f++)
            key[f] = (uint64_t)ref[f] << 32 | (uint64_t)f;
        qsort(key, nf, sizeof *key, cmp_u64);
        double cnt = 0;
        for (size_t i = 0; i < nf; i++) {
            if (i > 0 && key[i] >> 32 != key[i - 1] >> 32) {
                r->ref_pairs += pairs(cnt), cnt = 0;
                r->nref++;
            }
            rid[(uint32_t)key[i]] = (uint32_t)r->nref;
            cnt++;
        }
        r->ref_pairs += pairs(cnt);
        r->nref += nf > 0;
        /* cells: sort (patch, ref) */
        for (size_t f = 0; f < nf; f++)
            key[f] = (uint64_t)fpatch[f] << 32 | rid[f];
        qsort(key, nf, sizeof *key, cmp_u64);
        size_t nc = 0;
        for (size_t i = 0; i < nf; i++)
            nc += i == 0 || key[i] != key[i - 1];
        r->cref = malloc((nc + 1) * sizeof *r->cref), r->ccount = calloc(nc + 1, sizeof *r->ccount);
        r->acc = calloc(r->nref + 1, sizeof *r->acc), r->touched = malloc((r->nref + 1) * sizeof *r->touched);
        ok = r->cref && r->ccount && r->acc && r->touched;
        for (size_t i = 0, c = (size_t)-1; ok && i < nf; i++) {
            uint32_t p = (uint32_t)(key[i] >> 32);
            if (i == 0 || key[i] != key[i - 1]) {
                c++;
                r->cref[c] = (uint32_t)key[i];
                r->cstart[p + 1] = (uint32_t)(c + 1);
            }
            r->ccount[c] += 1, r->psize[p] += 1;
        }
        for (size_t p = 0; ok && p < np; p++) /* patches without a face of their own */
            if (r->cstart[p + 1] < r->cstart[p])
                r->cstart[p + 1] = r->cstart[p];
        for (size_t e = 0; ok && e < ne; e++)
            r->astart[edge[2 * e] + 1]++, r->astart[edge[2 * e + 1] + 1]++;
        for (size_t p = 0; ok && p < np; p++)
            r->astart[p + 1] += r->astart[p];
        for (size_t p = 0; ok && p < np; p++)
            r->seen[p] = r->astart[p];
        for (size_t e = 0; ok && e < ne; e++) {
            uint32_t a = edge[2 * e], b = edge[2 * e + 1];
            r->adj[r->seen[a]++] = b, r->adj[r->seen[b]++] = a;
        }
    }
    free(fpatch), free(key), free(rid), free(tunit), free(uedge);
    if (!ok) {
        ps_patch_rand_free(r);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    return PS_OK;
}

static void *dup_array(const void *src, size_t n, size_t size)
{
    void *d = malloc(n * size + 1);
    if (d && n)
        memcpy(d, src, n * size);
    return d;
}

int ps_patch_rand_clone(ps_patch_rand *dst, const ps_patch_rand *src, ps_error *err)
{
    size_t np = src->np, nc = src->cstart[np], nadj = src->astart[np], nref = src->nref;
    *dst = *src;
    dst->upatch = src->upatch ? dup_array(src->upatch, np, sizeof *src->upatch) : NULL;
    dst->ulab = src->upatch ? malloc((np + 1) * sizeof *dst->ulab) : NULL;
    dst->cstart = dup_array(src->cstart, np + 1, sizeof *src->cstart);
    dst->cref = dup_array(src->cref, nc, sizeof *src->cref);
    dst->ccount = dup_array(src->ccount, nc, sizeof *src->ccount);
    dst->psize = dup_array(src->psize, np, sizeof *src->psize);
    dst->astart = dup_array(src->astart, np + 1, sizeof *src->astart);
    dst->adj = dup_array(src->adj, nadj, sizeof *src->adj);
    dst->seen = malloc((np + 1) * sizeof *dst->seen), dst->stack = malloc((np + 1) * sizeof *dst->stack);
    dst->acc = calloc(nref + 1, sizeof *dst->acc), dst->touched = malloc((nref + 1) * sizeof *dst->touched);
    if (!dst->cstart || !dst->cref || !dst->ccount || !dst->psize || !dst->astart || !dst->adj || !dst->seen ||
        !dst->stack || !dst->acc || !dst->touched || (src->upatch && (!dst->upatch || !dst->ulab))) {
        ps_patch_rand_free(dst);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    return PS_OK;
}

double ps_patch_rand_score(ps_patch_rand *r, const uint32_t *labels, size_t *nseg)
{
    size_t np = r->np, ns = 0;
    double sa = 0, sab = 0;
    for (size_t p = 0; p < np; p++)
        r->seen[p] = 0;
    if (r->upatch) { /* units are pieces of patches: each takes its patch's label */
        for (size_t p = 0; p < np; p++)
            r->ulab[p] = labels[r->upatch[p]];
        labels = r->ulab;
    }
    for (size_t p0 = 0; p0 < np; p0++) {
        if (r->seen[p0])
            continue;
        size_t sp = 0, nt = 0;
        double size = 0;
        r->stack[sp++] = (uint32_t)p0;
        r->seen[p0] = 1;
        while (sp) {
            uint32_t p = r->stack[--sp];
            size += r->psize[p];
            for (uint32_t c = r->cstart[p]; c < r->cstart[p + 1]; c++) {
                if (r->acc[r->cref[c]] == 0)
                    r->touched[nt++] = r->cref[c];
                r->acc[r->cref[c]] += r->ccount[c];
            }
            for (uint32_t q = r->astart[p]; q < r->astart[p + 1]; q++) {
                uint32_t u = r->adj[q];
                if (!r->seen[u] && labels[u] == labels[p])
                    r->seen[u] = 1, r->stack[sp++] = u;
            }
        }
        for (size_t i = 0; i < nt; i++) {
            sab += pairs(r->acc[r->touched[i]]);
            r->acc[r->touched[i]] = 0;
        }
        sa += pairs(size);
        ns += size > 0;
    }
    if (nseg)
        *nseg = ns;
    return (sa + r->ref_pairs - 2 * sab) / pairs((double)r->nf);
}
