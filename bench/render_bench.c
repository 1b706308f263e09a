/* render_bench.c — time of the renderer (no PNG encoding) on one mesh at 512x512 with and without 2x2
 * supersampling, and of the terminal encoding of an 80x40-cell preview. Best of N runs, one thread.
 * usage: render_bench MESH [RUNS] */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "../core/shape.h"
#include "../render/render.h"
#include "../render/term.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: render_bench MESH [RUNS]\n");
        return 2;
    }
    int runs = argc > 2 ? atoi(argv[2]) : 10;
    ps_shape s;
    ps_error e;
    ps_error_clear(&e);
    if (ps_shape_load(argv[1], PS_READER_AUTO, &s, &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return 3;
    }
    uint32_t *lab = malloc(s.mesh.nt * sizeof *lab);
    for (size_t t = 0; t < s.mesh.nt; t++)
        lab[t] = (uint32_t)(t / 997 % 11); /* some labels, so borders are drawn */
    /* as the workstation redraws: one renderer, the mesh set once, frames drawn again and again */
    ps_renderer *r = ps_renderer_new();
    double t0 = now();
    if (!r || ps_renderer_set_mesh(r, &s.mesh, &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    printf("set mesh (normals of %zu faces): %.2f ms\n", s.mesh.nt, 1e3 * (now() - t0));
    for (int ss = 1; ss <= 2; ss++) {
        ps_render_opts o;
        ps_render_opts_default(&o);
        o.ssaa = ss;
        double best = 1e9;
        ps_image img = {0, 0, NULL};
        for (int i = 0; i < runs; i++) {
            o.view.azimuth = 30 + i; /* a new view each frame, as when rotating */
            double t1 = now();
            if (ps_renderer_draw(r, lab, &o, &img, &e)) {
                fprintf(stderr, "%s\n", e.msg);
                return 1;
            }
            double t = now() - t1;
            best = t < best ? t : best;
        }
        ps_image_free(&img);
        printf("render 512x512, %zu faces, ssaa %dx%d: %.2f ms (best of %d)\n", s.mesh.nt, ss, ss, 1e3 * best, runs);
    }
    ps_renderer_free(r);
    ps_render_opts o;
    ps_render_opts_default(&o);
    o.width = 80, o.height = 80;
    ps_image img;
    if (ps_render(&s.mesh, lab, &o, &img, &e))
        return 1;
    double best = 1e9;
    size_t bytes = 0;
    for (int i = 0; i < runs * 10; i++) {
        double t0 = now();
        ps_cell cells[80 * 40];
        ps_cells_from_image(&img, 80, 40, cells);
        size_t len;
        char *text = ps_cells_encode(cells, 80, 40, PS_TERM_TRUECOLOR, &len);
        double t = now() - t0;
        best = t < best ? t : best;
        bytes = len;
        free(text);
    }
    printf("terminal preview 80x40 cells (truecolor, %zu bytes) after rasterizing: %.3f ms\n", bytes, 1e3 * best);
    ps_image_free(&img);
    free(lab);
    ps_shape_free(&s);
    return 0;
}
