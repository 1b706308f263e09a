/* render.c — one pass rasterizes triangle ids and depth at the supersampled size; then each output pixel
 * is shaded from the id buffer (deferred): once per distinct triangle among its samples, as multisampling
 * does, with borders found per sample. The cost follows the output size, not the overdraw or the samples,
 * and no supersampled colour buffer exists. */
#include "render.h"
#include "../core/vec3.h"
#include "palette.h"
#include "raster.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ps_renderer {
    const ps_mesh *m;
    double *fn, *vn;  /* face and vertex normals of m */
    double *scr;      /* 2*nv screen positions for the current view */
    float *dep;       /* nv depths */
    unsigned char *ok; /* nv: in front of the near plane */
    size_t vcap, tcap;
    ps_fb fb;
};

void ps_render_opts_default(ps_render_opts *o)
{
    o->width = 512, o->height = 512;
    o->view = (ps_view){30, 20, 1};
    o->ssaa = 2;
    o->smooth = 1;
    o->borders = 1;
    o->highlight = -1;
    o->region = NULL;
    o->sheet = 0;
}

uint32_t *ps_tri_labels(const ps_mesh *m, const uint32_t *face_labels)
{
    uint32_t *tl = malloc((m->nt + 1) * sizeof *tl);
    for (size_t t = 0; tl && t < m->nt; t++)
        tl[t] = face_labels ? face_labels[m->tri_face[t]] : PS_UNLABELED;
    return tl;
}

void ps_image_free(ps_image *img)
{
    free(img->rgb);
    img->rgb = NULL;
    img->w = img->h = 0;
}

ps_renderer *ps_renderer_new(void) { return calloc(1, sizeof(ps_renderer)); }

void ps_renderer_free(ps_renderer *r)
{
    if (!r)
        return;
    free(r->fn), free(r->vn), free(r->scr), free(r->dep), free(r->ok);
    ps_fb_free(&r->fb);
    free(r);
}

int ps_renderer_set_mesh(ps_renderer *r, const ps_mesh *m, ps_error *err)
{
    if (m->nt == 0)
        return ps_fail(err, PS_EINPUT, "the mesh has no faces to render");
    if (m->nv > r->vcap) {
        free(r->vn), free(r->scr), free(r->dep), free(r->ok);
        r->vn = malloc(3 * m->nv * sizeof *r->vn);
        r->scr = malloc(2 * m->nv * sizeof *r->scr);
        r->dep = malloc(m->nv * sizeof *r->dep);
        r->ok = malloc(m->nv);
        r->vcap = m->nv;
    }
    if (m->nt > r->tcap) {
        free(r->fn);
        r->fn = malloc(3 * m->nt * sizeof *r->fn);
        r->tcap = m->nt;
    }
    if (!r->vn || !r->scr || !r->dep || !r->ok || !r->fn) {
        r->vcap = r->tcap = 0;
        r->m = NULL;
        return ps_fail(err, PS_EFAIL, "out of memory for a mesh of %zu faces", m->nt);
    }
    memset(r->vn, 0, 3 * m->nv * sizeof *r->vn);
    for (size_t t = 0; t < m->nt; t++) {
        const uint32_t *tv = m->tri + 3 * t;
        double a[3], b[3], n[3];
        v3_sub(m->v + 3 * (size_t)tv[1], m->v + 3 * (size_t)tv[0], a);
        v3_sub(m->v + 3 * (size_t)tv[2], m->v + 3 * (size_t)tv[0], b);
        v3_cross(a, b, n); /* |n| = 2 area: area-weighted vertex normals for free */
        for (int c = 0; c < 3; c++)
            for (int k = 0; k < 3; k++)
                r->vn[3 * (size_t)tv[c] + k] += n[k];
        v3_normalize(n);
        memcpy(r->fn + 3 * t, n, sizeof n);
    }
    for (size_t i = 0; i < m->nv; i++)
        v3_normalize(r->vn + 3 * i);
    r->m = m;
    return PS_OK;
}

typedef struct view_ctx {
    const ps_renderer *r;
    const uint32_t *label;
    const ps_render_opts *o;
    ps_camera cam;
    double light[3];
} view_ctx;

static inline uint32_t label_of(const view_ctx *v, uint32_t t) { return v->label ? v->label[t] : PS_UNLABELED; }

