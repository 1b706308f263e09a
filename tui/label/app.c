/* app.c — the workstation's state (see app.h): shapes prepared in the background, and every action on the
 * document (box moves, accepts, takes, names, labels by hand, undo and redo), each one lb_begin, the change
 * and lb_commit, so the session file always holds a whole action. The graph and its box's labelling are in
 * app_box.c, the training and segmentation jobs in app_jobs.c. */
#include "app.h"
#include "app_int.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../../core/hash.h"
#include "../../core/parallel.h"
#include "../../core/prep_cache.h"
#include "../../render/palette.h"
#include "../seg_output.h"

void lb_note(lb_app *a, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a->message, sizeof a->message, fmt, ap);
    va_end(ap);
}

/* --- background preparation ------------------------------------------------------------------------ */

static void key_range(void *ctx, size_t begin, size_t end, int w)
{
    (void)w;
    lb_app *a = ctx;
    for (size_t i = begin; i < end && !atomic_load(&a->stop); i++) {
        ps_error e;
        a->key[i] = ps_prep_key(a->ses.path[i], &a->ses.params, &e); /* 0: unreadable, reported below */
    }
}

static void prep_range(void *ctx, size_t begin, size_t end, int w)
{
    (void)w;
    lb_app *a = ctx;
    char cache[4200];
    snprintf(cache, sizeof cache, "%s/cache", a->ses.dir);
    ps_seg_params p = a->ses.params;
    p.threads = 1; /* parallel over shapes instead: the results never depend on it */
    for (size_t i = begin; i < end && !atomic_load(&a->stop); i++) {
        ps_error e;
        int hit = 0;
        ps_error_clear(&e);
        uint64_t k = a->key[i] ? a->key[i] : ps_prep_key(a->ses.path[i], &p, &e);
        int rc = k ? ps_prepare_cached_unweighted(a->ses.path[i], &p, cache, k, &a->prep[i], &hit, &a->unw[i], &e)
                   : e.code;
        a->key[i] = k;
        if (rc) {
            a->fail[i] = strdup(e.msg);
            atomic_store(&a->ready[i], -1);
        } else {
            if (hit)
                atomic_fetch_add(&a->ncached, 1);
            a->fp[i] = ps_mesh_fingerprint(&a->prep[i].shape.mesh);
            atomic_store(&a->ready[i], 1);
        }
        atomic_fetch_add(&a->nprepared, 1);
    }
}

uint64_t lb_graph_key(uint64_t k, const ps_seg_params *p)
{
    k = ps_fnv1a64(k, p->weight, sizeof p->weight);
    uint64_t rep = (uint64_t)p->rep;
    return ps_fnv1a64(k, &rep, sizeof rep);
}

int lb_joint_rows_ready(lb_app *a, long *of, uint64_t *jkey, ps_error *e)
{
    ps_prepared *sub = malloc((a->ses.ns + 1) * sizeof *sub);
    if (!sub)
        return ps_fail(e, PS_EFAIL, "out of memory");
    uint64_t k = PS_FNV1A_INIT; /* the joint graph's input: the ready shapes' content keys in order */
    size_t m = 0;
    for (size_t i = 0; i < a->ses.ns; i++) {
        of[i] = -1;
        if (atomic_load(&a->ready[i]) == 1) {
            k = ps_fnv1a64(k, &a->key[i], sizeof a->key[i]);
            of[i] = (long)m, sub[m++] = a->prep[i];
        }
    }
    *jkey = lb_graph_key(k, &a->ses.params);
    int rc = m < 1 ? ps_fail(e, PS_EINPUT, "no shape could be read") : ps_joint_rows(sub, m, &a->joint, e);
    free(sub);
    return rc;
}

int lb_dpc_cached(const lb_app *a, const ps_joint *j, uint64_t key, ps_dpc *out, ps_error *e)
{
    char cache[4200];
    snprintf(cache, sizeof cache, "%.4000s/cache", a->ses.dir);
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    dp.threads = a->threads;
    int hit = 0;
    return ps_dpc_cached(j->x, j->n, j->dim, &dp, key, cache, out, &hit, e);
}

int lb_joint_graph(lb_app *a, uint64_t jkey, ps_error *e)
{
    int rc = lb_dpc_cached(a, &a->joint, jkey, &a->jdpc, e);
    if (!rc && !(a->jlabel = malloc((a->joint.n + 1) * sizeof *a->jlabel))) {
        ps_dpc_free(&a->jdpc);
        rc = ps_fail(e, PS_EFAIL, "out of memory");
    }
    return rc;
}

/* The decision graph straight from the cache, before any shape is loaded: the content keys name the
 * shapes, the cached entries' headers give their patch counts. Only an entry written for exactly these
 * shapes (all of them prepared) can match, so the shapes loaded afterwards agree with it. */
