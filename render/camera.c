/* camera.c — the bounding sphere is the vertex centroid's farthest-vertex sphere (cheap and stable); a 30°
 * field of view with the eye at the distance where the sphere just fits. */
#include "camera.h"
#include "../core/vec3.h"

#include <math.h>

void ps_camera_fit(const ps_mesh *m, const ps_view *v, int w, int h, ps_camera *c)
{
    double lo[3], hi[3], ctr[3], r = 0;
    ps_mesh_bbox(m, lo, hi);
    for (int k = 0; k < 3; k++)
        ctr[k] = 0.5 * (lo[k] + hi[k]);
    for (size_t i = 0; i < m->nv; i++) {
        double d = v3_dist(m->v + 3 * i, ctr);
        r = d > r ? d : r;
    }
    if (r <= 0)
        r = 1;
    double az = v->azimuth * M_PI / 180, el = v->elevation * M_PI / 180, zoom = v->zoom > 0 ? v->zoom : 1;
    double half = 15 * M_PI / 180;
    double dist = r / sin(half);
    /* the camera stands opposite its viewing direction */
    double dir[3] = {sin(az) * cos(el), cos(az) * cos(el), -sin(el)}; /* forward */
    for (int k = 0; k < 3; k++) {
        c->fwd[k] = dir[k];
        c->eye[k] = ctr[k] - dist * dir[k];
    }
    double worldup[3] = {0, 0, 1};
    if (fabs(dir[2]) > 0.999) { /* looking straight down or up: the horizontal view direction becomes the screen's up */
        worldup[0] = sin(az), worldup[1] = cos(az), worldup[2] = 0;
        if (dir[2] > 0)
            worldup[0] = -worldup[0], worldup[1] = -worldup[1];
    }
    v3_cross(c->fwd, worldup, c->right);
    v3_normalize(c->right);
    v3_cross(c->right, c->fwd, c->up);
    int side = w < h ? w : h;
    c->focal = zoom * 0.5 * side / tan(half);
    c->cx = 0.5 * w, c->cy = 0.5 * h;
    c->near = fmax(dist - 1.01 * r, 1e-3 * r);
    c->far = dist + 1.01 * r;
}

int ps_camera_project(const ps_camera *c, const double p[3], double xy[2], float *depth)
{
    double d[3];
    v3_sub(p, c->eye, d);
    double z = v3_dot(d, c->fwd);
    if (z < c->near * 0.999)
        return 0;
    xy[0] = c->cx + c->focal * v3_dot(d, c->right) / z;
    xy[1] = c->cy - c->focal * v3_dot(d, c->up) / z;
    /* depth as the perspective-correct (affine in screen space) 1/z mapping of [near, far] to [0, 1] */
    *depth = (float)((1.0 / c->near - 1.0 / z) / (1.0 / c->near - 1.0 / c->far));
    return 1;
}
