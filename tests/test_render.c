/* test_render.c — the rasterizer against exact answers (pixel coverage of triangles, no cracks or double
 * coverage on shared edges, depth order), colours landing on the right faces, PNG round trips, a golden
 * image, determinism, and the terminal encoders on a tiny scene. */
#include "shapes.h"
#include "testlib.h"

#include <string.h>
#include <unistd.h>

#include "../core/demo/creature.h"
#include "../render/palette.h"
#include "../render/png.h"
#include "../render/raster.h"
#include "../render/render.h"
#include "../render/term.h"

static size_t covered(const ps_fb *fb, uint32_t id)
{
    size_t n = 0;
    for (size_t p = 0; p < (size_t)fb->w * (size_t)fb->h; p++)
        n += fb->id[p] == id;
    return n;
}

static void draw(ps_fb *fb, double ax, double ay, double bx, double by, double cx, double cy, float z, uint32_t id)
{
    double xy[3][2] = {{ax, ay}, {bx, by}, {cx, cy}};
    float d[3] = {z, z, z};
    ps_raster_triangle(fb, xy, d, id);
}

static void coverage_exact(void)
{
    ps_fb fb;
    CHECK(ps_fb_init(&fb, 64, 64) == 0);
    /* right triangle with legs n on the pixel grid: centres (i+.5, j+.5) with i + j + 1 < n are inside,
     * those on the hypotenuse (i + j + 1 = n) belong to its bottom-right edge, which is not drawn:
     * n (n - 1) / 2 pixels, for either winding */
    for (int n = 1; n <= 20; n++) {
        ps_fb_clear(&fb);
        draw(&fb, 0, 0, n, 0, 0, n, 0.5f, 1);
        CHECK(covered(&fb, 1) == (size_t)(n * (n - 1) / 2));
        ps_fb_clear(&fb);
        draw(&fb, 0, 0, 0, n, n, 0, 0.5f, 1);
        CHECK(covered(&fb, 1) == (size_t)(n * (n - 1) / 2));
    }
    /* the complementary triangle takes the diagonal: together exactly n*n, none twice */
    for (int n = 1; n <= 20; n++) {
        ps_fb a, b;
        ps_fb_init(&a, 32, 32), ps_fb_init(&b, 32, 32);
        draw(&a, 0, 0, n, 0, 0, n, 0.5f, 1);
        draw(&b, n, 0, n, n, 0, n, 0.5f, 2);
        size_t both = 0;
        for (size_t p = 0; p < 32 * 32; p++)
            both += a.id[p] == 1 && b.id[p] == 2;
        CHECK(covered(&a, 1) + covered(&b, 2) == (size_t)(n * n) && both == 0);
        ps_fb_free(&a), ps_fb_free(&b);
    }
    /* centres exactly on a vertical left edge are drawn, on a right edge not: [2.5, 6.5] x [1, 9) */
    ps_fb_clear(&fb);
    draw(&fb, 2.5, 1, 6.5, 1, 6.5, 9, 0.5f, 3);
    draw(&fb, 2.5, 1, 6.5, 9, 2.5, 9, 0.5f, 3);
    CHECK(covered(&fb, 3) == 4 * 8);
    CHECK(fb.id[1 * 64 + 2] == 3 && fb.id[1 * 64 + 6] == PS_NO_TRI);
    /* degenerate triangles draw nothing */
    ps_fb_clear(&fb);
    draw(&fb, 1, 1, 5, 5, 9, 9, 0.5f, 4);
    CHECK(covered(&fb, 4) == 0);
    ps_fb_free(&fb);
}

