/* app_weights.c — the descriptor weighting of the workstation's graphs (keys 1-5): the document holds it, the
 * prepared shapes are reweighted from their unweighted face features and the decision graphs rebuilt, so a
 * user compares weightings by their previews, as the benchmark's simulated user does (`bench --try-weights`).
 * The over-segmentation and the descriptors do not depend on it: nothing is computed again but the graphs. */
#include "app_int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* The values each key steps through: those `bench --try-weights tube` compares, and the anisotropy's default */
const double lb_agd_steps[2] = {0.3, 1}, lb_gc_steps[2] = {0.15, 1}, lb_aniso_steps[3] = {0.01, PS_ANISO_WEIGHT, 1},
             lb_tube_steps[2] = {0, PS_TUBE_WEIGHT};

/* the step after v (the first one above it, or the first of all) */
static double next_step(const double *steps, size_t n, double v)
{
    for (size_t i = 0; i < n; i++)
        if (steps[i] > v)
            return steps[i];
    return steps[0];
}

int lb_weights_applied(const lb_app *a, const lb_doc *d)
{
    return memcmp(a->ses.params.weight, d->weight, sizeof d->weight) == 0 && a->ses.params.rep == d->rep;
}

int lb_app_model_fits(const lb_app *a)
{
    const ps_seg_params *m = &a->doc.model->m.params;
    return memcmp(m->weight, a->doc.weight, sizeof m->weight) == 0 && m->rep == a->doc.rep;
}

/* The joint rows and decision graph again over the ready shapes, as the preparation worker builds them. */
static int rebuild_joint(lb_app *a, ps_error *e)
{
    ps_joint_free(&a->joint);
    ps_dpc_free(&a->jdpc);
    free(a->jlabel), a->jlabel = NULL;
    uint64_t jkey = 0;
    int rc = lb_joint_rows_ready(a, a->joint_of, &jkey, e);
    if (!rc) {
        memcpy(a->goff, a->joint.offset, (a->joint.ns + 1) * sizeof *a->goff);
        rc = lb_joint_graph(a, jkey, e);
    }
    if (rc) { /* nothing to draw or accept on until the weighting changes again */
        snprintf(a->joint_fail, sizeof a->joint_fail, "%.250s", e->msg);
        atomic_store(&a->graph_state, -1), atomic_store(&a->joint_state, -1);
    } else
        atomic_store(&a->graph_state, 1), atomic_store(&a->joint_state, 1);
    return rc;
}

int lb_weights_apply(lb_app *a, ps_error *e)
{
    if (lb_weights_applied(a, &a->doc))
        return PS_OK;
    memcpy(a->ses.params.weight, a->doc.weight, sizeof a->doc.weight);
    a->ses.params.rep = a->doc.rep;
    a->graph_gen++; /* the same ps_dpc structs hold other graphs: the view's dot positions are stale */
    for (size_t i = 0; i < a->ses.ns; i++) {
        if (a->own_ok[i] == 1)
            ps_dpc_free(&a->own[i]);
        a->own_ok[i] = 0; /* built again on first use */
        if (atomic_load(&a->ready[i]) != 1)
            continue;
        int rc = ps_prepared_reweight(&a->prep[i], a->unw[i], a->doc.weight, a->doc.rep, e);
        if (rc) { /* out of memory: the shape is lost for this run, as a failed preparation */
            ps_prepared_free(&a->prep[i]);
            free(a->fail[i]);
            a->fail[i] = strdup(e->msg);
            atomic_store(&a->ready[i], -1);
        }
    }
    return rebuild_joint(a, e);
}

int lb_set_weighting(lb_app *a, const double *w, ps_patch_rep rep, double rho0, double delta0, ps_error *e)
{
    memcpy(a->doc.weight, w, sizeof a->doc.weight);
    a->doc.rep = rep;
    a->doc.joint.rho0 = rho0, a->doc.joint.delta0 = delta0;
    for (size_t i = 0; i < a->ses.ns; i++) {
        a->doc.own[i].rho0 = a->doc.own[i].delta0 = -1;
        free(a->doc.rel[i]), a->doc.rel[i] = NULL;
    }
    a->pick = -1, a->box_dirty = 0;
    int rc = lb_weights_apply(a, e);
    lb_app_relabel(a);
    return rc;
}

int lb_app_weight(lb_app *a, int which)
{
    if (atomic_load(&a->job) != LB_JOB_NONE || atomic_load(&a->joint_state) != 1) {
        lb_note(a, "busy: wait for the features and the running job");
        return -1;
    }
    double w[PS_N_DESCRIPTORS];
    memcpy(w, a->doc.weight, sizeof w);
    ps_patch_rep rep = a->doc.rep;
    switch (which) {
    case 0: w[0] = next_step(lb_agd_steps, 2, w[0]); break;
    case 1: w[2] = next_step(lb_gc_steps, 2, w[2]); break;
    case 2: w[3] = next_step(lb_aniso_steps, 3, w[3]); break;
    case 3: w[4] = next_step(lb_tube_steps, 2, w[4]); break;
    default: rep = rep == PS_REP_AREA_MEAN ? PS_REP_CLOSEST_TO_MEAN : PS_REP_AREA_MEAN;
    }
    if (lb_begin(a))
        return -1;
    /* thresholds on another graph mean nothing here: every box starts where the automatic choice would */
    ps_error e;
    int rc = lb_set_weighting(a, w, rep, -1, -1, &e);
    const char *rn = rep == PS_REP_AREA_MEAN ? "mean" : "closest";
    char what[200];
    snprintf(what, sizeof what, "weights %.3g %.3g %.3g %.3g %.3g %s", w[0], w[1], w[2], w[3], w[4], rn);
    lb_commit(a, what);
    if (rc)
        lb_note(a, "weights: %s", e.msg);
    else {
        size_t nl = 0;
        for (size_t i = 0; i < a->ses.ns; i++)
            nl += (size_t)lb_app_labeled(a, i);
        /* the accepted labellings stay as they are, and the new graph's clusters take their ids (joint_map) */
        char kept[96] = "";
        if (nl)
            snprintf(kept, sizeof kept, "; %zu accepted shape%s %s", nl, nl == 1 ? "" : "s",
                     nl == 1 ? "keeps its labels" : "keep their labels");
        lb_note(a, "weights AGD %.3g SDF %.3g GC %.3g aniso %.3g tube %.3g, patch %s: the boxes start over%s%s", w[0],
                w[1], w[2], w[3], w[4], rn, kept,
                a->doc.model && !lb_app_model_fits(a) ? "; the model has other weights (m trains with these)" : "");
    }
    return rc ? -1 : 0;
}
