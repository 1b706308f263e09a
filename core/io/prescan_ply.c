/* prescan_ply.c — PLY, checked completely before OpenMesh reads it: OpenMesh's PLY reader loops forever on
 * a malformed header line or an out-of-range integer in the body, and allocates whatever counts claim. So
 * the header is parsed into its elements and properties, the body is walked record by record (ASCII
 * tokens or binary bytes), list lengths bounded, coordinates finite, vertex indices in range. */
#include "prescan.h"
#include "text_scan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 };

static int type_of(const char *t)
{
    static const struct { const char *name; int type; } types[] = {
        {"char", T_I8}, {"uchar", T_U8}, {"int8", T_I8}, {"uint8", T_U8}, {"short", T_I16}, {"ushort", T_U16},
        {"int16", T_I16}, {"uint16", T_U16}, {"int", T_I32}, {"uint", T_U32}, {"int32", T_I32}, {"uint32", T_U32},
        {"float", T_F32}, {"float32", T_F32}, {"double", T_F64}, {"float64", T_F64},
    };
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strcmp(t, types[i].name) == 0)
            return types[i].type;
    return T_NONE;
}

static const int type_size[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};

#define MAXPROP 32
#define MAXELEM 16
#define MAX_POLY 4096 /* vertices in one polygon */

typedef struct prop {
    int list;       /* 1: list of item_type with a count of count_type */
    int count_type, type;
    int role;       /* 1..3: x, y, z of the vertex element; 4: the face element's index list */
} prop;

typedef struct elem {
    char name[64];
    uint64_t count;
    int nprop;
    prop p[MAXPROP];
    size_t line;
} elem;

typedef struct body {
    const unsigned char *p, *end;
    int big;
} body;

static int bin_read(body *b, int type, double *out)
{
    int n = type_size[type];
    if (b->end - b->p < n)
        return 0;
    unsigned char u[8];
    for (int i = 0; i < n; i++)
        u[i] = b->p[b->big ? n - 1 - i : i]; /* to little endian (the host order on every supported target) */
    b->p += n;
    switch (type) {
    case T_I8: *out = (int8_t)u[0]; break;
    case T_U8: *out = u[0]; break;
    case T_I16: { int16_t x; memcpy(&x, u, 2); *out = x; break; }
    case T_U16: { uint16_t x; memcpy(&x, u, 2); *out = x; break; }
    case T_I32: { int32_t x; memcpy(&x, u, 4); *out = x; break; }
    case T_U32: { uint32_t x; memcpy(&x, u, 4); *out = x; break; }
    case T_F32: { float x; memcpy(&x, u, 4); *out = x; break; }
    default: { double x; memcpy(&x, u, 8); *out = x; break; }
    }
    return 1;
}

static int is_int_type(int t) { return t >= T_I8 && t <= T_U32; }

/* An ASCII value of the given type: integers must be whole and in the type's range. */
static int ascii_read(ps_scan *s, int type, double *out)
{
    if (!ps_scan_skip_space(s))
        return 0;
    if (is_int_type(type)) {
        int64_t v;
        if (!ps_scan_int(s, &v))
            return 0;
        static const double lo[] = {0, -128, 0, -32768, 0, -2147483648.0, 0};
        static const double hi[] = {0, 127, 255, 32767, 65535, 2147483647.0, 4294967295.0};
        if ((double)v < lo[type] || (double)v > hi[type])
            return 0;
        *out = (double)v;
        return 1;
    }
    return ps_scan_double(s, out);
}

/* The next word on the current header line; 0 at its end. A header line is one record: a word taken from
 * the next line would let through a header that OpenMesh's reader parses otherwise (a property line
 * without its name made it loop forever). */
static int line_word(ps_scan *s, char *out, size_t cap)
{
    out[0] = 0;
    return ps_scan_skip_blank(s) && ps_scan_word(s, out, cap);
}

