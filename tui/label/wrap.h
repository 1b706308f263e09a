/* wrap.h — a text laid out in rows for a terminal of any width (the help and quit overlays). A line too
 * long breaks at spaces; its continuation rows hang under its second column, so a key table stays a table.
 * Widths count UTF-8 code points (one cell each), so a row never splits a character. */
#ifndef LB_WRAP_H
#define LB_WRAP_H

#include <stddef.h>

/* One row: bytes [start, start + len) of the text, drawn after indent spaces. */
typedef struct {
    size_t start;
    int len, indent;
} lb_wrap_row;

/* Lays text (lines separated by '\n'; a final '\n' ends the last line) out in rows of at most width
 * columns (width >= 1). A continuation row is indented to the line's second column, the text after its
 * widest run of two or more spaces past a word, when that is at most half the width; otherwise not
 * indented. A word longer than a row is cut. Fills at most cap rows and returns how many there are. */
size_t lb_wrap(const char *text, int width, lb_wrap_row *rows, size_t cap);

/* Columns of the bytes [s, s + len): the code points, counted by their lead bytes. */
int lb_wrap_columns(const char *s, size_t len);

/* How many bytes of s[0, len) fit in cols columns without splitting a character. */
size_t lb_wrap_fit(const char *s, size_t len, int cols);

#endif
