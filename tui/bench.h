/* bench.h — what the benchmark command's files share (cmd_bench.c runs it, bench_final.c segments and
 * scores each shape as it ends, bench_report.c prints it): the simulated user's options, a trained variant
 * and one category's result. Scores are sums over shapes until reported. */
#ifndef PS_BENCH_H
#define PS_BENCH_H

#include <stddef.h>

#include "bench_data.h"
#include "cli.h"
#include "psb_categories.h"

#include "../core/features/features.h"
#include "../core/ps_error.h"
#include "../core/segmenter.h"

/* Sums of the per-shape scores (each the mean over the shape's humans) of a set of shapes. */
typedef struct tally {
    double ri, cd, hd, gce, acc, segs;
    int n, ncd;
} tally;

/* --train-final: a training shape ends as its trained labelling through the face level, as the model
 * segments a new shape, whichever of the two the user's review keeps, as the user accepted it (the
 * workstation's labels/<name>.seg), or whichever the review keeps of those three and the trained
 * labelling finished with the model's (tuned) clean-up. */
enum { MAX_VARIANTS = 32 }; /* --try-weights */

enum { TRAIN_FINAL_LABELS, TRAIN_FINAL_MODEL, TRAIN_FINAL_REVIEW, TRAIN_FINAL_ACCEPTED, TRAIN_FINAL_BEST };
extern const char *const train_final_name[]; /* indexed by TRAIN_FINAL_* */

/* How the simulated user works: with the oracle or automatic centres, which intent, the joint or per-shape
 * graph, and the grid of box corners it tries. */
typedef struct bench_opts {
    int oracle, intent_first, per_shape, grid;
    int pick_preview; /* --try-weights: keep the variant with the best preview instead of training each */
    int refine;       /* after the joint box, each shape's own graph redraws its borders (labels stay joint) */
    int tune_post;    /* the clean-up is tuned on the model's segmentations of the training shapes (intent) */
    int tune_join;    /* that tuning also joins labels */
    int tune_smooth;  /* and chooses the face-level smoothness */
    int tune_price;   /* and the price per patch-level segment */
    int tune_painted; /* --tune-ref: the tuning agrees with the intent of the first tune_painted training shapes
                       * (-1, the default: all of them) and with the labels training ended with on the rest, as
                       * `train --tune-folds` (0) and `train --tune-ref` with painted segmentations do */
    int refine_means; /* the refinement also tries matching clusters to the category's label means */
    int preview_split; /* previews are scored after the crease split of --split-crease, as the workstation's */
    int train_final;   /* a training shape's final segmentation: TRAIN_FINAL_* */
    int tune_folds;    /* >= 2: the clean-up is tuned on each training shape as segmented by a fold's networks */
    int fold_nets;     /* networks per fold */
    int fold_ensemble; /* the folds' networks join the tuned model's ensemble */
    int fold_epochs;   /* their epochs (0: as the model's fresh members) */
    int pick_top;      /* --pick-variant preview: the best pick_top previews of each tube weight are trained */
    int rivals;        /* set per category: previews chose more than one variant, which compete on their folds */
    double rate;      /* d_c's neighbour rate for the decision graphs (0: the default) */
    double rates[4];  /* --try-rates candidates, compared by their previews, nrates of them */
    size_t nrates;
    double flat[8]; /* --try-merge-flat candidates (radians), nflat of them */
    size_t nflat;
    const char *models; /* --models DIR: each category's final model written to DIR/<category>.psm */
} bench_opts;

typedef struct result {
    const psb_category *c;
    int ids[20], nids, ntrain;
    tally tr, te;
    int moves;
    size_t labels;
    double preview, t_prep, t_user, t_train, t_seg;
    int variant; /* the descriptor weighting kept (--try-weights) */
    int trained; /* the weightings trained (all, or those --pick-variant preview chose) */
    double rate; /* the neighbour rate kept (--try-rates) */
    double merge_flat; /* the flat-border threshold kept (--try-merge-flat, --tune-post) */
    double min_segment; /* the small-segment share kept (--tune-post) */
    int tuned;
    size_t joined; /* labels the tuned clean-up joins into others (--tune-join) */
    double face_gamma; /* the model's face-level smoothness (--tune-smooth) */
    double seg_price;  /* the model's price per segment (--tune-price) */
    double split_crease; /* the crease-split threshold kept (--tune-post) */
    int reviewed; /* training shapes whose final segmentation is the model's (--train-final model|review|best) */
    int accepted; /* training shapes that end as the user accepted them (--train-final accepted|best) */
    int cleaned;  /* training shapes that end as trained, with the model's clean-up (--train-final best) */
    double cv;    /* --tune-folds: the folds' segmentations of the training shapes, tuned, against the intent */
    int nets;     /* networks in the kept model's ensemble */
} result;

/* A variant trained and tuned, before its final stage: the model, the parameters its training shapes'
 * face level uses, the final patch labels and their offsets per shape. */
typedef struct variant_state {
    ps_model m;
    ps_seg_params p;
    uint32_t *lab, *acc; /* final patch labels; the patch labels the user accepted */
    size_t *offset;
} variant_state;
void variant_state_free(variant_state *v);

/* The final stage of a variant: every shape segmented (training shapes first, nt of n) and scored into r,
 * each shape's face labels into fl_out[i] (2 nf: the segments' ids, then each face's label), and the
 * training shapes' mean 1 - RI to the intent added to *intent. maxf: the largest face count. */
int bench_finish_variant(const ps_prepared *sh, const bench_human *hum, int n, int nt, size_t maxf, const bench_opts *bo,
                         const ps_globals *g, const variant_state *vs, result *r, uint32_t **fl_out, double *intent,
                         ps_error *err);

/* The table's header line, one category's row (and its notes on what the user kept), on out. width: the
 * terminal's (wrap_width), 0 for a pipe or file; a terminal narrower than the table gets a narrow one,
 * whose rows give their label count, box moves, preview score and seconds in a note, and whose notes wrap. */
int bench_report_narrow(int width);
void bench_report_header(FILE *out, int width);
void bench_report_row(FILE *out, const result *r, const bench_opts *o, const double (*wlist)[PS_N_DESCRIPTORS],
                      const ps_patch_rep *wrep, size_t nw, int width);
/* The mean row over res[nres], and with json (a path, or NULL) the whole table as JSON, written atomically.
 * Errors: the JSON file's. */
int bench_report_mean(FILE *out, const result *res, size_t nres, const char *json, const bench_opts *o,
                      const ps_seg_params *base, const double (*wlist)[PS_N_DESCRIPTORS], const ps_patch_rep *wrep, size_t nw,
                      int width, ps_error *err);

#endif