static int early_graph(lb_app *a, const char *cache, const ps_dpc_params *dp)
{
    uint64_t k = PS_FNV1A_INIT;
    size_t m = 0;
    a->goff[0] = 0;
    for (size_t i = 0; i < a->ses.ns; i++) {
        size_t np = a->key[i] ? ps_prep_cache_patches(cache, a->key[i]) : 0;
        if (!np)
            return 0;
        a->joint_of[i] = (long)m;
        a->goff[m + 1] = a->goff[m] + np;
        m++;
        k = ps_fnv1a64(k, &a->key[i], sizeof a->key[i]);
    }
    if (!ps_dpc_cache_read(a->goff[m], ps_n_descriptors, dp, lb_graph_key(k, &a->ses.params), cache, &a->jdpc))
        return 0;
    if (!(a->jlabel = malloc((a->goff[m] + 1) * sizeof *a->jlabel))) {
        ps_dpc_free(&a->jdpc);
        return 0;
    }
    atomic_store(&a->graph_state, 1);
    return 1;
}

static void joint_failed(lb_app *a, const char *why)
{
    snprintf(a->joint_fail, sizeof a->joint_fail, "%.250s", why);
    if (atomic_load(&a->graph_state) != 1)
        atomic_store(&a->graph_state, -1);
    atomic_store(&a->joint_state, -1);
}

static void *worker(void *arg)
{
    lb_app *a = arg;
    char cache[4200];
    snprintf(cache, sizeof cache, "%s/cache", a->ses.dir);
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    dp.threads = a->threads;
    ps_parallel_for(a->threads, a->ses.ns, 1, key_range, a);
    int early = !atomic_load(&a->stop) && early_graph(a, cache, &dp);
    ps_parallel_for(a->threads, a->ses.ns, 1, prep_range, a);
    if (atomic_load(&a->stop))
        return NULL;
    uint64_t jkey = 0;
    long *of = malloc((a->ses.ns + 1) * sizeof *of);
    ps_error e;
    if (!of || lb_joint_rows_ready(a, of, &jkey, &e)) {
        joint_failed(a, !of ? "out of memory" : e.msg);
    } else if (early) {
        int same = a->joint.ns == a->ses.ns && a->joint.n == a->jdpc.n;
        for (size_t i = 0; same && i <= a->joint.ns; i++)
            same = a->joint.offset[i] == a->goff[i];
        if (same)
            atomic_store(&a->joint_state, 1);
        else
            joint_failed(a, "the cached decision graph does not match the shapes: remove the session's cache/");
    } else {
        memcpy(a->joint_of, of, a->ses.ns * sizeof *of);
        memcpy(a->goff, a->joint.offset, (a->joint.ns + 1) * sizeof *a->goff);
        if (lb_joint_graph(a, jkey, &e))
            joint_failed(a, e.msg);
        else
            atomic_store(&a->graph_state, 1), atomic_store(&a->joint_state, 1);
    }
    free(of);
    return NULL;
}

int lb_app_open(lb_app *a, const char *dir, char **paths, size_t n, const ps_seg_params *p, int threads, ps_error *err)
{
    memset(a, 0, sizeof *a);
    a->pick = -1, a->last_label = -1;
    int resumed;
    /* before the lock creates dir, so a mistyped folder is not left behind as an empty session skeleton */
    int rc = lb_session_check_args(dir, paths, n, err);
    if (rc)
        return rc;
    rc = lb_session_lock(dir, &a->lock_fd, err);
    if (rc)
        return rc;
    if ((rc = lb_session_open(&a->ses, &a->doc, dir, paths, n, p, &resumed, err))) {
        lb_session_unlock(a->lock_fd);
        a->lock_fd = -1;
        return rc;
    }
    size_t ns = a->ses.ns;
    a->threads = threads;
    a->ses.params.threads = threads;
    a->prep = calloc(ns + 1, sizeof *a->prep);
    a->fail = calloc(ns + 1, sizeof *a->fail);
    a->ready = calloc(ns + 1, sizeof *a->ready);
    a->joint_of = calloc(ns + 1, sizeof *a->joint_of);
    a->own = calloc(ns + 1, sizeof *a->own);
    a->own_ok = calloc(ns + 1, sizeof *a->own_ok);
    a->job_pred = calloc(ns + 1, sizeof *a->job_pred);
    a->key = calloc(ns + 1, sizeof *a->key), a->fp = calloc(ns + 1, sizeof *a->fp);
    a->unw = calloc(ns + 1, sizeof *a->unw);
    a->ref = calloc(ns + 1, sizeof *a->ref), a->ref_read = calloc(ns + 1, 1), a->ref_score = NAN;
    a->goff = calloc(ns + 2, sizeof *a->goff);
    if (!a->goff || !a->key || !a->unw || !a->fp || !a->ref || !a->ref_read || !a->prep || !a->fail || !a->ready || !a->joint_of || !a->own || !a->own_ok || !a->job_pred) {
        lb_app_close(a);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t i = 0; i < ns; i++)
        atomic_init(&a->ready[i], 0);
    if (pthread_create(&a->worker, NULL, worker, a)) {
        lb_app_close(a);
        return ps_fail(err, PS_EFAIL, "cannot start the feature worker");
    }
    a->worker_started = 1;
    lb_note(a, resumed ? "resumed the session in %s" : "new session in %s", dir);
    return PS_OK;
}

