/* view.c — see view.h. */
#define _XOPEN_SOURCE_EXTENDED 1
#include "view.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../render/palette.h"
#include "../../render/term.h"
#include "../wrap.h"

const char lb_view_keys_help[] =
    "  arrows  h j k l   move the box corner (shifted, or H J K L: 5x steps)\n"
    "  n p  Tab S-Tab    next / previous shape\n"
    "  Space  Enter      accept the box's labels for this shape\n"
    "  A                 accept them for every unlabeled shape (joint graph)\n"
    "  g                 joint graph of all shapes / this shape's own graph\n"
    "  v                 own graph: labels by joint vote / nearest label means\n"
    "  [  ]              pick the previous / next cluster (joint graph: a label)\n"
    "  ,  .  N  ;        own graph: its label by hand (prev / next / new / last)\n"
    "  i                 name the picked label (type, Enter; models keep it)\n"
    "  x                 linear / log axes\n"
    "  1 2 3 4  5        weights: AGD GC aniso tube (next) / patch mean, closest\n"
    "  f                 fit weights and joint box to the shapes' reference/*.seg\n"
    "  u  C-r            undo / redo (every action)\n"
    "  r R e E + - 0     rotate, tilt, zoom, reset the preview\n"
    "  w  W              write the preview / a 2x2 sheet to PNG\n"
    "  m  s              train on the accepted shapes / segment the rest with it\n"
    "  t                 label this shape as the model segments it (u undoes)\n"
    "  c                 cancel the running job (training, segmenting, fitting)\n"
    "  ?  F1             this help (any key closes it; j k scroll it when cut)\n"
    "  q                 quit (asks if the box is unaccepted or a job runs)\n";

enum { PAIR_LABEL = 1, PAIR_GREY = 30, PAIR_BOX, PAIR_TITLE, PAIR_CELLS };

static int colour_index(const lb_view *v, const uint8_t rgb[3])
{
    return v->colours >= 256 ? ps_term_rgb256(rgb) : ps_term_rgb_ansi(rgb, v->colours);
}

int lb_view_init(lb_view *v, int utf8)
{
    memset(v, 0, sizeof *v);
    v->utf8 = utf8, v->rshape = -1;
    if (!(v->r = ps_renderer_new()))
        return -1;
    const char *nc = getenv("NO_COLOR");
    if (has_colors() && !(nc && nc[0])) {
        start_color();
        use_default_colors();
        v->colours = COLORS >= 256 ? 256 : COLORS >= 16 ? 16 : COLORS >= 8 ? 8 : 0;
    }
    if (v->colours) {
        for (int l = 0; l < PS_PALETTE_SIZE; l++) {
            uint8_t c[3];
            ps_palette_rgb((uint32_t)l, c);
            init_pair((short)(PAIR_LABEL + l), (short)colour_index(v, c), -1);
        }
        init_pair(PAIR_GREY, v->colours >= 256 ? 244 : 7, -1);
        init_pair(PAIR_BOX, v->colours >= 256 ? 226 : 3, -1);
        init_pair(PAIR_TITLE, v->colours >= 256 ? 81 : 6, -1);
        v->pair_of = calloc(65536, sizeof *v->pair_of);
        if (!v->pair_of)
            return -1;
    }
    return 0;
}

void lb_view_free(lb_view *v)
{
    ps_renderer_free(v->r);
    ps_image_free(&v->img);
    lb_braille_free(&v->br);
    free(v->pair_of);
    free(v->pos);
    memset(v, 0, sizeof *v);
}

static void frame(const lb_view *v, int y, int x, int h, int w, const char *title)
{
    if (h < 2 || w < 2)
        return;
    if (v->utf8) {
        mvhline(y, x + 1, ACS_HLINE, w - 2);
        mvhline(y + h - 1, x + 1, ACS_HLINE, w - 2);
        mvvline(y + 1, x, ACS_VLINE, h - 2);
        mvvline(y + 1, x + w - 1, ACS_VLINE, h - 2);
        mvaddch(y, x, ACS_ULCORNER), mvaddch(y, x + w - 1, ACS_URCORNER);
        mvaddch(y + h - 1, x, ACS_LLCORNER), mvaddch(y + h - 1, x + w - 1, ACS_LRCORNER);
    } else {
        mvhline(y, x, '-', w), mvhline(y + h - 1, x, '-', w);
        mvvline(y + 1, x, '|', h - 2), mvvline(y + 1, x + w - 1, '|', h - 2);
        mvaddch(y, x, '+'), mvaddch(y, x + w - 1, '+'), mvaddch(y + h - 1, x, '+'), mvaddch(y + h - 1, x + w - 1, '+');
    }
    if (title && w > 6) {
        attron(A_BOLD);
        mvaddnstr(y, x + 2, title, (int)wrap_fit(title, strlen(title), w - 4)); /* columns, whole glyphs */
        attroff(A_BOLD);
    }
}

