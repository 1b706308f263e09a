/* cmd_train.c — `peakseg train`: label a category's training shapes by one selection on their joint
 * decision graph, learn the model, write it (and, on request, the training segmentations). */
#include "cli.h"
#include "fsutil.h"
#include "mesh_category.h"
#include "mesh_list.h"
#include "seg_output.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/metrics.h"
#include "../core/model_io.h"
#include "../core/seg_io.h"
#include "../core/prep_cache.h"
#include "../core/tune_folds.h"
#include "label/session.h"

#include <unistd.h>


static int progress(void *ctx, int iter, size_t changed)
{
    const ps_globals *g = ctx;
    if (iter >= 0 && !g->quiet) /* -1: a poll after an epoch or a network, from a worker thread */
        fprintf(stderr, "train: iteration %d: %zu patches changed label\n", iter + 1, changed);
    return 0;
}

static int tune_progress(void *ctx, int step, size_t changed)
{
    (void)changed;
    const ps_globals *g = ctx;
    if (step >= 0 && !g->quiet)
        fprintf(stderr, step == 0 ? "train: the folds' networks are trained\n" : "train: the clean-up is tuned\n");
    return 0;
}

/* --tune-ref DIR: DIR/<stem>.seg for each training shape that has one (a painted segmentation, one id per
 * face of the file, any ids: PSB's and COSEG's gt/ alike); the others keep NULL, their trained labels. */
static int read_refs(const char *dir, const mesh_list *ml, const ps_prepared *sh, uint32_t ***out, const ps_globals *g)
{
    uint32_t **ref = calloc(ml->n, sizeof *ref);
    if (!ref) {
        cli_error("out of memory");
        return EXIT_FAIL;
    }
    size_t found = 0;
    for (size_t i = 0; i < ml->n; i++) {
        char stem[256], path[4400];
        mesh_list_stem(ml->path[i], stem, sizeof stem);
        snprintf(path, sizeof path, "%.4000s/%s.seg", dir, stem);
        if (access(path, F_OK) != 0)
            continue;
        size_t n;
        ps_error e;
        if (ps_seg_read(path, sh[i].shape.mesh.nf, &ref[i], &n, &e)) {
            for (size_t q = 0; q < ml->n; q++) /* calloc'd: NULL where nothing was read */
                free(ref[q]);
            free(ref);
            return cli_report(&e);
        }
        found++;
    }
    if (!found) {
        cli_error("%s: no <name>.seg for any of the %zu training shapes", dir, ml->n);
        free(ref);
        return EXIT_INPUT;
    }
    if (!g->quiet)
        fprintf(stderr, "train: the clean-up is tuned against %zu painted segmentation%s from %s, the other %zu shapes' "
                        "trained labels\n", found, found == 1 ? "" : "s", dir, ml->n - found);
    *out = ref;
    return EXIT_OK;
}

static int read_centers(const char *path, uint32_t **c, size_t *n)
{
    ps_error e;
    if (ps_seg_read(path, 0, c, n, &e)) {
        cli_report(&e);
        return -1;
    }
    return 0;
}

/* The session's training reports its iterations, then the tuning's two steps numbered after them. */
typedef struct session_progress_ctx {
    const ps_globals *g;
    int iters;
} session_progress_ctx;

static int session_progress(void *ctx, int iter, size_t changed)
{
    const session_progress_ctx *c = ctx;
    return iter < c->iters ? progress((void *)c->g, iter, changed) : tune_progress((void *)c->g, iter - c->iters, changed);
}

/* The workstation's training, outside it: the session's accepted shapes and labels, its stored engine
 * parameters, and lb_session_train, so the model is the one 'm' in `peakseg label` writes, bit for bit. */