static void clear_stack(lb_doc *s, size_t *n)
{
    for (size_t i = 0; i < *n; i++)
        lb_doc_free(&s[i]);
    *n = 0;
}

void lb_app_close(lb_app *a)
{
    if (a->ses.ns)
        lb_app_flush(a);
    atomic_store(&a->stop, 1);
    if (atomic_load(&a->job) != LB_JOB_NONE) {
        atomic_store(&a->job_cancel, 1);
        pthread_join(a->job_thread, NULL);
        ps_model_free(&a->job_model);
        for (size_t i = 0; a->job_pred && i < a->ses.ns; i++)
            lb_blob_unref(a->job_pred[i]);
    }
    if (a->worker_started)
        pthread_join(a->worker, NULL);
    for (size_t i = 0; a->prep && i < a->ses.ns; i++) {
        if (a->ready[i] == 1)
            ps_prepared_free(&a->prep[i]);
        free(a->fail[i]), free(a->ref ? a->ref[i] : NULL), free(a->unw ? a->unw[i] : NULL);
        if (a->own_ok && a->own_ok[i] == 1)
            ps_dpc_free(&a->own[i]);
    }
    ps_joint_free(&a->joint);
    ps_dpc_free(&a->jdpc);
    free(a->goff);
    clear_stack(a->undo, &a->nundo);
    clear_stack(a->redo, &a->nredo);
    free(a->undo), free(a->redo);
    free(a->prep), free(a->fail), free((void *)a->ready), free(a->joint_of), free(a->own), free(a->own_ok);
    free(a->job_pred), free(a->key), free(a->unw), free(a->fp), free(a->ref), free(a->ref_read), free(a->jlabel), free(a->olabel), free(a->map), free(a->map0), free(a->face);
    lb_doc_free(&a->doc);
    lb_session_close(&a->ses);
    lb_session_unlock(a->lock_fd);
    memset(a, 0, sizeof *a);
    a->lock_fd = -1;
}

int lb_fits(const lb_app *a, const lb_blob *b, size_t i)
{
    return lb_blob_fits(b, &a->prep[i], a->fp[i]);
}

int lb_app_labeled(const lb_app *a, size_t i)
{
    return a->doc.lab[i] && (atomic_load(&a->ready[i]) != 1 || lb_fits(a, a->doc.lab[i], i));
}

int lb_app_busy(const lb_app *a)
{
    return atomic_load(&a->joint_state) == 0 || atomic_load(&a->job) != LB_JOB_NONE;
}

lb_state lb_app_state(const lb_app *a, size_t i)
{
    int r = atomic_load(&a->ready[i]);
    if (r < 0)
        return LB_FAILED;
    if (r == 1 && ((a->doc.lab[i] && !lb_fits(a, a->doc.lab[i], i)) || (a->doc.pred[i] && !lb_fits(a, a->doc.pred[i], i))))
        return LB_CHANGED;
    if (a->doc.lab[i])
        return LB_LABELED;
    if (a->doc.pred[i])
        return LB_PREDICTED;
    return r ? LB_UNLABELED : LB_PENDING;
}

/* --- actions ---------------------------------------------------------------------------------------- */

static int push(lb_doc **st, size_t *n, size_t *cap, const lb_doc *d)
{
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 64;
        lb_doc *p = realloc(*st, c * sizeof *p);
        if (!p)
            return -1;
        *st = p, *cap = c;
    }
    if (lb_doc_copy(&(*st)[*n], d))
        return -1;
    (*n)++;
    return 0;
}

int lb_begin(lb_app *a)
{
    if (push(&a->undo, &a->nundo, &a->capundo, &a->doc)) {
        lb_note(a, "out of memory");
        return -1;
    }
    clear_stack(a->redo, &a->nredo);
    return 0;
}

void lb_commit(lb_app *a, const char *what)
{
    char line[700];
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    size_t o = strftime(line, sizeof line, "%Y-%m-%dT%H:%M:%SZ ", &tm);
    snprintf(line + o, sizeof line - o, "%s", what);
    size_t n = strlen(a->pending), m = strlen(line);
    if (n + m + 2 < sizeof a->pending) {
        if (n)
            a->pending[n++] = '\n';
        memcpy(a->pending + n, line, m + 1);
    }
    a->unsaved = 1;
}

int lb_app_flush(lb_app *a)
{
    if (!a->unsaved)
        return 0;
    ps_error e;
    if (lb_session_save(&a->ses, &a->doc, &e) || (a->pending[0] && lb_session_log(&a->ses, a->pending, &e))) {
        lb_note(a, "NOT SAVED: %s", e.msg);
        return -1;
    }
    a->pending[0] = 0;
    a->unsaved = 0;
    return 0;
}

