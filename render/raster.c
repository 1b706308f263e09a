/* raster.c — bounding box scan with incremental integer edge functions. The top-left rule is a bias of -1
 * on edges that are neither top nor left, applied to ">= 0" tests on exact integers. */
#include "raster.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SUB 256 /* sub-pixel steps */

int ps_fb_init(ps_fb *fb, int w, int h)
{
    memset(fb, 0, sizeof *fb);
    return ps_fb_resize(fb, w, h);
}

int ps_fb_resize(ps_fb *fb, int w, int h)
{
    size_t n = (size_t)w * (size_t)h;
    if (n > fb->cap) {
        free(fb->depth), free(fb->id);
        fb->depth = malloc(n * sizeof *fb->depth + 1);
        fb->id = malloc(n * sizeof *fb->id + 1);
        if (!fb->depth || !fb->id) {
            ps_fb_free(fb);
            return -1;
        }
        fb->cap = n;
    }
    fb->w = w, fb->h = h;
    ps_fb_clear(fb);
    return 0;
}

void ps_fb_clear(ps_fb *fb)
{
    size_t n = (size_t)fb->w * (size_t)fb->h;
    for (size_t i = 0; i < n; i++)
        fb->depth[i] = INFINITY;
    memset(fb->id, 0xFF, n * sizeof *fb->id);
}

void ps_fb_free(ps_fb *fb)
{
    free(fb->depth), free(fb->id);
    memset(fb, 0, sizeof *fb);
}

static int top_left(int64_t dx, int64_t dy) { return dy < 0 || (dy == 0 && dx > 0); }

void ps_raster_triangle(ps_fb *fb, const double xy[3][2], const float zin[3], uint32_t id)
{
    int64_t X[3], Y[3];
    for (int k = 0; k < 3; k++) {
        if (!(fabs(xy[k][0]) < 1e7 && fabs(xy[k][1]) < 1e7))
            return; /* behind the camera or absurdly far off screen: the caller clips by depth */
        X[k] = llround(xy[k][0] * SUB);
        Y[k] = llround(xy[k][1] * SUB);
    }
    float z[3] = {zin[0], zin[1], zin[2]};
    int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    if (area == 0)
        return;
    if (area < 0) { /* make the edge functions positive inside */
        int64_t t;
        t = X[1], X[1] = X[2], X[2] = t;
        t = Y[1], Y[1] = Y[2], Y[2] = t;
        float f = z[1];
        z[1] = z[2], z[2] = f;
        area = -area;
    }
    int64_t minx = X[0], maxx = X[0], miny = Y[0], maxy = Y[0];
    for (int k = 1; k < 3; k++) {
        minx = X[k] < minx ? X[k] : minx, maxx = X[k] > maxx ? X[k] : maxx;
        miny = Y[k] < miny ? Y[k] : miny, maxy = Y[k] > maxy ? Y[k] : maxy;
    }
    /* pixels whose centres (i*SUB + SUB/2) can lie in [min, max] */
    int64_t i0 = (minx - SUB / 2 + SUB - 1) / SUB, i1 = (maxx - SUB / 2) / SUB;
    int64_t j0 = (miny - SUB / 2 + SUB - 1) / SUB, j1 = (maxy - SUB / 2) / SUB;
    if (minx - SUB / 2 < 0)
        i0 = 0;
    if (miny - SUB / 2 < 0)
        j0 = 0;
    if (i1 >= fb->w)
        i1 = fb->w - 1;
    if (j1 >= fb->h)
        j1 = fb->h - 1;
    if (i0 > i1 || j0 > j1)
        return;
    /* edge k runs from vertex k+1 to k+2 and is 0 at vertex k's opposite side */
    int64_t A[3], B[3], C[3];
    for (int k = 0; k < 3; k++) {
        int a = (k + 1) % 3, b = (k + 2) % 3;
        int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
        /* E(p) = dx * (py - ya) - dy * (px - xa) */
        A[k] = -dy * SUB; /* step per pixel in x */
        B[k] = dx * SUB;  /* step per pixel in y */
        int64_t px = i0 * SUB + SUB / 2, py = j0 * SUB + SUB / 2;
        C[k] = dx * (py - Y[a]) - dy * (px - X[a]) + (top_left(dx, dy) ? 0 : -1);
    }
    float inv = 1.0f / (float)area;
    for (int64_t j = j0; j <= j1; j++) {
        int64_t e0 = C[0], e1 = C[1], e2 = C[2];
        float *drow = fb->depth + (size_t)j * (size_t)fb->w;
        for (int64_t i = i0; i <= i1; i++) {
            if ((e0 | e1 | e2) >= 0) {
                float w1 = (float)e1 * inv, w2 = (float)e2 * inv;
                float w0 = 1.0f - w1 - w2;
                float d = w0 * z[0] + w1 * z[1] + w2 * z[2];
                if (d < drow[i]) {
                    drow[i] = d;
                    fb->id[(size_t)j * (size_t)fb->w + (size_t)i] = id;
                }
            }
            e0 += A[0], e1 += A[1], e2 += A[2];
        }
        C[0] += B[0], C[1] += B[1], C[2] += B[2];
    }
}
