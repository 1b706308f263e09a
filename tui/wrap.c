/* wrap.c — see wrap.h. */
#include "wrap.h"

#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

static int lead(unsigned char c) { return (c & 0xC0) != 0x80; }

int wrap_columns(const char *s, size_t len)
{
    int n = 0;
    for (size_t i = 0; i < len; i++)
        n += lead((unsigned char)s[i]);
    return n;
}

size_t wrap_fit(const char *s, size_t len, int cols)
{
    size_t i = 0;
    for (int c = 0; i < len && c < cols; c++)
        for (i++; i < len && !lead((unsigned char)s[i]); i++)
            ;
    return i;
}

/* The column a line's continuation rows hang under: after its widest run of 2+ spaces past a word (a
 * key table's gap before the description is wider than the gaps between its keys). 0 when it has none. */
static int hang_of(const char *s, size_t len)
{
    size_t i = 0, best = 0, best_run = 1;
    while (i < len && s[i] == ' ')
        i++;
    while (i < len) {
        size_t j = i;
        while (j < len && s[j] == ' ')
            j++;
        if (j - i > best_run && j < len)
            best = j, best_run = j - i;
        i = j > i ? j : i + 1;
    }
    return best ? wrap_columns(s, best) : 0;
}

size_t wrap_rows(const char *text, int width, int hang_in, wrap_row *rows, size_t cap)
{
    size_t n = 0;
    const char *p = text;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        int hang = hang_in >= 0 ? hang_in : hang_of(p, len), lead_sp = 0;
        while ((size_t)lead_sp < len && p[lead_sp] == ' ')
            lead_sp++;
        if (hang_in < 0 && hang < lead_sp && (size_t)lead_sp < len) /* an indented line keeps its indent */
            hang = lead_sp;
        if (hang > width / 2)
            hang = hang_in >= 0 && hang_in < width ? hang_in : 0;
        size_t at = 0;
        int indent = 0;
        do {
            size_t rest = len - at, take = wrap_fit(p + at, rest, width - indent);
            if (take < rest) { /* break at the last space that fits, or cut a word longer than the row */
                size_t sp = take;
                while (sp > 0 && p[at + sp] != ' ')
                    sp--;
                while (sp > 0 && p[at + sp - 1] == ' ')
                    sp--;
                if (sp > 0)
                    take = sp;
            }
            if (take == 0 && rest > 0) /* a row of no columns (cannot happen: hang < width) still moves on */
                take = wrap_fit(p + at, rest, 1);
            if (n < cap)
                rows[n] = (wrap_row){(size_t)(p - text) + at, (int)take, indent};
            n++;
            at += take;
            while (at < len && p[at] == ' ')
                at++;
            indent = hang;
        } while (at < len);
        if (!nl)
            break;
        p = nl + 1;
    }
    return n;
}

static int indent_of(const char *s, size_t len)
{
    int i = 0;
    while ((size_t)i < len && s[i] == ' ')
        i++;
    return (size_t)i == len ? -1 : i; /* -1: blank */
}

/* One logical line (a source line, or a paragraph joined from several) out at width, hanging by hang. */
static int put_wrapped(FILE *f, const char *s, size_t len, int width, int hang)
{
    char *line = malloc(len + 1);
    if (!line)
        return -1;
    memcpy(line, s, len);
    line[len] = 0;
    size_t n = wrap_rows(line, width, hang, NULL, 0);
    wrap_row *r = malloc((n ? n : 1) * sizeof *r);
    if (!r) {
        free(line);
        return -1;
    }
    wrap_rows(line, width, hang, r, n);
    for (size_t i = 0; i < len; i++) /* the synopsis' bracketed spaces, held together while wrapping */
        line[i] = line[i] == '\x01' ? ' ' : line[i];
    int rc = 0;
    for (size_t i = 0; i < n; i++)
        if (fprintf(f, "%*s%.*s\n", r[i].indent, "", r[i].len, line + r[i].start) < 0)
            rc = -1;
    free(r), free(line);
    return rc;
}

int wrap_print(FILE *f, const char *text, int width)
{
    size_t widest = 0;
    for (const char *p = text; *p;) {
        const char *q = strchr(p, '\n');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        size_t c = (size_t)wrap_columns(p, n);
        widest = c > widest ? c : widest;
        p += n + (q != NULL);
    }
    if (width <= 0 || widest <= (size_t)width)
        return fputs(text, f) < 0 ? -1 : 0;
    char *buf = malloc(strlen(text) + 1); /* a joined paragraph is never longer than the text */
    if (!buf) {
        fputs(text, f);
        return -1;
    }
    int rc = 0, synopsis = 1;
    const char *p = text;
    while (*p) {
        const char *q = strchr(p, '\n');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        int ind = indent_of(p, n);
        if (ind < 0) {
            synopsis = 0;
            rc |= fputc('\n', f) == EOF ? -1 : 0;
            p += n + (q != NULL);
            continue;
        }
        size_t bl = 0, last = n;
        memcpy(buf, p, n), bl = n;
        int hang = -1, base = ind;
        const char *next = p + n + (q != NULL);
        /* carry on while the line before filled nearly the widest line and this one continues it */
        while (!synopsis && q && *next) {
            const char *q2 = strchr(next, '\n');
            size_t n2 = q2 ? (size_t)(q2 - next) : strlen(next);
            int ind2 = indent_of(next, n2);
            int full = (size_t)wrap_columns(next - last - 1, last) * 100 >= widest * 85;
            /* a line of a table (a key, a gap, its text) starts an entry of its own */
            if (ind2 < 0 || !full || !(ind2 > base || (ind2 == 0 && base == 0)) || hang_of(next, n2) > 0)
                break;
            if (hang < 0)
                hang = ind2;
            buf[bl++] = ' ';
            memcpy(buf + bl, next + ind2, n2 - (size_t)ind2), bl += n2 - (size_t)ind2;
            last = n2, q = q2;
            next = next + n2 + (q2 != NULL);
        }
        if (synopsis) { /* "usage: ..." and its further forms: continuations under the command, and an
                         * option in brackets ("[--zoom Z]") is not broken */
            hang = strncmp(p, "usage: ", 7) == 0 ? 7 : ind;
            int depth = 0;
            for (size_t i = 0; i < bl; i++) {
                depth += buf[i] == '[' ? 1 : buf[i] == ']' && depth > 0 ? -1 : 0;
                if (buf[i] == ' ' && depth > 0)
                    buf[i] = '\x01';
            }
        }
        rc |= put_wrapped(f, buf, bl, width, hang);
        p = next;
    }
    free(buf);
    return rc;
}

int wrap_width(FILE *f)
{
    const char *c = getenv("COLUMNS");
    if (c && *c) {
        char *end;
        long v = strtol(c, &end, 10);
        if (!*end && v >= 20 && v <= 1000)
            return (int)v;
    }
    struct winsize ws;
    if (isatty(fileno(f)) && ioctl(fileno(f), TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 20)
        return ws.ws_col;
    return 0;
}
