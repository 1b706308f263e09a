/* tune_folds.h — a trained model finished as new shapes will need it: cross-validation folds segment each
 * training shape with networks that never saw it, the clean-up is tuned on those segmentations against a
 * reference (by default the labels training ended with), and the folds' networks may then join the ensemble. */
#ifndef PS_TUNE_FOLDS_H
#define PS_TUNE_FOLDS_H

#include "tune_cleanup.h"

/* Tunes m (trained by ps_train on sh[j->ns] and the final labels[j->n] it returned) as ps_tune_cleanup_by
 * does, `what` being PS_TUNE_* flags. With nfolds >= 2, shape s is segmented by fold s % nfolds of
 * ps_train_folds (fold_nets networks each, fold_epochs as there); with nfolds 0 by m's own networks.
 * ref[s] are the file-face labels shape s should get (any ids: segments are compared); a NULL ref, or a
 * NULL ref[s], stands for the shape's labels[] through m's face level as m stands on entry, the
 * segmentation training gave it. With `ensemble` the folds' networks then join m's (ps_model_adopt).
 * progress (may be NULL) is polled with step -1 while the folds' networks train (from worker threads, as
 * ps_train polls it), called with step 0 once they are trained (at once without folds), where a non-zero
 * return cancels (PS_EFAIL "cancelled"), and with step 1 once all is done (its return ignored: m is final
 * then); changed is 0. *score (may be NULL) gets the tuned mean 1 - RI. Deterministic for any
 * m->params.threads. Errors: PS_EUSAGE (nfolds 1 or more than the shapes or PS_MAX_FOLDS, fold_nets out of
 * range, an ensemble past PS_MAX_NETS), PS_EFAIL, those of ps_segment; m is unchanged on error. */
int ps_tune_folds(ps_model *m, const ps_prepared *sh, const ps_joint *j, const uint32_t *labels, size_t nfolds,
                  int fold_nets, int fold_epochs, const uint32_t *const *ref, int what, int ensemble,
                  ps_progress_fn progress, void *pctx, double *score, ps_error *err);

/* What `train` and the workstation do after ps_train when m->params.tune_folds is F >= 2 (nothing at 0):
 * ps_tune_folds with F folds of m's own network count, joins and the face-level smoothness tuned against
 * ref (painted segmentations where the user has them; NULL, or a NULL ref[s], for the labels training
 * ended with), and the folds' networks adopted (the benchmark's best configuration). progress and errors
 * as ps_tune_folds. */
int ps_train_tune(ps_model *m, const ps_prepared *sh, const ps_joint *j, const uint32_t *labels,
                  const uint32_t *const *ref, ps_progress_fn progress, void *pctx, ps_error *err);

#endif
