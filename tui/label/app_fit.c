/* app_fit.c — key f: the descriptor weighting and joint box whose previews agree best with the segmentations
 * painted for some shapes (reference/<name>.seg), found as the benchmark's simulated user finds its own: every
 * weighting the keys 1-5 reach, the box corner over bench_user's grid. A background job on copies of the patch
 * features; the result is folded in as one undoable action (app_jobs.c). */
#include "app_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../core/hash.h"
#include "../../core/patch_rand.h"
#include "../bench_user.h"

/* The weightings tried: every one keys 1-5 reach (the document's SDF weight kept), in a fixed order. */
enum { NVARIANTS = 2 * 2 * 3 * 2 * 2 };
static void variants(const lb_doc *d, double (*w)[PS_N_DESCRIPTORS], ps_patch_rep *rep)
{
    const double *agd = lb_agd_steps, *gc = lb_gc_steps, *an = lb_aniso_steps, *tu = lb_tube_steps;
    static const ps_patch_rep reps[] = {PS_REP_AREA_MEAN, PS_REP_CLOSEST_TO_MEAN};
    size_t n = 0;
    for (int r = 0; r < 2; r++)
        for (int t = 0; t < 2; t++)
            for (int x = 0; x < 3; x++)
                for (int g = 0; g < 2; g++)
                    for (int q = 0; q < 2; q++, n++) {
                        w[n][0] = agd[q], w[n][1] = d->weight[1], w[n][2] = gc[g], w[n][3] = an[x], w[n][4] = tu[t];
                        rep[n] = reps[r];
                    }
}

/* One weighting's joint rows and decision graph over the ready shapes (in order, as the workstation builds
 * them), through the session's cache, so applying the winner afterwards finds its graph there. */
static int weighted_graph(lb_app *a, const double *w, ps_patch_rep rep, ps_joint *j, ps_dpc *d, ps_error *e)
{
    size_t ns = a->ses.ns, m = 0;
    ps_prepared *sub = calloc(ns + 1, sizeof *sub);
    if (!sub)
        return ps_fail(e, PS_EFAIL, "out of memory");
    int rc = PS_OK;
    uint64_t key = PS_FNV1A_INIT;
    for (size_t i = 0; i < ns && rc == PS_OK; i++) {
        if (atomic_load(&a->ready[i]) != 1)
            continue;
        const ps_prepared *s = &a->prep[i];
        double *tri = malloc((s->shape.mesh.nt * PS_N_DESCRIPTORS + 1) * sizeof *tri);
        if (!tri) {
            rc = ps_fail(e, PS_EFAIL, "out of memory");
            break;
        }
        sub[m].shape = s->shape; /* shared, read only: the weighting keys wait for the job */
        rc = ps_patch_graph_reweighted(&s->shape, &s->pg, a->unw[i], w, rep, tri, &sub[m].pg, e);
        free(tri);
        if (rc == PS_OK)
            m++;
        key = ps_fnv1a64(key, &a->key[i], sizeof a->key[i]);
    }
    if (rc == PS_OK)
        rc = ps_joint_rows(sub, m, j, e);
    if (rc == PS_OK) {
        ps_seg_params p = a->ses.params;
        memcpy(p.weight, w, sizeof p.weight);
        p.rep = rep;
        if ((rc = lb_dpc_cached(a, j, lb_graph_key(key, &p), d, e)))
            ps_joint_free(j);
    }
    for (size_t i = 0; i < m; i++)
        ps_patch_graph_free(&sub[i].pg);
    free(sub);
    return rc;
}

/* The mean preview 1 - RI of box (rho0, delta0) on graph d over the scored shapes; INFINITY when it selects
 * fewer than 2 centres. */
static double box_score(const ps_dpc *d, const ps_joint *j, ps_patch_rand *pr, const size_t *shapes, size_t ns,
                        double rho0, double delta0, uint32_t *lab)
{
    uint32_t c[256];
    size_t k = ps_dpc_centers_box(d, rho0, delta0, c, 256);
    ps_error e;
    if (k < 2 || k > 256 || ps_dpc_assign(d, c, k, lab, &e))
        return INFINITY;
    double s = 0;
    for (size_t t = 0; t < ns; t++)
        s += ps_patch_rand_score(&pr[t], lab + j->offset[shapes[t]], NULL) / (double)ns;
    return s;
}

