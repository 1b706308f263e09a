/* term_check.c — see term_io.h (lb_term_check). A file of its own because term.h's capability macros
 * (lines, columns, bell, ...) clash with names in vterm.h, which term_io.c needs. */
#include "term_io.h"

#include <curses.h>
#include <stdlib.h>
#include <term.h>
#include <unistd.h>

int lb_term_check(char *msg, size_t cap)
{
    if (!isatty(0) || !isatty(1)) {
        snprintf(msg, cap, "label needs a terminal on stdin and stdout (or --headless WxH for scripted runs)");
        return -1;
    }
    const char *term = getenv("TERM");
    if (!term || !*term) {
        snprintf(msg, cap,
                 "TERM is not set; set it to the terminal's type (xterm-256color, tmux-256color, screen, ...)");
        return -1;
    }
    TERMINAL *was = cur_term;
    int err = 0;
    if (setupterm(term, 1, &err) != OK) {
        snprintf(msg, cap, "TERM=%s is unknown to terminfo here (on Debian, ncurses-term holds the rarer entries); set "
                           "TERM to a type this machine knows, such as xterm-256color", term);
        return -1;
    }
    /* a terminal that cannot move its cursor (TERM=dumb, as Emacs' shell and some CI runners set) would
     * get every frame as a scroll of garbage */
    const char *cup = tigetstr("cup");
    int usable = cup && cup != (const char *)-1 && tigetflag("hc") <= 0 && tigetflag("gn") <= 0;
    del_curterm(cur_term);
    set_curterm(was);
    if (!usable) {
        snprintf(msg, cap, "TERM=%s cannot move the cursor, which the workstation draws with; set TERM to the "
                           "terminal's own type (xterm-256color, tmux-256color, screen, ...) or use --headless WxH", term);
        return -1;
    }
    return 0;
}
