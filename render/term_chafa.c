/* term_chafa.c — the optional libchafa back end: chafa picks symbols (or emits sixel / kitty graphics) for
 * the same framebuffer. Built only when libchafa is found; otherwise the stubs below say "unavailable". */
#include "term.h"

#include <stdlib.h>
#include <string.h>

#ifdef PS_HAVE_CHAFA
#include <chafa.h>

int ps_term_have_chafa(void) { return 1; }

char *ps_term_chafa(const ps_image *img, int cols, int rows, ps_term_mode mode, size_t *len)
{
    ChafaSymbolMap *map = chafa_symbol_map_new();
    chafa_symbol_map_add_by_tags(map, CHAFA_SYMBOL_TAG_BLOCK | CHAFA_SYMBOL_TAG_BORDER | CHAFA_SYMBOL_TAG_SPACE);
    ChafaCanvasConfig *cfg = chafa_canvas_config_new();
    chafa_canvas_config_set_geometry(cfg, cols, rows);
    chafa_canvas_config_set_symbol_map(cfg, map);
    chafa_canvas_config_set_canvas_mode(cfg, CHAFA_CANVAS_MODE_TRUECOLOR);
    chafa_canvas_config_set_pixel_mode(cfg, mode == PS_TERM_SIXEL   ? CHAFA_PIXEL_MODE_SIXELS
                                            : mode == PS_TERM_KITTY ? CHAFA_PIXEL_MODE_KITTY
                                                                    : CHAFA_PIXEL_MODE_SYMBOLS);
    ChafaCanvas *canvas = chafa_canvas_new(cfg);
    /* chafa wants RGBA rows */
    unsigned char *rgba = malloc(4 * (size_t)img->w * (size_t)img->h + 4);
    char *out = NULL;
    if (rgba && canvas) {
        for (size_t i = 0; i < (size_t)img->w * (size_t)img->h; i++) {
            memcpy(rgba + 4 * i, img->rgb + 3 * i, 3);
            rgba[4 * i + 3] = 255;
        }
        chafa_canvas_draw_all_pixels(canvas, CHAFA_PIXEL_RGBA8_UNASSOCIATED, rgba, img->w, img->h, img->w * 4);
        extern char **environ;
        /* what the environment's terminal is known to support, completed with chafa's generic modern
         * sequences: the user asked for this mode explicitly, so it is emitted even if TERM does not say */
        ChafaTermDb *db = chafa_term_db_get_default();
        ChafaTermInfo *ti = chafa_term_db_detect(db, environ), *fb = chafa_term_db_get_fallback_info(db);
        chafa_term_info_supplement(ti, fb);
        chafa_term_info_unref(fb);
        GString *gs = chafa_canvas_print(canvas, ti);
        chafa_term_info_unref(ti);
        out = malloc(gs->len + 2);
        if (out) {
            memcpy(out, gs->str, gs->len);
            out[gs->len] = '\n';
            out[gs->len + 1] = 0;
            *len = gs->len + 1;
        }
        g_string_free(gs, TRUE);
    }
    free(rgba);
    if (canvas)
        chafa_canvas_unref(canvas);
    chafa_canvas_config_unref(cfg);
    chafa_symbol_map_unref(map);
    return out;
}
#else
int ps_term_have_chafa(void) { return 0; }

char *ps_term_chafa(const ps_image *img, int cols, int rows, ps_term_mode mode, size_t *len)
{
    (void)img, (void)cols, (void)rows, (void)mode, (void)len;
    return NULL;
}
#endif
