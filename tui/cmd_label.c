/* cmd_label.c — `peakseg label`: the keyboard-only labeling workstation. This file owns the terminal's
 * life (open, signals, restore), the event loop and the key bindings; label/app.c owns the state and
 * label/view.c the drawing (tmux's split of input, state and output). */
#define _XOPEN_SOURCE_EXTENDED 1
#include "cli.h"
#include "fsutil.h"
#include "mesh_list.h"
#include "mesh_category.h"

#include <curses.h>
#include <errno.h>
#include <langinfo.h>
#include <locale.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../core/io/read_file.h"
#include "../render/palette.h"
#include "../render/png.h"
#include "label/app.h"
#include "label/keys.h"
#include "label/term_io.h"
#include "label/view.h"

static volatile sig_atomic_t got_signal;
static void on_signal(int s) { got_signal = s; }

static double now_ms(void) { return 1e3 * cli_seconds(); }

typedef struct loop {
    lb_app *a;
    lb_view *v;
    lb_term *t;
    int quit;
    int png_serial;
    int gs_drawn, js_drawn; /* graph and load state as of the last frame (for --timing) */
} loop;

static void write_png(loop *L, int sheet)
{
    lb_app *a = L->a;
    size_t i = a->doc.cur;
    if (atomic_load(&a->ready[i]) != 1) {
        snprintf(a->message, sizeof a->message, "the shape is not ready yet");
        return;
    }
    const ps_prepared *s = &a->prep[i];
    const uint32_t *label, *face = lb_app_preview(a, &label);
    uint32_t *tl = ps_tri_labels(&s->shape.mesh, label), *ts = ps_tri_labels(&s->shape.mesh, face);
    if (!tl || !ts) {
        free(tl), free(ts);
        return;
    }
    ps_render_opts o;
    ps_render_opts_default(&o);
    o.width = o.height = 1024, o.view = a->doc.view, o.sheet = sheet, o.region = ts;
    o.highlight = lb_app_highlight(a, face, tl); /* as the preview shows it */
    ps_image img = {0, 0, NULL};
    ps_error e;
    char path[4400];
    do
        snprintf(path, sizeof path, "%s/png/%s-%s-%d.png", a->ses.dir, a->ses.stem[i], sheet ? "sheet" : "view", ++L->png_serial);
    while (access(path, F_OK) == 0);
    if (ps_render(&s->shape.mesh, tl, &o, &img, &e) || ps_png_write(&img, path, &e))
        snprintf(a->message, sizeof a->message, "PNG: %.400s", e.msg);
    else
        snprintf(a->message, sizeof a->message, "wrote %.400s", path);
    ps_image_free(&img);
    free(tl), free(ts);
}

