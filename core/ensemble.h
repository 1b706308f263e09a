/* ensemble.h — a model's ensemble grown by another model's networks: the cross-validation folds' networks,
 * trained for tuning the clean-up, kept for segmenting (bagging at no training cost). Both models must give
 * the same labels from the same inputs; the adopted networks' probabilities are averaged with the rest. */
#ifndef PS_ENSEMBLE_H
#define PS_ENSEMBLE_H

#include "segmenter.h"

/* Moves every network of `from` to the end of m's ensemble (m->params.nets grows by from's); from keeps its
 * parameters and no network (ps_model_free it). Errors: PS_EUSAGE when the label counts or the networks'
 * layer sizes differ, or the ensemble would pass PS_MAX_NETS; m and from are then unchanged. */
int ps_model_adopt(ps_model *m, ps_model *from, ps_error *err);

#endif
