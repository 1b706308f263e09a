/* app.h — the workstation's state and actions, with no terminal in sight: the session and its document,
 * shapes prepared by a background worker (through the content cache), the joint and per-shape decision
 * graphs, the labelling the current box gives, undo/redo snapshots, and training or segmentation running
 * as a cancellable job. Only the main thread calls these; workers publish through atomics. */
#ifndef LB_APP_H
#define LB_APP_H

#include <pthread.h>
#include <stdatomic.h>

#include "session.h"

/* LB_CHANGED: its mesh file changed after it was labelled or predicted (lb_blob_fits): accept it again */
typedef enum lb_state { LB_PENDING = 0, LB_UNLABELED, LB_LABELED, LB_PREDICTED, LB_FAILED, LB_CHANGED } lb_state;
typedef enum lb_job { LB_JOB_NONE = 0, LB_JOB_TRAIN, LB_JOB_SEGMENT, LB_JOB_FIT } lb_job;

typedef struct lb_graph { /* what the decision graph panel shows: a view of a ps_dpc and its rows */
    const ps_dpc *dpc;
    size_t r0, r1;         /* rows of the current shape (all rows are drawn, these are highlighted) */
    const uint32_t *label; /* dpc->n cluster of each point under the box, or NULL */
    const uint32_t *centers;
    size_t ncenters;
    const uint32_t *map;   /* ncenters: each cluster's label, or NULL (the cluster is its label) */
    lb_box box;
} lb_graph;

typedef struct lb_app {
    lb_session ses;
    lb_doc doc;
    int threads;
    /* preparation (worker thread) */
    ps_prepared *prep;
    char **fail;            /* ns: why a shape could not be prepared */
    uint64_t *key;          /* ns: content keys (see prep_cache.h) */
    double **unw;           /* ns: each prepared shape's face features before the weights (keys 1-5 reweight) */
    uint64_t *fp;           /* ns: each prepared mesh's ps_mesh_fingerprint (set before ready is) */
    int changed_noted;      /* the shapes whose mesh changed since they were labelled have been reported */
    atomic_int *ready;      /* ns: 0 pending, 1 ready, -1 failed */
    atomic_size_t nprepared, ncached;
    atomic_int graph_state; /* the joint decision graph can be drawn: 0 pending, 1 ready, -1 failed */
    atomic_int joint_state; /* ... and every shape is loaded (accept, train): 0 pending, 1 ready, -1 failed */
    ps_dpc jdpc;            /* the joint decision graph (from the cache before the shapes are loaded) */
    size_t *goff;           /* its rows per joint shape: goff[joint_of[i]] .. goff[joint_of[i] + 1] */
    char joint_fail[256];
    ps_joint joint;         /* over the ready shapes, in order */
    long *joint_of;         /* ns: the shape's index in the joint, or -1 */
    pthread_t worker;
    int worker_started;
    int lock_fd; /* the session's lock (lb_session_lock), held while the workstation is open; -1 none */
    atomic_int stop;
    unsigned graph_gen;     /* counts rebuilds of the graphs in place (keys 1-5): what drawing caches checks */
    /* per-shape graphs, built on first use */
    ps_dpc *own;
    int *own_ok;
    /* the labelling the current box gives */
    uint32_t *jlabel;       /* joint.n */
    uint32_t *olabel;       /* the current shape's own graph */
    uint32_t centers[256];
    size_t ncenters;
    uint32_t *map;          /* the box's clusters -> labels: joint, matched to the accepted shapes' labels;
                             * per-shape, to the category's, the hand-set ones (doc.rel) applied */
    uint32_t *map0;         /* ... as vote or means give them */
    long last_label;        /* the label the keys set by hand last, or -1 */
    long pick;              /* the box's cluster the `,` `.` `N` `i` keys label or name, or -1 (a view: not undone) */
    uint32_t *face;         /* the current shape's preview: face_n segment ids, then face_n labels */
    size_t face_n, nclusters, nsegments;
    unsigned char shown[256]; /* the labels (below 256) of the last preview lb_app_preview returned */
    double ref_score;         /* that preview's 1 - RI against the shape's reference/<stem>.seg; NaN: none */
    uint32_t **ref;           /* ns: each shape's reference, read when it is first previewed (NULL: none) */
    unsigned char *ref_read;  /* ns: 1 once tried */
    int preview_ok;         /* face[] holds a labelling of the current shape */
    /* undo / redo */
    lb_doc *undo, *redo;
    size_t nundo, nredo, capundo, capredo;
    int box_dirty;          /* the box moved since the last accept */
    /* job */
    pthread_t job_thread;
    atomic_int job;         /* lb_job running, or NONE */
    atomic_int job_done, job_cancel, job_rc;
    atomic_size_t job_step, job_steps;
    ps_model job_model;
    lb_blob **job_pred;
    struct {                /* the fit job's result (key f) */
        double w[PS_N_DESCRIPTORS];
        ps_patch_rep rep;
        double rho0, delta0, score, was; /* the best box, its previews' mean 1 - RI; the document's box's */
        size_t nref, refused; /* references fitted to; refused (wrong length...), the first one's note in why */
        int moves;
        char why[512];
    } fit;
    char job_msg[768];
    char message[512];      /* the status line's last note */
    char pending[4096];     /* history lines of actions not yet written */
    int unsaved;
} lb_app;

