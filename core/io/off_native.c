/* off_native.c — ASCII OFF. Each vertex and face record is one line, read token by token; the rest of the
 * line (colours, normals, texture coordinates) is ignored; counts are checked against the bytes left so a
 * header promising 10^12 faces fails at once instead of allocating. */
#include "off_native.h"
#include "text_scan.h"

#include <stdlib.h>
#include <string.h>

#define MIN_VERTEX_BYTES 6 /* "0 0 0\n" */
#define MIN_FACE_BYTES 8   /* "3 0 1 2\n" */

static int grow(int64_t **a, size_t *cap, size_t need)
{
    if (need <= *cap)
        return 1;
    size_t c = *cap ? *cap : 1024;
    while (c < need)
        c *= 2;
    int64_t *n = realloc(*a, c * sizeof *n);
    if (!n)
        return 0;
    *a = n;
    *cap = c;
    return 1;
}

/* The header keyword [ST][C][N][4][n]OFF: 0 and its flags, 1 not ending in OFF, 2 an unknown prefix letter. */
static int keyword(const char *word, int *homogeneous, int *ndim)
{
    size_t wl = strlen(word);
    if (wl < 3 || strcmp(word + wl - 3, "OFF") != 0)
        return 1;
    for (size_t i = 0; i + 3 < wl; i++) {
        switch (word[i]) {
        case 'S': case 'T': case 'C': break; /* texture and colour data are skipped with the line */
        case 'N': break; /* vertex normals are skipped with the line */
        case '4': *homogeneous = 1; break;
        case 'n': *ndim = 1; break;
        default: return 2;
        }
    }
    return 0;
}

int ps_off_sniff(const char *buf, size_t len)
{
    ps_scan s;
    ps_scan_init(&s, buf, len, '#');
    ps_scan_skip_bom(&s);
    char word[64];
    int h = 0, n = 0;
    return ps_scan_skip_space(&s) && ps_scan_word(&s, word, sizeof word) && keyword(word, &h, &n) == 0;
}

