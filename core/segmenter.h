/* segmenter.h — the method of the paper (its section 3) end to end: shapes prepared into patch graphs,
 * one joint density-peaks decision graph over all training patches (one box labels every shape with the
 * same label ids), alternation of MLP training and alpha-expansion on
 *   E = -log P_sdpc - log P_mlp + lambda * feature term + gamma * dihedral smoothness,
 * then segmentation of new shapes by the trained model with a face-level graph cut along concave edges. */
#ifndef PS_SEGMENTER_H
#define PS_SEGMENTER_H

#include "dpc.h"
#include "features/features.h"
#include "merge_small.h" /* ps_merge_small_segments, part of ps_finish_labels */
#include "mlp.h"
#include "patch_graph.h"

/* The anisotropy's default scale (the others' are 0.3 AGD, 1 SDF, 0.15 GC, 0 the tube), and the tube's scale
 * where it is in: it helps some categories and hurts others, which the folds tell and previews do not
 * (BENCHMARKS.md), so it is out unless asked for or chosen by `bench --try-weights tube`. */
#define PS_ANISO_WEIGHT 0.25
#define PS_TUBE_WEIGHT 0.3

typedef struct ps_seg_params {
    size_t patches;      /* over-segmentation size, default 750 */
    double lambda;       /* feature term weight, default 1.0 */
    double gamma;        /* smoothness weight, default 0.13 */
    double face_gamma;   /* smoothness of the face-level refinement, default 0.5 */
    int iters;           /* MLP / graph-cut alternations, default 4 */
    ps_patch_rep rep;    /* patch feature: area-weighted mean (default, measured) or the face closest to it */
    double weight[PS_N_DESCRIPTORS]; /* per-descriptor scale (AGD, SDF, GC, anisotropy, tube) before clustering
                                      * and learning; 0 takes a descriptor out of both */
    double min_segment;  /* segments below this share of the area merge into their longest-border neighbour */
    double merge_flat;   /* radians: neighbouring segments whose border is less concave than this join (0: off) */
    double split_crease; /* radians: segments split along closed loops of edges more concave than this (0: off) */
    double seg_price;    /* segmentation's price per patch-level segment, in unary units of a mean patch (0: off) */
    int context;         /* 1: the network also sees each patch's neighbourhood (its inputs double) */
    double prior_weight; /* weight of -log P_sdpc against -log P_mlp in training's unary, default 1 */
    int self_prior;      /* 1: a new shape's own density peaks, matched to the network's labels, act as P_sdpc */
    int nets;            /* networks whose probabilities are averaged (1..PS_MAX_NETS; training trains at most
                          * PS_TRAIN_NETS, the rest a model adopts: ensemble.h), default 1 */
    int tune_folds;      /* after training (train, the workstation; not in the model file): 0 off, or F >= 2
                          * cross-validation folds of `nets` networks each, on whose segmentations of the
                          * training shapes the clean-up is tuned, and whose networks then join the model's
                          * (tune_folds.h) */
    ps_feature_params feat;
    ps_mlp_train_params mlp;
    int threads;
} ps_seg_params;

void ps_seg_params_default(ps_seg_params *p);
/* PS_OK when every parameter is in the range the engine works with, else PS_EINPUT naming the first one
 * out of range. What a model or session file read from disk must pass. */
int ps_seg_params_check(const ps_seg_params *p, ps_error *err);
/* The network's input width for a context level and dim descriptors. */
size_t ps_net_inputs(int context, size_t dim);

/* A shape with its features and patch graph. */
typedef struct ps_prepared {
    ps_shape shape;
    double *tri_feat; /* nt * ps_n_descriptors, normalised per shape */
    ps_patch_graph pg;
} ps_prepared;

int ps_prepare(const char *path, const ps_seg_params *p, ps_prepared *out, ps_error *err);
/* ps_prepare of paths[n] into out[n], shapes spread over p->threads workers (each shape on one thread):
 * the same results as one at a time, but METIS, which runs on one thread, overlaps the other shapes'
 * descriptors. On failure every out[] is freed and the first failing path's error (in order) returned. */
int ps_prepare_all(const char *const *paths, size_t n, const ps_seg_params *p, ps_prepared *out, ps_error *err);
/* order = 0..n-1 by file size, largest first (unreadable: 0 bytes), the order ps_prepare_all hands meshes
 * to its workers in, so no large mesh is left to one worker at the end. -1 (order unset) without memory. */
int ps_largest_files_first(const char *const *paths, size_t n, size_t *order);
/* Takes ownership of *m. */
int ps_prepare_mesh(ps_mesh *m, const ps_seg_params *p, ps_prepared *out, ps_error *err);
/* The features and patch graph of out->shape, already built (the rest of out zeroed); frees out on failure. */
int ps_prepare_shape(const ps_seg_params *p, ps_prepared *out, ps_error *err);
void ps_prepared_free(ps_prepared *s);
/* s's face features become what preparing it with weights w would have made (one product from the
 * unweighted ones, as ps_prepare_shape does), and its patch graph is rebuilt from them with representative
 * rep on the same patches (the over-segmentation does not depend on the descriptors). */
