/* term.c — cell sampling and the ANSI encoders. Escape codes are only emitted when a colour changes, which
 * keeps an 80x40 preview around 20 KB in truecolor and lets it redraw quickly over SSH. */
#include "term.h"
#include "palette.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ps_cells_from_image(const ps_image *img, int cols, int rows, ps_cell *cells)
{
    int ph = 2 * rows;
    for (int r = 0; r < ph; r++) {
        int y0 = (int)((long)r * img->h / ph), y1 = (int)((long)(r + 1) * img->h / ph);
        if (y1 <= y0)
            y1 = y0 + 1;
        for (int c = 0; c < cols; c++) {
            int x0 = (int)((long)c * img->w / cols), x1 = (int)((long)(c + 1) * img->w / cols);
            if (x1 <= x0)
                x1 = x0 + 1;
            unsigned acc[3] = {0, 0, 0}, n = 0;
            for (int y = y0; y < y1 && y < img->h; y++)
                for (int x = x0; x < x1 && x < img->w; x++) {
                    const uint8_t *p = img->rgb + 3 * ((size_t)y * (size_t)img->w + (size_t)x);
                    acc[0] += p[0], acc[1] += p[1], acc[2] += p[2], n++;
                }
            uint8_t *dst = (r % 2 == 0) ? cells[(r / 2) * cols + c].fg : cells[(r / 2) * cols + c].bg;
            for (int k = 0; k < 3; k++)
                dst[k] = (uint8_t)(n ? (acc[k] + n / 2) / n : 0);
        }
    }
}

static int cube_level(int v) { return v < 48 ? 0 : v < 115 ? 1 : (v - 35) / 40; }

/* Nearest xterm-256 index: the 6x6x6 cube or the 24-step grey ramp, whichever is closer. */
int ps_term_rgb256(const uint8_t c[3])
{
    static const int lv[6] = {0, 95, 135, 175, 215, 255};
    int r = cube_level(c[0]), g = cube_level(c[1]), b = cube_level(c[2]);
    int cr = lv[r], cg = lv[g], cb = lv[b];
    long dc = (long)(cr - c[0]) * (cr - c[0]) + (long)(cg - c[1]) * (cg - c[1]) + (long)(cb - c[2]) * (cb - c[2]);
    int avg = (c[0] + c[1] + c[2]) / 3, gi = avg > 238 ? 23 : avg < 8 ? 0 : (avg - 8) / 10, gv = 8 + 10 * gi;
    long dg = (long)(gv - c[0]) * (gv - c[0]) + (long)(gv - c[1]) * (gv - c[1]) + (long)(gv - c[2]) * (gv - c[2]);
    return dg < dc ? 232 + gi : 16 + 36 * r + 6 * g + b;
}

/* The ANSI colour (0..7, +8 for bright when n is 16) for c. Nearest RGB distance would send muted colours
 * (most of the label palette) to grey, so saturated colours go by hue to one of the six chromatic ANSI
 * colours, greys by luminance to black, grey or white. */
int ps_term_rgb_ansi(const uint8_t c[3], int n)
{
    double r = c[0] / 255.0, g = c[1] / 255.0, b = c[2] / 255.0;
    double mx = fmax(r, fmax(g, b)), mn = fmin(r, fmin(g, b)), ch = mx - mn;
    if (ch < 0.12 || mx < 0.12) { /* grey */
        double l = 0.3 * r + 0.59 * g + 0.11 * b;
        if (n < 16)
            return l < 0.3 ? 0 : 7;
        return l < 0.2 ? 0 : l < 0.5 ? 8 : l < 0.8 ? 7 : 15;
    }
    double h; /* hue in [0, 6) */
    if (mx == r)
        h = fmod((g - b) / ch + 6.0, 6.0);
    else if (mx == g)
        h = (b - r) / ch + 2.0;
    else
        h = (r - g) / ch + 4.0;
    /* ANSI order: 1 red (h 0), 3 yellow (1), 2 green (2), 6 cyan (3), 4 blue (4), 5 magenta (5) */
    static const int by_hue[6] = {1, 3, 2, 6, 4, 5};
    int k = by_hue[(int)floor(h + 0.5) % 6];
    return n >= 16 && mx > 0.6 ? k + 8 : k;
}

typedef struct sbuf {
    char *p;
    size_t n, cap;
    int oom;
} sbuf;