static void bar(int y, int x, int w, size_t done, size_t total)
{
    if (w < 3)
        return;
    int fill = total ? (int)((double)(w - 2) * (double)done / (double)total) : 0;
    mvaddch(y, x, '[');
    for (int i = 0; i < w - 2; i++)
        addch(i < fill ? '#' : '.');
    addch(']');
}

static char marker(size_t l)
{
    static const char m[] = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
    return l < sizeof m - 1 ? m[l] : '*';
}

static void draw_graph(lb_view *v, lb_app *a, int y, int x, int h, int w)
{
    lb_graph g;
    char title[200];
    int ok = lb_app_graph(a, &g);
    if (ok) { /* the box's corner first: in a narrow panel the point count, then the mode, give way */
        const char *mode = a->doc.per_shape ? "shape" : "joint", *lg = a->doc.log_axes ? " log" : "";
        int n = snprintf(title, sizeof title, v->utf8 ? " \xcf\x81\xe2\x89\xa5%.4g \xce\xb4\xe2\x89\xa5%.3g "
                                                      : " rho>=%.4g delta>=%.3g ", g.box.rho0, g.box.delta0);
        int c = wrap_columns(title, (size_t)n);
        char tail[64];
        snprintf(tail, sizeof tail, " %s graph%s %zu pts ", mode, lg, g.dpc->n);
        if (c + (int)strlen(tail) > w - 4)
            snprintf(tail, sizeof tail, " %s graph%s ", mode, lg);
        if (c + (int)strlen(tail) > w - 4)
            snprintf(tail, sizeof tail, " %s%s ", mode, lg);
        if (c + (int)strlen(tail) <= w - 4)
            snprintf(title + n, sizeof title - (size_t)n, "%s", tail);
    } else
        snprintf(title, sizeof title, " decision graph ");
    frame(v, y, x, h, w, title);
    int pw = w - 2, ph = h - 2;
    if (pw < 2 || ph < 2)
        return;
    if (!ok) {
        size_t np = atomic_load(&a->nprepared);
        if (atomic_load(&a->graph_state) < 0)
            mvaddnstr(y + 1 + ph / 2, x + 2, a->joint_fail, pw - 2);
        else if (np < a->ses.ns) {
            char s[96];
            snprintf(s, sizeof s, "features %zu/%zu (%zu cached)", np, a->ses.ns, atomic_load(&a->ncached));
            mvaddnstr(y + ph / 2, x + 2, s, pw - 2);
            bar(y + 1 + ph / 2, x + 2, pw - 2, np, a->ses.ns);
        } else {
            mvaddnstr(y + 1 + ph / 2, x + 2, "building the decision graph...", pw - 2);
        }
        return;
    }
    if (v->br.cols != pw || v->br.rows != ph) {
        lb_braille_free(&v->br);
        if (lb_braille_init(&v->br, pw, ph))
            return;
    }
    lb_braille_clear(&v->br);
    double rlo, rhi, dlo, dhi;
    lb_graph_range(g.dpc, &rlo, &rhi, &dlo, &dhi);
    const ps_dpc *d = g.dpc;
    int W = 2 * pw, H = 4 * ph;
    /* dot positions change only with the graph, the axes or the panel size, not with the box */
    if (v->pos_dpc != d || v->pos_gen != a->graph_gen || v->pos_n != d->n || v->pos_log != a->doc.log_axes || v->pos_w != W || v->pos_h != H) {
        free(v->pos);
        v->pos_dpc = NULL;
        if (!(v->pos = malloc((2 * d->n + 1) * sizeof *v->pos)))
            return;
        for (size_t i = 0; i < d->n; i++) {
            double u = lb_axis(a, d->rho[i], rlo, rhi), t = lb_axis(a, d->delta[i], dlo, dhi);
            v->pos[2 * i] = (int)lround(u * (W - 1)), v->pos[2 * i + 1] = (int)lround((1 - t) * (H - 1));
        }
        v->pos_dpc = d, v->pos_gen = a->graph_gen, v->pos_n = d->n, v->pos_log = a->doc.log_axes, v->pos_w = W, v->pos_h = H;
    }
    for (size_t i = 0; i < d->n; i++) { /* in its label's colour, as the preview and the legend show it */
        int c = !g.label || !a->ncenters ? LB_BRAILLE_COLOURS - 1
                : g.map && g.label[i] < g.ncenters ? (int)(g.map[g.label[i]] % PS_PALETTE_SIZE)
                                                     : (int)(g.label[i] % PS_PALETTE_SIZE);
        lb_braille_set(&v->br, v->pos[2 * i], v->pos[2 * i + 1], c);
    }
    for (int cy = 0; cy < ph; cy++)
        for (int cx = 0; cx < pw; cx++) {
            int c = lb_braille_colour(&v->br, cx, cy);
            if (c < 0)
                continue;
            char gl[4];
            lb_braille_glyph(&v->br, cx, cy, !v->utf8, gl);
            int pair = c == LB_BRAILLE_COLOURS - 1 ? PAIR_GREY : PAIR_LABEL + c;
            if (v->colours)
                attron(COLOR_PAIR(pair));
            mvaddstr(y + 1 + cy, x + 1 + cx, gl);
            if (v->colours)
                attroff(COLOR_PAIR(pair));
        }
    /* the box: its corner at the thresholds, anchored at the top right */
    int bx = (int)floor(lb_axis(a, g.box.rho0, rlo, rhi) * pw), by = (int)floor((1 - lb_axis(a, g.box.delta0, dlo, dhi)) * ph);
    bx = bx < 0 ? 0 : bx >= pw ? pw - 1 : bx;
    by = by < 0 ? 0 : by >= ph ? ph - 1 : by;
    attron(A_BOLD | (v->colours ? COLOR_PAIR(PAIR_BOX) : 0));
    for (int r = 0; r < by; r++)
        mvaddch(y + 1 + r, x + 1 + bx, v->utf8 ? ACS_VLINE : '|');
    for (int c = bx + 1; c < pw; c++)
        mvaddch(y + 1 + by, x + 1 + c, v->utf8 ? ACS_HLINE : '-');
    mvaddch(y + 1 + by, x + 1 + bx, v->utf8 ? ACS_LLCORNER : '+');
    attroff(A_BOLD | (v->colours ? COLOR_PAIR(PAIR_BOX) : 0));
    /* centres: their label's marker (the id the legend shows), so monochrome and 8-colour terminals tell
     * them apart too */
    for (size_t c = 0; c < a->ncenters; c++) {
        uint32_t p = a->centers[c];
        double u = lb_axis(a, d->rho[p], rlo, rhi), t = lb_axis(a, d->delta[p], dlo, dhi);
        int cx = (int)lround(u * (W - 1)) / 2, cy = (int)lround((1 - t) * (H - 1)) / 4;
        size_t l = g.map ? g.map[c] : c;
        int pair = PAIR_LABEL + (int)(l % PS_PALETTE_SIZE);
        attron(A_BOLD | A_REVERSE | (v->colours ? COLOR_PAIR(pair) : 0));
        mvaddch(y + 1 + cy, x + 1 + cx, (chtype)marker(l));
        attroff(A_BOLD | A_REVERSE | (v->colours ? COLOR_PAIR(pair) : 0));
    }
    /* axis ends on the bottom border: delta's top at the left, rho's right end at the right */
    char ax[64];
    int n = snprintf(ax, sizeof ax, v->utf8 ? " \xcf\x81 \xe2\x86\x92 %.3g " : " rho -> %.3g ", rhi);
    int cols = v->utf8 ? n - 3 : n; /* rho (2 bytes) and the arrow (3) take one column each */
    if (cols + 2 < w)
        mvaddstr(y + h - 1, x + w - 1 - cols, ax);
    n = snprintf(ax, sizeof ax, v->utf8 ? " \xce\xb4 \xe2\x86\x91 %.3g " : " delta ^ %.3g ", dhi);
    int dcols = v->utf8 ? n - 3 : n;
    if (dcols + cols + 4 < w)
        mvaddstr(y + h - 1, x + 1, ax);
    else
        dcols = 0;
    /* between them, where there is room, the weighting the graph is built with (keys 1-5 change it) */
    const double *wt = a->doc.weight;
    const char *rep = a->doc.rep == PS_REP_AREA_MEAN ? "mean" : "closest";
    char wl[96];
    int room = w - 2 - dcols - cols;
    n = snprintf(wl, sizeof wl, " weights %.3g %.3g %.3g %.3g %.3g %s ", wt[0], wt[1], wt[2], wt[3], wt[4], rep);
    if (n > room)
        n = snprintf(wl, sizeof wl, " w %.3g %.3g %.3g %.3g %.3g %c ", wt[0], wt[1], wt[2], wt[3], wt[4], rep[0]);
    if (n > room && wt[1] == 1) { /* the keys leave SDF at 1: the four they step, without leading zeros */
        char t[4][16];
        for (int k = 0; k < 4; k++) {
            snprintf(t[k], sizeof t[k], "%.3g", wt[k == 0 ? 0 : k + 1]);
            if (t[k][0] == '0' && t[k][1] == '.')
                memmove(t[k], t[k] + 1, strlen(t[k]));
        }
        n = snprintf(wl, sizeof wl, " w %s %s %s %s %c ", t[0], t[1], t[2], t[3], rep[0]);
    }
    if (n <= room)
        mvaddstr(y + h - 1, x + 1 + dcols + (room - n) / 2, wl);
}

