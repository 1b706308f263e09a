/* merge_small.h — the small-segment clean-up: pieces under a share of the surface merge, smallest first,
 * into the neighbour they share the longest border with, unless that joins two large pieces of one label
 * into one segment. A segment graph built once can be merged at any number of thresholds, each in time
 * proportional to the segments, not to the mesh. */
#ifndef PS_MERGE_SMALL_H
#define PS_MERGE_SMALL_H

#include <stddef.h>
#include <stdint.h>

#include "ps_error.h"
#include "shape.h"

/* Pieces of at least this share of the surface (the clean-up tuner's largest threshold) are large: a small
 * piece does not take a label that would join two of them, since it is then the only border between two
 * parts (Chair 103's seat and back, BENCHMARKS.md); it takes its next longest border's label, or stays. */
#define PS_MERGE_APART_SHARE 0.02

typedef struct ps_seg_nb {
    uint32_t to;  /* the neighbouring segment */
    double len;   /* one crossing edge's length: a pair of segments has one entry per shared edge */
} ps_seg_nb;

/* Segments (connected components of equal label, ps_segments_from_labels's ids) with what the merge
 * reads: area, label, first triangle in mesh order (the tie-break), and border crossings in mesh order. */
typedef struct ps_seg_graph {
    size_t nf, ns;
    uint32_t *seg;      /* nf: file face -> segment */
    double *area;       /* ns */
    uint32_t *lab;      /* ns */
    uint32_t *first;    /* ns */
    uint32_t *nb_start; /* ns + 1: segment k's crossings are nb[nb_start[k] .. nb_start[k + 1]) */
    ps_seg_nb *nb;
} ps_seg_graph;

/* labels: one per file face. Errors: PS_EFAIL (memory). */
int ps_seg_graph_build(const ps_shape *s, const uint32_t *labels, ps_seg_graph *g, ps_error *err);
void ps_seg_graph_free(ps_seg_graph *g);

/* Merges at min_share of total_area; g is not changed. root[k] is the segment whose piece segment k ends
 * in (every piece is connected and differs in label from each neighbour, so the pieces are exactly the
 * segments of the merged labelling), lab[k] that piece's label. Errors: PS_EFAIL (memory). */
int ps_seg_graph_merge(const ps_seg_graph *g, double min_share, double total_area, uint32_t *root, uint32_t *lab,
                       ps_error *err);

/* The same at nl non-decreasing shares at once, for the cost of the highest: root[l * ns + k] is segment
 * k's piece at shares[l]; lab (or NULL) the pieces' labels at the last. Errors: PS_EUSAGE (decreasing
 * shares), PS_EFAIL (memory). */
int ps_seg_graph_merge_levels(const ps_seg_graph *g, const double *shares, size_t nl, double total_area, uint32_t *root,
                              uint32_t *lab, ps_error *err);

/* Both steps on a labelling of file faces, in place: connected pieces of equal label smaller than min_share
 * of the surface take the label of the neighbouring piece they share the longest border with, smallest
 * first, until none is left (a piece alone on its component stays), except where that label would join
 * two large pieces (PS_MERGE_APART_SHARE): then the longest border that does not, or none until the
 * pieces about it change. */
int ps_merge_small_segments(const ps_shape *s, uint32_t *labels, double min_share, ps_error *err);

#endif
