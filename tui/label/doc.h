/* doc.h — the labeling session's document (lb_doc): everything undo restores. Graph mode, boxes, current
 * shape, view, label names, and per shape its accepted labelling and prediction (immutable,
 * reference-counted blobs, so a snapshot costs a few bytes a shape) and its clusters labelled by hand
 * (allocated only where there are some). Plain data: session.h keeps it in a folder. */
#ifndef LB_DOC_H
#define LB_DOC_H

#include <stdint.h>

#include "../../core/segmenter.h"
#include "../../render/camera.h"

/* A labelling of one shape: accepted (patch labels, their SDPC probabilities and face labels) or
 * predicted by the model (face labels only). Never changed once made. */
typedef struct lb_blob {
    int refs;
    uint64_t serial; /* names its file: blobs/<serial>.lab */
    size_t np, k, nf;
    uint32_t *patch; /* np, or NULL for a prediction */
    double *P;       /* np*k, or NULL */
    uint32_t *face;  /* nf: the segments' ids (ps_finish_labels: a crease-split piece has one of its own) */
    uint32_t *label; /* nf: each face's label, what .labels and the legend show */
    uint64_t mesh;   /* ps_mesh_fingerprint of the mesh it was made on; 0: not known (a version-1 file) */
    int saved;
} lb_blob;

/* 1 when b still belongs to shape s: the same faces (and patches, for an accepted one) and, where known,
 * the same mesh. A mesh file edited or replaced after its shape was labelled gives 0. */
int lb_blob_fits(const lb_blob *b, const ps_prepared *s, uint64_t fingerprint); /* ps_mesh_fingerprint of s */

typedef struct lb_modelref {
    int refs;
    uint64_t serial; /* models/<serial>.psm; the current one is also model.psm */
    ps_model m;
    int saved;
} lb_modelref;

typedef struct lb_box {
    double rho0, delta0;
} lb_box;

/* Clusters of a shape's own box given a label by hand (the `[` `]` `,` `.` `N` keys): cluster i of the box's
 * centres in decreasing rho * delta order takes label[i] instead of the one vote or means give it, so a part the
 * joint graph has no peak for (one only a few shapes have) can still get a label of its own. Valid for the
 * box they were made on: moving the shape's own box clears them. */
enum { LB_MAX_RELABEL = 64 };
typedef struct lb_relabel {
    uint32_t n;
    uint32_t cluster[LB_MAX_RELABEL], label[LB_MAX_RELABEL];
} lb_relabel;

typedef struct lb_doc {
    size_t ns;
    int per_shape; /* 0: the joint decision graph of all shapes; 1: the current shape's own */
    int match_means; /* per-shape: 0 a cluster takes the joint label most of its area has, 1 the category's
                      * label whose mean feature is nearest its own */
    int log_axes;
    size_t cur;
    lb_box joint;
    lb_box *own;       /* ns; rho0 < 0 means not set yet */
    lb_relabel **rel;  /* ns: clusters of the own box labelled by hand, NULL for none (each doc owns its own) */
    uint32_t nnames;   /* labels 0..nnames-1 have a slot in names */
    char (*names)[PS_LABEL_NAME_MAX]; /* nnames: the category's label names ("" for none); NULL when nnames is 0 */
    lb_blob **lab;     /* ns accepted labellings or NULL */
    lb_blob **pred;    /* ns predictions or NULL */
    lb_modelref *model;
    ps_view view;
    /* the descriptor weights and patch representative the graphs are built with (keys 1-5): the session's
     * `param weight-*` and `param rep` lines, kept here so undo restores them */
    double weight[PS_N_DESCRIPTORS];
    ps_patch_rep rep;
} lb_doc;

/* Sets shape i's clusters labelled by hand to *r (copied; r->n == 0 clears). -1 when out of memory. */
int lb_doc_set_relabel(lb_doc *d, size_t i, const lb_relabel *r);

lb_blob *lb_blob_new(size_t np, size_t k, size_t nf, int accepted, uint64_t serial);
lb_blob *lb_blob_ref(lb_blob *b);
void lb_blob_unref(lb_blob *b);
lb_modelref *lb_model_ref(lb_modelref *m);
void lb_model_unref(lb_modelref *m);

int lb_doc_init(lb_doc *d, size_t ns);
/* The document's defaults where a session file says nothing: no joint box yet, the first view, log axes. */
void lb_doc_defaults(lb_doc *d);
/* A copy sharing the blobs (their counts raised). */
int lb_doc_copy(lb_doc *dst, const lb_doc *src);
void lb_doc_free(lb_doc *d);

/* Label l's name in d, or NULL when it has none. */
const char *lb_doc_name(const lb_doc *d, uint32_t l);
/* Names label l (name "" removes its name; else ps_label_name_ok). Returns -1 when out of memory. */
int lb_doc_set_name(lb_doc *d, uint32_t l, const char *name);

#endif