static const char *state_name(lb_state s)
{
    static const char *n[] = {"pending", "unlabeled", "labeled", "predicted", "failed", "changed"};
    return n[s];
}

/* A shape's name in at most cols columns: a longer one loses its middle, since names of one dataset tend to
 * share a prefix and differ in their numbers at the end ("scan_2019_chair_0113"). */
static void fit_name(const lb_view *v, const char *stem, int cols, char *out, size_t cap)
{
    size_t len = strlen(stem);
    int c = wrap_columns(stem, len);
    if (c <= cols) {
        snprintf(out, cap, "%s", stem);
        return;
    }
    int head = (cols - 1) / 2, tail = cols - 1 - head;
    size_t hb = wrap_fit(stem, len, head), tb = 0;
    for (int tc = 0; tc < tail && tb < len; tc++) /* whole glyphs from the end */
        for (tb++; tb < len && ((unsigned char)stem[len - tb] & 0xC0) == 0x80; tb++)
            ;
    snprintf(out, cap, "%.*s%s%s", (int)hb, stem, v->utf8 ? "\xe2\x80\xa6" : "~", stem + len - tb);
}

/* hidden: how many of its last rows a long message covers this frame; the current shape stays above them */
static void draw_list(lb_view *v, lb_app *a, int y, int x, int h, int w, int hidden)
{
    char title[64];
    size_t nl = 0;
    for (size_t i = 0; i < a->ses.ns; i++)
        nl += (size_t)lb_app_labeled(a, i);
    snprintf(title, sizeof title, " shapes %zu/%zu labeled ", nl, a->ses.ns);
    frame(v, y, x, h, w, title);
    int rows = h - 2;
    if (rows < 1 || w < 8)
        return;
    /* the name column takes the width the counts and states leave: "> " name " " 9 faces " " "predicted" */
    int nw = w - 2 - 2 - 1 - 9 - 1 - 9;
    nw = nw < 10 ? 10 : nw > 60 ? 60 : nw;
    int seen = rows - hidden > 1 ? rows - hidden : 1;
    size_t first = a->doc.cur >= (size_t)seen ? a->doc.cur - (size_t)seen + 1 : 0;
    for (int r = 0; r < rows && first + (size_t)r < a->ses.ns; r++) {
        size_t i = first + (size_t)r;
        lb_state s = lb_app_state(a, i);
        char line[512], faces[32] = "", name[256];
        if (atomic_load(&a->ready[i]) == 1) /* prep[i] belongs to the worker until then */
            snprintf(faces, sizeof faces, "%zu f", a->prep[i].shape.mesh.nf);
        fit_name(v, a->ses.stem[i], nw, name, sizeof name);
        int pad = nw - wrap_columns(name, strlen(name));
        snprintf(line, sizeof line, "%c %s%*s %9s %s", i == a->doc.cur ? '>' : ' ', name, pad > 0 ? pad : 0, "", faces,
                 state_name(s));
        int attr = i == a->doc.cur ? A_REVERSE : s == LB_LABELED ? A_BOLD : 0;
        attron(attr);
        mvaddnstr(y + 1 + r, x + 1, line, (int)wrap_fit(line, strlen(line), w - 2));
        attroff(attr);
    }
}

