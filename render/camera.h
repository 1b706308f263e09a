/* camera.h — a perspective camera fitted to a mesh's bounding sphere: azimuth about the up axis (+z, the
 * PSB convention), elevation above the horizon, zoom. Maps world points to screen pixels and depth. */
#ifndef PS_CAMERA_H
#define PS_CAMERA_H

#include "../core/mesh.h"

typedef struct ps_view {
    double azimuth;   /* degrees; 0 looks along +y (the camera stands on -y) */
    double elevation; /* degrees; 90 looks straight down */
    double zoom;      /* 1 fits the bounding sphere in the smaller image side */
} ps_view;

typedef struct ps_camera {
    double eye[3], right[3], up[3], fwd[3];
    double focal;    /* pixels per unit of tan(angle) */
    double cx, cy;   /* image centre in pixels */
    double near, far;
} ps_camera;

/* Fits a camera to m seen from v in a w x h image. */
void ps_camera_fit(const ps_mesh *m, const ps_view *v, int w, int h, ps_camera *c);

/* Projects p: screen x, y (pixels) and depth in [0, 1] for points between near and far. Returns 0 for points
 * behind the near plane. */
int ps_camera_project(const ps_camera *c, const double p[3], double xy[2], float *depth);

#endif