int lb_app_move_box(lb_app *a, int dx, int dy, int big)
{
    lb_graph g;
    if (!lb_app_graph(a, &g)) {
        lb_note(a, "the decision graph is not ready yet");
        return -1;
    }
    double rlo, rhi, dlo, dhi, step = big ? 0.1 : 0.02;
    lb_graph_range(g.dpc, &rlo, &rhi, &dlo, &dhi);
    double u = lb_axis(a, g.box.rho0, rlo, rhi) + dx * step, v = lb_axis(a, g.box.delta0, dlo, dhi) + dy * step;
    u = fmin(fmax(u, 0), 1), v = fmin(fmax(v, 0), 1);
    /* only the coordinate that moved changes: the axis round trip is not exact, and a threshold sitting on
     * a point (the automatic start does) must not drop it */
    lb_box nb = {dx ? lb_axis_inv(a, u, rlo, rhi) : g.box.rho0, dy ? lb_axis_inv(a, v, dlo, dhi) : g.box.delta0};
    if (nb.rho0 == g.box.rho0 && nb.delta0 == g.box.delta0)
        return 0;
    if (lb_begin(a))
        return -1;
    if (a->doc.per_shape) /* the clusters change with the box: the ones labelled by hand no longer exist */
        a->doc.own[a->doc.cur] = nb, free(a->doc.rel[a->doc.cur]), a->doc.rel[a->doc.cur] = NULL;
    else
        a->doc.joint = nb;
    a->pick = -1;
    a->box_dirty = 1;
    lb_app_relabel(a);
    char w[160];
    snprintf(w, sizeof w, "box %s %.6g %.6g", a->doc.per_shape ? a->ses.stem[a->doc.cur] : "joint", nb.rho0, nb.delta0);
    lb_commit(a, w);
    return 0;
}

int lb_app_set_shape(lb_app *a, long delta)
{
    long ns = (long)a->ses.ns, c = ((long)a->doc.cur + delta % ns + ns) % ns;
    if ((size_t)c == a->doc.cur || lb_begin(a))
        return 0;
    a->doc.cur = (size_t)c;
    a->box_dirty = 0, a->pick = -1;
    lb_app_relabel(a);
    char w[300];
    snprintf(w, sizeof w, "shape %s", a->ses.stem[c]);
    lb_commit(a, w);
    return 0;
}

/* The accepted labelling of shape i from the current graph (joint: its rows; per-shape: its own graph). */
static lb_blob *make_accepted(lb_app *a, size_t i, const ps_dpc_soft_index *ix, ps_error *e)
{
    const ps_prepared *s = &a->prep[i];
    size_t np = s->pg.np, nf = s->shape.mesh.nf, k = a->ncenters;
    double *P = NULL;
    lb_blob *b = NULL;
    size_t K = 0; /* both graphs: the clusters' soft rows folded onto the labels they map to */
    for (size_t l = 0; l < k; l++)
        K = a->map[l] + 1u > K ? a->map[l] + 1u : K;
    if (K > PS_MAX_LABELS) {
        ps_fail(e, PS_EUSAGE, "%zu labels in use with this box: at most %d", K, PS_MAX_LABELS);
        return NULL;
    }
    if (!(P = malloc((np * k + 1) * sizeof *P)) || !(b = lb_blob_new(np, K, nf, 1, a->ses.next_serial))) {
        free(P);
        ps_fail(e, PS_EFAIL, "out of memory");
        return NULL;
    }
    const uint32_t *lab = a->doc.per_shape ? a->olabel : a->jlabel + a->joint.offset[a->joint_of[i]];
    int rc = a->doc.per_shape ? ps_dpc_soft(&a->own[i], s->pg.feat, a->olabel, k, P, e)
                              : ps_dpc_soft_rows_ix(&a->jdpc, a->joint.x, a->jlabel, k, ix, a->joint.offset[a->joint_of[i]],
                                                    a->joint.offset[a->joint_of[i]] + np, P, e);
    if (rc) {
        free(P), lb_blob_unref(b);
        return NULL;
    }
    for (size_t q = 0; q < np; q++)
        b->patch[q] = a->map[lab[q]];
    ps_dpc_fold(P, np, k, a->map, K, b->P);
    free(P);
    ps_patch_to_faces(s, b->patch, b->face);
    if (ps_finish_labels(&s->shape, b->face, &a->ses.params, b->label, e)) {
        lb_blob_unref(b);
        return NULL;
    }
    b->mesh = a->fp[i];
    a->ses.next_serial++;
    return b;
}

/* The labels an accepted labelling's faces show (its ids need not be 0..k-1: matched labels keep theirs). */
static size_t blob_labels(const lb_blob *b)
{
    unsigned char seen[PS_MAX_LABELS] = {0};
    size_t n = 0;
    for (size_t f = 0; f < b->nf; f++)
        if (b->label[f] < PS_MAX_LABELS && !seen[b->label[f]])
            seen[b->label[f]] = 1, n++;
    return n;
}