static void no_cracks(void)
{
    /* a finely subdivided, jittered plane: every pixel inside is drawn by exactly one triangle */
    int n = 40, W = 256;
    double *x = malloc((size_t)(n + 1) * (n + 1) * 2 * sizeof *x);
    uint64_t r = 12345;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) {
            double jx = 0, jy = 0;
            if (i > 0 && i < n && j > 0 && j < n) {
                r = r * 6364136223846793005ull + 1442695040888963407ull;
                jx = ((double)(r >> 40) / (1 << 24) - 0.5) * 2.5;
                r = r * 6364136223846793005ull + 1442695040888963407ull;
                jy = ((double)(r >> 40) / (1 << 24) - 0.5) * 2.5;
            }
            x[2 * (j * (n + 1) + i)] = 8 + i * 6.0 + jx;
            x[2 * (j * (n + 1) + i) + 1] = 8 + j * 6.0 + jy;
        }
    ps_fb fb;
    ps_fb_init(&fb, W, W);
    unsigned char *hits = calloc((size_t)W * W, 1);
    uint32_t id = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            int tris[2][3] = {{a, b, c}, {a, c, d}};
            for (int t = 0; t < 2; t++) {
                /* clear, draw and count within the triangle's bounding box only */
                double *p0 = x + 2 * tris[t][0], *p1 = x + 2 * tris[t][1], *p2 = x + 2 * tris[t][2];
                int x0 = (int)fmin(p0[0], fmin(p1[0], p2[0])) - 1, x1 = (int)fmax(p0[0], fmax(p1[0], p2[0])) + 1;
                int y0 = (int)fmin(p0[1], fmin(p1[1], p2[1])) - 1, y1 = (int)fmax(p0[1], fmax(p1[1], p2[1])) + 1;
                for (int yy = y0; yy <= y1; yy++)
                    for (int xx = x0; xx <= x1; xx++)
                        fb.id[yy * W + xx] = PS_NO_TRI, fb.depth[yy * W + xx] = INFINITY;
                draw(&fb, p0[0], p0[1], p1[0], p1[1], p2[0], p2[1], 0.5f, id);
                for (int yy = y0; yy <= y1; yy++)
                    for (int xx = x0; xx <= x1; xx++)
                        hits[yy * W + xx] += fb.id[yy * W + xx] == id;
                id++;
            }
        }
    size_t holes = 0, doubles = 0;
    for (int y = 9; y < 8 + 6 * n - 1; y++)
        for (int xx = 9; xx < 8 + 6 * n - 1; xx++) {
            holes += hits[y * W + xx] == 0;
            doubles += hits[y * W + xx] > 1;
        }
    CHECK(holes == 0 && doubles == 0);
    free(hits), free(x);
    ps_fb_free(&fb);
}

static void depth_order(void)
{
    ps_fb fb;
    ps_fb_init(&fb, 32, 32);
    for (int order = 0; order < 2; order++) {
        ps_fb_clear(&fb);
        if (order == 0) {
            draw(&fb, 0, 0, 30, 0, 0, 30, 0.3f, 1); /* nearer */
            draw(&fb, 2, 2, 31, 2, 2, 31, 0.6f, 2);
        } else {
            draw(&fb, 2, 2, 31, 2, 2, 31, 0.6f, 2);
            draw(&fb, 0, 0, 30, 0, 0, 30, 0.3f, 1);
        }
        CHECK(fb.id[5 * 32 + 5] == 1);  /* overlap: the nearer one */
        CHECK(fb.id[15 * 32 + 15] == 2); /* only the farther one covers this (x + y = 31) */
    }
    ps_fb_free(&fb);
}