static void put(sbuf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (b->n + n + 1 > b->cap) {
        size_t c = b->cap ? 2 * b->cap : 4096;
        while (c < b->n + n + 1)
            c *= 2;
        char *q = realloc(b->p, c);
        if (!q) {
            b->oom = 1;
            return;
        }
        b->p = q, b->cap = c;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = 0;
}

static void puts_(sbuf *b, const char *s) { put(b, s, strlen(s)); }

/* the colour escape for fg (is_fg) or bg in the given mode, into out; returns its length */
static int colour_code(const uint8_t *c, int is_fg, ps_term_mode mode, char *out, size_t cap)
{
    switch (mode) {
    case PS_TERM_TRUECOLOR:
        return snprintf(out, cap, "\033[%d;2;%d;%d;%dm", is_fg ? 38 : 48, c[0], c[1], c[2]);
    case PS_TERM_256:
        return snprintf(out, cap, "\033[%d;5;%dm", is_fg ? 38 : 48, ps_term_rgb256(c));
    default: {
        int i = ps_term_rgb_ansi(c, mode == PS_TERM_8 ? 8 : 16);
        int base = is_fg ? (i < 8 ? 30 : 90) : (i < 8 ? 40 : 100);
        return snprintf(out, cap, "\033[%dm", base + i % 8);
    }
    }
}

char *ps_cells_encode(const ps_cell *cells, int cols, int rows, ps_term_mode mode, size_t *len)
{
    sbuf b = {0};
    put(&b, "", 0);
    static const char ramp[] = " .:-=+*#%@";
    for (int r = 0; r < rows; r++) {
        char last_fg[40] = "", last_bg[40] = "";
        for (int c = 0; c < cols; c++) {
            const ps_cell *cell = cells + (size_t)r * (size_t)cols + (size_t)c;
            if (mode == PS_TERM_MONO) {
                /* background stays blank so the shape reads; the surface spans the ramp's other steps */
                uint8_t bgc[3];
                ps_palette_background(bgc);
                int is_bg = memcmp(cell->fg, bgc, 3) == 0 && memcmp(cell->bg, bgc, 3) == 0;
                int lum = 0;
                for (int k = 0; k < 3; k++)
                    lum += cell->fg[k] + cell->bg[k];
                lum /= 6; /* 0..255 */
                char ch = is_bg ? ' ' : ramp[1 + lum * (int)(sizeof ramp - 3) / 255];
                put(&b, &ch, 1);
                continue;
            }
            char fg[40], bg[40];
            colour_code(cell->fg, 1, mode, fg, sizeof fg);
            colour_code(cell->bg, 0, mode, bg, sizeof bg);
            if (strcmp(fg, last_fg) != 0) {
                puts_(&b, fg);
                memcpy(last_fg, fg, sizeof fg);
            }
            if (strcmp(bg, last_bg) != 0) {
                puts_(&b, bg);
                memcpy(last_bg, bg, sizeof bg);
            }
            puts_(&b, "\xe2\x96\x80"); /* U+2580 upper half block */
        }
        if (mode != PS_TERM_MONO)
            puts_(&b, "\033[0m");
        puts_(&b, "\n");
    }
    if (b.oom) {
        free(b.p);
        return NULL;
    }
    *len = b.n;
    return b.p;
}

ps_term_mode ps_term_mode_detect(void)
{
    const char *nc = getenv("NO_COLOR"), *ct = getenv("COLORTERM"), *t = getenv("TERM");
    if (nc && *nc)
        return PS_TERM_MONO;
    if (ct && (strcmp(ct, "truecolor") == 0 || strcmp(ct, "24bit") == 0))
        return PS_TERM_TRUECOLOR;
    if (!t || !*t || strcmp(t, "dumb") == 0)
        return PS_TERM_MONO;
    if (strstr(t, "256color") || strstr(t, "direct"))
        return PS_TERM_256;
    return PS_TERM_16;
}

int ps_term_mode_parse(const char *s)
{
    static const char *names[] = {"auto", "truecolor", "256", "16", "8", "mono", "chafa", "sixel", "kitty"};
    for (int i = 0; i < (int)(sizeof names / sizeof names[0]); i++)
        if (strcmp(s, names[i]) == 0)
            return i;
    return -1;
}
