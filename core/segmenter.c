/* segmenter.c — the method's parameters: their defaults (each measured, BENCHMARKS.md) and the ranges a
 * model or session file read from disk must keep to. Its stages live in prepare.c, joint.c, train.c,
 * segment.c, finish_labels.c and model.c. */
#include "segmenter.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ps_seg_params_default(ps_seg_params *p)
{
    p->patches = 750;
    p->lambda = 1.0;
    p->gamma = 0.13;
    p->face_gamma = 0.5;
    p->iters = 4;
    /* measured over the 13 PSB categories (BENCHMARKS.md): the area-weighted mean gives train 0.149 /
     * test 0.157 against 0.152 / 0.165 for the paper's closest-to-mean face */
    p->rep = PS_REP_AREA_MEAN;
    /* measured on the demo category: AGD at full weight splits limbs into bands of equal geodesic
     * distance and GC is noisy; thickness (SDF) tells parts apart best */
    p->weight[0] = 0.3, p->weight[1] = 1.0, p->weight[2] = 0.15, p->weight[3] = PS_ANISO_WEIGHT;
    p->weight[4] = 0; /* the tube: out unless the user, or bench's folds, take it in (PS_TUBE_WEIGHT) */
    /* 0.1 %: at 1 % every table leg and many fingers were merged away (Table train 0.332 -> 0.091 with
     * 1,1,1 weights); over the 13 PSB categories 0.001 gives 0.145 / 0.153 against 0.149 / 0.157 */
    p->min_segment = 0.001;
    p->merge_flat = 0;
    p->split_crease = 0;
    p->seg_price = 0;
    p->context = 0;
    p->self_prior = 0;
    p->nets = 1;
    p->prior_weight = 1;
    p->tune_folds = 0;
    ps_feature_params_default(&p->feat);
    ps_mlp_train_params_default(&p->mlp);
    p->threads = 1;
}

int ps_seg_params_check(const ps_seg_params *p, ps_error *err)
{
    const char *bad = p->patches < 1                                       ? "patches"
                      : !(p->lambda >= 0 && p->lambda <= 1000)             ? "lambda"
                      : !(p->gamma >= 0 && p->gamma <= 1000)               ? "gamma"
                      : !(p->face_gamma >= 0 && p->face_gamma <= 1000)     ? "face-gamma"
                      : p->rep != PS_REP_CLOSEST_TO_MEAN && p->rep != PS_REP_AREA_MEAN ? "rep"
                      : !(p->weight[0] >= 0 && p->weight[0] <= 100)        ? "weight-agd"
                      : !(p->weight[1] >= 0 && p->weight[1] <= 100)        ? "weight-sdf"
                      : !(p->weight[2] >= 0 && p->weight[2] <= 100)        ? "weight-gc"
                      : !(p->weight[3] >= 0 && p->weight[3] <= 100)        ? "weight-aniso"
                      : !(p->weight[4] >= 0 && p->weight[4] <= 100)        ? "weight-tube"
                      : !(p->min_segment >= 0 && p->min_segment <= 0.5)    ? "min-segment"
                      : !(p->merge_flat >= 0 && p->merge_flat <= 2)        ? "merge-flat"
                      : !(p->split_crease >= 0 && p->split_crease <= 3.15) ? "split-crease"
                      : !(p->seg_price >= 0 && p->seg_price <= 1e6)        ? "segment-price"
                      : !(p->prior_weight >= 0 && p->prior_weight <= 100)  ? "prior-weight"
                      : p->context < 0 || p->context > 1                   ? "context"
                      : p->nets < 1 || p->nets > PS_MAX_NETS               ? "nets"
                      : p->tune_folds < 0 || p->tune_folds == 1 || p->tune_folds > PS_MAX_FOLDS ||
                              (long)p->nets * (1 + p->tune_folds) > PS_MAX_NETS
                          ? "tune-folds"
                      : p->feat.sdf_rays < 1 || p->feat.sdf_rays > 512     ? "sdf-rays"
                      : p->feat.agd_sources < 1                            ? "agd-sources"
                      : !(p->feat.sdf_clip >= 0 && p->feat.sdf_clip < 0.5) ? "sdf-clip"
                      : !(p->feat.gc_scale >= 0 && p->feat.gc_scale <= 0.5) ? "gc-scale"
                                                                           : NULL;
    return bad ? ps_fail(err, PS_EINPUT, "parameter %s out of range", bad) : PS_OK;
}

size_t ps_net_inputs(int context, size_t dim) { return context ? 2 * dim : dim; }
