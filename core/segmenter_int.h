/* segmenter_int.h — what the method's stages (prepare, joint, train, segment, model) share inside core/ and
 * nobody else uses. The energy's unary terms are weighted by patch area and the pairwise terms by border
 * length (both relative to their means), so the balance of lambda and gamma does not depend on how finely a
 * mesh is tessellated or over-segmented. */
#ifndef PS_SEGMENTER_INT_H
#define PS_SEGMENTER_INT_H

#include "segmenter.h"

#include <math.h>
#include <string.h>

/* One row of the network's input: own features (a patch's or a face's), then the context of its patch. */
static inline void ps__net_input(const ps_patch_graph *g, int context, const double *own, size_t patch, double *in)
{
    size_t dim = g->dim;
    memcpy(in, own, dim * sizeof *in);
    if (context)
        memcpy(in + dim, g->ctx + patch * dim, dim * sizeof *in);
}

/* -log p, with p floored at 1e-6 so that a label the network rules out still costs a finite amount */
static inline double ps__nlog(double p) { return -log(p > 1e-6 ? p : 1e-6); }

/* alpha-expansion on one patch graph; unary[np*k] given, pairwise from the graph; then, with a price per
 * segment (seg_price > 0), segments that do not pay for themselves are relabelled. Segments of the model's
 * labels, not of joined ones (no classes): the price is tuned before the joins are chosen. */
int ps__patch_cut(const ps_patch_graph *g, const double *unary, size_t k, double lambda, double gamma, double sigma,
                  double seg_price, uint32_t *labels, ps_error *err);

#endif
