/* prescan_obj.c — OBJ: every "v" line has three finite numbers, every "f" line at least three
 * references to vertices already defined (1-based, or negative = relative), as the format requires.
 * Keywords end where OpenMesh's stream extraction ends them (any blank, '\r' included), and control
 * characters are refused outright: OpenMesh asserts on a face it tokenises differently from us. */
#include "prescan.h"
#include "text_scan.h"

#include <math.h>
#include <string.h>

static int keyword_ends(const ps_scan *s, size_t k)
{
    return s->p + k >= s->end || s->p[k] == ' ' || s->p[k] == '\t' || s->p[k] == '\r' || s->p[k] == '\n';
}

int ps_prescan_obj(const char *buf, size_t len, const char *path, ps_declared *d, ps_error *err)
{
    memset(d, 0, sizeof *d);
    const char *nul = memchr(buf, '\0', len);
    if (nul)
        return ps_fail(err, PS_EINPUT, "%s: NUL byte at offset %zu: not a text OBJ file", path, (size_t)(nul - buf));
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)buf[i];
        if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
            size_t line = 1;
            for (size_t j = 0; j < i; j++)
                line += buf[j] == '\n';
            return ps_fail(err, PS_EINPUT, "%s:%zu: control character 0x%02x: not a text OBJ file", path, line, c);
        }
    }
    ps_scan s;
    ps_scan_init(&s, buf, len, '#');
    while (ps_scan_skip_space(&s)) {
        size_t line = s.line;
        if (s.p[0] == 'v' && keyword_ends(&s, 1)) {
            s.p += 1;
            int got = ps_scan_vec3(&s, NULL);
            if (got == 0)
                return ps_fail(err, PS_EINPUT, "%s:%zu: vertex needs three numbers", path, line);
            if (got < 0)
                return ps_fail(err, PS_EINPUT, "%s:%zu: non-finite vertex coordinate", path, line);
            d->nv++;
        } else if (s.p[0] == 'f' && keyword_ends(&s, 1)) {
            s.p += 1;
            size_t n = 0;
            while (ps_scan_skip_blank(&s)) {
                int64_t i;
                if (!ps_scan_int(&s, &i))
                    return ps_fail(err, PS_EINPUT, "%s:%zu: face: expected a vertex index", path, line);
                if (i == 0 || (i > 0 && (uint64_t)i > d->nv) || (i < 0 && (uint64_t)(-i) > d->nv))
                    return ps_fail(err, PS_EINPUT, "%s:%zu: face refers to vertex %lld, but only %zu are defined",
                                   path, line, (long long)i, d->nv);
                while (s.p < s.end && *s.p != ' ' && *s.p != '\t' && *s.p != '\n' && *s.p != '\r')
                    s.p++; /* skip "/vt/vn" */
                n++;
            }
            if (n < 3)
                return ps_fail(err, PS_EINPUT, "%s:%zu: face has %zu vertices (at least 3 needed)", path, line, n);
            d->nf++;
            d->corners += n;
        }
        ps_scan_next_line(&s);
    }
    return PS_OK;
}