static int train_session(const char *dir, const char *out, const ps_globals *g)
{
    lb_session ses;
    lb_doc doc;
    ps_error err;
    int resumed, rc = EXIT_OK;
    ps_error_clear(&err);
    char file[4200];
    snprintf(file, sizeof file, "%.4000s/session.txt", dir);
    if (access(file, F_OK) != 0) {
        cli_error("%s: no session here (expected %s)", dir, file);
        return EXIT_INPUT;
    }
    if (lb_session_open(&ses, &doc, dir, NULL, 0, NULL, &resumed, &err))
        return cli_report(&err);
    ps_seg_params p = ses.params;
    p.threads = g->threads;
    ses.params.threads = g->threads;
    ps_prepared *sh = calloc(ses.ns + 1, sizeof *sh);
    char cache[4200];
    snprintf(cache, sizeof cache, "%.4000s/cache", dir);
    size_t n = 0;
    for (size_t i = 0; sh && rc == EXIT_OK && i < ses.ns; i++) {
        int hit;
        if (doc.lab[i] && ps_prepare_cached(ses.path[i], &p, cache, &sh[i], &hit, NULL, &err))
            rc = cli_report(&err);
        n += doc.lab[i] != NULL;
    }
    if (!sh) {
        cli_error("out of memory");
        rc = EXIT_FAIL;
    }
    ps_model m;
    memset(&m, 0, sizeof m);
    if (rc == EXIT_OK) {
        if (!g->quiet)
            fprintf(stderr, "train: session %s: %zu accepted shapes of %zu\n", dir, n, ses.ns);
        double t0 = cli_seconds();
        session_progress_ctx pc = {g, p.iters > 0 ? p.iters : 1};
        if (lb_session_train(&ses, sh, &doc, session_progress, &pc, &m, &err) || ps_model_write(&m, out, &err))
            rc = cli_report(&err);
        else if (!g->quiet)
            fprintf(stderr, "train: model written to %s (%.1f s)\n", out, cli_seconds() - t0);
    }
    ps_model_free(&m);
    for (size_t i = 0; sh && i < ses.ns; i++)
        if (doc.lab[i])
            ps_prepared_free(&sh[i]);
    free(sh);
    lb_doc_free(&doc);
    lb_session_close(&ses);
    return rc;
}