static void colours_on_faces(void)
{
    /* a cube whose six faces carry labels 0..5, seen head-on from -y: the middle pixel is face "y = 0"
     * (triangles 4, 5 in shape_cube's order), its colour a shaded multiple of that label's palette colour */
    ps_mesh m;
    shape_cube(&m, 0, 0, 0);
    uint32_t lab[12];
    for (int t = 0; t < 12; t++)
        lab[t] = (uint32_t)(t / 2);
    ps_render_opts o;
    ps_render_opts_default(&o);
    o.width = o.height = 101, o.view = (ps_view){0, 0, 1}, o.smooth = 0, o.borders = 0, o.ssaa = 1;
    ps_image img;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_render(&m, lab, &o, &img, &e), &e);
    uint8_t pal[3];
    ps_palette_rgb(2, pal);
    const uint8_t *px = img.rgb + 3 * (50 * 101 + 50);
    double k = (double)px[0] / pal[0];
    CHECK(k > 0.3 && k <= 1.0);
    CHECK_NEAR(px[1], k * pal[1], 2.0);
    CHECK_NEAR(px[2], k * pal[2], 2.0);
    /* highlight another label: this face fades towards grey (its chroma drops) */
    o.highlight = 0;
    ps_image faded;
    CHECK_OK(ps_render(&m, lab, &o, &faded, &e), &e);
    const uint8_t *q = faded.rgb + 3 * (50 * 101 + 50);
    int spread_a = abs(px[0] - px[1]) + abs(px[1] - px[2]), spread_b = abs(q[0] - q[1]) + abs(q[1] - q[2]);
    CHECK(spread_b < spread_a);
    ps_image_free(&img), ps_image_free(&faded);
    ps_mesh_free(&m);
}


/* o.region: labels colour, regions add lines. One label over the cube with its front face's two triangles in
 * two regions: the front face gets a dark line along its diagonal and nothing else changes; regions equal
 * to the labels change no pixel. */
static void region_borders(void)
{
    ps_mesh m;
    shape_cube(&m, 0, 0, 0);
    uint32_t lab[12], reg[12];
    for (int t = 0; t < 12; t++)
        lab[t] = 0, reg[t] = t == 5;
    ps_render_opts o;
    ps_render_opts_default(&o);
    o.width = o.height = 101, o.view = (ps_view){0, 0, 1}, o.smooth = 0, o.ssaa = 2;
    ps_image plain, lined, same;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_render(&m, lab, &o, &plain, &e), &e);
    o.region = lab;
    CHECK_OK(ps_render(&m, lab, &o, &same, &e), &e);
    CHECK(memcmp(plain.rgb, same.rgb, 3 * 101 * 101) == 0);
    o.region = reg;
    CHECK_OK(ps_render(&m, lab, &o, &lined, &e), &e);
    size_t darker = 0, lighter = 0;
    for (size_t p = 0; p < 101 * 101; p++) {
        int a = plain.rgb[3 * p] + plain.rgb[3 * p + 1] + plain.rgb[3 * p + 2];
        int b = lined.rgb[3 * p] + lined.rgb[3 * p + 1] + lined.rgb[3 * p + 2];
        darker += b < a, lighter += b > a;
    }
    /* the front face fills the middle: its diagonal is about 2 * 40 * sqrt(2) pixels long at most */
    CHECK(darker >= 30 && darker <= 300 && lighter == 0);
    const uint8_t *mid = lined.rgb + 3 * (50 * 101 + 50), *mid0 = plain.rgb + 3 * (50 * 101 + 50);
    CHECK(mid[0] < mid0[0]); /* the centre lies on the diagonal */
    ps_image_free(&plain), ps_image_free(&lined), ps_image_free(&same);
    ps_mesh_free(&m);
}