int lb_app_accept(lb_app *a, int all)
{
    size_t cur = a->doc.cur;
    if (atomic_load(&a->ready[cur]) != 1 || (!a->doc.per_shape && atomic_load(&a->joint_state) != 1)) {
        lb_note(a, "not ready: features are still being computed");
        return -1;
    }
    if (all && a->doc.per_shape) {
        lb_note(a, "accept-all ('A') works on the joint graph; press g to switch");
        return -1;
    }
    lb_app_relabel(a);
    if (a->ncenters < 2) {
        lb_note(a, "the box selects %zu centre%s; at least 2 are needed (move it left or down)", a->ncenters,
             a->ncenters == 1 ? "" : "s");
        return -1;
    }
    if (lb_begin(a))
        return -1;
    ps_error e;
    size_t done = 0;
    char labdir[4200];
    snprintf(labdir, sizeof labdir, "%s/labels", a->ses.dir);
    /* every shape's soft rows search the same joint labelling: its trees are built once (accept-all of 200
     * shapes: 10.6 s with them rebuilt per shape, 2.4 s; BENCHMARKS.md) */
    ps_dpc_soft_index ix = {NULL, 0};
    int have_ix = all && ps_dpc_soft_index_build(&a->jdpc, a->joint.x, a->jlabel, a->ncenters, &ix, &e) == PS_OK;
    for (size_t i = all ? 0 : cur; i < (all ? a->ses.ns : cur + 1); i++) {
        if (atomic_load(&a->ready[i]) != 1 || (all && lb_app_labeled(a, i)) || (!a->doc.per_shape && a->joint_of[i] < 0))
            continue;
        lb_blob *b = make_accepted(a, i, have_ix ? &ix : NULL, &e);
        if (!b || seg_output_write(&a->prep[i].shape, b->face, b->label, labdir, a->ses.stem[i], 1, NULL, &e)) {
            lb_blob_unref(b);
            lb_note(a, "accept %s: %s", a->ses.stem[i], e.msg);
            break;
        }
        lb_blob_unref(a->doc.lab[i]);
        a->doc.lab[i] = b;
        done++;
    }
    ps_dpc_soft_index_free(&ix);
    if (!done) {
        lb_doc_free(&a->doc);
        a->doc = a->undo[--a->nundo];
        return -1;
    }
    a->box_dirty = 0, a->pick = -1;
    size_t nlab = all ? a->ncenters : blob_labels(a->doc.lab[cur]); /* the labels it shows, not the ids' range */
    char w[300];
    if (all)
        snprintf(w, sizeof w, "accept-all %zu shapes %zu labels", done, nlab);
    else
        snprintf(w, sizeof w, "accept %s %zu labels", a->ses.stem[cur], nlab);
    if (!all) { /* on to the next shape that still needs labels */
        for (size_t d = 1; d < a->ses.ns; d++) {
            size_t j = (cur + d) % a->ses.ns;
            if (!lb_app_labeled(a, j)) { /* a changed shape needs them again */
                a->doc.cur = j;
                break;
            }
        }
    }
    lb_app_relabel(a);
    lb_commit(a, w);
    size_t nl = 0;
    for (size_t i = 0; i < a->ses.ns; i++)
        nl += (size_t)lb_app_labeled(a, i);
    lb_note(a, "accepted %s (%zu labels); %zu of %zu shapes labeled", all ? "all shapes" : a->ses.stem[cur], nlab, nl,
         a->ses.ns);
    return 0;
}

int lb_app_take(lb_app *a)
{
    size_t i = a->doc.cur;
    if (!a->doc.model) {
        lb_note(a, "no model yet: accept shapes and train (m) first");
        return -1;
    }
    if (!lb_app_model_fits(a)) {
        lb_note(a, "the model was trained with other descriptor weights: m trains with these (or u goes back)");
        return -1;
    }
    if (atomic_load(&a->ready[i]) != 1) {
        lb_note(a, "not ready: features are still being computed");
        return -1;
    }
    const ps_model *m = &a->doc.model->m;
    const ps_prepared *s = &a->prep[i];
    size_t np = s->pg.np, k = m->k, nf = s->shape.mesh.nf;
    double *prob = malloc((np * k + 1) * sizeof *prob);
    lb_blob *b = lb_blob_new(np, k, nf, 1, a->ses.next_serial);
    if (b)
        b->mesh = a->fp[i];
    ps_error e;
    char dir[4200];
    snprintf(dir, sizeof dir, "%s/labels", a->ses.dir);
    int rc = prob && b ? PS_OK : ps_fail(&e, PS_EFAIL, "out of memory");
    /* the labelling as segmentation makes it (face labels), and as training will read it: the patch
     * labels before the face level and the network's rows as their soft probabilities, both through the
     * model's label joins, so that retraining learns what the user saw */
    if (rc == PS_OK && !(rc = ps_model_patch_probs(m, s, prob, &e)) &&
        !(rc = ps_segment_patches(m, s, NULL, NULL, b->patch, &e)) &&
        !(rc = ps_segment_faces(m, s, b->patch, b->face, b->label, &e))) {
        for (size_t q = 0; q < np * k; q++)
            b->P[q] = 0;
        for (size_t q = 0; q < np; q++) {
            for (size_t l = 0; l < k; l++)
                b->P[q * k + (m->join ? m->join[l] : l)] += prob[q * k + l];
            if (m->join)
                b->patch[q] = m->join[b->patch[q]];
        }
    }
    free(prob);
    if (rc)
        lb_note(a, "take %s: %s", a->ses.stem[i], e.msg);
    if (rc || lb_begin(a)) {
        lb_blob_unref(b);
        return -1;
    }
    if (seg_output_write(&s->shape, b->face, b->label, dir, a->ses.stem[i], 1, NULL, &e)) {
        lb_note(a, "take %s: %s", a->ses.stem[i], e.msg);
        lb_blob_unref(b);
        lb_doc_free(&a->doc);
        a->doc = a->undo[--a->nundo];
        return -1;
    }
    a->ses.next_serial++;
    lb_blob_unref(a->doc.lab[i]);
    a->doc.lab[i] = b;
    a->box_dirty = 0;
    lb_app_relabel(a);
    char w[300];
    snprintf(w, sizeof w, "take %s %zu labels", a->ses.stem[i], k);
    lb_commit(a, w);
    lb_note(a, "%s labeled as the model segments it (u undoes)", a->ses.stem[i]);
    return 0;
}