/* Opens the session and starts preparing shapes in the background. */
int lb_app_open(lb_app *a, const char *dir, char **paths, size_t n, const ps_seg_params *p, int threads, ps_error *err);
void lb_app_close(lb_app *a);

/* Writes the document and the history of the actions since the last call (atomic, fsync'd). */
int lb_app_flush(lb_app *a);

/* Called by the main loop: folds finished background work into the state. Returns 1 if something changed. */
int lb_app_poll(lb_app *a);
/* 1 while features, the joint graph or a job are still running. */
int lb_app_busy(const lb_app *a);

lb_state lb_app_state(const lb_app *a, size_t i);
/* 1 when shape i has an accepted labelling that still belongs to its mesh (one whose mesh changed does not
 * count: A and Space label it again). */
int lb_app_labeled(const lb_app *a, size_t i);
/* The graph to draw for the current mode and shape, or 0 when it is not ready. */
int lb_app_graph(lb_app *a, lb_graph *g);
/* Recomputes the labelling of the box (cheap: centres + one pass along the density order). */
void lb_app_relabel(lb_app *a);
/* The labelling to preview for the current shape (accepted, predicted or the box's): its segments' ids
 * (ps_finish_labels), with each face's label in *label; NULL (both) when there is none. */
const uint32_t *lb_app_preview(lb_app *a, const uint32_t **label);

/* Actions (each undoable, saved and logged; they return 0 or set a->message and return -1). */
int lb_app_move_box(lb_app *a, int dx, int dy, int big);
int lb_app_set_shape(lb_app *a, long delta);
int lb_app_accept(lb_app *a, int all);
/* The current shape's accepted labelling becomes the model's segmentation of it (a labeled shape's is
 * replaced; undo restores it): the user's review of a training shape, or a prediction taken as training data. */
int lb_app_take(lb_app *a);
int lb_app_toggle_mode(lb_app *a);
/* Per-shape mode: clusters take the joint labels by vote, or the category's labels by their mean features. */
int lb_app_toggle_match(lb_app *a);
int lb_app_toggle_axes(lb_app *a);
/* The next (delta 1) or previous (-1) cluster of the box, to label or name by hand (on the joint graph a
 * cluster is a label); it is drawn in full colour while the others fade. Not undoable (a view). */
int lb_app_pick(lb_app *a, int delta);
/* The picked cluster's label into *label; 0 when nothing is picked. */
int lb_app_picked(const lb_app *a, uint32_t *label);
/* Names the picked cluster's label (ps_label_name_ok, not another label's name; "" removes the name).
 * Undoable; saved as a `name` line; a model trained afterwards carries the names. */
int lb_app_name(lb_app *a, const char *name);
/* The picked cluster's label: the next (delta 1) or previous (-1) of the category's labels and one new label
 * after them, or (fresh) a new one. Undoable; saved as the shape's `relabel` line; moving its box clears it. */
int lb_app_set_label(lb_app *a, int delta, int fresh);
/* The picked cluster takes the label last set by hand (so a part can be gathered from several clusters). */
int lb_app_repeat_label(lb_app *a);
/* Drawing the preview face[] (lb_app_preview's) as triangle labels tl[]: with a cluster picked, the label to
 * draw in full colour (its faces keep their ids, the others' move past every label to ids of the same colour, so they fade, and the
 * cluster's border is drawn); else -1. */
int64_t lb_app_highlight(const lb_app *a, const uint32_t *face, uint32_t *tl);
/* Keys 1-5: the next value of one descriptor's weight (0 AGD 0.3 / 1, 1 GC 0.15 / 1, 2 the anisotropy 0.01 /
 * 0.25 / 1, 3 the tube 0 / 0.3) or (4) the other patch representative. Every shape's patch features and the
 * decision graphs are rebuilt from the unweighted features (no descriptor is computed again); the boxes start
 * over. Undoable; saved as the session's weight lines, which training uses. */
int lb_app_weight(lb_app *a, int which);
/* 1 when the model was trained with the document's weighting (segmenting needs that). */
int lb_app_model_fits(const lb_app *a);
int lb_app_undo(lb_app *a);
int lb_app_redo(lb_app *a);
int lb_app_train(lb_app *a);   /* starts the job */
int lb_app_segment(lb_app *a); /* starts the job */
/* Key f: the job that tries every weighting keys 1-5 reach and the box corner over the benchmark user's grid
 * on each, scored against the shapes' reference/<name>.seg; the best weighting and joint box become the
 * document's, as one undoable action. Needs one reference at least. */
int lb_app_fit(lb_app *a);
void lb_app_cancel(lb_app *a);
/* Not undoable (the view): */
void lb_app_view(lb_app *a, double dazimuth, double delevation, double zoom_factor, int reset);

/* Axis transform of the graph: value -> [0, 1] along the axis (linear or log). */
double lb_axis(const lb_app *a, double v, double lo, double hi);
double lb_axis_inv(const lb_app *a, double u, double lo, double hi);
void lb_graph_range(const ps_dpc *d, double *rlo, double *rhi, double *dlo, double *dhi);

#endif
