/* cmd_render.c — `peakseg render MESH`: a shaded preview, coloured by a segmentation or a label file, to
 * PNG or straight to the terminal. */
#include "cli.h"
#include "fsutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "../core/seg_io.h"
#include "../core/shape.h"
#include "../render/palette.h"
#include "../render/png.h"
#include "../render/render.h"
#include "../render/term.h"

static int parse_pair(const char *opt, const char *s, char sep, double *a, double *b)
{
    char *end;
    *a = strtod(s, &end);
    if (end == s || *end != sep) {
        cli_error("%s: expected two numbers separated by '%c', got '%s'", opt, sep, s);
        return 0;
    }
    const char *t = end + 1;
    *b = strtod(t, &end);
    if (end == t || *end) {
        cli_error("%s: expected two numbers separated by '%c', got '%s'", opt, sep, s);
        return 0;
    }
    return 1;
}

static int run(int argc, char **argv, const ps_globals *g)
{
    char obuf[32];
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *path = NULL, *out = NULL, *seg = NULL, *lab = NULL, *s, *v;
    int is_opt, term = 0;
    long cols = 0, rows = 0, n;
    int mode = PS_TERM_AUTO;
    ps_render_opts o;
    ps_render_opts_default(&o);
    while ((s = cli_next(&a, &is_opt))) {
        double x, y;
        if (!is_opt) {
            if (path) {
                cli_error("render: one mesh at a time");
                return cli_usage(&cmd_render, 0);
            }
            path = cli_input_path(s);
        } else if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0) {
            if (!(out = cli_output_path(cli_value(&a, s), g, obuf, sizeof obuf)))
                return EXIT_USAGE;
        } else if (strcmp(s, "--seg") == 0 || strcmp(s, "--labels") == 0) {
            const char **dst = s[2] == 's' ? &seg : &lab;
            if (*dst) {
                cli_error("render: %s given twice", s);
                return EXIT_USAGE;
            }
            if (!(*dst = cli_input_path(cli_value(&a, s))))
                return EXIT_USAGE;
        } else if (strcmp(s, "--view") == 0) {
            if (!(v = cli_value(&a, s)) || !parse_pair(s, v, ',', &x, &y))
                return EXIT_USAGE;
            if (!(x >= -3600 && x <= 3600 && y >= -90 && y <= 90)) {
                cli_error("--view: azimuth in -3600..3600, elevation in -90..90 degrees");
                return EXIT_USAGE;
            }
            o.view.azimuth = x, o.view.elevation = y;
        } else if (strcmp(s, "--zoom") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_double(s, v, 0.05, 50, &o.view.zoom))
                return EXIT_USAGE;
        } else if (strcmp(s, "--size") == 0) {
            /* decimal only: strtod would read "0x10" as hexadecimal */
            char *e1, *e2 = NULL;
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            long wl = strtol(v, &e1, 10), hl = *e1 == 'x' ? strtol(e1 + 1, &e2, 10) : 0;
            if (e1 == v || *e1 != 'x' || e2 == e1 + 1 || *e2 || v[0] == '-' || v[0] == '+') {
                cli_error("--size: expected WIDTHxHEIGHT in pixels, got '%s'", v);
                return EXIT_USAGE;
            }
            x = (double)wl, y = (double)hl;
            if (!(x >= 1 && y >= 1 && x <= PS_RENDER_MAX_SIDE && y <= PS_RENDER_MAX_SIDE && x * y <= PS_RENDER_MAX_PIXELS)) {
                cli_error("--size: %s is outside 1x1 .. %dx%d (at most %u Mpixels)", v, PS_RENDER_MAX_SIDE,
                          PS_RENDER_MAX_SIDE, PS_RENDER_MAX_PIXELS >> 20);
                return EXIT_USAGE;
            }
            o.width = (int)x, o.height = (int)y;
        } else if (strcmp(s, "--highlight") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 0, 2147483647L, &n))
                return EXIT_USAGE;
            o.highlight = n;
        } else if (strcmp(s, "--sheet") == 0) {
            o.sheet = 1;
        } else if (strcmp(s, "--flat") == 0) {
            o.smooth = 0;
        } else if (strcmp(s, "--no-borders") == 0) {
            o.borders = 0;
        } else if (strcmp(s, "--ssaa") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 1, 4, &n))
                return EXIT_USAGE;
            o.ssaa = (int)n;
        } else if (strcmp(s, "--term") == 0) {
            term = 1;
        } else if (strcmp(s, "--cols") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 4, 2000, &cols))
                return EXIT_USAGE;
        } else if (strcmp(s, "--rows") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 2, 1000, &rows))
                return EXIT_USAGE;
        } else if (strcmp(s, "--term-mode") == 0) {
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            mode = ps_term_mode_parse(v);
            if (mode < 0) {
                cli_error("--term-mode: expected auto, truecolor, 256, 16, 8, mono, chafa, sixel or kitty, got '%s'", v);
                return EXIT_USAGE;
            }
        } else {
            cli_error("render: unknown option '%s'", s);
            return cli_usage(&cmd_render, 0);
        }
    }
    if (!path || (!out && !term) || (out && term)) {
        if (path)
            cli_error("render: give exactly one of -o OUT.png and --term");
        else
            cli_error("render needs a MESH");
        return cli_usage(&cmd_render, 0);
    }
    if (cli_is_terminal(out)) {
        cli_error("render: -o %s is a terminal; for a picture there, use --term", out);
        return EXIT_USAGE;
    }
    if (out && fs_file_writable(out))
        return EXIT_FAIL;
    if (mode == PS_TERM_AUTO)
        mode = ps_term_mode_detect();
    if (mode >= PS_TERM_CHAFA && !ps_term_have_chafa()) {
        cli_error("--term-mode: this peakseg was built without libchafa");
        return EXIT_USAGE;
    }
    ps_error err;
    ps_error_clear(&err);
    ps_shape sh;
    int rc = ps_shape_load(path, PS_READER_AUTO, &sh, &err);
    if (rc)
        return cli_report(&err);
    /* the colours come from --labels where given (else --seg); with both, --seg's borders are drawn too */
    uint32_t *tl = NULL, *ts = NULL;
    const char *file[2] = {lab ? lab : seg, lab ? seg : NULL};
    uint32_t **tri[2] = {&tl, &ts};
    for (int w = 0; w < 2 && file[w]; w++) {
        uint32_t *fl = NULL;
        size_t nl;
        if ((rc = ps_seg_read(file[w], sh.mesh.nf, &fl, &nl, &err))) {
            free(tl), ps_shape_free(&sh);
            return cli_report(&err);
        }
        *tri[w] = ps_tri_labels(&sh.mesh, fl);
        free(fl);
        if (!*tri[w]) {
            free(tl), ps_shape_free(&sh);
            cli_error("out of memory");
            return EXIT_FAIL;
        }
    }
    o.region = ts;
    if (term) {
        if (!cols || !rows) {
            struct winsize ws;
            int ofd = fileno(g->out), tty = isatty(ofd) && ioctl(ofd, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0;
            if (!cols)
                cols = tty ? ws.ws_col : 80;
            if (!rows)
                rows = tty ? ws.ws_row - 1 : 40;
        }
        /* chafa resamples itself and wants detail; the half-block encoders need 2 pixels a cell */
        int k = mode >= PS_TERM_CHAFA ? 8 : 1;
        o.width = (int)cols * k, o.height = (int)rows * 2 * k;
        if (!o.sheet && o.width > 2 * o.height) /* keep the shape square on screen */
            o.width = o.height;
    }
    ps_image img;
    rc = ps_render(&sh.mesh, tl, &o, &img, &err);
    free(tl), free(ts);
    ps_shape_free(&sh);
    if (rc)
        return cli_report(&err);
    if (term) {
        size_t len = 0;
        char *text;
        if (mode >= PS_TERM_CHAFA) {
            text = ps_term_chafa(&img, (int)(o.width / 8), (int)rows, mode, &len);
        } else {
            int c = o.width, r = o.height / 2;
            ps_cell *cells = malloc((size_t)c * (size_t)r * sizeof *cells);
            text = NULL;
            if (cells) {
                ps_cells_from_image(&img, c, r, cells);
                text = ps_cells_encode(cells, c, r, (ps_term_mode)mode, &len);
            }
            free(cells);
        }
        ps_image_free(&img);
        if (!text) {
            cli_error("out of memory encoding the terminal picture");
            return EXIT_FAIL;
        }
        int bad = fwrite(text, 1, len, g->out) != len || fflush(g->out) != 0;
        free(text);
        if (bad) {
            cli_error("stdout: write failed");
            return EXIT_FAIL;
        }
        return EXIT_OK;
    }
    rc = ps_png_write(&img, out, &err);
    ps_image_free(&img);
    return rc ? cli_report(&err) : EXIT_OK;
}