static int run(int argc, char **argv, const ps_globals *g)
{
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *out = NULL, *sel_s = NULL, *seg_out = NULL, *session = NULL, *tune_ref = NULL, *category = NULL, *s;
    char **pos = calloc((size_t)argc, sizeof *pos);
    size_t npos = 0;
    int is_opt, h, nseg = 0; /* nseg: engine options given */
    ps_seg_params p;
    ps_seg_params_default(&p);
    p.threads = g->threads;
    while ((s = cli_next(&a, &is_opt))) {
        if (!is_opt) {
            pos[npos++] = (char *)cli_input_path(s);
        } else if (strcmp(s, "-o") == 0) {
            if (!(out = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--select") == 0) {
            if (!(sel_s = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--session") == 0) {
            if (!(session = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--seg-out") == 0) {
            if (!(seg_out = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--tune-ref") == 0) {
            if (!(tune_ref = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--category") == 0) {
            if (!(category = cli_value(&a, s)))
                goto usage;
        } else if ((h = cli_seg_option(&a, s, &p)) != 0) {
            if (h < 0)
                goto usage;
            nseg++;
        } else {
            cli_error("train: unknown option '%s'", s);
            goto usage;
        }
    }
    char obuf[32];
    out = cli_output_path(out, g, obuf, sizeof obuf);
    if (cli_is_terminal(out)) {
        cli_error("train: -o %s is a terminal; a model is binary: give a file, or redirect stdout", out == obuf ? "/dev/stdout" : out);
        free(pos);
        return EXIT_USAGE;
    }
    if (!cli_seg_check(&p))
        goto usage;
    if (session) {
        if (npos || sel_s || seg_out || tune_ref || category) {
            cli_error("train --session takes the shapes and labels from the session: no meshes, --select, --seg-out, "
                      "--tune-ref or --category");
            goto usage;
        }
        if (nseg) { /* they would be ignored: the model must be the workstation's, bit for bit */
            cli_error("train --session trains with the session's own parameters (its 'param' lines): no engine options");
            goto usage;
        }
        free(pos);
        if (!out) {
            cli_error("train --session needs -o MODEL");
            return cli_usage(&cmd_train, 0);
        }
        if (fs_file_writable(out)) /* now, not after the training */
            return EXIT_FAIL;
        return train_session(session, out, g);
    }
    if (!npos || !out || !sel_s) {
        cli_error("train needs %s", !npos ? "the training meshes (files, or a folder)"
                                   : !out ? "-o MODEL, the model file to write"
                                          : "--select box:RHO0,DELTA0, centers:FILE or auto (the centres)");
        goto usage;
    }
    /* the command line first (exit 2), then the outputs (1), then the inputs (3) */
    if (tune_ref && !p.tune_folds) {
        cli_error("--tune-ref: the references tune the folds' clean-up; give --tune-folds F too");
        goto usage;
    }
    ps_selection sel = {PS_SELECT_AUTO, 0, 0, NULL, 0, 20};
    uint32_t *centers = NULL;
    if (strncmp(sel_s, "box:", 4) == 0) {
        char *end;
        sel.mode = PS_SELECT_BOX;
        sel.rho0 = strtod(sel_s + 4, &end);
        if (*end != ',' || (sel.delta0 = strtod(end + 1, &end), *end)) {
            cli_error("--select: expected box:RHO0,DELTA0, got '%s'", sel_s);
            goto usage;
        }
    } else if (strncmp(sel_s, "centers:", 8) == 0) {
        sel.mode = PS_SELECT_CENTERS;
    } else if (strcmp(sel_s, "auto") != 0) {
        cli_error("--select: expected box:RHO0,DELTA0, centers:FILE or auto, got '%s'", sel_s);
        goto usage;
    }
    /* outputs that could not be written are refused now, not after the training */
    if (fs_file_writable(out) || (seg_out && fs_dir_creatable(seg_out))) {
        free(pos);
        return EXIT_FAIL;
    }
    if (sel.mode == PS_SELECT_CENTERS) {
        if (read_centers(sel_s + 8, &centers, &sel.ncenters)) {
            free(pos);
            return EXIT_INPUT;
        }
        sel.centers = centers;
    }
    mesh_list ml;
    int mrc = mesh_list_category(pos, npos, category, "train", &ml);
    if (mrc) {
        free(pos), free(centers);
        return mrc;
    }
    free(pos);
    pos = NULL;
    int rc = EXIT_OK;
    ps_error err;
    ps_error_clear(&err);
    if (ml.n < 2) {
        cli_error("train: %zu training shape%s; at least 2 are needed", ml.n, ml.n == 1 ? "" : "s");
        mesh_list_free(&ml), free(centers);
        return EXIT_USAGE;
    }
    if (seg_out && mesh_list_unique_stems(&ml, seg_out)) {
        mesh_list_free(&ml), free(centers);
        return EXIT_USAGE;
    }
    if ((size_t)p.tune_folds > ml.n) {
        cli_error("--tune-folds %d: %zu training shapes, and each fold holds at least one out", p.tune_folds, ml.n);
        mesh_list_free(&ml), free(centers);
        return EXIT_USAGE;
    }
    double t0 = cli_seconds();
    ps_prepared *sh = calloc(ml.n, sizeof *sh);
    size_t ready = 0;
    if (sh && g->progress)
        fprintf(stderr, "train: features and patches of %zu shapes\n", ml.n);
    if (sh && ps_prepare_all((const char *const *)ml.path, ml.n, &p, sh, &err))
        rc = cli_report(&err);
    else if (sh)
        ready = ml.n;
    ps_joint j;
    memset(&j, 0, sizeof j);
    uint32_t *labels = NULL;
    double *P = NULL;
    size_t k = 0;
    ps_model m;
    memset(&m, 0, sizeof m);
    if (rc == EXIT_OK) {
        ps_dpc_params dp;
        ps_dpc_params_default(&dp);
        dp.threads = g->threads;
        double t1 = cli_seconds();
        if (ps_joint_build(sh, ml.n, &dp, &j, &err) || !(labels = malloc(j.n * sizeof *labels)) ||
            ps_joint_label(&j, &sel, labels, &P, &k, &err))
            rc = cli_report(&err);
        else if (!g->quiet)
            fprintf(stderr, "train: %zu shapes, %zu patches (%.1f s); decision graph d_c %.4g (%.1f s); %zu labels\n",
                    ml.n, j.n, t1 - t0, j.dpc.dc, cli_seconds() - t1, k);
    }
    uint32_t **ref = NULL;
    if (rc == EXIT_OK && tune_ref)
        rc = read_refs(tune_ref, &ml, sh, &ref, g);
    if (rc == EXIT_OK) {
        double t2 = cli_seconds();
        if (ps_train(sh, &j, labels, P, k, &p, progress, (void *)g, &m, &err) ||
            ps_train_tune(&m, sh, &j, labels, (const uint32_t *const *)ref, tune_progress, (void *)g, &err) ||
            ps_model_write(&m, out, &err))
            rc = cli_report(&err);
        else if (!g->quiet)
            fprintf(stderr, "train: model written to %s (%.1f s training, %.1f s in all)\n", out, cli_seconds() - t2, cli_seconds() - t0);
    }
    if (rc == EXIT_OK && seg_out) {
        if (fs_mkdirs(seg_out))
            rc = EXIT_FAIL;
        for (size_t i = 0; rc == EXIT_OK && i < ml.n; i++) {
            size_t nf = sh[i].shape.mesh.nf;
            uint32_t *fl = malloc(2 * nf * sizeof *fl); /* the segments' ids, then each face's label */
            char stem[256];
            mesh_list_stem(ml.path[i], stem, sizeof stem);
            if (!fl) {
                cli_error("out of memory");
                rc = EXIT_FAIL;
            } else {
                if (ps_segment_faces(&m, &sh[i], labels + j.offset[i], fl, fl + nf, &err) ||
                    seg_output_write(&sh[i].shape, fl, fl + nf, seg_out, stem, 1, NULL, &err))
                    rc = cli_report(&err);
            }
            free(fl);
        }
    }
    for (size_t i = 0; ref && i < ml.n; i++)
        free(ref[i]);
    free(ref);
    ps_model_free(&m);
    free(labels), free(P), free(centers);
    ps_joint_free(&j);
    for (size_t i = 0; sh && i < ready; i++)
        ps_prepared_free(&sh[i]);
    free(sh);
    mesh_list_free(&ml);
    return rc;
usage:
    free(pos);
    return cli_usage(&cmd_train, 0);
}

const ps_command cmd_train = {
    "train", "learn a category's model from one selection on the joint decision graph",
    "MESHES...|DIR [--category NAME|all] --select box:RHO0,DELTA0|centers:FILE|auto -o MODEL\n"
    "       [--seg-out DIR]\n"
    "       --session DIR -o MODEL\n"
    "       [--patches 750] [--iters 4] [--epochs 60] [--lambda 1.0] [--gamma 0.13] [--face-gamma 0.5]\n"
    "       [--context] [--self-prior] [--prior-weight 1] [--nets 1] [--seed 1] [--sdf-clip 0] [--gc-scale 0]\n"
    "       [--segment-price 0] [--tune-folds 0 [--tune-ref DIR]]\n"
    "       [--preset psb|default]\n\n"
    "Over-segments every training shape into patches, computes their descriptors (AGD, SDF, GC, anisotropy,\n"
    "tube), builds one density peaks decision graph over all of them, takes the centres the selection gives\n"
    "(box: rho >= RHO0 and delta >= DELTA0; centers: a file of patch rows, one per line; auto: the largest gap\n"
    "in rho * delta), and alternates MLP training with alpha-expansion graph cuts; with --nets N, N - 1 more\n"
    "networks, fresh from their own seeds, learn training's final labels and the model averages all N. DIR may\n"
    "be a PSB tree (data/off), a COSEG tree (shapes/) or a folder of meshes. A model learns one category:\n"
    "meshes of several PSB categories (by their ids in data/off) or COSEG sets are refused; --category NAME\n"
    "takes one category of a PSB tree, --category all takes every mesh as one. --seg-out writes each training\n"
    "shape's segmentation (.seg) and labels (.labels). --session trains on a workstation session's accepted\n"
    "shapes with the session's own parameters: the same model, bit for bit, as training from the workstation.\n"
    "--segment-price X: the model's segmentations relabel whole patch-level segments while that lowers the\n"
    "cut's energy plus X per segment (0, the default: off; the model file keeps X). --tune-folds F: after\n"
    "training, F cross-validation folds of --nets networks each segment the training shapes they never saw,\n"
    "the model's clean-up (label joins, face-level smoothness, small-segment share, flat-border merge, crease\n"
    "split) is tuned on those segmentations against the labels training ended with, and the folds' networks\n"
    "join the model's (1 + F times --nets in all, at most 32; 0, the default: off; a session's 'param\n"
    "tune-folds'). --tune-ref DIR: the tuning agrees with DIR/<name>.seg instead, for each training shape that\n"
    "has one (a painted segmentation, one id per face, any ids: a COSEG gt/ folder works as it is). --preset\n"
    "psb: the engine options measured best on the PSB categories, --nets 4 --prior-weight 10 --face-gamma 2\n"
    "--split-crease 12 --sdf-clip 0.01 --gc-scale 0.05 --tune-folds 3 (options after it override it; also for\n"
    "label's new sessions); --preset default: the defaults.\n",
    run,
    NULL,
};
