/* mesh.c — validation and triangulation of polygon soups; the only place a ps_mesh is born, so the
 * index-range and finiteness checks live here once for every reader. */
#include "mesh.h"
#include "hash.h"
#include "triangulate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ps_polysoup_free(ps_polysoup *s)
{
    if (!s)
        return;
    free(s->v);
    free(s->fstart);
    free(s->fidx);
    free(s->vline);
    free(s->fline);
    memset(s, 0, sizeof *s);
}

void ps_mesh_free(ps_mesh *m)
{
    if (!m)
        return;
    free(m->v);
    free(m->tri);
    free(m->tri_face);
    memset(m, 0, sizeof *m);
}

static int where(char *buf, size_t n, const char *path, const size_t *lines, size_t k)
{
    if (lines)
        return snprintf(buf, n, "%s:%zu", path, lines[k]);
    return snprintf(buf, n, "%s", path);
}

int ps_mesh_from_polysoup(const ps_polysoup *s, const char *path, ps_mesh *out, ps_error *err)
{
    char at[512];
    memset(out, 0, sizeof *out);
    if (s->nv == 0 || s->nf == 0)
        return ps_fail(err, PS_EINPUT, "%s: mesh is empty (%zu vertices, %zu faces)", path, s->nv, s->nf);
    if (s->nv > UINT32_MAX / 2 || s->nf > UINT32_MAX / 4)
        return ps_fail(err, PS_EINPUT, "%s: mesh too large (%zu vertices, %zu faces)", path, s->nv, s->nf);
    for (size_t i = 0; i < s->nv; i++) {
        const double *p = s->v + 3 * i;
        if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
            where(at, sizeof at, path, s->vline, i);
            return ps_fail(err, PS_EINPUT, "%s: vertex %zu has a non-finite coordinate", at, i);
        }
    }
    size_t nt = 0;
    for (size_t f = 0; f < s->nf; f++) {
        size_t n = s->fstart[f + 1] - s->fstart[f];
        if (n < 3) {
            where(at, sizeof at, path, s->fline, f);
            return ps_fail(err, PS_EINPUT, "%s: face %zu has %zu vertices (at least 3 needed)", at, f, n);
        }
        for (size_t k = s->fstart[f]; k < s->fstart[f + 1]; k++) {
            if (s->fidx[k] < 0 || (uint64_t)s->fidx[k] >= s->nv) {
                where(at, sizeof at, path, s->fline, f);
                return ps_fail(err, PS_EINPUT, "%s: face %zu refers to vertex %lld, but there are %zu vertices",
                               at, f, (long long)s->fidx[k], s->nv);
            }
        }
        nt += n - 2;
        if (nt > UINT32_MAX / 4)
            return ps_fail(err, PS_EINPUT, "%s: too many triangles", path);
    }
    out->v = malloc(3 * s->nv * sizeof *out->v);
    out->tri = malloc(3 * nt * sizeof *out->tri);
    out->tri_face = malloc(nt * sizeof *out->tri_face);
    if (!out->v || !out->tri || !out->tri_face) {
        ps_mesh_free(out);
        return ps_fail(err, PS_EFAIL, "%s: out of memory for %zu triangles", path, nt);
    }
    memcpy(out->v, s->v, 3 * s->nv * sizeof *out->v);
    out->nv = s->nv;
    out->nf = s->nf;
    size_t t = 0;
    uint32_t stackbuf[3 * 64];
    uint32_t polybuf[64];
    for (size_t f = 0; f < s->nf; f++) {
        size_t n = s->fstart[f + 1] - s->fstart[f];
        const int64_t *idx = s->fidx + s->fstart[f];
        if (n == 3) {
            for (int k = 0; k < 3; k++)
                out->tri[3 * t + k] = (uint32_t)idx[k];
            out->tri_face[t++] = (uint32_t)f;
            continue;
        }
        uint32_t *poly = polybuf, *tris = stackbuf;
        if (n > 64) {
            poly = malloc(n * sizeof *poly);
            tris = malloc(3 * (n - 2) * sizeof *tris);
            if (!poly || !tris) {
                free(poly == polybuf ? NULL : poly);
                free(tris == stackbuf ? NULL : tris);
                ps_mesh_free(out);
                return ps_fail(err, PS_EFAIL, "%s: out of memory triangulating face %zu", path, f);
            }
        }
        for (size_t k = 0; k < n; k++)
            poly[k] = (uint32_t)idx[k];
        ps_triangulate_polygon(out->v, poly, n, tris);
        for (size_t k = 0; k < n - 2; k++) {
            memcpy(out->tri + 3 * t, tris + 3 * k, 3 * sizeof *tris);
            out->tri_face[t++] = (uint32_t)f;
        }
        if (n > 64) {
            free(poly);
            free(tris);
        }
    }
    out->nt = t;
    return PS_OK;
}

int ps_mesh_copy(const ps_mesh *src, ps_mesh *dst, ps_error *err)
{
    memset(dst, 0, sizeof *dst);
    dst->v = malloc(3 * src->nv * sizeof *dst->v + 1);
    dst->tri = malloc(3 * src->nt * sizeof *dst->tri + 1);
    dst->tri_face = malloc(src->nt * sizeof *dst->tri_face + 1);
    if (!dst->v || !dst->tri || !dst->tri_face) {
        ps_mesh_free(dst);
        return ps_fail(err, PS_EFAIL, "out of memory copying a mesh");
    }
    dst->nv = src->nv;
    dst->nt = src->nt;
    dst->nf = src->nf;
    memcpy(dst->v, src->v, 3 * src->nv * sizeof *dst->v);
    memcpy(dst->tri, src->tri, 3 * src->nt * sizeof *dst->tri);
    memcpy(dst->tri_face, src->tri_face, src->nt * sizeof *dst->tri_face);
    return PS_OK;
}

void ps_mesh_bbox(const ps_mesh *m, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++)
        lo[k] = hi[k] = m->nv ? m->v[k] : 0.0;
    for (size_t i = 1; i < m->nv; i++)
        for (int k = 0; k < 3; k++) {
            double x = m->v[3 * i + k];
            if (x < lo[k])
                lo[k] = x;
            if (x > hi[k])
                hi[k] = x;
        }
}

double ps_mesh_diag(const ps_mesh *m)
{
    double lo[3], hi[3];
    ps_mesh_bbox(m, lo, hi);
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

uint64_t ps_mesh_fingerprint(const ps_mesh *m)
{
    uint64_t n[2] = {m->nv, m->nf};
    uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, n, sizeof n);
    h = ps_fnv1a64(h, m->v, 3 * m->nv * sizeof *m->v);
    return h ? h : 1;
}