const ps_command cmd_render = {
    "render", "a shaded preview coloured by segments or labels, to PNG or the terminal",
    "MESH [--seg FILE] [--labels FILE] [--view AZ,EL] [--zoom Z] [--sheet] [--size WxH]\n"
    "       [--highlight ID] [--flat] [--no-borders] [--ssaa N] (-o OUT.png | --term [--cols C] [--rows R]\n"
    "       [--term-mode M])\n\n"
    "Renders MESH on the CPU (perspective camera fitted to its bounding sphere, z-buffer, Lambert shading\n"
    "with ambient and a soft headlight, back faces shaded). Faces are coloured by the ids of a PSB .seg file\n"
    "or a label file (one id per face of the file), from a 23-colour palette that stays distinguishable for\n"
    "colour-blind viewers, with thin dark lines on borders between ids and on silhouettes.\n\n"
    "  --seg FILE, --labels FILE  per-face ids (segments or semantic labels); with both, faces are\n"
    "                 coloured by label and lines drawn between segments too (a label in two pieces)\n"
    "  --view AZ,EL   azimuth and elevation in degrees (default 30,20; 0,0 looks along +y, z is up)\n"
    "  --zoom Z       1 fits the bounding sphere (default 1)\n"
    "  --sheet        front, side, top and three-quarter views in a 2x2 sheet\n"
    "  --size WxH     output size (default 512x512; at most 16384 a side, 64 Mpixels)\n"
    "  --highlight ID draw id ID in full colour and fade the others\n"
    "  --flat         flat per-face shading (default: smooth per-vertex normals)\n"
    "  --no-borders   no border and silhouette lines\n"
    "  --ssaa N       N x N supersampling (1..4, default 2)\n"
    "  -o OUT.png     write a PNG (atomically; through the OpenImageIO plugin)\n"
    "  --term         print to the terminal instead: half-block cells, size from the terminal or 80x40\n"
    "  --term-mode M  auto (default: from NO_COLOR, COLORTERM, TERM), truecolor, 256, 16, 8, mono, or with\n"
    "                 libchafa: chafa, sixel, kitty\n",
    run,
    NULL,
};