int lb_app_toggle_mode(lb_app *a)
{
    if (lb_begin(a))
        return -1;
    a->doc.per_shape = !a->doc.per_shape;
    a->box_dirty = 0, a->pick = -1;
    lb_app_relabel(a);
    lb_commit(a, a->doc.per_shape ? "mode per-shape" : "mode joint");
    lb_note(a, "%s decision graph", a->doc.per_shape ? "per-shape" : "joint");
    return 0;
}

int lb_app_toggle_match(lb_app *a)
{
    if (lb_begin(a))
        return -1;
    a->doc.match_means = !a->doc.match_means;
    lb_app_relabel(a);
    lb_commit(a, a->doc.match_means ? "match means" : "match vote");
    lb_note(a, "per-shape clusters take %s", a->doc.match_means ? "the nearest category label (means)" : "the joint labels (vote)");
    return 0;
}

/* The label of the picked cluster (on the joint graph one label each, matched to the accepted shapes'; on a
 * shape's own graph, as vote, means or the hand give it). 0 when nothing is picked. */
static int picked_label(const lb_app *a, uint32_t *l)
{
    if (a->pick < 0 || (size_t)a->pick >= a->ncenters || !a->preview_ok || !a->map)
        return 0;
    *l = a->map[a->pick];
    return 1;
}

int lb_app_pick(lb_app *a, int delta)
{
    lb_app_relabel(a);
    if (!a->preview_ok || a->ncenters < 1 || !a->map) {
        lb_note(a, "no clusters to pick: the decision graph or its box is not ready");
        return -1;
    }
    long n = (long)a->ncenters;
    a->pick = a->pick < 0 ? (delta > 0 ? 0 : n - 1) : ((a->pick + delta) % n + n) % n;
    a->box_dirty = 1; /* the box's labels are what is shown and labelled */
    uint32_t c = (uint32_t)a->pick, l = 0;
    picked_label(a, &l);
    const char *nm = lb_doc_name(&a->doc, l);
    if (a->doc.per_shape)
        lb_note(a, "cluster %u of %zu: label %u%s%s%s (, . change it, N a new label, i names it)", c + 1, a->ncenters, l,
             nm ? " " : "", nm ? nm : "", a->map[c] != a->map0[c] ? ", set by hand" : "");
    else
        lb_note(a, "cluster %u of %zu: label %u%s%s (i names it)", c + 1, a->ncenters, l, nm ? " " : "", nm ? nm : "");
    return 0;
}

int lb_app_picked(const lb_app *a, uint32_t *label) { return picked_label(a, label); }

/* A new model reference: src's networks under the document's label names (models are immutable, so a
 * renaming is a new model, and undo brings the old one back). NULL with a note when out of memory. */
static lb_modelref *named_model(lb_app *a, const ps_model *src)
{
    ps_error e;
    lb_modelref *m = calloc(1, sizeof *m);
    if (!m || ps_model_copy(&m->m, src, &e) ||
        ps_model_set_names(&m->m, (const char(*)[PS_LABEL_NAME_MAX])a->doc.names, a->doc.nnames, &e)) {
        if (m)
            ps_model_free(&m->m);
        free(m);
        lb_note(a, "out of memory");
        return NULL;
    }
    m->refs = 1, m->serial = a->ses.next_serial++;
    return m;
}