int ps_prescan_ply(const char *buf, size_t len, const char *path, ps_declared *d, ps_error *err)
{
    memset(d, 0, sizeof *d);
    if (len < 4 || memcmp(buf, "ply", 3) != 0 || (buf[3] != '\n' && buf[3] != '\r'))
        return ps_fail(err, PS_EINPUT, "%s:1: not a PLY file (no 'ply' magic)", path);
    const char *eh = strstr(buf, "end_header");
    while (eh && !((eh == buf || eh[-1] == '\n') && (eh[10] == '\n' || (eh[10] == '\r' && eh[11] == '\n'))))
        eh = strstr(eh + 1, "end_header");
    if (!eh)
        return ps_fail(err, PS_EINPUT, "%s: PLY header has no 'end_header' line", path);
    for (const char *c = buf; c < eh; c++)
        if (!((*c >= 0x20 && *c < 0x7f) || *c == '\n' || *c == '\r' || *c == '\t'))
            return ps_fail(err, PS_EINPUT, "%s: PLY header holds a non-text byte (0x%02x at offset %zu)", path,
                           (unsigned char)*c, (size_t)(c - buf));
    ps_scan s;
    ps_scan_init(&s, buf, (size_t)(eh - buf), 0);
    ps_scan_next_line(&s);
    int binary = -1, big = 0, nel = 0;
    elem *el = calloc(MAXELEM, sizeof *el);
    if (!el)
        return ps_fail(err, PS_EFAIL, "out of memory");
    int rc = PS_OK;
    char w[128];
#define BAD(...)                                                                                                       \
    do {                                                                                                               \
        rc = ps_fail(err, PS_EINPUT, __VA_ARGS__);                                                                     \
        goto done;                                                                                                     \
    } while (0)
    while (ps_scan_word(&s, w, sizeof w)) {
        size_t line = s.line;
        if (strcmp(w, "format") == 0) {
            line_word(&s, w, sizeof w);
            if (strcmp(w, "ascii") == 0)
                binary = 0;
            else if (strcmp(w, "binary_little_endian") == 0)
                binary = 1;
            else if (strcmp(w, "binary_big_endian") == 0)
                binary = 1, big = 1;
            else
                BAD("%s:%zu: unknown PLY format '%s'", path, line, w);
            if (!line_word(&s, w, sizeof w) || strcmp(w, "1.0") != 0)
                BAD("%s:%zu: unsupported PLY version '%s' (1.0 expected)", path, line, w);
        } else if (strcmp(w, "element") == 0) {
            if (nel == MAXELEM)
                BAD("%s:%zu: more than %d PLY elements", path, line, MAXELEM);
            elem *e = &el[nel++];
            int64_t n;
            if (!line_word(&s, e->name, sizeof e->name) || !ps_scan_skip_blank(&s) || !ps_scan_int(&s, &n) || n < 0)
                BAD("%s:%zu: element needs a name and a non-negative count", path, line);
            if ((uint64_t)n > len)
                BAD("%s:%zu: element '%s' declares %lld records in a %zu-byte file", path, line, e->name, (long long)n,
                    len);
            e->count = (uint64_t)n;
            e->line = line;
        } else if (strcmp(w, "property") == 0) {
            if (nel == 0)
                BAD("%s:%zu: property before any element", path, line);
            elem *e = &el[nel - 1];
            if (e->nprop == MAXPROP)
                BAD("%s:%zu: more than %d properties", path, line, MAXPROP);
            prop *p = &e->p[e->nprop++];
            char t[64], a[64], name[64];
            line_word(&s, t, sizeof t);
            if (strcmp(t, "list") == 0) {
                line_word(&s, a, sizeof a);
                line_word(&s, t, sizeof t);
                p->list = 1;
                p->count_type = type_of(a);
                if (!is_int_type(p->count_type))
                    BAD("%s:%zu: a PLY list count must have an integer type, not '%s'", path, line, a);
            }
            p->type = type_of(t);
            if (p->type == T_NONE)
                BAD("%s:%zu: unknown PLY type '%s'", path, line, t);
            if (!line_word(&s, name, sizeof name))
                BAD("%s:%zu: property without a name", path, line);
            if (strcmp(e->name, "vertex") == 0 && !p->list)
                p->role = strcmp(name, "x") == 0 ? 1 : strcmp(name, "y") == 0 ? 2 : strcmp(name, "z") == 0 ? 3 : 0;
            if (strcmp(e->name, "face") == 0 && p->list &&
                (strcmp(name, "vertex_indices") == 0 || strcmp(name, "vertex_index") == 0)) {
                if (!is_int_type(p->type))
                    BAD("%s:%zu: vertex indices must have an integer type", path, line);
                p->role = 4;
            }
        } else if (strcmp(w, "comment") != 0 && strcmp(w, "obj_info") != 0) {
            BAD("%s:%zu: unexpected '%s' in the PLY header", path, line, w);
        }
        if (strcmp(w, "comment") != 0 && strcmp(w, "obj_info") != 0 && line_word(&s, w, sizeof w))
            BAD("%s:%zu: unexpected '%s' at the end of a PLY header line", path, line, w);
        ps_scan_next_line(&s);
    }
    if (binary < 0)
        BAD("%s: PLY header has no format line", path);
    uint64_t nv = 0, nf = 0;
    int roles = 0, has_list = 0, vfirst = 0;
    for (int i = 0; i < nel; i++) {
        if (strcmp(el[i].name, "vertex") == 0) {
            nv = el[i].count;
            vfirst = 1;
            for (int k = 0; k < el[i].nprop; k++)
                roles |= el[i].p[k].role ? 1 << el[i].p[k].role : 0;
        } else if (strcmp(el[i].name, "face") == 0) {
            nf = el[i].count;
            if (!vfirst)
                BAD("%s:%zu: the face element must follow the vertex element", path, el[i].line);
            for (int k = 0; k < el[i].nprop; k++)
                has_list |= el[i].p[k].role == 4;
        }
    }
    if ((roles & 0xE) != 0xE)
        BAD("%s: PLY vertex element lacks x, y, z", path);
    if (nf && !has_list)
        BAD("%s: PLY face element lacks a vertex_indices list", path);
    /* the body */
    const char *bstart = eh + (eh[10] == '\r' ? 12 : 11);
    body b = {(const unsigned char *)bstart, (const unsigned char *)buf + len, big};
    ps_scan_init(&s, bstart, (size_t)(buf + len - bstart), 0);
    s.line = 0;
    for (const char *c = buf; c < bstart; c++)
        s.line += *c == '\n';
    s.line++;
    uint64_t corners = 0;
    for (int i = 0; i < nel; i++) {
        elem *e = &el[i];
        for (uint64_t r = 0; r < e->count; r++) {
            for (int k = 0; k < e->nprop; k++) {
                prop *p = &e->p[k];
                double x, cnt = 1;
                char at[600]; /* "path:line" for ASCII; binary has no lines */
                if (binary)
                    snprintf(at, sizeof at, "%s", path);
                else
                    snprintf(at, sizeof at, "%s:%zu", path, s.line);
                if (p->list) {
                    int ok = binary ? bin_read(&b, p->count_type, &cnt) : ascii_read(&s, p->count_type, &cnt);
                    if (!ok)
                        goto truncated;
                    if (cnt < 0 || cnt > MAX_POLY)
                        BAD("%s: %s %llu: list of %g items", at, e->name, (unsigned long long)r, cnt);
                    if (p->role == 4)
                        corners += (uint64_t)cnt;
                }
                for (int c = 0; c < (int)cnt; c++) {
                    int ok = binary ? bin_read(&b, p->type, &x) : ascii_read(&s, p->type, &x);
                    if (!ok)
                        goto truncated;
                    if (p->role >= 1 && p->role <= 3 && !isfinite(x))
                        BAD("%s: vertex %llu has a non-finite coordinate", at, (unsigned long long)r);
                    if (p->role == 4 && (x < 0 || x >= (double)nv))
                        BAD("%s: face %llu refers to vertex %.0f, but there are %llu vertices", at, (unsigned long long)r,
                            x, (unsigned long long)nv);
                }
            }
            if (!binary)
                ps_scan_next_line(&s);
        }
    }
    d->binary = binary;
    d->nv = (size_t)nv;
    d->nf = (size_t)nf;
    d->corners = (size_t)corners;
    rc = PS_OK;
    goto done;
truncated:
    rc = ps_fail(err, PS_EINPUT, "%s: PLY body ends early or holds a malformed value (truncated?)", path);
done:
    free(el);
    return rc;
#undef BAD
}
