/* wrap.c — see wrap.h. */
#include "wrap.h"

#include <string.h>

static int lead(unsigned char c) { return (c & 0xC0) != 0x80; }

int lb_wrap_columns(const char *s, size_t len)
{
    int n = 0;
    for (size_t i = 0; i < len; i++)
        n += lead((unsigned char)s[i]);
    return n;
}

size_t lb_wrap_fit(const char *s, size_t len, int cols)
{
    size_t i = 0;
    for (int c = 0; i < len; c++) {
        if (c == cols)
            break;
        i++;
        while (i < len && !lead((unsigned char)s[i]))
            i++;
    }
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
    return best ? lb_wrap_columns(s, best) : 0;
}

size_t lb_wrap(const char *text, int width, lb_wrap_row *rows, size_t cap)
{
    size_t n = 0;
    const char *p = text;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        int hang = hang_of(p, len);
        if (hang > width / 2)
            hang = 0;
        size_t at = 0;
        int indent = 0;
        do {
            size_t rest = len - at, take = lb_wrap_fit(p + at, rest, width - indent);
            if (take < rest) { /* break at the last space that fits, or cut a word longer than the row */
                size_t sp = take;
                while (sp > 0 && p[at + sp] != ' ')
                    sp--;
                while (sp > 0 && p[at + sp - 1] == ' ')
                    sp--;
                if (sp > 0)
                    take = sp;
            }
            if (n < cap)
                rows[n] = (lb_wrap_row){(size_t)(p - text) + at, (int)take, indent};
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
