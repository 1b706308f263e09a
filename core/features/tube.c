/* tube.c — see tube.h. No per-shape scale: the product is already size-free, and a fixed map keeps a tube a
 * tube on every shape of a category whatever else the shape has. */
#include "tube.h"

void ps_tube_normalize(const ps_shape *s, const ps_feature_params *p, double *vals)
{
    (void)p;
    for (size_t i = 0; i < s->mesh.nt; i++) {
        double x = (vals[i] + 1) / 3;
        vals[i] = x < 0 ? 0 : x > 1 ? 1 : x;
    }
}