/* Returns 1 for keys that move the box (timed for the benchmark). */
static int handle(loop *L, lb_key k)
{
    lb_app *a = L->a;
    lb_view *v = L->v;
    int c = k.code;
    if (c == LB_K_RESIZE) {
        lb_term_resize(L->t, k.w, k.h);
        return 0;
    }
    if (v->help) { /* in a terminal too short for it, the help scrolls; any other key closes it */
        int step = c == 'j' || c == LB_K_DOWN ? 1 : c == 'k' || c == LB_K_UP ? -1
                 : c == LB_K_PGDN ? LINES - 4 : c == LB_K_PGUP ? 4 - LINES : 0;
        if (step && (v->help_hidden || v->help_top))
            v->help_top += step;
        else
            v->help = 0, v->help_top = 0;
        return 0;
    }
    if (v->naming) { /* a line editor for the name: the characters a name may hold, Backspace, Enter, Esc */
        if (c == LB_K_ENTER) {
            v->naming = 0;
            uint32_t l;
            if (lb_app_picked(a, &l) && l == v->name_label)
                lb_app_name(a, v->name);
        } else if (c == LB_K_ESC) {
            v->naming = 0;
            snprintf(a->message, sizeof a->message, "not named");
        } else if (c == LB_K_BS || c == 8) {
            if (v->name_len)
                v->name[--v->name_len] = 0;
        } else if (c > 32 && c < 127 && v->name_len + 1 < sizeof v->name) {
            char ch[2] = {(char)c, 0};
            if (ps_label_name_ok(ch))
                v->name[v->name_len++] = (char)c, v->name[v->name_len] = 0;
        }
        return 0;
    }
    if (v->confirm) {
        v->confirm = 0;
        if (c == 'y' || c == 'Y')
            L->quit = 1;
        else
            snprintf(a->message, sizeof a->message, "not quitting");
        return 0;
    }
    int big = c >= LB_K_BASE && (c & LB_K_SHIFT);
    if (big)
        c -= LB_K_SHIFT;
    switch (c) {
    case LB_K_LEFT: case 'h': case 'H': lb_app_move_box(a, -1, 0, big || c == 'H'); return 1;
    case LB_K_RIGHT: case 'l': case 'L': lb_app_move_box(a, 1, 0, big || c == 'L'); return 1;
    case LB_K_UP: case 'k': case 'K': lb_app_move_box(a, 0, 1, big || c == 'K'); return 1;
    case LB_K_DOWN: case 'j': case 'J': lb_app_move_box(a, 0, -1, big || c == 'J'); return 1;
    case 'n': case LB_K_TAB: case LB_K_PGDN: lb_app_set_shape(a, 1); break;
    case 'p': case LB_K_BTAB: case LB_K_PGUP: lb_app_set_shape(a, -1); break;
    case LB_K_HOME: lb_app_set_shape(a, -(long)a->doc.cur); break;
    case LB_K_END: lb_app_set_shape(a, (long)(a->ses.ns - 1 - a->doc.cur)); break;
    case ' ': case LB_K_ENTER: lb_app_accept(a, 0); break;
    case 'A': lb_app_accept(a, 1); break;
    case 'g': lb_app_toggle_mode(a); break;
    case 'v': lb_app_toggle_match(a); break;
    case '[': lb_app_pick(a, -1); break;
    case ']': lb_app_pick(a, 1); break;
    case ',': lb_app_set_label(a, -1, 0); break;
    case '.': lb_app_set_label(a, 1, 0); break;
    case 'N': lb_app_set_label(a, 0, 1); break;
    case ';': lb_app_repeat_label(a); break;
    case 'i': {
        uint32_t l;
        if (!lb_app_picked(a, &l)) {
            snprintf(a->message, sizeof a->message, "pick a label to name first: [ or ]");
            break;
        }
        const char *nm = lb_doc_name(&a->doc, l);
        v->naming = 1, v->name_label = l;
        snprintf(v->name, sizeof v->name, "%s", nm ? nm : "");
        v->name_len = strlen(v->name);
        break;
    }
    case 'x': lb_app_toggle_axes(a); break;
    case '1': case '2': case '3': case '4': case '5': lb_app_weight(a, c - '1'); break;
    case 'u': lb_app_undo(a); break;
    case 18: lb_app_redo(a); break; /* C-r */
    case 'r': lb_app_view(a, 15, 0, 1, 0); break;
    case 'R': lb_app_view(a, -15, 0, 1, 0); break;
    case 'e': lb_app_view(a, 0, 10, 1, 0); break;
    case 'E': lb_app_view(a, 0, -10, 1, 0); break;
    case '+': case '=': lb_app_view(a, 0, 0, 1.25, 0); break;
    case '-': lb_app_view(a, 0, 0, 0.8, 0); break;
    case '0': lb_app_view(a, 0, 0, 1, 1); break;
    case 'w': write_png(L, 0); break;
    case 'W': write_png(L, 1); break;
    case 'f': lb_app_fit(a); break;
    case 'm': lb_app_train(a); break;
    case 's': lb_app_segment(a); break;
    case 't': lb_app_take(a); break;
    case 'c': case LB_K_ESC: lb_app_cancel(a); break;
    case '?': case LB_K_F1: v->help = 1; break;
    case 12: clearok(curscr, TRUE); break; /* C-l */
    case 'q':
        if (lb_app_busy(a) || a->box_dirty)
            v->confirm = 1;
        else
            L->quit = 1;
        break;
    default: {
        char n[32];
        snprintf(a->message, sizeof a->message, "%s does nothing here; ? lists the keys", lb_key_name(k, n, sizeof n));
    }
    }
    return 0;
}

static void draw(loop *L)
{
    L->gs_drawn = atomic_load(&L->a->graph_state), L->js_drawn = atomic_load(&L->a->joint_state);
    lb_view_draw(L->v, L->a);
    refresh();
    lb_term_flush(L->t);
}

