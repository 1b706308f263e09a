/* render.h — shaded, label-coloured previews of a mesh on the CPU: perspective camera, z-buffer, flat or
 * smooth Lambert shading with ambient and a soft headlight, back faces shaded (open meshes), thin dark
 * lines on label borders and silhouettes, one label highlighted, supersampling, a 2x2 multi-view sheet.
 * The same input always gives the same pixels (integer rasterization, no threads). */
#ifndef PS_RENDER_H
#define PS_RENDER_H

#include "../core/mesh.h"
#include "camera.h"
#include "image.h"

#define PS_RENDER_MAX_SIDE 16384
#define PS_RENDER_MAX_PIXELS (64u << 20) /* output pixels; supersampling multiplies the work, not this */

typedef struct ps_render_opts {
    int width, height; /* output size in pixels */
    ps_view view;
    int ssaa;          /* supersampling factor per axis, 1..4 (default 2) */
    int smooth;        /* 1: per-vertex normals; 0: flat per face */
    int borders;       /* 1: dark lines on label borders and silhouettes */
    int64_t highlight; /* label drawn in full colour while the others fade, or -1 */
    int sheet;         /* 1: front, side, top and three-quarter views in a 2x2 sheet */
    const uint32_t *region; /* per triangle, or NULL: borders also where it changes (labels colour, segments
                             * draw the lines: two pieces of one label) */
} ps_render_opts;

void ps_render_opts_default(ps_render_opts *o);

/* A renderer keeps its buffers and a mesh's normals between frames, so a live preview redrawn on every key
 * press pays neither allocation nor page faults: an opaque handle, one per thread. */
typedef struct ps_renderer ps_renderer;

ps_renderer *ps_renderer_new(void); /* NULL when out of memory */
void ps_renderer_free(ps_renderer *r);

/* The mesh to draw; its normals are computed here. m must stay alive and unchanged while it is drawn.
 * Errors: PS_EINPUT for a mesh without triangles, PS_EFAIL when out of memory. */
int ps_renderer_set_mesh(ps_renderer *r, const ps_mesh *m, ps_error *err);

/* Draws the current mesh (see ps_render for labels and errors). img->rgb is reused when it already holds
 * an image of the requested size, allocated otherwise. */
int ps_renderer_draw(ps_renderer *r, const uint32_t *tri_label, const ps_render_opts *o, ps_image *img, ps_error *err);

/* Per-triangle labels from per-file-face ones (face_labels NULL: all PS_UNLABELED), malloc'd; NULL when out
 * of memory. */
uint32_t *ps_tri_labels(const ps_mesh *m, const uint32_t *face_labels);

/* One-shot: renders m into *img (allocated here). tri_label: one label per triangle (PS_UNLABELED for none), or NULL
 * for an unlabelled grey surface. Errors: PS_EUSAGE for sizes outside 1..PS_RENDER_MAX_SIDE or more than
 * PS_RENDER_MAX_PIXELS, PS_EINPUT for a mesh without triangles, PS_EFAIL when out of memory. */
int ps_render(const ps_mesh *m, const uint32_t *tri_label, const ps_render_opts *o, ps_image *img, ps_error *err);

#endif
