/* term_io.c — see term_io.h. */
#define _XOPEN_SOURCE_EXTENDED 1
#include "term_io.h"

#include <curses.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <vterm.h>

#include "../../core/atomic_file.h"

static void setup(void)
{
    cbreak();
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    curs_set(0);
    set_escdelay(25);
}

int lb_term_open_tty(lb_term *t, char *msg, size_t cap)
{
    memset(t, 0, sizeof *t);
    /* ncurses draws through its own descriptor for the terminal, and fd 1 points at /dev/null until
     * lb_term_close: a library that prints on stdout (METIS does, on some small uneven meshes) would
     * otherwise write over the screen. Without the spare descriptors, ncurses uses stdout as it is. */
    fflush(stdout);
    int tfd = fcntl(1, F_DUPFD_CLOEXEC, 3), nul = open("/dev/null", O_WRONLY | O_CLOEXEC);
    FILE *tout = tfd >= 0 && nul >= 0 ? fdopen(tfd, "w") : NULL;
    if (tout && dup2(nul, 1) >= 0) {
        t->out = tout, t->stdout_moved = 1;
    } else if (tout) {
        fclose(tout);
    } else if (tfd >= 0) {
        close(tfd);
    }
    if (nul >= 0)
        close(nul);
    SCREEN *s = newterm(NULL, t->out ? t->out : stdout, stdin);
    if (!s) {
        lb_term_close(t);
        snprintf(msg, cap, "cannot start the terminal (TERM=%s unknown to terminfo?)", getenv("TERM") ? getenv("TERM") : "");
        return -1;
    }
    t->screen = s;
    setup();
    t->w = COLS, t->h = LINES;
    return 0;
}

int lb_term_open_headless(lb_term *t, int w, int h, char *msg, size_t cap)
{
    memset(t, 0, sizeof *t);
    t->headless = 1, t->w = w, t->h = h;
    t->out = tmpfile();
    t->in = fopen("/dev/null", "r");
    if (!t->out || !t->in) {
        snprintf(msg, cap, "cannot open a temporary file for the in-memory terminal");
        lb_term_close(t);
        return -1;
    }
    char b[16];
    snprintf(b, sizeof b, "%d", h);
    setenv("LINES", b, 1);
    snprintf(b, sizeof b, "%d", w);
    setenv("COLUMNS", b, 1);
    /* the in-memory terminal is an xterm with 256 colours whatever TERM the caller has */
    SCREEN *s = newterm("xterm-256color", t->out, t->in);
    if (!s) {
        snprintf(msg, cap, "terminfo has no xterm-256color entry (install ncurses-base)");
        lb_term_close(t);
        return -1;
    }
    t->screen = s;
    setup();
    resize_term(h, w);
    VTerm *vt = vterm_new(h, w);
    if (!vt) {
        snprintf(msg, cap, "out of memory");
        lb_term_close(t);
        return -1;
    }
    vterm_set_utf8(vt, 1);
    VTermScreen *vs = vterm_obtain_screen(vt);
    vterm_screen_reset(vs, 1);
    t->vt = vt;
    return 0;
}

void lb_term_flush(lb_term *t)
{
    if (!t->headless || !t->vt)
        return;
    fflush(t->out);
    int fd = fileno(t->out);
    off_t end = lseek(fd, 0, SEEK_END);
    char buf[65536];
    for (off_t at = 0; at < end;) {
        ssize_t n = pread(fd, buf, sizeof buf, at);
        if (n <= 0)
            break;
        vterm_input_write(t->vt, buf, (size_t)n);
        at += n;
    }
    /* start over so the file never grows: ncurses writes at the descriptor's offset */
    if (ftruncate(fd, 0) == 0)
        lseek(fd, 0, SEEK_SET);
}

void lb_term_resize(lb_term *t, int w, int h)
{
    t->w = w, t->h = h;
    if (t->headless) {
        resize_term(h, w);
        vterm_set_size(t->vt, h, w);
        clearok(curscr, TRUE);
    }
}