static int cell_pair(lb_view *v, int fg, int bg)
{
    int key = fg * 256 + bg;
    if (v->pair_of[key])
        return v->pair_of[key];
    int limit = (COLOR_PAIRS < 32767 ? COLOR_PAIRS : 32767) - 1;
    if (PAIR_CELLS + v->npairs > limit)
        return 0;
    int p = PAIR_CELLS + v->npairs++;
    init_pair((short)p, (short)fg, (short)bg);
    return v->pair_of[key] = p;
}

/* One row under the preview: each label it shows, as a block of its colour, its id and its name, as many
 * as fit (with no colours, ids and names only). */
static void draw_legend(lb_view *v, const lb_app *a, int y, int x, int w)
{
    int at = 0;
    for (uint32_t l = 0; l < 256; l++) {
        if (!a->shown[l]) /* counted with the preview (lb_app_preview) */
            continue;
        const char *nm = lb_doc_name(&a->doc, l);
        char item[64];
        int n = snprintf(item, sizeof item, " %u%s%s  ", l, nm ? " " : "", nm ? nm : "");
        if (at + 1 + n > w) {
            if (at + 3 <= w)
                mvaddstr(y, x + at, v->utf8 ? " \xe2\x80\xa6" : " ...");
            return;
        }
        if (v->colours) { /* the graph's fixed label pairs: never recycled, whatever the image needed */
            int p = PAIR_LABEL + (int)(l % PS_PALETTE_SIZE);
            attron(COLOR_PAIR(p));
            mvaddstr(y, x + at, v->utf8 ? "\xe2\x96\x88" : "#");
            attroff(COLOR_PAIR(p));
        } else {
            mvaddstr(y, x + at, v->utf8 ? "\xe2\x96\xa0" : "*");
        }
        mvaddstr(y, x + at + 1, item);
        at += 1 + n;
    }
}