int ps_prepared_reweight(ps_prepared *s, const double *unweighted, const double *w, ps_patch_rep rep, ps_error *err);
/* The same without touching the shape: its face features under w into tri_feat[nt * ps_n_descriptors] and the
 * patch graph on pg's patches into *out (the caller frees it). What the workstation's fit builds for every
 * weighting it tries while the shapes keep theirs. */
int ps_patch_graph_reweighted(const ps_shape *sh, const ps_patch_graph *pg, const double *unweighted, const double *w,
                              ps_patch_rep rep, double *tri_feat, ps_patch_graph *out, ps_error *err);

/* The joint decision graph over the patches of ns shapes (rows in shape order; shape i's patches start at
 * offset[i], offset[ns] = total). */
typedef struct ps_joint {
    size_t ns, n, dim;
    size_t *offset;
    double *x; /* n*dim patch features */
    ps_dpc dpc;
} ps_joint;

int ps_joint_build(const ps_prepared *shapes, size_t ns, const ps_dpc_params *dp, ps_joint *j, ps_error *err);
/* Only the rows (offset, x) without the decision graph: what ps_train needs of training shapes labelled
 * elsewhere (the workstation's accepted shapes). */
int ps_joint_rows(const ps_prepared *shapes, size_t ns, ps_joint *j, ps_error *err);
void ps_joint_free(ps_joint *j);

/* How the user picked centres on the decision graph. */
typedef struct ps_selection {
    enum { PS_SELECT_BOX, PS_SELECT_CENTERS, PS_SELECT_AUTO } mode;
    double rho0, delta0;       /* box */
    const uint32_t *centers;   /* explicit patch rows */
    size_t ncenters;
    size_t kmax;               /* auto */
} ps_selection;

/* Hard labels[n] and soft P[n*k] (allocated, caller frees) from a selection; *k the label count.
 * Errors: PS_EUSAGE when the selection gives fewer than 2 centres. */
int ps_joint_label(const ps_joint *j, const ps_selection *sel, uint32_t *labels, double **P, size_t *k, ps_error *err);

/* What every labelling written or shown goes through: the crease split (p->split_crease), the flat-border
 * merge (p->merge_flat), then the small-segment merge (p->min_segment). labels[nf] (file faces) end as the
 * segments' ids: a piece split off at a crease has an id of its own above the input's labels, so that it
 * stays a segment. semantic (NULL, or nf) gets each face's label among the input's: a split piece's is the
 * label it was split from, what .labels files, label accuracy and legends show. */
int ps_finish_labels(const ps_shape *s, uint32_t *labels, const ps_seg_params *p, uint32_t *semantic, ps_error *err);

/* Per-shape labelling: shape i's patches on their own decision graph (dpc[i], built by the caller from the
 * rows of j) with their own selection sel[i]; clusters are matched to the category's labels, the clusters
 * of the shape with the most centres, by Hungarian matching on cluster mean features (extra clusters go to
 * the nearest). Fills labels[j->n] and P[j->n * k] (allocated) as ps_joint_label does. */
int ps_label_per_shape(const ps_joint *j, const ps_dpc *dpc, const ps_selection *sel, uint32_t *labels, double **P,
                       size_t *k, ps_error *err);

/* Face labels (file faces) of a shape from its patch labels (a preview of a selection). */
void ps_patch_to_faces(const ps_prepared *s, const uint32_t *patch_labels, uint32_t *face_labels);

/* A trained model: the network and what segmentation needs to repeat training's conditions. */
/* PS_TRAIN_NETS: the networks one training trains (more were measured no better, BENCHMARKS.md);
 * PS_MAX_NETS: what a model holds, its own and those it adopts from its cross-validation folds;
 * PS_MAX_FOLDS: the most cross-validation folds a tuning takes (each holds at least one shape out). */
enum { PS_TRAIN_NETS = 8, PS_MAX_NETS = 32, PS_MAX_FOLDS = 16,
       PS_MAX_LABELS = 256 /* what a selection may give, and a model may hold */ };

enum { PS_LABEL_NAME_MAX = 32 }; /* a label's name, its NUL included */

typedef struct ps_model {
    ps_mlp mlp[PS_MAX_NETS]; /* params.nets of them: the first is the one training alternates with */
    uint32_t k;
    double feat_sigma; /* scale of the feature term */
    ps_seg_params params;
    uint32_t *join; /* k entries: each label's output label after the clean-up's joins; NULL: none */
    char *names;    /* k * PS_LABEL_NAME_MAX: each label's name, NUL-terminated, "" for none; NULL: none named */
} ps_model;

void ps_model_free(ps_model *m);
/* A deep copy of src into dst (dst's old contents are not freed). Errors: PS_EFAIL. */
int ps_model_copy(ps_model *dst, const ps_model *src, ps_error *err);
/* Replaces m's label names by names[0..n) ("" for none; labels from m->k on are ignored, those past n have
 * none), each ps_label_name_ok or "". Errors: PS_EFAIL. */
