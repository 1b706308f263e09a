/* term_io.h — where the workstation's screen goes and its keys come from: the real terminal (ncurses on
 * the tty), or an in-memory terminal for tests (ncurses writes into a temporary file whose bytes are fed
 * to libvterm; the final screen is dumped as text). Drawing code sees stdscr either way. */
#ifndef LB_TERM_IO_H
#define LB_TERM_IO_H

#include <stdio.h>

#include "keys.h"

typedef struct lb_term {
    int headless;
    int stdout_moved; /* tty: fd 1 is /dev/null while open; out is the terminal's own descriptor */
    void *screen;     /* SCREEN * */
    FILE *out, *in;
    void *vt;     /* VTerm * */
    int w, h;
} lb_term;

/* Whether the real terminal can be drawn on, asked before anything is opened or created: stdin and
 * stdout a terminal, TERM set, known to terminfo, able to move the cursor. 0, or -1 with a message. */
int lb_term_check(char *msg, size_t cap);
/* Real terminal, once lb_term_check has passed: fails with a message when ncurses cannot start on it. */
int lb_term_open_tty(lb_term *t, char *msg, size_t cap);
/* In-memory terminal of w x h cells. */
int lb_term_open_headless(lb_term *t, int w, int h, char *msg, size_t cap);
/* After each doupdate(): hands what ncurses wrote to the in-memory terminal. */
void lb_term_flush(lb_term *t);
/* Resizes (headless: both ncurses and libvterm; tty: ncurses after SIGWINCH). */
void lb_term_resize(lb_term *t, int w, int h);
/* Waits up to timeout_ms for a key (tty only); returns 1 with *k set, 0 on timeout. */
int lb_term_key(lb_term *t, int timeout_ms, lb_key *k);
/* Writes the in-memory screen as UTF-8 text, one line a row, trailing blanks trimmed, atomically. */
int lb_term_dump(lb_term *t, const char *path, char *msg, size_t cap);
void lb_term_close(lb_term *t);

#endif
