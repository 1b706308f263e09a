/* keys.h — the workstation's keys as data: one code per key whatever the source (a terminal, a keystroke
 * script), the script format ("<Left>", "<S-Up>", "<C-r>", "<Esc>", plain text; see keys_syntax) and its
 * names for --record. A script parses completely or not at all: a bad name is reported with line and column. */
#ifndef LB_KEYS_H
#define LB_KEYS_H

#include <stddef.h>

/* Codes: printable ASCII is itself; Ctrl-a..Ctrl-z are 1..26 (Tab 9, Enter 13); specials from LB_K_BASE. */
enum {
    LB_K_TAB = 9,
    LB_K_ENTER = 13,
    LB_K_ESC = 27,
    LB_K_SPACE = ' ',
    LB_K_BS = 127,
    LB_K_BASE = 0x110000,
    LB_K_LEFT = LB_K_BASE, LB_K_RIGHT, LB_K_UP, LB_K_DOWN,
    LB_K_HOME, LB_K_END, LB_K_PGUP, LB_K_PGDN, LB_K_BTAB, LB_K_F1,
    LB_K_RESIZE, /* a terminal size change; in scripts "<Resize:WxH>" */
    LB_K_SHIFT = 0x200000, /* added to arrows, Home and End */
};

typedef struct lb_key {
    int code;
    int w, h; /* LB_K_RESIZE only */
} lb_key;

typedef struct lb_keys {
    lb_key *k;
    size_t n;
} lb_keys;

/* Parses a script held in text[len]. Newlines and carriage returns are layout only (use <Enter>);
 * "<lt>" is a literal '<'. On error returns -1 with "LINE:COL: what" in msg. */
int lb_keys_parse(const char *text, size_t len, lb_keys *out, char *msg, size_t cap);
void lb_keys_free(lb_keys *k);

/* The script form of k (for --record and messages), into out; returns out. */
const char *lb_key_name(lb_key k, char *out, size_t cap);

/* The key syntax, for --help and error messages. */
extern const char lb_keys_syntax[];

#endif
