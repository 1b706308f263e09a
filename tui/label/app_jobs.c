/* app_jobs.c — the workstation's background jobs: training, segmentation and the fit run on their own thread from a
 * snapshot of the document, so the user goes on labelling; the main loop folds a finished job in
 * (lb_app_poll), as one action, undoable like any other. */
#include "app.h"
#include "app_int.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../seg_output.h"

typedef struct job_ctx {
    lb_app *a;
    lb_doc snap; /* the document the job works from; the user may go on labelling meanwhile */
} job_ctx;

static int job_progress(void *ctx, int iter, size_t changed)
{
    (void)changed;
    lb_app *a = ctx;
    if (iter >= 0) /* -1: a poll after an epoch or a network (from a worker thread), which only asks about cancelling */
        atomic_store(&a->job_step, (size_t)iter + 1);
    return atomic_load(&a->job_cancel);
}

static void *job_main(void *arg)
{
    job_ctx *c = arg;
    lb_app *a = c->a;
    ps_error e;
    ps_error_clear(&e);
    int rc = PS_OK;
    if (atomic_load(&a->job) == LB_JOB_TRAIN) {
        rc = lb_session_train(&a->ses, a->prep, &c->snap, job_progress, a, &a->job_model, &e);
    } else if (atomic_load(&a->job) == LB_JOB_FIT) {
        rc = lb_fit_run(a, &c->snap, &e);
    } else {
        const ps_model *m = &c->snap.model->m;
        for (size_t i = 0; i < a->ses.ns && rc == PS_OK; i++) {
            if (c->snap.lab[i] || atomic_load(&a->ready[i]) != 1)
                continue;
            if (atomic_load(&a->job_cancel)) {
                rc = ps_fail(&e, PS_EFAIL, "cancelled");
                break;
            }
            const ps_prepared *s = &a->prep[i];
            lb_blob *b = lb_blob_new(s->pg.np, m->k, s->shape.mesh.nf, 0, 0);
            if (b)
                b->mesh = a->fp[i];
            if (!b)
                rc = ps_fail(&e, PS_EFAIL, "out of memory");
            else if ((rc = ps_segment(m, s, NULL, NULL, b->face, b->label, &e)))
                lb_blob_unref(b);
            else
                a->job_pred[i] = b;
            atomic_fetch_add(&a->job_step, 1);
        }
    }
    snprintf(a->job_msg, sizeof a->job_msg, "%s", e.msg);
    atomic_store(&a->job_rc, rc);
    lb_doc_free(&c->snap);
    free(c);
    atomic_store(&a->job_done, 1);
    return NULL;
}

int lb_start_job(lb_app *a, lb_job kind, size_t steps)
{
    job_ctx *c = calloc(1, sizeof *c);
    if (!c || lb_doc_copy(&c->snap, &a->doc)) {
        free(c);
        lb_note(a, "out of memory");
        return -1;
    }
    c->a = a;
    atomic_store(&a->job_done, 0), atomic_store(&a->job_cancel, 0), atomic_store(&a->job_step, 0);
    atomic_store(&a->job_steps, steps);
    atomic_store(&a->job, kind);
    memset(&a->job_model, 0, sizeof a->job_model);
    if (pthread_create(&a->job_thread, NULL, job_main, c)) {
        atomic_store(&a->job, LB_JOB_NONE);
        lb_doc_free(&c->snap);
        free(c);
        lb_note(a, "cannot start a thread");
        return -1;
    }
    return 0;
}

int lb_app_train(lb_app *a)
{
    size_t n = 0;
    for (size_t i = 0; i < a->ses.ns; i++)
        n += a->doc.lab[i] != NULL;
    if (atomic_load(&a->job) != LB_JOB_NONE || atomic_load(&a->joint_state) == 0) {
        lb_note(a, "busy: wait for the features and the running job");
        return -1;
    }
    if (n < 2) {
        lb_note(a, "%zu shape%s accepted; accept at least 2 (Space) before training", n, n == 1 ? "" : "s");
        return -1;
    }
    lb_note(a, "training on %zu shapes (c cancels)", n);
    /* training's iterations, then the tuning's two steps (the folds trained, the clean-up tuned) */
    size_t steps = (size_t)(a->ses.params.iters > 0 ? a->ses.params.iters : 1) + (a->ses.params.tune_folds ? 2 : 0);
    return lb_start_job(a, LB_JOB_TRAIN, steps);
}

int lb_app_segment(lb_app *a)
{
    if (atomic_load(&a->job) != LB_JOB_NONE || atomic_load(&a->joint_state) == 0) {
        lb_note(a, "busy: wait for the features and the running job");
        return -1;
    }
    if (!a->doc.model) {
        lb_note(a, "no model yet: accept shapes and train (m) first");
        return -1;
    }
    if (!lb_app_model_fits(a)) {
        lb_note(a, "the model was trained with other descriptor weights: m trains with these (or u goes back)");
        return -1;
    }
    size_t n = 0;
    for (size_t i = 0; i < a->ses.ns; i++)
        n += !a->doc.lab[i] && a->ready[i] == 1;
    if (!n) {
        lb_note(a, "every shape is labeled; nothing to segment");
        return -1;
    }
    lb_note(a, "segmenting %zu shapes (c cancels)", n);
    return lb_start_job(a, LB_JOB_SEGMENT, n);
}

