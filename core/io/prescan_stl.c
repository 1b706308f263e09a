/* prescan_stl.c — STL: binary when the size is exactly 84 + 50 * (declared triangles), else ASCII
 * "solid ... facet ... vertex x y z (x3) ... endfacet", every coordinate finite. */
#include "prescan.h"
#include "text_scan.h"

#include <math.h>
#include <string.h>

int ps_prescan_stl(const char *buf, size_t len, const char *path, ps_declared *d, ps_error *err)
{
    memset(d, 0, sizeof *d);
    if (len >= 84) {
        const unsigned char *u = (const unsigned char *)buf + 80;
        uint64_t n = (uint64_t)u[0] | (uint64_t)u[1] << 8 | (uint64_t)u[2] << 16 | (uint64_t)u[3] << 24;
        if (84 + 50 * n == len) {
            d->binary = 1;
            d->nf = (size_t)n;
            d->nv = 3 * (size_t)n;
            d->corners = 3 * (size_t)n;
            for (uint64_t t = 0; t < n; t++) {
                const char *rec = buf + 84 + 50 * t;
                for (int k = 0; k < 9; k++) {
                    float x;
                    memcpy(&x, rec + 12 + 4 * k, 4);
                    if (!isfinite(x))
                        return ps_fail(err, PS_EINPUT, "%s: triangle %llu has a non-finite coordinate", path,
                                       (unsigned long long)t);
                }
            }
            if (n == 0)
                return ps_fail(err, PS_EINPUT, "%s: binary STL with no triangles", path);
            return PS_OK;
        }
    }
    ps_scan s;
    ps_scan_init(&s, buf, len, 0);
    char w[64];
    const char *nul = memchr(buf, '\0', len);
    if (nul && len >= 84)
        return ps_fail(err, PS_EINPUT, "%s: not an STL file: binary size does not match its triangle count and it is "
                                       "not text (NUL byte at offset %zu)", path, (size_t)(nul - buf));
    if (nul || !ps_scan_word(&s, w, sizeof w) || strcmp(w, "solid") != 0) {
        if (len >= 84)
            return ps_fail(err, PS_EINPUT, "%s: not an STL file: binary size does not match its triangle count "
                                           "and it does not start with 'solid'", path);
        return ps_fail(err, PS_EINPUT, "%s: not an STL file (too short for binary, no 'solid' header)", path);
    }
    ps_scan_next_line(&s);
    size_t in_facet = 0, verts = 0, facet_line = 0;
    while (ps_scan_word(&s, w, sizeof w)) {
        size_t line = s.line;
        if (strcmp(w, "facet") == 0) {
            if (in_facet)
                return ps_fail(err, PS_EINPUT, "%s:%zu: 'facet' inside a facet", path, line);
            in_facet = 1;
            verts = 0;
            facet_line = line;
        } else if (strcmp(w, "vertex") == 0) {
            if (!in_facet)
                return ps_fail(err, PS_EINPUT, "%s:%zu: 'vertex' outside a facet", path, line);
            int got = ps_scan_vec3(&s, NULL);
            if (got == 0)
                return ps_fail(err, PS_EINPUT, "%s:%zu: vertex needs three numbers", path, line);
            if (got < 0)
                return ps_fail(err, PS_EINPUT, "%s:%zu: non-finite vertex coordinate", path, line);
            verts++;
        } else if (strcmp(w, "endfacet") == 0) {
            if (!in_facet || verts != 3)
                return ps_fail(err, PS_EINPUT, "%s:%zu: facet has %zu vertices (3 needed)", path,
                               in_facet ? facet_line : line, verts);
            in_facet = 0;
            d->nf++;
            d->nv += 3;
            d->corners += 3;
        } else if (strcmp(w, "endsolid") == 0) {
            break;
        }
        ps_scan_next_line(&s);
    }
    if (in_facet)
        return ps_fail(err, PS_EINPUT, "%s:%zu: file ends inside a facet", path, facet_line);
    if (d->nf == 0)
        return ps_fail(err, PS_EINPUT, "%s: ASCII STL with no facets", path);
    return PS_OK;
}