/* Any readable file, pipes included (`--keys <(printf ...)`; "-" is standard input): ps_read_file reads
 * a stream to its end. */
static int read_keys(const char *path, lb_keys *k)
{
    char *text, msg[300];
    size_t len;
    ps_error e;
    ps_error_clear(&e);
    if (ps_read_file(strcmp(path, "-") ? path : "/dev/stdin", &text, &len, &e)) {
        cli_error("key script %s", e.msg);
        return -1;
    }
    int rc = lb_keys_parse(text, len, k, msg, sizeof msg);
    free(text);
    if (rc)
        cli_error("%s:%s", path, msg);
    return rc;
}

static long peak_rss_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (f && fgets(line, sizeof line, f))
        if (sscanf(line, "VmHWM: %ld", &kb) == 1)
            break;
    if (f)
        fclose(f);
    return kb;
}

static int run(int argc, char **argv, const ps_globals *g)
{
    char dbuf[32];
    double t_start = now_ms();
    cli_args ca;
    cli_args_init(&ca, argc, argv);
    const char *session = "peakseg-session", *category = NULL, *keys_path = NULL, *record = NULL, *dump = NULL, *headless = NULL, *s;
    int ascii = 0, timing = 0, is_opt, h;
    char **pos = calloc((size_t)argc + 1, sizeof *pos);
    size_t npos = 0;
    ps_seg_params p;
    ps_seg_params_default(&p);
    while ((s = cli_next(&ca, &is_opt))) {
        if (!is_opt)
            pos[npos++] = (char *)s;
        else if (strcmp(s, "--session") == 0) {
            if (!(session = cli_value(&ca, s)))
                goto usage;
        } else if (strcmp(s, "--keys") == 0) {
            if (!(keys_path = cli_input_path(cli_value(&ca, s))))
                goto usage;
        } else if (strcmp(s, "--record") == 0) {
            if (!(record = cli_value(&ca, s)))
                goto usage;
        } else if (strcmp(s, "--dump-screen") == 0) {
            if (!(dump = cli_output_path(cli_value(&ca, s), g, dbuf, sizeof dbuf)))
                goto usage;
        } else if (strcmp(s, "--headless") == 0) {
            if (!(headless = cli_value(&ca, s)))
                goto usage;
        } else if (strcmp(s, "--category") == 0) {
            if (!(category = cli_value(&ca, s)))
                goto usage;
        } else if (strcmp(s, "--ascii") == 0) {
            ascii = 1;
        } else if (strcmp(s, "--timing") == 0) {
            timing = 1;
        } else if ((h = cli_seg_option(&ca, s, &p)) != 0) {
            if (h < 0)
                goto usage;
        } else {
            cli_error("label: unknown option '%s'", s);
            goto usage;
        }
    }
    if (!cli_seg_check(&p))
        goto usage;
    int hw = 0, hh = 0;
    if (headless) {
        int used = 0;
        if (sscanf(headless, "%dx%d%n", &hw, &hh, &used) != 2 || headless[used] || hw < 20 || hh < 10 || hw > 1000 || hh > 500) {
            cli_error("--headless: expected WxH (20x10 to 1000x500), got '%s'", headless);
            goto usage;
        }
    }
    if (dump && !headless) {
        cli_error("--dump-screen needs --headless WxH");
        goto usage;
    }
    lb_keys keys = {NULL, 0};
    if (keys_path && read_keys(keys_path, &keys)) {
        free(pos);
        return EXIT_INPUT;
    }
    mesh_list ml = {NULL, 0};
    if (npos || category) {
        int mrc = mesh_list_category(pos, npos, category, "label", &ml);
        if (mrc) {
            free(pos), lb_keys_free(&keys);
            return mrc;
        }
    }
    /* a mistyped mesh is refused now, before a session is made over it (a mesh that goes missing later, in
     * a resumed session, shows as failed in the list instead) */
    for (size_t i = 0; i < ml.n; i++)
        if (access(ml.path[i], R_OK) != 0) {
            cli_error("%s: cannot open: %s", ml.path[i], strerror(errno));
            mesh_list_free(&ml), free(pos), lb_keys_free(&keys);
            return EXIT_INPUT;
        }
    free(pos);
    pos = NULL;
    char tmsg[300];
    if (!headless && lb_term_check(tmsg, sizeof tmsg)) { /* before the session or the record is created */
        cli_error("%s", tmsg);
        mesh_list_free(&ml), lb_keys_free(&keys);
        return EXIT_FAIL;
    }
    if (dump && fs_file_writable(dump)) { /* the screen is written at the end: refused before the session */
        mesh_list_free(&ml), lb_keys_free(&keys);
        return EXIT_FAIL;
    }
    FILE *rec = NULL;
    /* opened now, so an unwritable record fails before the session loads; emptied only once the session is
     * ours (a second workstation, refused, must not wipe the first one's record) */
    if (record && !(rec = fopen(record, "a"))) {
        cli_error("%s: cannot write the key record", record);
        mesh_list_free(&ml), lb_keys_free(&keys);
        return EXIT_FAIL;
    }
    /* locale: braille and box drawing need UTF-8; the in-memory terminal always has it */
    setlocale(LC_ALL, "");
    int utf8 = strcmp(nl_langinfo(CODESET), "UTF-8") == 0;
    if (!utf8 && headless && setlocale(LC_CTYPE, "C.UTF-8"))
        utf8 = 1;
    if (ascii)
        utf8 = 0;
    lb_app a;
    ps_error e;
    ps_error_clear(&e);
    if (lb_app_open(&a, session, ml.path, ml.n, &p, g->threads, &e)) {
        mesh_list_free(&ml), lb_keys_free(&keys);
        if (rec)
            fclose(rec);
        return cli_report(&e);
    }
    mesh_list_free(&ml);
    if (rec && (fflush(rec) != 0 || ftruncate(fileno(rec), 0) != 0)) {
        cli_error("%s: cannot write the key record", record);
        fclose(rec), lb_app_close(&a), lb_keys_free(&keys);
        return EXIT_FAIL;
    }
    /* before ncurses starts, so it leaves these to us: the loop ends, the terminal is restored */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGHUP, &sa, NULL), sigaction(SIGTERM, &sa, NULL), sigaction(SIGINT, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
    lb_term t;
    char msg[300];
    if (headless ? lb_term_open_headless(&t, hw, hh, msg, sizeof msg) : lb_term_open_tty(&t, msg, sizeof msg)) {
        cli_error("%s", msg);
        lb_app_close(&a), lb_keys_free(&keys);
        if (rec)
            fclose(rec);
        return EXIT_FAIL;
    }
    lb_view v;
    if (lb_view_init(&v, utf8)) {
        lb_term_close(&t);
        cli_error("out of memory");
        lb_app_close(&a), lb_keys_free(&keys);
        return EXIT_FAIL;
    }
    loop L = {&a, &v, &t, 0, 0, 0, 0};
    size_t ki = 0, last_np = (size_t)-1, last_step = (size_t)-1, moves = 0;
    int last_js = -2, last_job = -1, last_gs = -2, need = 1, background = 0, settle = 1;
    double t_drawn = 0;
    double t_first = -1, t_graph = -1, t_ready = -1, move_sum = 0, move_max = 0;
    while (!L.quit && !got_signal) {
        if (lb_app_poll(&a))
            need = 1;
        lb_app_flush(&a);
        size_t np = atomic_load(&a.nprepared), st = atomic_load(&a.job_step);
        int js = atomic_load(&a.joint_state), jb = atomic_load(&a.job), gs = atomic_load(&a.graph_state);
        if (np != last_np || js != last_js || st != last_step || jb != last_job || gs != last_gs) {
            if (gs == 1 && (last_gs != 1 || np != last_np))
                lb_app_relabel(&a); /* the graph appeared, or the current shape may have loaded */
            last_np = np, last_js = js, last_step = st, last_job = jb, last_gs = gs, need = 1, background = 1;
        }
        /* background progress redraws at most every 40 ms, so loading does not steal the cores it waits for */
        if (need && (!background || now_ms() - t_drawn >= 40)) {
            draw(&L);
            t_drawn = now_ms();
            background = 0;
            need = 0;
        }
        if (t_drawn > 0) { /* what the user could see by the last frame */
            if (t_first < 0)
                t_first = t_drawn - t_start;
            if (t_graph < 0 && L.gs_drawn != 0)
                t_graph = t_drawn - t_start;
            if (t_ready < 0 && L.js_drawn != 0)
                t_ready = t_drawn - t_start;
        }
        lb_key k;
        int have = 0;
        if (ki < keys.n || headless) {
            if (lb_app_busy(&a)) { /* scripts see the same state on any machine: keys wait for idle */
                usleep(5000);
                settle = 1;
                continue;
            }
            if (settle) { /* idle since the loop's top polled: one more pass folds the finished work in first */
                settle = 0;
                continue;
            }
            if (ki >= keys.n) {
                lb_app_poll(&a);
                lb_app_relabel(&a);
                draw(&L);
                t_drawn = now_ms();
                if (t_graph < 0)
                    t_graph = t_drawn - t_start;
                if (t_ready < 0)
                    t_ready = t_drawn - t_start;
                break;
            }
            k = keys.k[ki++], have = 1;
        } else {
            have = lb_term_key(&t, 50, &k);
        }
        if (!have)
            continue;
        if (rec) {
            char n[32];
            fputs(lb_key_name(k, n, sizeof n), rec);
            if (k.code == LB_K_ENTER)
                fputc('\n', rec);
            fflush(rec);
        }
        double t0 = now_ms();
        int is_move = handle(&L, k);
        draw(&L);
        t_drawn = now_ms(), need = 0;
        double dt = now_ms() - t0;
        lb_app_flush(&a);
        if (is_move) {
            move_sum += dt, moves++;
            move_max = dt > move_max ? dt : move_max;
        }
    }
    int rc = EXIT_OK;
    if (dump && lb_term_dump(&t, dump, msg, sizeof msg))
        rc = EXIT_FAIL;
    lb_view_free(&v);
    lb_term_close(&t);
    if (rc)
        cli_error("%s", msg);
    if (got_signal && !g->quiet)
        fprintf(stderr, "peakseg: label: signal %d; the session is saved in %s\n", (int)got_signal, session);
    if (timing)
        fprintf(stderr, "label timing: first frame %.1f ms, graph drawn %.1f ms, all shapes loaded %.1f ms, %zu box moves mean %.2f ms max %.2f ms, "
                        "peak RSS %ld MB, %zu of %zu shapes from the cache\n",
                t_first, t_graph, t_ready, moves, moves ? move_sum / (double)moves : 0, move_max, peak_rss_kb() / 1024,
                atomic_load(&a.ncached), a.ses.ns);
    lb_app_close(&a);
    lb_keys_free(&keys);
    if (rec)
        fclose(rec);
    return rc ? rc : got_signal ? 128 + (int)got_signal : EXIT_OK;
usage:
    free(pos);
    return cli_usage(&cmd_label, 0);
}

