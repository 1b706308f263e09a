/* vec3.h — the few double-precision 3-vector operations the geometry code shares (header-only). */
#ifndef PS_VEC3_H
#define PS_VEC3_H

#include <math.h>

static inline void v3_sub(const double *a, const double *b, double *o)
{
    o[0] = a[0] - b[0];
    o[1] = a[1] - b[1];
    o[2] = a[2] - b[2];
}
static inline void v3_cross(const double *a, const double *b, double *o)
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x;
    o[1] = y;
    o[2] = z;
}
static inline double v3_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double v3_norm(const double *a) { return sqrt(v3_dot(a, a)); }
static inline double v3_dist(const double *a, const double *b)
{
    double d[3];
    v3_sub(a, b, d);
    return v3_norm(d);
}
/* Normalises in place; returns the old length (0 leaves the vector unchanged). */
static inline double v3_normalize(double *a)
{
    double n = v3_norm(a);
    if (n > 0) {
        a[0] /= n;
        a[1] /= n;
        a[2] /= n;
    }
    return n;
}
/* Angle between two vectors in [0, pi], robust near 0 and pi (atan2 of |a x b| and a.b). */
static inline double v3_angle(const double *a, const double *b)
{
    double c[3];
    v3_cross(a, b, c);
    return atan2(v3_norm(c), v3_dot(a, b));
}

#endif