int lb_app_name(lb_app *a, const char *name)
{
    uint32_t l;
    if (!picked_label(a, &l)) {
        lb_note(a, "pick a label first: [ or ]");
        return -1;
    }
    if (name[0] && !ps_label_name_ok(name)) {
        lb_note(a, "'%.40s' cannot name a label: 1 to %d of A-Z a-z 0-9 _ . -", name, PS_LABEL_NAME_MAX - 1);
        return -1;
    }
    for (uint32_t o = 0; name[0] && o < a->doc.nnames; o++)
        if (o != l && strcmp(a->doc.names[o], name) == 0) {
            lb_note(a, "label %u is called %s already", o, name);
            return -1;
        }
    const char *old = lb_doc_name(&a->doc, l);
    if ((!old && !name[0]) || (old && strcmp(old, name) == 0))
        return 0;
    if (lb_begin(a))
        return -1;
    if (lb_doc_set_name(&a->doc, l, name)) {
        lb_doc_free(&a->doc);
        a->doc = a->undo[--a->nundo];
        lb_note(a, "out of memory");
        return -1;
    }
    lb_modelref *m = NULL;
    if (a->doc.model && l < a->doc.model->m.k && !(m = named_model(a, &a->doc.model->m))) {
        lb_doc_free(&a->doc);
        a->doc = a->undo[--a->nundo];
        return -1;
    }
    if (m) /* the model file says what the document says, as `train --session` would give it */
        lb_model_unref(a->doc.model), a->doc.model = m;
    char w[300];
    snprintf(w, sizeof w, "name %u %s", l, name[0] ? name : "-");
    lb_commit(a, w);
    if (name[0])
        lb_note(a, "label %u is %s%s", l, name, m ? " (in the model too)" : "");
    else
        lb_note(a, "label %u has no name", l);
    return 0;
}

int64_t lb_app_highlight(const lb_app *a, const uint32_t *face, uint32_t *tl)
{
    uint32_t l;
    if (face != a->face || !picked_label(a, &l))
        return -1;
    if (!a->doc.per_shape) /* the joint graph's clusters are its labels */
        return l;
    if (!a->olabel)
        return -1;
    const ps_prepared *s = &a->prep[a->doc.cur];
    for (size_t t = 0; t < s->shape.mesh.nt; t++)
        if (a->olabel[s->pg.patch[t]] != (uint32_t)a->pick)
            tl[t] += PS_PALETTE_SIZE * 64; /* past every label (< 256), in the same colour */
    return a->map[a->pick];
}

/* The number of labels in use: accepted shapes', the box's, and those set by hand on this shape. The label
 * after them is the new one the keys offer. */
static uint32_t labels_in_use(lb_app *a)
{
    uint32_t K = 0;
    for (size_t i = 0; i < a->ses.ns; i++)
        if (a->doc.lab[i] && a->doc.lab[i]->k > K)
            K = (uint32_t)a->doc.lab[i]->k;
    for (size_t c = 0; a->map && c < a->ncenters; c++) {
        K = a->map[c] + 1 > K ? a->map[c] + 1 : K;
        K = a->map0[c] + 1 > K ? a->map0[c] + 1 : K;
    }
    size_t kj = lb_joint_labels(a); /* the joint box's labels, all of them */
    return kj > K ? (uint32_t)kj : K;
}

static int set_label_to(lb_app *a, uint32_t to, uint32_t K);

/* A label can be set by hand: on a shape's own graph, with a cluster picked (its label into *cur). */
static int can_set_label(lb_app *a, uint32_t *cur)
{
    if (!a->doc.per_shape) {
        lb_note(a, "labels are set by hand on a shape's own graph: press g, then [ or ]");
        return 0;
    }
    if (!picked_label(a, cur)) {
        lb_note(a, "pick a cluster first: [ or ]");
        return 0;
    }
    return 1;
}

int lb_app_set_label(lb_app *a, int delta, int fresh)
{
    uint32_t cur;
    if (!can_set_label(a, &cur))
        return -1;
    uint32_t K = labels_in_use(a);
    uint32_t to = fresh ? K : (uint32_t)(((long)cur + delta + (long)K + 1) % ((long)K + 1));
    if (to >= PS_MAX_LABELS) {
        lb_note(a, "%d labels in use: no room for another", PS_MAX_LABELS);
        return -1;
    }
    return set_label_to(a, to, K);
}

int lb_app_repeat_label(lb_app *a)
{
    uint32_t cur;
    if (a->last_label < 0) {
        lb_note(a, "no label set by hand yet: , . or N set one");
        return -1;
    }
    if (!can_set_label(a, &cur))
        return -1;
    uint32_t K = labels_in_use(a);
    return set_label_to(a, (uint32_t)a->last_label > K ? K : (uint32_t)a->last_label, K);
}