int ps_off_parse(const char *buf, size_t len, const char *path, ps_polysoup *out, int *binary, ps_error *err)
{
    memset(out, 0, sizeof *out);
    *binary = 0;
    const char *eol = memchr(buf, '\n', len);
    size_t l1 = eol ? (size_t)(eol - buf) : len;
    for (size_t i = 0; i + 10 <= l1; i++)
        if (memcmp(buf + i, "OFF BINARY", 10) == 0) {
            *binary = 1;
            return PS_OK;
        }
    const char *nul = memchr(buf, '\0', len);
    if (nul) {
        size_t line = 1;
        for (const char *c = buf; c < nul; c++)
            line += *c == '\n';
        return ps_fail(err, PS_EINPUT, "%s:%zu: NUL byte at offset %zu: not a text OFF file", path, line,
                       (size_t)(nul - buf));
    }
    ps_scan s;
    ps_scan_init(&s, buf, len, '#');
    ps_scan_skip_bom(&s);
    if (!ps_scan_skip_space(&s))
        return ps_fail(err, PS_EINPUT, "%s:%zu: empty file", path, s.line);
    int homogeneous = 0, ndim = 0;
    char word[64];
    if (!(*s.p >= '0' && *s.p <= '9')) {
        ps_scan_word(&s, word, sizeof word);
        int k = keyword(word, &homogeneous, &ndim);
        if (k == 1)
            return ps_fail(err, PS_EINPUT, "%s:%zu: not an OFF file (header '%.20s')", path, s.line, word);
        if (k == 2)
            return ps_fail(err, PS_EINPUT, "%s:%zu: unknown OFF variant '%s'", path, s.line, word);
        if (ps_scan_skip_blank(&s)) {
            const char *q = s.p;
            ps_scan_word(&s, word, sizeof word);
            if (strcmp(word, "BINARY") == 0) {
                *binary = 1;
                return PS_OK;
            }
            s.p = q;
        }
        if (ndim) {
            int64_t d;
            if (!ps_scan_skip_space(&s) || !ps_scan_int(&s, &d) || d != 3)
                return ps_fail(err, PS_EINPUT, "%s:%zu: only 3-dimensional nOFF is supported", path, s.line);
        }
    }
    int64_t nv, nf, ne;
    ps_scan_skip_space(&s);
    size_t hline = s.line;
    if (!ps_scan_skip_space(&s) || !ps_scan_int(&s, &nv) || !ps_scan_skip_space(&s) || !ps_scan_int(&s, &nf))
        return ps_fail(err, PS_EINPUT, "%s:%zu: expected vertex and face counts", path, s.line);
    if (ps_scan_skip_blank(&s) && !ps_scan_int(&s, &ne))
        return ps_fail(err, PS_EINPUT, "%s:%zu: expected an edge count", path, s.line);
    ps_scan_next_line(&s);
    size_t left = (size_t)(s.end - s.p);
    if (nv < 0 || nf < 0)
        return ps_fail(err, PS_EINPUT, "%s:%zu: negative counts (%lld vertices, %lld faces)", path, hline,
                       (long long)nv, (long long)nf);
    if ((uint64_t)nv > left / MIN_VERTEX_BYTES + 1 || (uint64_t)nf > left / MIN_FACE_BYTES + 1 ||
        (uint64_t)nv * MIN_VERTEX_BYTES + (uint64_t)nf * (MIN_FACE_BYTES - 1) > left + MIN_FACE_BYTES)
        return ps_fail(err, PS_EINPUT,
                       "%s:%zu: header declares %lld vertices and %lld faces, more than the %zu bytes that "
                       "follow can hold",
                       path, hline, (long long)nv, (long long)nf, left);
    out->nv = (size_t)nv;
    out->nf = (size_t)nf;
    out->v = malloc((3 * out->nv + 1) * sizeof *out->v);
    out->vline = malloc((out->nv + 1) * sizeof *out->vline);
    out->fstart = malloc((out->nf + 1) * sizeof *out->fstart);
    out->fline = malloc((out->nf + 1) * sizeof *out->fline);
    size_t cap = 0;
    if (!out->v || !out->vline || !out->fstart || !out->fline || !grow(&out->fidx, &cap, 3 * out->nf + 3)) {
        ps_polysoup_free(out);
        return ps_fail(err, PS_EFAIL, "%s: out of memory", path);
    }
    for (size_t i = 0; i < out->nv; i++) {
        if (!ps_scan_skip_space(&s)) {
            size_t line = s.line;
            ps_polysoup_free(out);
            return ps_fail(err, PS_EINPUT, "%s:%zu: file ends after %zu of %lld vertices", path, line, i,
                           (long long)nv);
        }
        out->vline[i] = s.line;
        double w = 1.0;
        for (int k = 0; k < 3 + homogeneous; k++) {
            double x;
            if (!ps_scan_skip_blank(&s) || !ps_scan_double(&s, &x)) {
                size_t line = s.line;
                ps_polysoup_free(out);
                return ps_fail(err, PS_EINPUT, "%s:%zu: vertex %zu: expected %d numbers on the line", path, line, i,
                               3 + homogeneous);
            }
            if (k < 3)
                out->v[3 * i + k] = x;
            else
                w = x;
        }
        if (homogeneous)
            for (int k = 0; k < 3; k++)
                out->v[3 * i + k] /= w;
        ps_scan_next_line(&s);
    }
    size_t at = 0;
    for (size_t f = 0; f < out->nf; f++) {
        if (!ps_scan_skip_space(&s)) {
            size_t line = s.line;
            ps_polysoup_free(out);
            return ps_fail(err, PS_EINPUT, "%s:%zu: file ends after %zu of %lld faces", path, line, f,
                           (long long)nf);
        }
        out->fline[f] = s.line;
        out->fstart[f] = at;
        int64_t n;
        if (!ps_scan_int(&s, &n)) {
            size_t line = s.line;
            ps_polysoup_free(out);
            return ps_fail(err, PS_EINPUT, "%s:%zu: face %zu: expected a vertex count", path, line, f);
        }
        left = (size_t)(s.end - s.p);
        if (n < 0 || (uint64_t)n > left / 2 + 1) {
            size_t line = s.line;
            ps_polysoup_free(out);
            return ps_fail(err, PS_EINPUT, "%s:%zu: face %zu declares %lld vertices, more than the file holds",
                           path, line, f, (long long)n);
        }
        if (!grow(&out->fidx, &cap, at + (size_t)n)) {
            ps_polysoup_free(out);
            return ps_fail(err, PS_EFAIL, "%s: out of memory", path);
        }
        for (int64_t k = 0; k < n; k++) {
            if (!ps_scan_skip_blank(&s) || !ps_scan_int(&s, &out->fidx[at])) {
                size_t line = s.line;
                ps_polysoup_free(out);
                return ps_fail(err, PS_EINPUT, "%s:%zu: face %zu: expected %lld vertex indices on the line", path,
                               line, f, (long long)n);
            }
            at++;
        }
        ps_scan_next_line(&s);
    }
    out->fstart[out->nf] = at;
    return PS_OK;
}
