/* braille.c — see braille.h. */
#include "braille.h"

#include <stdlib.h>
#include <string.h>

int lb_braille_init(lb_braille *b, int cols, int rows)
{
    b->cols = cols < 1 ? 1 : cols, b->rows = rows < 1 ? 1 : rows;
    size_t n = (size_t)b->cols * (size_t)b->rows;
    b->dots = calloc(n, 1);
    b->count = calloc(n * LB_BRAILLE_COLOURS, sizeof *b->count);
    if (!b->dots || !b->count) {
        lb_braille_free(b);
        return -1;
    }
    return 0;
}

void lb_braille_free(lb_braille *b)
{
    free(b->dots), free(b->count);
    memset(b, 0, sizeof *b);
}

void lb_braille_clear(lb_braille *b)
{
    size_t n = (size_t)b->cols * (size_t)b->rows;
    memset(b->dots, 0, n);
    memset(b->count, 0, n * LB_BRAILLE_COLOURS * sizeof *b->count);
}

unsigned lb_braille_bit(int dx, int dy)
{
    /* dots 1,2,3 down the left column, 4,5,6 down the right, 7 and 8 below them */
    static const unsigned bit[2][4] = {{0x01, 0x02, 0x04, 0x40}, {0x08, 0x10, 0x20, 0x80}};
    return bit[dx & 1][dy & 3];
}

void lb_braille_set(lb_braille *b, int x, int y, int colour)
{
    if (x < 0 || y < 0 || x >= 2 * b->cols || y >= 4 * b->rows)
        return;
    size_t c = (size_t)(y / 4) * (size_t)b->cols + (size_t)(x / 2);
    b->dots[c] |= (uint8_t)lb_braille_bit(x % 2, y % 4);
    if (colour < 0)
        colour = 0;
    if (colour >= LB_BRAILLE_COLOURS)
        colour = LB_BRAILLE_COLOURS - 1;
    uint16_t *n = &b->count[c * LB_BRAILLE_COLOURS + (size_t)colour];
    if (*n < UINT16_MAX)
        (*n)++;
}

unsigned lb_braille_mask(const lb_braille *b, int cx, int cy)
{
    if (cx < 0 || cy < 0 || cx >= b->cols || cy >= b->rows)
        return 0;
    return b->dots[(size_t)cy * (size_t)b->cols + (size_t)cx];
}

int lb_braille_colour(const lb_braille *b, int cx, int cy)
{
    if (!lb_braille_mask(b, cx, cy))
        return -1;
    const uint16_t *n = &b->count[((size_t)cy * (size_t)b->cols + (size_t)cx) * LB_BRAILLE_COLOURS];
    int best = 0;
    for (int c = 1; c < LB_BRAILLE_COLOURS; c++)
        if (n[c] > n[best])
            best = c;
    return best;
}

void lb_braille_glyph(const lb_braille *b, int cx, int cy, int ascii, char out[4])
{
    unsigned m = lb_braille_mask(b, cx, cy);
    if (ascii) {
        int k = __builtin_popcount(m);
        out[0] = k == 0 ? ' ' : k == 1 ? '.' : k <= 3 ? ':' : k <= 5 ? 'o' : '#';
        out[1] = 0;
        return;
    }
    if (!m) {
        out[0] = ' ', out[1] = 0;
        return;
    }
    unsigned cp = 0x2800 + m; /* U+2800..U+28FF: E2 A0..A3 80..BF */
    out[0] = (char)(0xE0 | (cp >> 12));
    out[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
    out[2] = (char)(0x80 | (cp & 0x3F));
    out[3] = 0;
}