static void draw_preview(lb_view *v, lb_app *a, int y, int x, int h, int w)
{
    size_t i = a->doc.cur;
    const uint32_t *label, *face = lb_app_preview(a, &label);
    char title[300];
    const char *what = !face ? "surface" : (face == a->face ? "box labels" : a->doc.lab[i] && !a->box_dirty ? "accepted" : "predicted");
    char name[200]; /* the state stays in sight: a long name gives way, from its middle */
    int room = w - 4 - (int)strlen(what) - 4;
    fit_name(v, a->ses.stem[i], room > 8 ? room : 8, name, sizeof name);
    snprintf(title, sizeof title, " %s: %s ", name, what);
    frame(v, y, x, h, w, title);
    int cw = w - 2, ch = h - 2;
    if (cw < 2 || ch < 2)
        return;
    if (atomic_load(&a->ready[i]) != 1) {
        const char *m = atomic_load(&a->ready[i]) < 0 ? a->fail[i] : "features pending...";
        wrap_row rows[64]; /* wrapped: the message names the file and line */
        int lw = cw - 2 > 1 ? cw - 2 : 1, n = (int)wrap_rows(m, lw, -1, rows, 64);
        n = n > 64 ? 64 : n;
        for (int r = 0; r < n && r < ch; r++)
            mvaddnstr(y + 1 + (ch > n ? (ch - n) / 2 : 0) + r, x + 2 + rows[r].indent, m + rows[r].start, rows[r].len);
        return;
    }
    const ps_prepared *s = &a->prep[i];
    ps_error e;
    if (v->rshape != (long)i) {
        if (ps_renderer_set_mesh(v->r, &s->shape.mesh, &e))
            return;
        v->rshape = (long)i;
    }
    int legend = face && ch >= 8; /* the legend takes the panel's last row */
    if (legend)
        ch--;
    /* coloured by label; the lines also fence off a piece of a label split at a crease: its own segment */
    uint32_t *tl = ps_tri_labels(&s->shape.mesh, label), *ts = ps_tri_labels(&s->shape.mesh, face);
    if (!tl || !ts) {
        free(tl), free(ts);
        return;
    }
    ps_render_opts o;
    ps_render_opts_default(&o);
    o.width = cw, o.height = 2 * ch, o.view = a->doc.view, o.ssaa = 2, o.region = ts;
    o.highlight = lb_app_highlight(a, face, tl);
    int rc = ps_renderer_draw(v->r, tl, &o, &v->img, &e);
    free(tl), free(ts);
    if (rc)
        return;
    ps_cell *cells = malloc((size_t)cw * (size_t)ch * sizeof *cells);
    if (!cells)
        return;
    ps_cells_from_image(&v->img, cw, ch, cells);
    if (v->colours && v->npairs > (COLOR_PAIRS < 32767 ? COLOR_PAIRS : 32767) - PAIR_CELLS - cw * ch) {
        memset(v->pair_of, 0, 65536 * sizeof *v->pair_of); /* room for a whole frame of new pairs */
        v->npairs = 0;
    }
    static const char ramp[] = " .:-=+*#%@";
    uint8_t bgc[3];
    ps_palette_background(bgc);
    for (int r = 0; r < ch; r++)
        for (int c = 0; c < cw; c++) {
            const ps_cell *q = &cells[r * cw + c];
            if (!v->colours) {
                double l = (0.3 * (q->fg[0] + q->bg[0]) + 0.59 * (q->fg[1] + q->bg[1]) + 0.11 * (q->fg[2] + q->bg[2])) / 510.0;
                mvaddch(y + 1 + r, x + 1 + c, (chtype)ramp[(int)(l * 9.99)]);
                continue;
            }
            if (!memcmp(q->fg, bgc, 3) && !memcmp(q->bg, bgc, 3)) {
                mvaddch(y + 1 + r, x + 1 + c, ' '); /* empty space takes the terminal's own background */
                continue;
            }
            int p = cell_pair(v, colour_index(v, q->fg), colour_index(v, q->bg));
            attron(COLOR_PAIR(p));
            mvaddstr(y + 1 + r, x + 1 + c, v->utf8 ? "\xe2\x96\x80" : " ");
            attroff(COLOR_PAIR(p));
        }
    free(cells);
    if (legend)
        draw_legend(v, a, y + 1 + ch, x + 1, cw);
}

