/* segment_penalty.h — a price per segment on a labelled MRF: whole segments (connected components whose
 * labels share a class) are relabelled to a neighbouring label while energy + sigma * segments goes down. */
#ifndef PS_SEGMENT_PENALTY_H
#define PS_SEGMENT_PENALTY_H

#include <stdint.h>

#include "alpha_expansion.h"
#include "ps_error.h"

/* Greedy descent on E(labels) + sigma * (number of segments), E the Potts energy of m: each step relabels
 * the one segment, to the one label of a class beside it, that lowers it most, until no step lowers it.
 * cls[k] maps a label to its class, a label < k (labels of one class form one segment, as joined labels
 * do; NULL: each label its own). sigma <= 0 leaves labels as they are. Each step costs O(n k + ne log ne);
 * there are fewer steps than segments. Deterministic: ties go to the lowest segment (by its lowest node),
 * then the lowest label. Errors: PS_EFAIL (memory; labels keep the steps taken, each of which lowered
 * the sum). */
int ps_segment_penalty(const ps_mrf *m, const uint32_t *cls, double sigma, uint32_t *labels, ps_error *err);

#endif
