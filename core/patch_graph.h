/* patch_graph.h — a shape as the method sees it: patches (from the over-segmentation) with one feature
 * vector each, their areas, and the patch adjacency with border length and the dihedral smoothness cost
 * of cutting along that border (paper eq. 9). The unit every labelling step works on. */
#ifndef PS_PATCH_GRAPH_H
#define PS_PATCH_GRAPH_H

#include "shape.h"

typedef enum ps_patch_rep { PS_REP_CLOSEST_TO_MEAN = 0, PS_REP_AREA_MEAN } ps_patch_rep;

typedef struct ps_patch_graph {
    size_t np, dim;
    uint32_t *patch; /* nt: patch of each triangle */
    double *feat;    /* np*dim */
    double *ctx;     /* np*dim: the border-weighted mean feature of each patch's neighbours (its context) */
    double *area;    /* np, relative to the mean patch area (mean 1) */
    size_t ne;
    uint32_t *edge;  /* 2*ne patch pairs (lower id first) */
    double *border;  /* ne: border length relative to the mean border (mean 1) */
    double *smooth;  /* ne: length-weighted mean of -log(min(1, w theta / pi)) over the border's mesh edges,
                      * theta the turning angle, w = 1 concave, 0.1 convex: low where the border is a crease */
} ps_patch_graph;

/* The smoothness cost of one mesh edge with signed turning angle turn (> 0 convex). */
double ps_crease_cost(double turn);

/* Builds the patch graph from per-triangle features tri_feat[nt*dim]. */
int ps_patch_graph_build(const ps_shape *s, const double *tri_feat, size_t dim, size_t npatch, ps_patch_rep rep,
                         ps_patch_graph *g, ps_error *err);
/* The same from a given over-segmentation patch[nt] (ids 0..np-1, each patch connected); takes ownership of
 * patch (freed on failure too). Lets a cached over-segmentation skip METIS. */
int ps_patch_graph_from_patches(const ps_shape *s, const double *tri_feat, size_t dim, uint32_t *patch, size_t np,
                                ps_patch_rep rep, ps_patch_graph *g, ps_error *err);
void ps_patch_graph_free(ps_patch_graph *g);

#endif