/* the status bar's left part: where the shape is and what its box gives. Terse leaves out the joint mode,
 * which the graph's title names too, so that at 80 columns the next keys keep a place */
static size_t status_state(lb_view *v, lb_app *a, int w, int terse, char *s, size_t cap)
{
    size_t n = 0;
    char name[200]; /* the shape's name in a quarter of the line at most: the counts matter more */
    fit_name(v, a->ses.stem[a->doc.cur], w / 4 > 12 ? w / 4 : 12, name, sizeof name);
    char cl[40] = ""; /* the labels the preview shows, only where merges left fewer than the box's centres */
    if (a->nclusters != a->ncenters)
        snprintf(cl, sizeof cl, " clusters %zu", a->nclusters);
    const char *mode = a->doc.per_shape ? (a->doc.match_means ? " | per-shape means" : " | per-shape")
                       : terse          ? ""
                                        : " | joint";
    n += (size_t)snprintf(s + n, cap - n, " [%zu/%zu] %s | centres %zu%s segments %zu%s%s", a->doc.cur + 1,
                          a->ses.ns, name, a->ncenters, cl, a->nsegments, mode, a->doc.model ? " | model" : "");
    if (isfinite(a->ref_score) && n < cap) /* against the shape's reference/<name>.seg */
        n += (size_t)snprintf(s + n, cap - n, " | ref 1-RI %.3f", a->ref_score);
    uint32_t pl;
    if (lb_app_picked(a, &pl) && n < cap) {
        const char *nm = lb_doc_name(&a->doc, pl);
        if (a->doc.per_shape)
            n += (size_t)snprintf(s + n, cap - n, " | cluster %ld: label %u%s%s", a->pick + 1, pl, nm ? " " : "",
                                  nm ? nm : "");
        else
            n += (size_t)snprintf(s + n, cap - n, " | label %u%s%s", pl, nm ? " " : "", nm ? nm : "");
    }
    if (n < cap && atomic_load(&a->joint_state) == 0) /* accept and train wait for every shape */
        n += (size_t)snprintf(s + n, cap - n, " | loading %zu/%zu", atomic_load(&a->nprepared), a->ses.ns);
    return n < cap ? n : cap - 1;
}

