/* view.h — drawing the workstation into stdscr from the app's state (htop's split: this file only draws;
 * it changes nothing in the app but its own caches). Panels: decision graph (braille), shape list,
 * preview (the CPU renderer in half-block cells), message line, status bar; the help and quit overlays. */
#ifndef LB_VIEW_H
#define LB_VIEW_H

#include "../../render/render.h"
#include "app.h"
#include "braille.h"

typedef struct lb_view {
    int utf8;        /* braille and box-drawing glyphs; ASCII otherwise */
    int colours;     /* 0 (monochrome or NO_COLOR), 8, 16 or 256 */
    int help;        /* the help overlay is up, shown from its row help_top */
    int help_top, help_hidden; /* help_hidden: its rows the last frame could not show (scroll keys then) */
    int confirm;     /* the quit question is up */
    int naming;      /* the message line edits a name for label name_label: name[name_len] typed so far */
    uint32_t name_label;
    char name[PS_LABEL_NAME_MAX];
    size_t name_len;
    ps_renderer *r;
    long rshape;     /* the shape the renderer holds, or -1 */
    ps_image img;
    lb_braille br;
    int npairs;      /* colour pairs in use for preview cells */
    int *pair_of;    /* (fg * 256 + bg) -> pair, 0 = none */
    int *pos;        /* 2n dot positions of the graph's points, for: */
    const ps_dpc *pos_dpc;
    unsigned pos_gen; /* the app's graph_gen they were computed at */
    size_t pos_n;
    int pos_log, pos_w, pos_h;
} lb_view;

/* After the terminal is open: picks glyphs and colours (utf8 from the locale; colours from the terminal,
 * off under NO_COLOR) and sets up colour pairs. */
int lb_view_init(lb_view *v, int utf8);
void lb_view_free(lb_view *v);

/* Draws everything (the caller refreshes). */
void lb_view_draw(lb_view *v, lb_app *a);

/* The text of the help overlay (also in --help and the README). */
extern const char lb_view_keys_help[];

#endif
