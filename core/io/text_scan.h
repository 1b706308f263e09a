/* text_scan.h — a cursor over a NUL-terminated text buffer that tracks line numbers, shared by the
 * native text readers and the pre-validators, so every message can say "file:line". */
#ifndef PS_TEXT_SCAN_H
#define PS_TEXT_SCAN_H

#include <stddef.h>
#include <stdint.h>

typedef struct ps_scan {
    const char *p, *end;
    size_t line;       /* 1-based line of *p */
    char comment;      /* comment character skipped with the rest of its line, or 0 */
} ps_scan;

void ps_scan_init(ps_scan *s, const char *buf, size_t len, char comment);
/* Skips a UTF-8 byte-order mark at the start of the buffer (what Windows editors put before text), for
 * the formats peakseg reads itself: OFF and .seg. */
void ps_scan_skip_bom(ps_scan *s);
/* Skips blanks, newlines and comments; returns 0 at end of buffer. */
int ps_scan_skip_space(ps_scan *s);
/* Skips blanks and comments within the current line only; returns 0 at end of line or buffer. */
int ps_scan_skip_blank(ps_scan *s);
/* Moves to the start of the next line. */
void ps_scan_next_line(ps_scan *s);
/* Parses a double / a signed integer at the cursor (after skip_space). 0 when no number is there. */
int ps_scan_double(ps_scan *s, double *out);
int ps_scan_int(ps_scan *s, int64_t *out);
/* Reads three numbers from the rest of the current line into v (may be NULL). Returns 1, or 0 when
 * fewer than three numbers are there, or -1 when one is not finite. */
int ps_scan_vec3(ps_scan *s, double *v);
/* Copies the next whitespace-delimited word (truncated to cap-1 chars); 0 at end. */
int ps_scan_word(ps_scan *s, char *out, size_t cap);

#endif
