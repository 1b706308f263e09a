/* keys.c — see keys.h. */
#include "keys.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

const char lb_keys_syntax[] =
    "Keystroke scripts (--keys FILE, written by --record FILE): plain characters are keys as typed;\n"
    "named keys go in angle brackets: <Left> <Right> <Up> <Down> <Home> <End> <PageUp> <PageDown>\n"
    "<Enter> <Tab> <S-Tab> <Esc> <Space> <BS> <F1>, shifted <S-Left> <S-Right> <S-Up> <S-Down>,\n"
    "control <C-a>..<C-z>, <lt> for a literal '<', and <Resize:WxH> to resize the terminal. Line breaks\n"
    "only lay the script out. Each key is delivered when the workstation is idle (features, training\n"
    "and segmentation finished), so a script gives the same result on any machine.\n";

static const struct {
    const char *name;
    int code;
} names[] = {
    {"Left", LB_K_LEFT}, {"Right", LB_K_RIGHT}, {"Up", LB_K_UP}, {"Down", LB_K_DOWN},
    {"Home", LB_K_HOME}, {"End", LB_K_END}, {"PageUp", LB_K_PGUP}, {"PageDown", LB_K_PGDN},
    {"Enter", LB_K_ENTER}, {"CR", LB_K_ENTER}, {"Tab", LB_K_TAB}, {"S-Tab", LB_K_BTAB},
    {"Esc", LB_K_ESC}, {"Space", LB_K_SPACE}, {"BS", LB_K_BS}, {"F1", LB_K_F1}, {"lt", '<'},
};

static int push(lb_keys *o, size_t *cap, lb_key k)
{
    if (o->n == *cap) {
        size_t c = *cap ? 2 * *cap : 64;
        lb_key *p = realloc(o->k, c * sizeof *p);
        if (!p)
            return -1;
        o->k = p, *cap = c;
    }
    o->k[o->n++] = k;
    return 0;
}

static int lookup(const char *s, size_t n, lb_key *k)
{
    memset(k, 0, sizeof *k);
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strlen(names[i].name) == n && strncasecmp(names[i].name, s, n) == 0) {
            k->code = names[i].code;
            return 0;
        }
    if (n >= 3 && (s[0] == 'S' || s[0] == 's') && s[1] == '-') { /* shifted motion keys */
        lb_key b;
        if (lookup(s + 2, n - 2, &b) == 0 && b.code >= LB_K_LEFT && b.code <= LB_K_END) {
            k->code = b.code + LB_K_SHIFT;
            return 0;
        }
    }
    if (n == 3 && (s[0] == 'C' || s[0] == 'c') && s[1] == '-') {
        char c = s[2];
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if (c >= 'a' && c <= 'z') {
            k->code = c - 'a' + 1;
            return 0;
        }
    }
    if (n > 7 && strncasecmp(s, "Resize:", 7) == 0) {
        char buf[32];
        int w, h, used = 0;
        if (n - 7 < sizeof buf) {
            memcpy(buf, s + 7, n - 7);
            buf[n - 7] = 0;
            if (sscanf(buf, "%dx%d%n", &w, &h, &used) == 2 && (size_t)used == n - 7 && w >= 20 && w <= 1000 &&
                h >= 10 && h <= 500) {
                k->code = LB_K_RESIZE, k->w = w, k->h = h;
                return 0;
            }
        }
    }
    return -1;
}

int lb_keys_parse(const char *text, size_t len, lb_keys *out, char *msg, size_t cap)
{
    size_t kcap = 0, line = 1, col = 1;
    memset(out, 0, sizeof *out);
    for (size_t i = 0; i < len; i++, col++) {
        unsigned char c = (unsigned char)text[i];
        lb_key k = {c, 0, 0};
        if (c == '\n') {
            line++, col = 0;
            continue;
        }
        if (c == '\r')
            continue;
        if (c == '<') {
            size_t j = i + 1;
            while (j < len && text[j] != '>' && text[j] != '<' && text[j] != '\n' && j - i < 40)
                j++;
            if (j >= len || text[j] != '>') {
                snprintf(msg, cap, "%zu:%zu: '<' without a closing '>' (write <lt> for a literal '<')", line, col);
                goto fail;
            }
            if (lookup(text + i + 1, j - i - 1, &k)) {
                snprintf(msg, cap, "%zu:%zu: unknown key <%.*s>", line, col, (int)(j - i - 1), text + i + 1);
                goto fail;
            }
            col += j - i;
            i = j;
        } else if (c < 32 || c > 126) {
            snprintf(msg, cap, "%zu:%zu: byte 0x%02x is not a key (name keys in angle brackets)", line, col, c);
            goto fail;
        }
        if (push(out, &kcap, k)) {
            snprintf(msg, cap, "out of memory");
            goto fail;
        }
    }
    return 0;
fail:
    lb_keys_free(out);
    return -1;
}

void lb_keys_free(lb_keys *k)
{
    free(k->k);
    memset(k, 0, sizeof *k);
}

const char *lb_key_name(lb_key k, char *out, size_t cap)
{
    int shift = k.code >= LB_K_BASE && (k.code & LB_K_SHIFT);
    int code = shift ? k.code - LB_K_SHIFT : k.code;
    if (code == LB_K_RESIZE) {
        snprintf(out, cap, "<Resize:%dx%d>", k.w, k.h);
        return out;
    }
    if (code == '<') {
        snprintf(out, cap, "<lt>");
        return out;
    }
    if (code > 32 && code < 127) {
        snprintf(out, cap, "%c", code);
        return out;
    }
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (names[i].code == code) {
            snprintf(out, cap, "<%s%s>", shift ? "S-" : "", names[i].name);
            return out;
        }
    if (code >= 1 && code <= 26) {
        snprintf(out, cap, "<C-%c>", 'a' + code - 1);
        return out;
    }
    snprintf(out, cap, "<?>");
    return out;
}
