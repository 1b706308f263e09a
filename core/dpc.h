/* dpc.h — density peaks clustering (Rodriguez & Laio 2014; the paper's eqs. 1-3): local density rho and
 * distance delta to the nearest denser point give the decision graph; centres are picked by a box
 * [rho >= rho0] x [delta >= delta0] (the workstation's, anchored top right), a list, or automatically;
 * points follow their nearest denser neighbour to a centre; soft probabilities per point and cluster. */
#ifndef PS_DPC_H
#define PS_DPC_H

#include <stddef.h>
#include <stdint.h>

#include "ps_error.h"

typedef enum ps_dpc_kernel { PS_DPC_CUTOFF = 0, PS_DPC_GAUSSIAN } ps_dpc_kernel;

typedef struct ps_dpc_params {
    ps_dpc_kernel kernel;
    double neighbour_rate; /* d_c: the distance within which the average point has this share of all points */
    int threads;
} ps_dpc_params;

void ps_dpc_params_default(ps_dpc_params *p); /* cutoff, 2 %, 1 thread */

typedef struct ps_dpc {
    size_t n, dim;
    double dc;
    int threads;   /* what ps_dpc_compute was given; ps_dpc_soft runs on as many */
    double *rho;   /* n. Cutoff: neighbours within d_c (the paper's integer count) plus the Gaussian density
                    * scaled below 1, which only breaks ties. Gaussian: sum of exp(-(d/dc)^2). */
    double *delta; /* n: distance to the nearest denser point; the densest point gets its largest distance */
    uint32_t *nh;  /* n: that nearest denser point; UINT32_MAX for the densest */
    uint32_t *order; /* n: points by decreasing density (ties by index): the order labels propagate in */
} ps_dpc;

/* Decision graph of n points of dimension dim (row-major x). rho by brute force, each pair once (pairs of
 * tiles of points), O(n^2 dim); the nearest denser point by a ring search over a grid of the first three
 * coordinates, identical to brute force (ties to the lower index). Parallel, results independent of the
 * thread count.
 * Errors: PS_EUSAGE for n < 2 or a bad rate, PS_EFAIL when out of memory. */
int ps_dpc_compute(const double *x, size_t n, size_t dim, const ps_dpc_params *p, ps_dpc *out, ps_error *err);
void ps_dpc_free(ps_dpc *d);

/* Centres in the box rho >= rho0 and delta >= delta0, by decreasing gamma = rho * delta; returns their
 * count (at most cap written). The densest point is always a centre when the box is not empty. */
size_t ps_dpc_centers_box(const ps_dpc *d, double rho0, double delta0, uint32_t *centers, size_t cap);

/* Automatic centres: the largest gap in gamma = (rho / max rho) * (delta / max delta) sorted decreasingly,
 * among the first kmax values (at least 2 centres). Returns their count. */
size_t ps_dpc_centers_auto(const ps_dpc *d, size_t kmax, uint32_t *centers, size_t cap);

/* Hard labels: centre c gets label c's index in centers; every other point its nearest denser neighbour's.
 * The densest point must be among the centres (else PS_EUSAGE). */
int ps_dpc_assign(const ps_dpc *d, const uint32_t *centers, size_t k, uint32_t *label, ps_error *err);

/* Soft probabilities P[n*k]: P[i][l] proportional to exp(-D(i,l)^2 / (2 sigma^2)) with D(i,l) the distance
 * from i to the nearest point labelled l, sigma = d_c; rows sum to 1. Rows are independent: parallel on
 * d->threads, the same numbers for any count. */
int ps_dpc_soft(const ps_dpc *d, const double *x, const uint32_t *label, size_t k, double *P, ps_error *err);
/* The same for rows r0..r1-1 only, into P[(r1-r0)*k] (one shape's patches of a joint graph: the same
 * numbers as the full computation, at a fraction of its cost). */
int ps_dpc_soft_rows(const ps_dpc *d, const double *x, const uint32_t *label, size_t k, size_t r0, size_t r1,
                     double *P, ps_error *err);

/* The nearest-point search ps_dpc_soft_rows builds for a labelling (one kd-tree per label, kdtree.h), kept
 * for many calls on the same d, x, label and k: the same rows, without rebuilding it each call. */
typedef struct ps_dpc_soft_index {
    struct ps_kdtree *tree; /* k of them */
    size_t k;
} ps_dpc_soft_index;
int ps_dpc_soft_index_build(const ps_dpc *d, const double *x, const uint32_t *label, size_t k, ps_dpc_soft_index *out,
                            ps_error *err);
void ps_dpc_soft_index_free(ps_dpc_soft_index *ix);
/* ps_dpc_soft_rows through ix (NULL: as ps_dpc_soft_rows). */
int ps_dpc_soft_rows_ix(const ps_dpc *d, const double *x, const uint32_t *label, size_t k,
                        const ps_dpc_soft_index *ix, size_t r0, size_t r1, double *P, ps_error *err);

/* Cluster rows Pc[n*kc] folded onto labels: cluster c counts for label map[c], each label takes the largest
 * weight among its clusters (the nearest of its points, as in ps_dpc_soft), rows renormalised into
 * P[n*k]. A point's own cluster weighs most in its row, so its own label stays its most probable however
 * many clusters share another label; a sum would let a small cluster's points lose their label to it. */
void ps_dpc_fold(const double *Pc, size_t n, size_t kc, const uint32_t *map, size_t k, double *P);

#endif
