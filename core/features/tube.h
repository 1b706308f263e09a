/* tube.h — how round a part's cross-section is for its thickness: the mean curvature over a disc times the
 * SDF. Dimensionless and the same at any size: about 1 on a tube (H = 1/2r, SDF ~ 2r), 0 on a slab's face,
 * more on a cap, below 0 in a concave crease; what tells a forearm from the palm it is as thick as. */
#ifndef PS_TUBE_H
#define PS_TUBE_H

#include "features.h"

/* Raw values are the product the descriptor table forms: the mean curvature (gc.h,
 * ps_mean_curvature_compute, over the GC's discs) times the raw SDF. This maps them to [0, 1] as
 * (x + 1) / 3 clamped, the same for every shape, so 1/3 is flat, 2/3 a tube and 1 a ball or more. */
void ps_tube_normalize(const ps_shape *s, const ps_feature_params *p, double *vals);

#endif