static void draw_status(lb_view *v, lb_app *a, int y, int w)
{
    char s[512];
    lb_job job = (lb_job)atomic_load(&a->job);
    size_t n = status_state(v, a, w, 0, s, sizeof s);
    /* the right end: the running job, or the next useful keys for where the user is. Where the two do not
     * fit, the state goes terse, the keys lose hints down to "? help", then the state is cut (and says so);
     * a job's stays whole */
    char r[128];
    if (job != LB_JOB_NONE)
        snprintf(r, sizeof r, "%s %zu/%zu  c cancels ", job == LB_JOB_TRAIN ? "training" : job == LB_JOB_FIT ? "fitting" : "segmenting",
                 atomic_load(&a->job_step), atomic_load(&a->job_steps));
    else {
        size_t nl = 0, np = 0;
        for (size_t i = 0; i < a->ses.ns; i++)
            nl += (size_t)lb_app_labeled(a, i), np += a->doc.pred[i] != NULL;
        const char *hint = a->ncenters < 2 ? "arrows move the box" :
                           nl < 2 ? "Space accept  A accept all" :
                           !a->doc.model || !lb_app_model_fits(a) ? "Space accept  m train" :
                           np ? "n/p review  t take  m retrain" :
                           nl < a->ses.ns ? "s segment the rest  t take  m retrain" : "m retrain  q quit";
        const char *g1 = strstr(hint, "  ");
        int h1 = g1 ? (int)(g1 - hint) : (int)strlen(hint);
        if (wrap_columns(s, n) + 2 + h1 + 9 > w)
            n = status_state(v, a, w, 1, s, sizeof s);
        /* the state first: the keys drop their last hint until they fit, down to "? help" */
        int sc = wrap_columns(s, n), hl = (int)strlen(hint);
        while (hl > 0 && sc + 2 + hl + 9 > w) {
            const char *gap = NULL;
            for (const char *q = hint; q + 1 < hint + hl; q++)
                if (q[0] == ' ' && q[1] == ' ')
                    gap = q;
            hl = gap ? (int)(gap - hint) : 0;
        }
        snprintf(r, sizeof r, "%.*s%s? help ", hl, hint, hl ? "  " : "");
    }
    size_t rb = strlen(r); /* ASCII: bytes are columns */
    int lc = wrap_columns(s, n), room = w - (int)rb - 2; /* two columns apart at least */
    attron(A_REVERSE);
    mvhline(y, 0, ' ', w);
    if (lc <= room)
        mvaddnstr(y, 0, s, (int)n);
    else if (room >= 8) { /* cut the state, and say so */
        mvaddnstr(y, 0, s, (int)wrap_fit(s, n, room - 1));
        addstr(v->utf8 ? "\xe2\x80\xa6" : "~");
    }
    if (room >= 8 || lc <= room)
        mvaddstr(y, w - (int)rb, r);
    else /* too narrow for both: the keys' end, "? help", stays */
        mvaddstr(y, 0, r + (rb > (size_t)w ? rb - (size_t)w : 0));
    attroff(A_REVERSE);
    if (job != LB_JOB_NONE && w > 60) {
        int bw = w / 4;
        bar(y - 1, w - bw - 1, bw, atomic_load(&a->job_step), atomic_load(&a->job_steps));
    }
}

/* A framed text in the middle of the screen, wrapped to its width. *top is the first row shown (clamped
 * here); when the rows do not all fit, the last row says which are shown and how to scroll. Returns how
 * many rows are hidden, 0 when all fit. */