int ps_model_set_names(ps_model *m, const char (*names)[PS_LABEL_NAME_MAX], uint32_t n, ps_error *err);

/* Label l's name: the one given, else "label<l>" (written into buf). */
const char *ps_model_label_name(const ps_model *m, uint32_t l, char buf[PS_LABEL_NAME_MAX]);
/* 1 when s can name a label: 1 to PS_LABEL_NAME_MAX - 1 characters of A-Z a-z 0-9 _ . - (so the session file,
 * the model and a legend parse it back as one word). */
int ps_label_name_ok(const char *s);

/* The model's label probabilities prob[k] for one network input row: the mean of its networks'. */
void ps_model_predict(const ps_model *m, const double *in, double *prob);

/* prob[n*k] for n rows in[n * inputs]: bit for bit n calls of ps_model_predict, in batches.
 * Errors: PS_EFAIL (memory). */
int ps_model_predict_rows(const ps_model *m, const double *in, size_t n, double *prob, ps_error *err);

/* Trains on the shapes' patches from initial labels[j->n] and SDPC probabilities P[j->n * k]; labels are
 * updated in place to the final training segmentation. PS_EUSAGE for k outside 2..PS_MAX_LABELS, a label
 * of k or more, or a P outside [0, 1]. progress (may be NULL) is called after each
 * alternation with (iteration, changed patches), and with iteration -1 (changed 0) after each epoch of
 * every network and after each network of the ensemble: those polls come from any worker thread, so the
 * function must be thread-safe. A non-zero return cancels (PS_EFAIL "cancelled"; after a poll, within an
 * epoch of every network in progress). Polling never changes the result. */
typedef int (*ps_progress_fn)(void *ctx, int iter, size_t changed);
int ps_train(const ps_prepared *shapes, const ps_joint *j, uint32_t *labels, const double *P, size_t k,
             const ps_seg_params *p, ps_progress_fn progress, void *pctx, ps_model *out, ps_error *err);

/* Cross-validation models of a trained model m: fold f (0..nfolds-1) is nets fresh networks trained, as the
 * ensemble's members are, on the final labels[j->n] of every shape s with s % nfolds != f, so shape s is one
 * the networks of folds[s % nfolds] never saw. Each fold keeps m's parameters (nets excepted), k and feature
 * scale: segmenting a training shape with its fold is how m would do on a new shape. folds[nfolds] are the
 * caller's (ps_model_free each). epochs > 0: each network trains that long instead (the members' twice the
 * first round's, epochs 0). progress (may be NULL) is polled as ps_train polls it (iteration -1).
 * Errors: PS_EUSAGE for fewer than 2 folds, more than j->ns, or nets outside 1..PS_TRAIN_NETS; PS_EFAIL
 * (also "cancelled"). */
int ps_train_folds(const ps_model *m, const ps_prepared *sh, const ps_joint *j, const uint32_t *labels, size_t nfolds,
                   int nets, int epochs, ps_progress_fn progress, void *pctx, ps_model *folds, ps_error *err);

/* Segments a prepared shape with the model: labels per file face (face_labels[nf]), and in semantic[nf]
 * (or NULL) each face's label among the model's (ps_finish_labels). With patch_prior (P_sdpc rows of this
 * shape's patches, or NULL) the prior joins the unary as in training. */
int ps_segment(const ps_model *m, const ps_prepared *s, const double *patch_prior, const uint32_t *patch_init,
               uint32_t *face_labels, uint32_t *semantic, ps_error *err);

/* The network's label probabilities prob[np * k] for each patch of a prepared shape: the rows
 * segmentation's patch level starts from. Errors: PS_EFAIL (memory). */
int ps_model_patch_probs(const ps_model *m, const ps_prepared *s, double *prob, ps_error *err);

/* Segmentation's patch level alone: the network (with patch_prior where given) and the patch cut, labels
 * into pl[np]. ps_segment is ps_segment_patches then ps_segment_faces. */
int ps_segment_patches(const ps_model *m, const ps_prepared *s, const double *patch_prior, const uint32_t *patch_init,
                       uint32_t *pl, ps_error *err);

/* Segmentation's face level alone: patch labels pl[np] of a prepared shape, loosened by the network's
 * prediction for each face, cut again on the faces so borders move onto concave creases inside a patch's
 * reach, then the model's clean-up (m->join, then m->params'; face_labels and semantic as ps_segment's).
 * What ps_segment ends with, and what a training shape's final patch labels go through to become its face
 * labels. */
int ps_segment_faces(const ps_model *m, const ps_prepared *s, const uint32_t *pl, uint32_t *face_labels,
                     uint32_t *semantic, ps_error *err);
/* The same, keeping the network's prediction of each face it looks at in pred[nt * k], marked in have[nt]
 * (both the caller's; have zeroed before the first call), and reusing them in later calls on the same
 * shape with the same network: the clean-up tuning's face levels at several smoothness values. */
int ps_segment_faces_cached(const ps_model *m, const ps_prepared *s, const uint32_t *pl, double *pred, unsigned char *have,
                            uint32_t *face_labels, uint32_t *semantic, ps_error *err);

#endif
