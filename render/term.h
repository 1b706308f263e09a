/* term.h — an image as terminal character cells, and cells as text for a terminal. Each cell is the upper
 * half block U+2580 with the upper pixel as foreground and the lower as background, so cells are square
 * pixel pairs. Encodings: 24-bit colour, the 256-colour cube, 16 or 8 ANSI colours, and a monochrome ASCII
 * ramp for terminals without colour (or NO_COLOR). Optional libchafa adds symbol, sixel and kitty output. */
#ifndef PS_TERM_H
#define PS_TERM_H

#include <stddef.h>
#include <stdint.h>

#include "image.h"

typedef enum ps_term_mode {
    PS_TERM_AUTO = 0,
    PS_TERM_TRUECOLOR,
    PS_TERM_256,
    PS_TERM_16,
    PS_TERM_8,
    PS_TERM_MONO,
    PS_TERM_CHAFA,  /* chafa's own symbol selection (needs libchafa) */
    PS_TERM_SIXEL,  /* via chafa */
    PS_TERM_KITTY,  /* via chafa */
} ps_term_mode;

typedef struct ps_cell {
    uint8_t fg[3], bg[3]; /* upper and lower pixel */
} ps_cell;

/* Area-averages img into cols x rows cells (2*rows pixel rows). cells: cols*rows entries. */
void ps_cells_from_image(const ps_image *img, int cols, int rows, ps_cell *cells);

/* Encodes cells as text with escape codes, rows separated by "\n", colours reset at each row's end.
 * Returns a malloc'd NUL-terminated string (NULL when out of memory) and its length in *len. */
char *ps_cells_encode(const ps_cell *cells, int cols, int rows, ps_term_mode mode, size_t *len);

/* One colour as an xterm-256 index (cube or grey ramp, whichever is nearer), or as an ANSI index for n = 8
 * (0..7) or n = 16 (0..15; saturated colours by hue, so muted label colours stay apart). */
int ps_term_rgb256(const uint8_t c[3]);
int ps_term_rgb_ansi(const uint8_t c[3], int n);

/* The mode the environment asks for: NO_COLOR -> mono; COLORTERM truecolor/24bit -> truecolor; TERM with
 * "256color" -> 256; "dumb" or unset -> mono; otherwise 16. */
ps_term_mode ps_term_mode_detect(void);

/* Parses "auto", "truecolor", "256", "16", "8", "mono", "chafa", "sixel", "kitty"; -1 when unknown. */
int ps_term_mode_parse(const char *s);

/* 1 when the chafa modes are available (built with libchafa). */
int ps_term_have_chafa(void);

/* Renders img with chafa in the given mode into cols x rows cells of text; NULL when unavailable. */
char *ps_term_chafa(const ps_image *img, int cols, int rows, ps_term_mode mode, size_t *len);

#endif