static int draw_overlay(const lb_view *v, const char *title, const char *text, int *top)
{
    int widest = wrap_columns(title, strlen(title));
    for (const char *p = text; *p;) {
        const char *q = strchr(p, '\n');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        int c = wrap_columns(p, n);
        widest = c > widest ? c : widest;
        p += n + (q != NULL);
    }
    int w = widest + 4 < COLS ? widest + 4 : COLS, tw = w - 3; /* a column of margin on the right */
    if (tw < 1)
        return 0;
    wrap_row rows[128];
    size_t cap = sizeof rows / sizeof rows[0], n = wrap_rows(text, tw, -1, rows, cap);
    if (n > cap)
        n = cap;
    /* borders, the rows and a blank row, which says what is hidden when the terminal is too short */
    int h = (int)n + 3 < LINES ? (int)n + 3 : LINES, shown = h - 3 < (int)n ? (h > 3 ? h - 3 : 0) : (int)n;
    int first = top ? *top : 0;
    first = first > (int)n - shown ? (int)n - shown : first;
    first = first < 0 ? 0 : first;
    if (top)
        *top = first;
    int y = (LINES - h) / 2, x = (COLS - w) / 2;
    for (int r = 0; r < h; r++)
        mvhline(y + r, x, ' ', w);
    frame(v, y, x, h, w, title);
    for (int r = 0; r < shown; r++)
        mvaddnstr(y + 1 + r, x + 1 + rows[first + r].indent, text + rows[first + r].start, rows[first + r].len);
    if (shown < (int)n && h >= 3) {
        char more[80];
        snprintf(more, sizeof more, "(rows %d-%d of %d; %s)", first + 1, first + shown, (int)n,
                 top ? "j k arrows PgUp PgDn scroll" : "a taller terminal shows all");
        attron(A_REVERSE);
        mvaddnstr(y + h - 2, x + 1, more, tw);
        attroff(A_REVERSE);
    }
    return (int)n - shown;
}

void lb_view_draw(lb_view *v, lb_app *a)
{
    erase();
    int W = COLS, H = LINES;
    if (W < 40 || H < 12) { /* word-wrapped, so it reads in a pane of any size; keys still work */
        char msg[160];
        snprintf(msg, sizeof msg, "peakseg label: %dx%d is too small, 40x12 at least", W, H);
        const char *p = msg;
        for (int y = 0; y < H && *p; y++) {
            int n = (int)strlen(p);
            if (n > W) {
                n = W;
                while (n > 0 && p[n] != ' ')
                    n--;
                if (n == 0)
                    n = W;
            }
            mvaddnstr(y, 0, p, n);
            p += n;
            while (*p == ' ')
                p++;
        }
        return;
    }
    int body = H - 2, lw = W * 9 / 20 < 30 ? 30 : W * 9 / 20, gh = body * 3 / 5;
    if (lw > W - 12)
        lw = W - 12;
    char line[200];
    const char *msg = a->message;
    if (v->naming) {
        snprintf(line, sizeof line, "name label %u: %s_   (Enter sets it, empty removes it, Esc cancels)", v->name_label,
                 v->name);
        msg = line;
    }
    /* a message wider than the terminal wraps upwards over the panels' last rows (up to 3, as tmux's
     * messages sit over its panes) rather than lose its end; the next frame gives the rows back */
    wrap_row mr[3];
    int all = (int)wrap_rows(msg, W, -1, mr, 3), nm = all > 3 ? 3 : all < 1 ? 1 : all;
    draw_graph(v, a, 0, 0, gh, lw);
    draw_list(v, a, gh, 0, body - gh, lw, nm - 2 > 0 ? nm - 2 : 0); /* rows body-1 .. are the frame's, then ours */
    draw_preview(v, a, 0, lw, body, W - lw);
    for (int r = 0; r < nm; r++) {
        move(H - 1 - nm + r, 0);
        clrtoeol();
        if (!*msg)
            continue;
        int len = mr[r].len, cut = r == 2 && all > 3; /* longer still: its third row ends in an ellipsis */
        if (cut)
            len = (int)wrap_fit(msg + mr[r].start, (size_t)len, W - mr[r].indent - 1);
        mvaddnstr(H - 1 - nm + r, mr[r].indent, msg + mr[r].start, len);
        if (cut)
            addstr(v->utf8 ? "\xe2\x80\xa6" : "~");
    }
    draw_status(v, a, H - 1, W);
    v->help_hidden = 0;
    if (v->help)
        v->help_hidden = draw_overlay(v, " keys ", lb_view_keys_help, &v->help_top);
    else if (v->confirm)
        draw_overlay(v, " quit? ", a->job != LB_JOB_NONE ? "A job is running and would be cancelled.\ny quits, any other key stays."
                                                     : "The box moved since the last accept (its labels are not accepted).\n"
                                                       "y quits, any other key stays.", NULL);
}
