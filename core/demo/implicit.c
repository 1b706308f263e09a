/* implicit.c — the ellipsoid distance is Quilez's first-order bound k0 (k0 - 1) / k1 (exact on spheres);
 * the capsule radius varies linearly along its axis. */
#include "implicit.h"
#include "../vec3.h"

#include <math.h>

double ps_prim_eval(const ps_prim *q, const double p[3])
{
    if (q->kind == PS_PRIM_ELLIPSOID) {
        double d[3], k0v[3], k1v[3];
        v3_sub(p, q->a, d);
        for (int i = 0; i < 3; i++) {
            k0v[i] = d[i] / q->b[i];
            k1v[i] = d[i] / (q->b[i] * q->b[i]);
        }
        double k0 = v3_norm(k0v), k1 = v3_norm(k1v);
        if (k1 < 1e-12)
            return -fmin(q->b[0], fmin(q->b[1], q->b[2]));
        return k0 * (k0 - 1.0) / k1;
    }
    double ab[3], ap[3];
    v3_sub(q->b, q->a, ab);
    v3_sub(p, q->a, ap);
    double l2 = v3_dot(ab, ab), h = l2 > 0 ? v3_dot(ap, ab) / l2 : 0.0;
    h = h < 0 ? 0 : h > 1 ? 1 : h;
    double c[3] = {q->a[0] + h * ab[0], q->a[1] + h * ab[1], q->a[2] + h * ab[2]};
    return v3_dist(p, c) - (q->r0 + h * (q->r1 - q->r0));
}

static double smin(double a, double b, double k)
{
    double h = fmax(k - fabs(a - b), 0.0) / k;
    return fmin(a, b) - h * h * k * 0.25;
}

double ps_implicit_eval(const ps_implicit *f, const double p[3])
{
    double d = ps_prim_eval(&f->prim[0], p);
    for (size_t i = 1; i < f->n; i++)
        d = smin(d, ps_prim_eval(&f->prim[i], p), f->blend);
    return d;
}

size_t ps_implicit_nearest(const ps_implicit *f, const double p[3])
{
    size_t best = 0;
    double bd = INFINITY;
    for (size_t i = 0; i < f->n; i++) {
        double d = ps_prim_eval(&f->prim[i], p);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}