/* The picked cluster takes label to (at most K, the new one); K: labels_in_use. */
static int set_label_to(lb_app *a, uint32_t to, uint32_t K)
{
    uint32_t c = (uint32_t)a->pick, cur = a->map[c];
    a->last_label = to;
    if (to == cur)
        return 0;
    lb_relabel r = {0, {0}, {0}};
    if (a->doc.rel[a->doc.cur])
        r = *a->doc.rel[a->doc.cur];
    uint32_t t = 0;
    while (t < r.n && r.cluster[t] != c)
        t++;
    if (to == a->map0[c]) { /* back to what vote or means give: no longer set by hand */
        if (t < r.n)
            r.cluster[t] = r.cluster[r.n - 1], r.label[t] = r.label[r.n - 1], r.n--;
    } else if (t < r.n) {
        r.label[t] = to;
    } else if (r.n == LB_MAX_RELABEL) {
        lb_note(a, "%d clusters of this box are labelled by hand already, the most one box holds", LB_MAX_RELABEL);
        return -1;
    } else {
        r.cluster[r.n] = c, r.label[r.n++] = to;
    }
    if (lb_begin(a))
        return -1;
    if (lb_doc_set_relabel(&a->doc, a->doc.cur, &r)) {
        lb_doc_free(&a->doc);
        a->doc = a->undo[--a->nundo];
        lb_note(a, "out of memory");
        return -1;
    }
    a->box_dirty = 1;
    lb_app_relabel(a);
    char w[300];
    snprintf(w, sizeof w, "relabel %s cluster %u label %u", a->ses.stem[a->doc.cur], c + 1, to);
    lb_commit(a, w);
    lb_note(a, "cluster %u of %zu: label %u%s%s", c + 1, a->ncenters, to, to == K ? " (new)" : "",
         to == a->map0[c] ? " (as matched)" : ", set by hand");
    return 0;
}

int lb_app_toggle_axes(lb_app *a)
{
    if (lb_begin(a))
        return -1;
    a->doc.log_axes = !a->doc.log_axes;
    lb_commit(a, a->doc.log_axes ? "axes log" : "axes linear");
    return 0;
}

/* The session's labels/ and predicted/ files follow the document: after an undo or redo, each shape whose
 * accepted labelling or prediction changed gets its files rewritten, or removed when it has none. */
static void sync_files(lb_app *a, const lb_doc *old)
{
    static const char *const sub[2] = {"labels", "predicted"};
    for (size_t i = 0; i < a->ses.ns; i++)
        for (int w = 0; w < 2; w++) {
            const lb_blob *now = w ? a->doc.pred[i] : a->doc.lab[i], *was = w ? old->pred[i] : old->lab[i];
            if (now == was)
                continue;
            char dir[4200], path[4400];
            snprintf(dir, sizeof dir, "%s/%s", a->ses.dir, sub[w]);
            ps_error e;
            if (now && atomic_load(&a->ready[i]) == 1 && lb_fits(a, now, i)) {
                if (seg_output_write(&a->prep[i].shape, now->face, now->label, dir, a->ses.stem[i], 1, NULL, &e))
                    lb_note(a, "%s", e.msg);
            } else if (!now) {
                snprintf(path, sizeof path, "%s/%s.seg", dir, a->ses.stem[i]);
                unlink(path);
                snprintf(path, sizeof path, "%s/%s.labels", dir, a->ses.stem[i]);
                unlink(path);
            }
        }
}

static int swap_doc(lb_app *a, lb_doc **from, size_t *nfrom, lb_doc **to, size_t *nto, size_t *capto, const char *what)
{
    if (atomic_load(&a->job) != LB_JOB_NONE) {
        lb_note(a, "wait for the running job (or cancel it with c) before %s", what);
        return -1;
    }
    if (!*nfrom) {
        lb_note(a, "nothing to %s", what);
        return -1;
    }
    const lb_doc *target = &(*from)[*nfrom - 1];
    if (!lb_weights_applied(a, target) && atomic_load(&a->joint_state) != 1) {
        lb_note(a, "wait for the shapes to load before the %s changes the descriptor weights", what);
        return -1;
    }
    if (push(to, nto, capto, &a->doc))
        return -1;
    ps_view v = a->doc.view;
    size_t was = a->doc.cur;
    int was_per_shape = a->doc.per_shape;
    lb_doc_free(&a->doc);
    a->doc = (*from)[--*nfrom];
    a->doc.view = v;
    if (a->doc.cur != was || a->doc.per_shape != was_per_shape) /* other clusters: the pick means nothing there */
        a->pick = -1;
    sync_files(a, &(*to)[*nto - 1]); /* the document just left, kept on the other stack */
    a->box_dirty = 0;
    ps_error e;
    if (lb_weights_apply(a, &e)) /* the graphs of the weighting it had */
        lb_note(a, "%s: %s", what, e.msg);
    lb_app_relabel(a);
    if (a->pick >= (long)a->ncenters)
        a->pick = -1;
    lb_commit(a, what);
    lb_note(a, "%s (%zu more to %s)", what, *nfrom, what);
    return 0;
}

int lb_app_undo(lb_app *a) { return swap_doc(a, &a->undo, &a->nundo, &a->redo, &a->nredo, &a->capredo, "undo"); }
int lb_app_redo(lb_app *a) { return swap_doc(a, &a->redo, &a->nredo, &a->undo, &a->nundo, &a->capundo, "redo"); }

void lb_app_view(lb_app *a, double daz, double del, double zoom, int reset)
{
    ps_view *v = &a->doc.view;
    if (reset) {
        v->azimuth = 30, v->elevation = 20, v->zoom = 1;
    } else {
        v->azimuth = fmod(v->azimuth + daz + 360.0, 360.0);
        v->elevation = fmin(fmax(v->elevation + del, -89), 89);
        v->zoom = fmin(fmax(v->zoom * zoom, 0.25), 8);
    }
}
