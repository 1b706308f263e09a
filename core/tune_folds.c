/* tune_folds.c — the clean-up tuned on the folds' segmentations of the training shapes, then the folds'
 * networks adopted: bagging at no further training cost. */
#include "tune_folds.h"

#include "ensemble.h"

#include <stdlib.h>
#include <string.h>

int ps_tune_folds(ps_model *m, const ps_prepared *sh, const ps_joint *j, const uint32_t *labels, size_t nfolds,
                  int fold_nets, int fold_epochs, const uint32_t *const *ref, int what, int ensemble,
                  ps_progress_fn progress, void *pctx, double *score, ps_error *err)
{
    size_t ns = j->ns;
    if (nfolds == 1 || nfolds > ns || nfolds > PS_MAX_FOLDS)
        return ps_fail(err, PS_EUSAGE, "folds: %zu folds of %zu shapes (2 to %d, or 0 for none)", nfolds, ns, PS_MAX_FOLDS);
    /* checked before anything is trained, so the adoption below cannot fail half way */
    if (ensemble && nfolds && m->params.nets + (long)nfolds * fold_nets > PS_MAX_NETS)
        return ps_fail(err, PS_EUSAGE, "an ensemble of %d networks and %zu folds of %d (at most %d in all)", m->params.nets,
                       nfolds, fold_nets, PS_MAX_NETS);
    ps_model folds[PS_MAX_FOLDS];
    const ps_model **by = NULL;
    /* the reference where none is given: the training's own segmentation of the shape */
    uint32_t **own = calloc(ns, sizeof *own);
    const uint32_t **use = calloc(ns, sizeof *use);
    int rc = own && use ? PS_OK : ps_fail(err, PS_EFAIL, "out of memory");
    for (size_t s = 0; rc == PS_OK && s < ns; s++) {
        if ((use[s] = ref ? ref[s] : NULL))
            continue;
        if (!(own[s] = malloc((sh[s].shape.mesh.nf + 1) * sizeof **own)))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        else
            rc = ps_segment_faces(m, &sh[s], labels + j->offset[s], own[s], NULL, err);
        use[s] = own[s];
    }
    if (rc == PS_OK && nfolds) {
        if (!(by = malloc(ns * sizeof *by)))
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        else if ((rc = ps_train_folds(m, sh, j, labels, nfolds, fold_nets, fold_epochs, progress, pctx, folds, err)) == PS_OK) {
            for (size_t s = 0; s < ns; s++)
                by[s] = &folds[s % nfolds];
        } else
            nfolds = 0; /* ps_train_folds freed them */
    }
    if (rc == PS_OK && progress && progress(pctx, 0, 0))
        rc = ps_fail(err, PS_EFAIL, "cancelled");
    if (rc == PS_OK)
        rc = ps_tune_cleanup_by(m, by, sh, ns, use, what, score, err);
    for (size_t f = 0; rc == PS_OK && ensemble && f < nfolds; f++)
        rc = ps_model_adopt(m, &folds[f], err);
    for (size_t f = 0; f < nfolds; f++)
        ps_model_free(&folds[f]);
    if (rc == PS_OK && progress)
        progress(pctx, 1, 0);
    for (size_t s = 0; own && s < ns; s++)
        free(own[s]);
    free(own), free(use), free(by);
    return rc;
}

int ps_train_tune(ps_model *m, const ps_prepared *sh, const ps_joint *j, const uint32_t *labels,
                  const uint32_t *const *ref, ps_progress_fn progress, void *pctx, ps_error *err)
{
    int f = m->params.tune_folds;
    if (f == 0)
        return PS_OK;
    return ps_tune_folds(m, sh, j, labels, (size_t)f, m->params.nets, 0, ref, PS_TUNE_JOINS | PS_TUNE_FACE_GAMMA, 1,
                         progress, pctx, NULL, err);
}