/* The lit colour of triangle t at supersampled screen point (sx, sy). */
static void shade(const view_ctx *v, uint32_t t, double sx, double sy, float out[3])
{
    const ps_renderer *r = v->r;
    const ps_mesh *m = r->m;
    const uint32_t *tv = m->tri + 3 * (size_t)t;
    double nrm[3];
    memcpy(nrm, r->fn + 3 * (size_t)t, sizeof nrm);
    if (v->o->smooth) {
        const double *p0 = r->scr + 2 * (size_t)tv[0], *p1 = r->scr + 2 * (size_t)tv[1], *p2 = r->scr + 2 * (size_t)tv[2];
        double area = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
        if (area != 0) {
            double b1 = ((sx - p0[0]) * (p2[1] - p0[1]) - (sy - p0[1]) * (p2[0] - p0[0])) / area;
            double b2 = ((p1[0] - p0[0]) * (sy - p0[1]) - (p1[1] - p0[1]) * (sx - p0[0])) / area;
            b1 = b1 < 0 ? 0 : b1 > 1 ? 1 : b1, b2 = b2 < 0 ? 0 : b2 > 1 - b1 ? 1 - b1 : b2;
            double b0 = 1 - b1 - b2, s[3];
            for (int k = 0; k < 3; k++)
                s[k] = b0 * r->vn[3 * (size_t)tv[0] + k] + b1 * r->vn[3 * (size_t)tv[1] + k] + b2 * r->vn[3 * (size_t)tv[2] + k];
            if (v3_normalize(s) > 0)
                memcpy(nrm, s, sizeof s);
        }
    }
    /* a back face (seen through a hole of an open mesh) is lit from its own side, a little darker */
    double tint = 1.0;
    if (v3_dot(r->fn + 3 * (size_t)t, v->cam.fwd) > 0) {
        nrm[0] = -nrm[0], nrm[1] = -nrm[1], nrm[2] = -nrm[2];
        tint = 0.7;
    }
    double lam = v3_dot(nrm, v->light);
    double k = tint * (0.30 + 0.70 * (lam > 0 ? lam : 0));
    uint8_t c[3];
    uint32_t lab = label_of(v, t);
    ps_palette_rgb(lab, c);
    double fade = v->o->highlight >= 0 && (int64_t)lab != v->o->highlight ? 0.75 : 0.0;
    for (int i = 0; i < 3; i++)
        out[i] = (float)((c[i] * (1 - fade) + 200.0 * fade) * k);
}

/* 0: inside a region; 1: next to another label; 2: next to background or across a depth jump. Supersampled,
 * both sides of a border within one sample count (about one output pixel in all); not supersampled, only
 * the right and lower neighbours (a one-pixel line). */
