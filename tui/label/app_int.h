/* app_int.h — what app.c (the document and its actions), app_box.c (the graph and its box's labelling) and
 * app_jobs.c (the background jobs) share of the workstation's state machine, and nobody else uses. Every
 * action is lb_begin, the change, lb_commit. */
#ifndef LB_APP_INT_H
#define LB_APP_INT_H

#include "app.h"

/* Blob b still belongs to prepared shape i (ready): see lb_blob_fits; the fingerprint is cached. */
int lb_fits(const lb_app *a, const lb_blob *b, size_t i);
/* The status line's message. */
void lb_note(lb_app *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The document as it is goes onto the undo stack, and the redo stack is cleared; -1 (noted) when out of
 * memory, and then nothing may change. */
int lb_begin(lb_app *a);
/* Records the action; lb_app_flush writes it (after the frame is drawn, so a slow fsync never delays the
 * screen; before the next key is read, so a kill loses at most this action). */
void lb_commit(lb_app *a, const char *what);

/* The decision graph cache's key for shapes whose content keys hash to k under p's weighting (the prepared
 * shapes' keys leave the weights out: one cache entry serves every weighting). */
uint64_t lb_graph_key(uint64_t k, const ps_seg_params *p);
/* The joint rows over the ready shapes, in order, into a->joint (of[ns]: each shape's index there, or -1),
 * and *jkey, the decision graph cache's key for them under the session's weighting. */
int lb_joint_rows_ready(lb_app *a, long *of, uint64_t *jkey, ps_error *e);
/* j's decision graph through the session's cache (key: lb_graph_key of its shapes and weighting) into *out. */
int lb_dpc_cached(const lb_app *a, const ps_joint *j, uint64_t key, ps_dpc *out, ps_error *e);
/* a->joint's decision graph through the session's cache (key jkey) into a->jdpc, and a->jlabel for it. */
int lb_joint_graph(lb_app *a, uint64_t jkey, ps_error *e);
/* The label ids the joint box gives (its clusters matched to the accepted shapes' labels): one past the
 * highest; 0 when the joint graph or its box is not there. */
size_t lb_joint_labels(lb_app *a);
/* Shape i's reference/<stem>.seg into a->ref[i] (NULL: none, or refused: noted), read once. Returns 1 when
 * this call refused it, else 0. */
int lb_ref_load(lb_app *a, size_t i);
/* Keys 1-5 and the fit: the document's weighting becomes w and rep and its joint box (rho0, delta0; -1: the
 * automatic one); own boxes and hand labels start over, the graphs are rebuilt, the box relabelled. */
int lb_set_weighting(lb_app *a, const double *w, ps_patch_rep rep, double rho0, double delta0, ps_error *e);
/* Starts a background job of steps steps on a snapshot of the document (app_jobs.c); -1 (noted) if it cannot. */
int lb_start_job(lb_app *a, lb_job kind, size_t steps);
/* The fit job's work (app_fit.c), on the job thread: a->fit from the prepared shapes; snap the document it
 * started from. And its result made the document's, on the main thread. */
int lb_fit_run(lb_app *a, const lb_doc *snap, ps_error *e);
void lb_fit_apply(lb_app *a);
/* The values keys 1-4 step the AGD, GC, anisotropy and tube weights through (app_weights.c); the fit tries
 * every combination of them. */
extern const double lb_agd_steps[2], lb_gc_steps[2], lb_aniso_steps[3], lb_tube_steps[2];
/* 1 when the prepared shapes and graphs are d's weighting. */
int lb_weights_applied(const lb_app *a, const lb_doc *d);
/* Makes the prepared shapes and graphs the document's weighting (nothing when they are already). */
int lb_weights_apply(lb_app *a, ps_error *e);

#endif