static int map_key(int c, lb_key *k)
{
    memset(k, 0, sizeof *k);
    switch (c) {
    case KEY_LEFT: k->code = LB_K_LEFT; break;
    case KEY_RIGHT: k->code = LB_K_RIGHT; break;
    case KEY_UP: k->code = LB_K_UP; break;
    case KEY_DOWN: k->code = LB_K_DOWN; break;
    case KEY_SLEFT: k->code = LB_K_LEFT + LB_K_SHIFT; break;
    case KEY_SRIGHT: k->code = LB_K_RIGHT + LB_K_SHIFT; break;
    case KEY_SR: k->code = LB_K_UP + LB_K_SHIFT; break;
    case KEY_SF: k->code = LB_K_DOWN + LB_K_SHIFT; break;
    case KEY_HOME: k->code = LB_K_HOME; break;
    case KEY_END: k->code = LB_K_END; break;
    case KEY_PPAGE: k->code = LB_K_PGUP; break;
    case KEY_NPAGE: k->code = LB_K_PGDN; break;
    case KEY_BTAB: k->code = LB_K_BTAB; break;
    case KEY_F(1): k->code = LB_K_F1; break;
    case KEY_ENTER: case '\n': case '\r': k->code = LB_K_ENTER; break;
    case KEY_BACKSPACE: case 8: case 127: k->code = LB_K_BS; break;
    case KEY_RESIZE: k->code = LB_K_RESIZE, k->w = COLS, k->h = LINES; break;
    default:
        if (c == 27 || (c >= 1 && c <= 26) || (c >= 32 && c < 127))
            k->code = c;
        else
            return 0;
    }
    return 1;
}

int lb_term_key(lb_term *t, int timeout_ms, lb_key *k)
{
    if (t->headless)
        return 0;
    timeout(timeout_ms);
    int c = getch();
    return c != ERR && map_key(c, k);
}

static size_t utf8(uint32_t c, char *o)
{
    if (c < 0x80)
        return o[0] = (char)c, 1;
    if (c < 0x800)
        return o[0] = (char)(0xC0 | (c >> 6)), o[1] = (char)(0x80 | (c & 0x3F)), 2;
    if (c < 0x10000)
        return o[0] = (char)(0xE0 | (c >> 12)), o[1] = (char)(0x80 | ((c >> 6) & 0x3F)), o[2] = (char)(0x80 | (c & 0x3F)), 3;
    o[0] = (char)(0xF0 | (c >> 18)), o[1] = (char)(0x80 | ((c >> 12) & 0x3F));
    o[2] = (char)(0x80 | ((c >> 6) & 0x3F)), o[3] = (char)(0x80 | (c & 0x3F));
    return 4;
}

int lb_term_dump(lb_term *t, const char *path, char *msg, size_t cap)
{
    if (!t->vt) {
        snprintf(msg, cap, "--dump-screen needs --headless");
        return -1;
    }
    lb_term_flush(t);
    ps_afile a;
    ps_error e;
    if (ps_afile_open(&a, path, &e)) {
        snprintf(msg, cap, "%s", e.msg);
        return -1;
    }
    VTermScreen *vs = vterm_obtain_screen(t->vt);
    int rows, cols;
    vterm_get_size(t->vt, &rows, &cols);
    char *line = malloc((size_t)cols * 4 * VTERM_MAX_CHARS_PER_CELL + 2);
    for (int r = 0; line && r < rows; r++) {
        size_t n = 0, keep = 0;
        for (int c = 0; c < cols;) {
            VTermScreenCell cell;
            VTermPos pos = {r, c};
            vterm_screen_get_cell(vs, pos, &cell);
            if (!cell.chars[0]) {
                line[n++] = ' ';
            } else {
                for (int i = 0; i < VTERM_MAX_CHARS_PER_CELL && cell.chars[i]; i++)
                    n += utf8(cell.chars[i], line + n);
                if (cell.chars[0] != ' ')
                    keep = n;
            }
            c += cell.width > 0 ? cell.width : 1;
        }
        line[keep] = '\n';
        fwrite(line, 1, keep + 1, a.f);
    }
    free(line);
    if (ps_afile_commit(&a, &e)) {
        snprintf(msg, cap, "%s", e.msg);
        return -1;
    }
    return 0;
}

void lb_term_close(lb_term *t)
{
    if (t->screen) {
        endwin();
        delscreen(t->screen);
    }
    if (t->vt)
        vterm_free(t->vt);
    if (t->stdout_moved) {
        fflush(stdout); /* what a library printed meanwhile goes to /dev/null, not to the restored stdout */
        dup2(fileno(t->out), 1);
    }
    if (t->out)
        fclose(t->out);
    if (t->in)
        fclose(t->in);
    memset(t, 0, sizeof *t);
}
