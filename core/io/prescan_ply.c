/* prescan_ply.c — PLY: the header's element counts must fit in the bytes after "end_header" (using the
 * smallest size each record can take), the vertex element must come with x, y, z and the face element
 * with a vertex_indices (or vertex_index) list. Body values are checked after OpenMesh has read them. */
#include "prescan.h"
#include "text_scan.h"

#include <stdlib.h>
#include <string.h>

static int type_size(const char *t)
{
    static const struct { const char *name; int size; } types[] = {
        {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2}, {"int16", 2},
        {"uint16", 2}, {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4}, {"float", 4}, {"float32", 4},
        {"double", 8}, {"float64", 8},
    };
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strcmp(t, types[i].name) == 0)
            return types[i].size;
    return 0;
}

int ps_prescan_ply(const char *buf, size_t len, const char *path, ps_declared *d, ps_error *err)
{
    memset(d, 0, sizeof *d);
    ps_scan s;
    ps_scan_init(&s, buf, len, 0);
    char w[128];
    if (!ps_scan_word(&s, w, sizeof w) || strcmp(w, "ply") != 0)
        return ps_fail(err, PS_EINPUT, "%s:1: not a PLY file (no 'ply' magic)", path);
    ps_scan_next_line(&s);
    int binary = -1, cur = 0; /* cur: 0 none, 1 vertex, 2 face, 3 other element */
    uint64_t counts[3] = {0, 0, 0}, min_bytes = 0, rec_bytes = 0, cur_count = 0;
    int has_xyz = 0, has_list = 0;
    for (;;) {
        if (!ps_scan_word(&s, w, sizeof w))
            return ps_fail(err, PS_EINPUT, "%s:%zu: file ends inside the PLY header", path, s.line);
        size_t line = s.line;
        if (strcmp(w, "format") == 0) {
            ps_scan_word(&s, w, sizeof w);
            if (strcmp(w, "ascii") == 0)
                binary = 0;
            else if (strcmp(w, "binary_little_endian") == 0 || strcmp(w, "binary_big_endian") == 0)
                binary = 1;
            else
                return ps_fail(err, PS_EINPUT, "%s:%zu: unknown PLY format '%s'", path, line, w);
        } else if (strcmp(w, "element") == 0) {
            min_bytes += rec_bytes * cur_count;
            rec_bytes = 0;
            char name[64];
            int64_t n;
            ps_scan_word(&s, name, sizeof name);
            if (!ps_scan_skip_blank(&s) || !ps_scan_int(&s, &n) || n < 0)
                return ps_fail(err, PS_EINPUT, "%s:%zu: element '%s' needs a non-negative count", path, line, name);
            cur = strcmp(name, "vertex") == 0 ? 1 : strcmp(name, "face") == 0 ? 2 : 0;
            cur_count = (uint64_t)n;
            if (cur)
                counts[cur] = (uint64_t)n;
            if ((uint64_t)n > len)
                return ps_fail(err, PS_EINPUT, "%s:%zu: element '%s' declares %lld records in a %zu-byte file",
                               path, line, name, (long long)n, len);
        } else if (strcmp(w, "property") == 0) {
            char t[64], a[64], b[64], name[64];
            ps_scan_word(&s, t, sizeof t);
            if (strcmp(t, "list") == 0) {
                ps_scan_word(&s, a, sizeof a);
                ps_scan_word(&s, b, sizeof b);
                ps_scan_word(&s, name, sizeof name);
                if (!type_size(a) || !type_size(b))
                    return ps_fail(err, PS_EINPUT, "%s:%zu: unknown PLY list types '%s %s'", path, line, a, b);
                if (cur == 2 && (strcmp(name, "vertex_indices") == 0 || strcmp(name, "vertex_index") == 0)) {
                    has_list = 1;
                    rec_bytes += binary == 1 ? (uint64_t)type_size(a) + 3u * (uint64_t)type_size(b) : 8;
                } else {
                    rec_bytes += binary == 1 ? (uint64_t)type_size(a) : 2;
                }
            } else {
                ps_scan_word(&s, name, sizeof name);
                int sz = type_size(t);
                if (!sz)
                    return ps_fail(err, PS_EINPUT, "%s:%zu: unknown PLY type '%s'", path, line, t);
                if (cur == 1 && (strcmp(name, "x") == 0 || strcmp(name, "y") == 0 || strcmp(name, "z") == 0))
                    has_xyz++;
                rec_bytes += binary == 1 ? (uint64_t)sz : 2;
            }
        } else if (strcmp(w, "end_header") == 0) {
            min_bytes += rec_bytes * cur_count;
            ps_scan_next_line(&s);
            break;
        } else if (strcmp(w, "comment") != 0 && strcmp(w, "obj_info") != 0) {
            return ps_fail(err, PS_EINPUT, "%s:%zu: unexpected '%s' in the PLY header", path, line, w);
        }
        ps_scan_next_line(&s);
    }
    if (binary < 0)
        return ps_fail(err, PS_EINPUT, "%s: PLY header has no format line", path);
    if (has_xyz < 3)
        return ps_fail(err, PS_EINPUT, "%s: PLY vertex element lacks x, y, z", path);
    if (counts[2] && !has_list)
        return ps_fail(err, PS_EINPUT, "%s: PLY face element lacks a vertex_indices list", path);
    size_t left = (size_t)(s.end - s.p);
    if (min_bytes > left + 1)
        return ps_fail(err, PS_EINPUT, "%s: PLY header declares %llu vertices and %llu faces, at least %llu bytes, "
                                       "but %zu follow the header (truncated?)",
                       path, (unsigned long long)counts[1], (unsigned long long)counts[2],
                       (unsigned long long)min_bytes, left);
    d->binary = binary;
    d->nv = (size_t)counts[1];
    d->nf = (size_t)counts[2];
    return PS_OK;
}
