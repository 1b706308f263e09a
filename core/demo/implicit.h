/* implicit.h — signed-distance primitives (ellipsoids, tapered capsules) and their smooth union: the
 * implicit creatures of the demo category. Negative inside; the union is C1 so parts blend. */
#ifndef PS_IMPLICIT_H
#define PS_IMPLICIT_H

#include <stddef.h>

typedef enum ps_prim_kind { PS_PRIM_ELLIPSOID, PS_PRIM_CAPSULE } ps_prim_kind;

typedef struct ps_prim {
    ps_prim_kind kind;
    double a[3];  /* ellipsoid centre, or capsule start */
    double b[3];  /* ellipsoid radii, or capsule end */
    double r0, r1; /* capsule radius at start and end */
    int segment;  /* part instance (a leg, the head, ...) the primitive belongs to */
} ps_prim;

typedef struct ps_implicit {
    const ps_prim *prim;
    size_t n;
    double blend; /* smooth-union radius k of the polynomial smooth minimum */
} ps_implicit;

/* Approximate signed distance of one primitive at p. */
double ps_prim_eval(const ps_prim *q, const double p[3]);

/* Smooth union of all primitives at p. */
double ps_implicit_eval(const ps_implicit *f, const double p[3]);

/* The primitive nearest p (smallest signed distance). */
size_t ps_implicit_nearest(const ps_implicit *f, const double p[3]);

#endif