static int edge_at(const view_ctx *v, const ps_fb *fb, int x, int y)
{
    static const int nb[8][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
    int n = v->o->ssaa > 1 ? 8 : 2, edge = 0;
    size_t p = (size_t)y * (size_t)fb->w + (size_t)x;
    uint32_t lab = label_of(v, fb->id[p]);
    for (int k = 0; k < n; k++) {
        int xx = x + nb[k][0], yy = y + nb[k][1];
        if (xx < 0 || yy < 0 || xx >= fb->w || yy >= fb->h)
            continue;
        size_t q = (size_t)yy * (size_t)fb->w + (size_t)xx;
        uint32_t u = fb->id[q];
        if (u == PS_NO_TRI || fabsf(fb->depth[q] - fb->depth[p]) > 0.02f)
            return 2;
        if (label_of(v, u) != lab || (v->o->region && v->o->region[u] != v->o->region[fb->id[p]]))
            edge = 1;
    }
    return edge;
}

static void draw_view(ps_renderer *r, const uint32_t *label, const ps_render_opts *o, const ps_view *vw, int ow, int oh,
                      ps_image *img, int ox, int oy)
{
    const ps_mesh *m = r->m;
    int s = o->ssaa, W = ow * s, H = oh * s;
    view_ctx v;
    memset(&v, 0, sizeof v);
    v.r = r, v.label = label, v.o = o;
    ps_camera_fit(m, vw, W, H, &v.cam);
    for (int k = 0; k < 3; k++) /* soft headlight: from the camera, a little above and to the left */
        v.light[k] = -v.cam.fwd[k] + 0.35 * v.cam.up[k] - 0.25 * v.cam.right[k];
    v3_normalize(v.light);
    ps_fb *fb = &r->fb;
    for (size_t i = 0; i < m->nv; i++)
        r->ok[i] = (unsigned char)ps_camera_project(&v.cam, m->v + 3 * i, r->scr + 2 * i, r->dep + i);
    for (size_t t = 0; t < m->nt; t++) {
        const uint32_t *tv = m->tri + 3 * t;
        if (!r->ok[tv[0]] || !r->ok[tv[1]] || !r->ok[tv[2]])
            continue; /* only when zoomed in past the near plane */
        double xy[3][2];
        float z[3];
        for (int k = 0; k < 3; k++) {
            xy[k][0] = r->scr[2 * (size_t)tv[k]], xy[k][1] = r->scr[2 * (size_t)tv[k] + 1];
            z[k] = r->dep[tv[k]];
        }
        ps_raster_triangle(fb, xy, z, (uint32_t)t);
    }
    uint8_t bg[3];
    ps_palette_background(bg);
    float inv = 1.0f / (float)(s * s);
    uint32_t ids[16];
    float cols[16][3];
    for (int y = 0; y < oh; y++)
        for (int x = 0; x < ow; x++) {
            float acc[3] = {0, 0, 0};
            int nid = 0;
            for (int j = 0; j < s; j++)
                for (int i = 0; i < s; i++) {
                    int sx = x * s + i, sy = y * s + j;
                    uint32_t t = fb->id[(size_t)sy * (size_t)W + (size_t)sx];
                    if (t == PS_NO_TRI) {
                        acc[0] += bg[0], acc[1] += bg[1], acc[2] += bg[2];
                        continue;
                    }
                    int k = 0;
                    while (k < nid && ids[k] != t)
                        k++;
                    if (k == nid) { /* first sample of this triangle in the pixel: shade at the pixel centre */
                        ids[nid++] = t;
                        shade(&v, t, (x + 0.5) * s, (y + 0.5) * s, cols[k]);
                    }
                    float f = 1.0f;
                    if (o->borders) {
                        int e = edge_at(&v, fb, sx, sy);
                        f = e == 1 ? 0.25f : e == 2 ? 0.45f : 1.0f;
                    }
                    acc[0] += f * cols[k][0], acc[1] += f * cols[k][1], acc[2] += f * cols[k][2];
                }
            uint8_t *out = img->rgb + 3 * ((size_t)(oy + y) * (size_t)img->w + (size_t)(ox + x));
            for (int k = 0; k < 3; k++) {
                float c = acc[k] * inv + 0.5f;
                out[k] = (uint8_t)(c > 255 ? 255 : c);
            }
        }
}

static int check_opts(const ps_render_opts *o, ps_error *err)
{
    if (o->width < 1 || o->height < 1 || o->width > PS_RENDER_MAX_SIDE || o->height > PS_RENDER_MAX_SIDE ||
        (uint64_t)o->width * (uint64_t)o->height > PS_RENDER_MAX_PIXELS)
        return ps_fail(err, PS_EUSAGE, "image size %dx%d is outside 1x1 .. %dx%d (and %u Mpixels)", o->width, o->height,
                       PS_RENDER_MAX_SIDE, PS_RENDER_MAX_SIDE, PS_RENDER_MAX_PIXELS >> 20);
    if (o->ssaa < 1 || o->ssaa > 4)
        return ps_fail(err, PS_EUSAGE, "supersampling must be 1..4 (got %d)", o->ssaa);
    return PS_OK;
}

int ps_renderer_draw(ps_renderer *r, const uint32_t *label, const ps_render_opts *o, ps_image *img, ps_error *err)
{
    int rc = check_opts(o, err);
    if (rc)
        return rc;
    if (!r->m)
        return ps_fail(err, PS_EUSAGE, "no mesh to render");
    int sheet = o->sheet ? 2 : 1, vw = o->width / sheet, vh = o->height / sheet;
    if (vw < 1 || vh < 1)
        return ps_fail(err, PS_EUSAGE, "image size %dx%d is too small for a 2x2 sheet", o->width, o->height);
    if (!img->rgb || img->w != o->width || img->h != o->height) {
        free(img->rgb);
        img->rgb = malloc(3 * (size_t)o->width * (size_t)o->height);
        img->w = img->rgb ? o->width : 0, img->h = img->rgb ? o->height : 0;
        if (!img->rgb)
            return ps_fail(err, PS_EFAIL, "out of memory for a %dx%d image", o->width, o->height);
    }
    uint8_t bg[3];
    ps_palette_background(bg);
    if (sheet > 1) /* odd sizes leave a seam between the views */
        for (size_t p = 0; p < (size_t)img->w * (size_t)img->h; p++)
            memcpy(img->rgb + 3 * p, bg, 3);
    /* front, side, top, three-quarter */
    ps_view views[4] = {{0, 0, o->view.zoom}, {90, 0, o->view.zoom}, {0, 90, o->view.zoom}, {35, 25, o->view.zoom}};
    for (int k = 0; k < sheet * sheet; k++) {
        if (ps_fb_resize(&r->fb, vw * o->ssaa, vh * o->ssaa) != 0)
            return ps_fail(err, PS_EFAIL, "out of memory for a %dx%d framebuffer", vw * o->ssaa, vh * o->ssaa);
        draw_view(r, label, o, sheet == 1 ? &o->view : &views[k], vw, vh, img, (k % 2) * vw, (k / 2) * vh);
    }
    return PS_OK;
}

int ps_render(const ps_mesh *m, const uint32_t *tri_label, const ps_render_opts *o, ps_image *img, ps_error *err)
{
    memset(img, 0, sizeof *img);
    int rc = check_opts(o, err);
    if (rc)
        return rc;
    ps_renderer *r = ps_renderer_new();
    if (!r)
        return ps_fail(err, PS_EFAIL, "out of memory");
    rc = ps_renderer_set_mesh(r, m, err);
    if (!rc)
        rc = ps_renderer_draw(r, tri_label, o, img, err);
    ps_renderer_free(r);
    if (rc)
        ps_image_free(img);
    return rc;
}