void lb_app_cancel(lb_app *a)
{
    if (atomic_load(&a->job) != LB_JOB_NONE) {
        atomic_store(&a->job_cancel, 1);
        lb_note(a, "cancelling...");
    }
}

/* dir/label-names.txt for the model's labels, named as the document names them now (names given after
 * training included; the model's own where the document has none). */
static int write_legend(const lb_app *a, const char *dir, ps_error *e)
{
    ps_model m = a->doc.model->m; /* a shallow copy: only its labels and joins are read */
    char *names = calloc((size_t)m.k * PS_LABEL_NAME_MAX + 1, 1);
    if (!names)
        return ps_fail(e, PS_EFAIL, "out of memory");
    for (uint32_t l = 0; l < m.k; l++) {
        char buf[PS_LABEL_NAME_MAX];
        const char *nm = lb_doc_name(&a->doc, l);
        snprintf(names + (size_t)l * PS_LABEL_NAME_MAX, PS_LABEL_NAME_MAX, "%s",
                 nm ? nm : ps_model_label_name(&a->doc.model->m, l, buf));
    }
    m.names = names;
    int rc = seg_output_names(&m, dir, e);
    free(names);
    return rc;
}

static void finish_job(lb_app *a)
{
    pthread_join(a->job_thread, NULL);
    lb_job kind = (lb_job)atomic_load(&a->job);
    int rc = atomic_load(&a->job_rc);
    atomic_store(&a->job, LB_JOB_NONE);
    if (rc) {
        lb_note(a, "%s: %s", kind == LB_JOB_TRAIN ? "training" : kind == LB_JOB_FIT ? "fit" : "segmentation", a->job_msg);
        ps_model_free(&a->job_model);
        for (size_t i = 0; i < a->ses.ns; i++)
            lb_blob_unref(a->job_pred[i]), a->job_pred[i] = NULL;
        return;
    }
    if (kind == LB_JOB_FIT) {
        lb_fit_apply(a);
        return;
    }
    ps_error e; /* names given while it trained */
    if (kind == LB_JOB_TRAIN &&
        ps_model_set_names(&a->job_model, (const char(*)[PS_LABEL_NAME_MAX])a->doc.names, a->doc.nnames, &e)) {
        lb_note(a, "training: %s", e.msg);
        ps_model_free(&a->job_model);
        return;
    }
    if (lb_begin(a))
        return;
    if (kind == LB_JOB_TRAIN) {
        lb_modelref *m = calloc(1, sizeof *m);
        if (!m) {
            ps_model_free(&a->job_model);
            lb_note(a, "out of memory");
            return;
        }
        m->refs = 1, m->serial = a->ses.next_serial++, m->m = a->job_model;
        memset(&a->job_model, 0, sizeof a->job_model);
        lb_model_unref(a->doc.model);
        a->doc.model = m;
        lb_commit(a, "train");
        if (m->m.params.tune_folds) /* the model holds the folds' networks too */
            lb_note(a, "trained: %u labels, %d networks, clean-up tuned on %d folds; s segments the remaining shapes",
                 m->m.k, m->m.params.nets, m->m.params.tune_folds);
        else
            lb_note(a, "trained: %u labels, %d network%s; s segments the remaining shapes", m->m.k, m->m.params.nets,
                 m->m.params.nets == 1 ? "" : "s");
        return;
    }
    char dir[4200];
    snprintf(dir, sizeof dir, "%s/predicted", a->ses.dir);
    size_t n = 0;
    for (size_t i = 0; i < a->ses.ns; i++) {
        lb_blob *b = a->job_pred[i];
        if (!b)
            continue;
        a->job_pred[i] = NULL;
        b->serial = a->ses.next_serial++;
        if (seg_output_write(&a->prep[i].shape, b->face, b->label, dir, a->ses.stem[i], 1, NULL, &e))
            lb_note(a, "%s", e.msg);
        lb_blob_unref(a->doc.pred[i]);
        a->doc.pred[i] = b;
        n++;
    }
    if (n && a->doc.model && write_legend(a, dir, &e)) /* the legend, as segment writes it */
        lb_note(a, "%s", e.msg);
    a->box_dirty = 0;
    lb_commit(a, "segment");
    lb_note(a, "segmented %zu shapes into %s; n / p to review them", n, dir);
}

int lb_app_poll(lb_app *a)
{
    int changed = 0;
    if (atomic_load(&a->job) != LB_JOB_NONE && atomic_load(&a->job_done)) {
        finish_job(a);
        changed = 1;
    }
    if (!a->changed_noted && atomic_load(&a->nprepared) == a->ses.ns) { /* once every shape is loaded */
        a->changed_noted = 1;
        size_t n = 0, first = 0;
        for (size_t i = 0; i < a->ses.ns; i++)
            if (lb_app_state(a, i) == LB_CHANGED && !n++)
                first = i;
        if (n) {
            lb_note(a, "%s%s changed after labelling: accept again or restore the file", a->ses.path[first],
                 n > 1 ? " (and others)" : "");
            changed = 1;
        }
    }
    return changed;
}