static void png_round_trip_and_golden(void)
{
    ps_creature c;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_creature_make(1, 0, 8000, 1, &c, &e), &e);
    ps_render_opts o;
    ps_render_opts_default(&o);
    o.width = o.height = 160, o.sheet = 1;
    ps_image a, b, back;
    CHECK_OK(ps_render(&c.mesh, c.segment, &o, &a, &e), &e);
    CHECK_OK(ps_render(&c.mesh, c.segment, &o, &b, &e), &e);
    CHECK(a.w == b.w && memcmp(a.rgb, b.rgb, 3 * (size_t)a.w * a.h) == 0); /* deterministic */
    char path[64];
    snprintf(path, sizeof path, "/tmp/peakseg-render-%d.png", (int)getpid());
    CHECK_OK(ps_png_write(&a, path, &e), &e);
    CHECK_OK(ps_png_read(path, &back, &e), &e);
    CHECK(back.w == a.w && back.h == a.h && memcmp(back.rgb, a.rgb, 3 * (size_t)a.w * a.h) == 0);
    unlink(path);
    ps_image_free(&back);
    /* golden image: PEAKSEG_UPDATE_GOLDEN=1 rewrites it (look at it before committing) */
    const char *src = getenv("TESTS_SRC");
    char golden[512];
    snprintf(golden, sizeof golden, "%s/data/golden_creature_sheet.png", src ? src : "../tests");
    if (getenv("PEAKSEG_UPDATE_GOLDEN"))
        CHECK_OK(ps_png_write(&a, golden, &e), &e);
    ps_image g;
    int rc = ps_png_read(golden, &g, &e);
    CHECK_OK(rc, &e);
    if (rc == 0) {
        CHECK(g.w == a.w && g.h == a.h);
        size_t off = 0, n = (size_t)a.w * a.h;
        int worst = 0;
        for (size_t i = 0; i < 3 * n && g.w == a.w && g.h == a.h; i++) {
            int d = abs(g.rgb[i] - a.rgb[i]);
            off += d > 8;
            worst = d > worst ? d : worst;
        }
        printf("  golden: %zu of %zu channel values differ by more than 8 (largest difference %d)\n", off, 3 * n, worst);
        CHECK(off <= 3 * n / 200); /* at most 0.5 %: other compilers may round a few edge pixels differently */
        ps_image_free(&g);
    }
    ps_image_free(&a), ps_image_free(&b);
    ps_image big;
    o.width = 100000, o.height = 100000;
    CHECK(ps_render(&c.mesh, NULL, &o, &big, &e) == PS_EUSAGE && big.rgb == NULL);
    o.width = 0;
    CHECK(ps_render(&c.mesh, NULL, &o, &big, &e) == PS_EUSAGE);
    o.width = 64, o.height = 64, o.ssaa = 9;
    CHECK(ps_render(&c.mesh, NULL, &o, &big, &e) == PS_EUSAGE);
    ps_creature_free(&c);
    o.ssaa = 2;
    CHECK(ps_render(&c.mesh, NULL, &o, &big, &e) == PS_EINPUT); /* no faces */
    CHECK(ps_png_write(&(ps_image){1, 1, (uint8_t[3]){0, 0, 0}}, "/nonexistent/dir/x.png", &e) == PS_EFAIL);
}

