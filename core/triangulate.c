/* triangulate.c — ear clipping for polygon faces (OFF, OBJ and PLY allow n-gons). */
#include "triangulate.h"
#include "vec3.h"

#include <stdlib.h>

static void put(uint32_t *t, uint32_t a, uint32_t b, uint32_t c)
{
    t[0] = a;
    t[1] = b;
    t[2] = c;
}

/* 2D cross product of (b-a) x (c-a) in the projected plane. */
static double orient2(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

void ps_triangulate_polygon(const double *v, const uint32_t *poly, size_t n, uint32_t *tris)
{
    if (n == 3) {
        put(tris, poly[0], poly[1], poly[2]);
        return;
    }
    if (n == 4) {
        double d02 = v3_dist(v + 3 * poly[0], v + 3 * poly[2]);
        double d13 = v3_dist(v + 3 * poly[1], v + 3 * poly[3]);
        if (d02 <= d13) {
            put(tris, poly[0], poly[1], poly[2]);
            put(tris + 3, poly[0], poly[2], poly[3]);
        } else {
            put(tris, poly[1], poly[2], poly[3]);
            put(tris + 3, poly[1], poly[3], poly[0]);
        }
        return;
    }
    /* Newell normal, then project onto the plane by dropping its largest axis. */
    double nrm[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        const double *a = v + 3 * poly[i], *b = v + 3 * poly[(i + 1) % n];
        nrm[0] += (a[1] - b[1]) * (a[2] + b[2]);
        nrm[1] += (a[2] - b[2]) * (a[0] + b[0]);
        nrm[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    int ax = 0;
    if (fabs(nrm[1]) > fabs(nrm[ax]))
        ax = 1;
    if (fabs(nrm[2]) > fabs(nrm[ax]))
        ax = 2;
    int u = (ax + 1) % 3, w = (ax + 2) % 3;
    double sign = nrm[ax] >= 0 ? 1.0 : -1.0;
    double *p = malloc(2 * n * sizeof *p);
    size_t *ring = malloc(n * sizeof *ring);
    size_t t = 0;
    if (!p || !ring) {
        free(p);
        free(ring);
        for (size_t i = 1; i + 1 < n; i++)
            put(tris + 3 * t++, poly[0], poly[i], poly[i + 1]);
        return;
    }
    for (size_t i = 0; i < n; i++) {
        p[2 * i] = v[3 * poly[i] + u];
        p[2 * i + 1] = sign * v[3 * poly[i] + w];
        ring[i] = i;
    }
    size_t m = n, guard = 0;
    size_t i = 0;
    while (m > 3 && guard < 2 * m) {
        size_t a = ring[(i + m - 1) % m], b = ring[i % m], c = ring[(i + 1) % m];
        int ear = orient2(p + 2 * a, p + 2 * b, p + 2 * c) > 0;
        for (size_t k = 0; ear && k < m; k++) {
            size_t q = ring[k];
            if (q == a || q == b || q == c)
                continue;
            if (orient2(p + 2 * a, p + 2 * b, p + 2 * q) >= 0 && orient2(p + 2 * b, p + 2 * c, p + 2 * q) >= 0 &&
                orient2(p + 2 * c, p + 2 * a, p + 2 * q) >= 0)
                ear = 0;
        }
        if (ear) {
            put(tris + 3 * t++, poly[a], poly[b], poly[c]);
            for (size_t k = i % m; k + 1 < m; k++)
                ring[k] = ring[k + 1];
            m--;
            guard = 0;
        } else {
            i++;
            guard++;
        }
    }
    /* What is left (a triangle, or a ring clipping could not resolve) becomes a fan. */
    for (size_t k = 1; k + 1 < m; k++)
        put(tris + 3 * t++, poly[ring[0]], poly[ring[k]], poly[ring[k + 1]]);
    free(p);
    free(ring);
}
