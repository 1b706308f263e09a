/* raster.h — the triangle rasterizer: screen-space triangles into a depth + triangle-id buffer (shading
 * happens afterwards, per pixel). Vertices snap to 1/256 pixel and edge functions are exact 64-bit integers
 * with the top-left fill rule, so a pixel whose centre lies on an edge shared by two triangles is drawn by
 * exactly one of them: no cracks, no double coverage, the same pixels on every machine. */
#ifndef PS_RASTER_H
#define PS_RASTER_H

#include <stddef.h>
#include <stdint.h>

#define PS_NO_TRI UINT32_MAX

typedef struct ps_fb {
    int w, h;
    float *depth; /* w*h, smaller is nearer; cleared to +inf */
    uint32_t *id; /* w*h triangle id, PS_NO_TRI where empty */
    size_t cap;   /* pixels allocated (>= w*h), so a framebuffer can be reused at other sizes */
} ps_fb;

int ps_fb_init(ps_fb *fb, int w, int h); /* 0 on success, -1 out of memory */
/* Resizes a framebuffer (keeping its memory when it is large enough) and clears it; 0 or -1. */
int ps_fb_resize(ps_fb *fb, int w, int h);
void ps_fb_clear(ps_fb *fb);
void ps_fb_free(ps_fb *fb);

/* Draws one triangle. xy: 3 screen points (x right, y down; pixel (i, j) covers [i, i+1) x [j, j+1), its
 * centre at (i + 0.5, j + 0.5)); z: depth at each vertex, interpolated linearly in screen space. Either
 * winding is drawn. A pixel takes the triangle if its depth is strictly smaller than what is there. */
void ps_raster_triangle(ps_fb *fb, const double xy[3][2], const float z[3], uint32_t id);

#endif