static void terminal_cells(void)
{
    /* a 2x4 image: two cells, each an upper and a lower pixel */
    uint8_t px[2 * 4 * 3] = {255, 0, 0, 0, 0, 255, /* row 0 */ 255, 0, 0, 0, 0, 255, /* row 1 */
                             0, 255, 0, 255, 255, 255, 0, 255, 0, 255, 255, 255};
    ps_image img = {2, 4, px};
    ps_cell cells[2];
    ps_cells_from_image(&img, 2, 1, cells);
    CHECK(cells[0].fg[0] == 255 && cells[0].fg[1] == 0 && cells[0].bg[1] == 255 && cells[0].bg[0] == 0);
    CHECK(cells[1].fg[2] == 255 && cells[1].bg[0] == 255 && cells[1].bg[1] == 255);
    size_t len;
    char *t = ps_cells_encode(cells, 2, 1, PS_TERM_TRUECOLOR, &len);
    const char *want = "\033[38;2;255;0;0m\033[48;2;0;255;0m\xe2\x96\x80\033[38;2;0;0;255m\033[48;2;255;255;255m"
                       "\xe2\x96\x80\033[0m\n";
    CHECK(t && strcmp(t, want) == 0 && len == strlen(want));
    free(t);
    t = ps_cells_encode(cells, 2, 1, PS_TERM_256, &len);
    CHECK(t && strcmp(t, "\033[38;5;196m\033[48;5;46m\xe2\x96\x80\033[38;5;21m\033[48;5;231m\xe2\x96\x80\033[0m\n") == 0);
    free(t);
    t = ps_cells_encode(cells, 2, 1, PS_TERM_8, &len);
    CHECK(t && strcmp(t, "\033[31m\033[42m\xe2\x96\x80\033[34m\033[47m\xe2\x96\x80\033[0m\n") == 0);
    free(t);
    /* muted palette colours keep their hue in 16 colours instead of turning grey */
    ps_cell muted[3] = {{{0x44, 0x77, 0xAA}, {0xEE, 0x66, 0x77}}, {{0x22, 0x88, 0x33}, {0xCC, 0xBB, 0x44}},
                        {{0x22, 0x24, 0x2A}, {0xC8, 0xCC, 0xD2}}};
    t = ps_cells_encode(muted, 3, 1, PS_TERM_16, &len);
    CHECK(t && strcmp(t, "\033[94m\033[101m\xe2\x96\x80\033[32m\033[103m\xe2\x96\x80\033[30m\033[47m\xe2\x96\x80\033[0m\n") == 0);
    if (t && strcmp(t, "\033[94m\033[101m\xe2\x96\x80\033[32m\033[103m\xe2\x96\x80\033[30m\033[47m\xe2\x96\x80\033[0m\n"))
        for (char *q = t; *q; q++)
            fprintf(stderr, "%c", *q == 27 ? 'E' : *q);
    free(t);
    t = ps_cells_encode(cells, 2, 1, PS_TERM_MONO, &len);
    CHECK(t && strlen(t) == 3 && t[0] != ' ' && t[1] != ' ' && t[2] == '\n' && t[1] > t[0] - 100);
    free(t);
    CHECK(ps_term_mode_parse("256") == PS_TERM_256 && ps_term_mode_parse("bogus") == -1);
    if (ps_term_have_chafa()) { /* sixel starts with DCS, kitty with APC G, symbols carry colour codes */
        uint8_t big[16 * 16 * 3];
        for (int i = 0; i < 16 * 16 * 3; i++)
            big[i] = (uint8_t)(i * 7);
        ps_image bi = {16, 16, big};
        t = ps_term_chafa(&bi, 4, 2, PS_TERM_SIXEL, &len);
        CHECK(t && strncmp(t, "\033P", 2) == 0);
        free(t);
        t = ps_term_chafa(&bi, 4, 2, PS_TERM_KITTY, &len);
        CHECK(t && strncmp(t, "\033_G", 3) == 0);
        free(t);
        t = ps_term_chafa(&bi, 4, 2, PS_TERM_CHAFA, &len);
        CHECK(t && strstr(t, "\033[") != NULL);
        free(t);
    } else {
        printf("  (built without libchafa: chafa modes not tested)\n");
    }
    setenv("NO_COLOR", "1", 1);
    CHECK(ps_term_mode_detect() == PS_TERM_MONO);
    unsetenv("NO_COLOR");
    setenv("COLORTERM", "truecolor", 1);
    CHECK(ps_term_mode_detect() == PS_TERM_TRUECOLOR);
    unsetenv("COLORTERM");
    setenv("TERM", "xterm-256color", 1);
    CHECK(ps_term_mode_detect() == PS_TERM_256);
    setenv("TERM", "vt100", 1);
    CHECK(ps_term_mode_detect() == PS_TERM_16);
}

int main(void)
{
    RUN(coverage_exact);
    RUN(no_cracks);
    RUN(depth_order);
    RUN(colours_on_faces);
    RUN(region_borders);
    RUN(png_round_trip_and_golden);
    RUN(terminal_cells);
    TEST_END();
}
