/* wrap.h — text laid out for a terminal of any width: the workstation's overlays, status and lists, and
 * every command's --help. Widths count UTF-8 code points (one cell each), so nothing splits a character;
 * words are never dropped or reordered, only moved to the next row. */
#ifndef PS_WRAP_H
#define PS_WRAP_H

#include <stddef.h>
#include <stdio.h>

/* One row: bytes [start, start + len) of the text, drawn after indent spaces. */
typedef struct {
    size_t start;
    int len, indent;
} wrap_row;

/* Lays text (lines separated by '\n'; a final '\n' ends the last line) out in rows of at most width
 * columns (width >= 1). A line too long breaks at its last space that fits (a word longer than a row is
 * cut); its continuation rows are indented by hang columns, or with hang < 0 by the line's second column,
 * the text after its widest run of two or more spaces past a word (a key table's description), or else
 * as the line is; an automatic indent wider than half the width is dropped. Fills at most cap rows and returns how many there are. */
size_t wrap_rows(const char *text, int width, int hang, wrap_row *rows, size_t cap);

/* Columns of the bytes [s, s + len): the code points, counted by their lead bytes. */
int wrap_columns(const char *s, size_t len);

/* How many bytes of s[0, len) fit in cols columns without splitting a character. */
size_t wrap_fit(const char *s, size_t len, int cols);

/* Writes a help text to f reflowed to width columns; verbatim when width <= 0 or every line fits. A
 * paragraph the author wrapped (a line filling nearly the text's widest line, then one at column 0, or
 * one indented deeper: an option's description carried on, but never a table's line, a key and a wide
 * gap) is joined and wrapped again, under the indent of its carried lines. The synopsis (the text up to its first blank line) and other lines keep
 * their breaks, and their continuation rows hang under their second column (the synopsis' under the
 * command, never breaking inside brackets). The text must not hold byte 0x01, which marks those spaces. Returns 0, or -1 on a
 * write error or no memory (the text is then written verbatim where possible). */
int wrap_print(FILE *f, const char *text, int width);

/* The width help on f reflows to: $COLUMNS when set (20 to 1000), else f's terminal's, else 0 (a pipe
 * or file gets the text verbatim). */
int wrap_width(FILE *f);

#endif