static void more_help(FILE *f)
{
    fprintf(f, "\nKeys (also on ? in the workstation):\n%s\n%s", lb_view_keys_help, lb_keys_syntax);
}

const ps_command cmd_label = {
    "label", "the keyboard-only labeling workstation (ncurses; works over SSH)",
    "DIR|MESHES...|PSB --category NAME|all [--session DIR] [--keys FILE] [--record FILE]\n"
    "       [--headless WxH --dump-screen FILE]\n"
    "       [--ascii] [--timing] [--patches 750] [--lambda 1.0] [--gamma 0.13] ...\n\n"
    "Label a category's shapes by moving a selection box on the density-peaks decision graph: the box\n"
    "(anchored top right) picks the cluster centres, the preview shows the labels it gives, Space accepts\n"
    "them. Train on the accepted shapes, segment the rest, review. Everything is saved in the session\n"
    "folder (default ./peakseg-session) after every action; reopening resumes exactly. DIR may be a PSB\n"
    "tree (data/off), a COSEG tree (shapes/) or a folder of meshes; without meshes the session's own list\n"
    "is used; --category NAME takes one category's 20 meshes from a PSB tree. Meshes of several PSB\n"
    "categories (by their ids in data/off) or of several COSEG sets are refused; --category all takes them as\n"
    "one. Engine options apply to a new session and are stored in it.\n\n"
    "  --session DIR      the session folder\n"
    "  --keys FILE        replay a keystroke script, then go on interactively (or end, when headless)\n"
    "  --record FILE      write the keys typed as a script\n"
    "  --headless WxH     run on an in-memory terminal of W x H cells (no TTY needed)\n"
    "  --dump-screen FILE with --headless: write the final screen as text\n"
    "  --ascii            ASCII plot and frames even in a UTF-8 locale\n"
    "  --timing           print first-frame and redraw times and peak memory at exit\n",
    run,
    more_help,
};
