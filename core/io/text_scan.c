/* text_scan.c — tokenising with line tracking; numbers go through strtod/strtoll so "nan", "1e400"
 * and friends are parsed the way the C library does and rejected later by the finiteness check. */
#include "text_scan.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void ps_scan_init(ps_scan *s, const char *buf, size_t len, char comment)
{
    s->p = buf;
    s->end = buf + len;
    s->line = 1;
    s->comment = comment;
}

void ps_scan_skip_bom(ps_scan *s)
{
    if (s->end - s->p >= 3 && memcmp(s->p, "\xEF\xBB\xBF", 3) == 0)
        s->p += 3;
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

int ps_scan_skip_space(ps_scan *s)
{
    while (s->p < s->end) {
        char c = *s->p;
        if (c == '\n') {
            s->line++;
            s->p++;
        } else if (is_blank(c) || c == '\0') {
            s->p++;
        } else if (s->comment && c == s->comment) {
            while (s->p < s->end && *s->p != '\n')
                s->p++;
        } else {
            return 1;
        }
    }
    return 0;
}

int ps_scan_skip_blank(ps_scan *s)
{
    while (s->p < s->end) {
        char c = *s->p;
        if (c == '\n')
            return 0;
        if (is_blank(c) || c == '\0') {
            s->p++;
        } else if (s->comment && c == s->comment) {
            while (s->p < s->end && *s->p != '\n')
                s->p++;
            return 0;
        } else {
            return 1;
        }
    }
    return 0;
}

void ps_scan_next_line(ps_scan *s)
{
    while (s->p < s->end && *s->p != '\n')
        s->p++;
    if (s->p < s->end) {
        s->p++;
        s->line++;
    }
}

int ps_scan_double(ps_scan *s, double *out)
{
    if (s->p >= s->end)
        return 0;
    char *e;
    errno = 0;
    double x = strtod(s->p, &e);
    if (e == s->p || e > s->end)
        return 0;
    if (e < s->end && !(is_blank(*e) || *e == '\n' || *e == '\0' || *e == s->comment || *e == '/'))
        return 0;
    s->p = e;
    *out = x; /* ERANGE overflow gives +-HUGE_VAL, which the builder rejects as non-finite */
    return 1;
}

int ps_scan_int(ps_scan *s, int64_t *out)
{
    if (s->p >= s->end)
        return 0;
    char *e;
    errno = 0;
    long long x = strtoll(s->p, &e, 10);
    if (e == s->p || e > s->end || errno == ERANGE)
        return 0;
    if (e < s->end && !(is_blank(*e) || *e == '\n' || *e == '\0' || *e == s->comment || *e == '/'))
        return 0;
    s->p = e;
    *out = x;
    return 1;
}

int ps_scan_word(ps_scan *s, char *out, size_t cap)
{
    if (!ps_scan_skip_space(s))
        return 0;
    size_t n = 0;
    while (s->p < s->end && !is_blank(*s->p) && *s->p != '\n' && *s->p != '\0') {
        if (n + 1 < cap)
            out[n++] = *s->p;
        s->p++;
    }
    out[n] = '\0';
    return 1;
}

int ps_scan_vec3(ps_scan *s, double *v)
{
    int finite = 1;
    for (int k = 0; k < 3; k++) {
        double x;
        if (!ps_scan_skip_blank(s) || !ps_scan_double(s, &x))
            return 0;
        finite &= isfinite(x) != 0;
        if (v)
            v[k] = x;
    }
    return finite ? 1 : -1;
}
