/* braille.h — a scatter plot on a grid of character cells, 2x4 dots per cell as Unicode braille (U+2800 plus
 * one bit per dot), or ASCII where the terminal has no UTF-8. Each cell carries one colour: the colour most
 * of its dots have (ties to the lower index), so a cell never mixes clusters. Points outside are clipped. */
#ifndef LB_BRAILLE_H
#define LB_BRAILLE_H

#include <stdint.h>

#define LB_BRAILLE_COLOURS 32 /* colour indices 0..31 */

typedef struct lb_braille {
    int cols, rows;     /* cells */
    uint8_t *dots;      /* cols*rows dot masks */
    uint16_t *count;    /* cols*rows*LB_BRAILLE_COLOURS dots per colour */
} lb_braille;

/* 0, or -1 when out of memory. Sizes below 1 are taken as 1. */
int lb_braille_init(lb_braille *b, int cols, int rows);
void lb_braille_free(lb_braille *b);
void lb_braille_clear(lb_braille *b);

/* Sets the dot at dot coordinates (x right, y down; 2*cols by 4*rows) in colour c; ignored outside. */
void lb_braille_set(lb_braille *b, int x, int y, int colour);

/* The bit of dot (dx, dy) within a cell (dx 0..1, dy 0..3), as Unicode numbers braille dots 1-8. */
unsigned lb_braille_bit(int dx, int dy);

/* Cell (cx, cy): its dot mask, and its colour (-1 for an empty cell). */
unsigned lb_braille_mask(const lb_braille *b, int cx, int cy);
int lb_braille_colour(const lb_braille *b, int cx, int cy);

/* The cell as UTF-8 (braille, 3 bytes) or ASCII (' ', '.', ':', 'o', '#' by dot count) into out[4]. */
void lb_braille_glyph(const lb_braille *b, int cx, int cy, int ascii, char out[4]);

#endif