int lb_fit_run(lb_app *a, const lb_doc *snap, ps_error *e)
{
    double w[NVARIANTS][PS_N_DESCRIPTORS];
    ps_patch_rep rep[NVARIANTS];
    variants(snap, w, rep);
    size_t nv = NVARIANTS, ns = a->ses.ns, nref = 0;
    size_t *shapes = malloc((ns + 1) * sizeof *shapes);
    ps_patch_rand *pr = calloc(ns + 1, sizeof *pr);
    int rc = shapes && pr ? PS_OK : ps_fail(e, PS_EFAIL, "out of memory");
    /* the scored shapes' rows in the joint graph: its shapes are the ready ones, in order */
    for (size_t i = 0, row = 0; rc == PS_OK && i < ns; i++) {
        if (atomic_load(&a->ready[i]) != 1)
            continue;
        if (a->ref[i]) {
            rc = ps_patch_rand_init(&pr[nref], &a->prep[i].shape, &a->prep[i].pg, a->ref[i], 0, e);
            if (rc == PS_OK)
                shapes[nref++] = row;
        }
        row++;
    }
    a->fit.nref = nref, a->fit.score = a->fit.was = INFINITY, a->fit.moves = 0;
    for (size_t v = 0; rc == PS_OK && v < nv; v++) {
        if (atomic_load(&a->job_cancel)) {
            rc = ps_fail(e, PS_EFAIL, "cancelled");
            break;
        }
        ps_joint j;
        ps_dpc d;
        memset(&j, 0, sizeof j), memset(&d, 0, sizeof d);
        if ((rc = weighted_graph(a, w[v], rep[v], &j, &d, e)))
            break;
        uint32_t *lab = malloc((d.n + 1) * sizeof *lab);
        if (!lab) {
            rc = ps_fail(e, PS_EFAIL, "out of memory");
        } else {
            ps_selection sel = {0};
            int moves = 0;
            double s = bench_user_search_shapes(&d, &j, pr, shapes, nref, 14, a->threads, lab, &sel, &moves);
            a->fit.moves += moves;
            if (s < a->fit.score) /* ties to the first weighting, in variants' order */
                a->fit.score = s, memcpy(a->fit.w, w[v], sizeof a->fit.w), a->fit.rep = rep[v],
                a->fit.rho0 = sel.rho0, a->fit.delta0 = sel.delta0;
            if (memcmp(w[v], snap->weight, sizeof w[v]) == 0 && rep[v] == snap->rep && snap->joint.rho0 >= 0)
                a->fit.was = box_score(&d, &j, pr, shapes, nref, snap->joint.rho0, snap->joint.delta0, lab);
        }
        free(lab);
        ps_dpc_free(&d);
        ps_joint_free(&j);
        atomic_fetch_add(&a->job_step, 1);
    }
    if (rc == PS_OK && !isfinite(a->fit.score))
        rc = ps_fail(e, PS_EINPUT, "no box of 2 to 40 centres on any weighting");
    for (size_t t = 0; t < nref; t++)
        ps_patch_rand_free(&pr[t]);
    free(pr), free(shapes);
    return rc;
}

int lb_app_fit(lb_app *a)
{
    if (atomic_load(&a->job) != LB_JOB_NONE || atomic_load(&a->joint_state) != 1) {
        lb_note(a, "busy: wait for the features and the running job");
        return -1;
    }
    size_t n = 0, refused = 0;
    char *why = a->fit.why;
    why[0] = 0;
    for (size_t i = 0; i < a->ses.ns; i++) { /* read here, so the job only reads them */
        if (lb_ref_load(a, i) && !refused++)
            snprintf(why, sizeof a->fit.why, "%s", a->message); /* the first refusal's note: file and line */
        n += a->ref[i] != NULL;
    }
    a->fit.refused = refused; /* told again when the fit ends */
    if (!n) {
        if (!refused)
            lb_note(a, "no reference to fit to: put a shape's painted segmentation in %s/reference/<name>.seg", a->ses.dir);
        return -1;
    }
    if (refused)
        lb_note(a, "fitting to %zu reference%s (c cancels); %zu refused: %s", n, n == 1 ? "" : "s", refused, why);
    else
        lb_note(a, "fitting the weighting and the box to %zu reference%s (c cancels)", n, n == 1 ? "" : "s");
    return lb_start_job(a, LB_JOB_FIT, NVARIANTS);
}

void lb_fit_apply(lb_app *a)
{
    if (lb_begin(a))
        return;
    a->doc.per_shape = 0; /* the fit is the joint box's */
    ps_error e;
    int rc = lb_set_weighting(a, a->fit.w, a->fit.rep, a->fit.rho0, a->fit.delta0, &e);
    const double *w = a->doc.weight;
    const char *rn = a->doc.rep == PS_REP_AREA_MEAN ? "mean" : "closest";
    char what[300];
    snprintf(what, sizeof what, "fit %zu weights %.3g %.3g %.3g %.3g %.3g %s box %.17g %.17g", a->fit.nref, w[0], w[1],
             w[2], w[3], w[4], rn, a->fit.rho0, a->fit.delta0);
    lb_commit(a, what);
    char was[64] = "", refused[600] = "";
    if (isfinite(a->fit.was))
        snprintf(was, sizeof was, " (the box before: %.3f)", a->fit.was);
    if (a->fit.refused)
        snprintf(refused, sizeof refused, "; %zu refused: %s", a->fit.refused, a->fit.why);
    if (rc)
        lb_note(a, "fit: %s", e.msg);
    else
        lb_note(a, "fitted to %zu reference%s: weights AGD %.3g GC %.3g aniso %.3g tube %.3g, patch %s and its best box; "
                   "their previews' 1-RI %.3f%s%s%s",
                a->fit.nref, a->fit.nref == 1 ? "" : "s", w[0], w[2], w[3], w[4], rn, a->fit.score, was,
                a->doc.model && !lb_app_model_fits(a) ? "; the model has other weights (m trains with these)" : "",
                refused);
}
