/* cmd_segment.c — `peakseg segment -m MODEL MESH...`: new shapes of the category, segmented by the model. */
#include "cli.h"
#include "fsutil.h"
#include "mesh_category.h"
#include "mesh_list.h"
#include "seg_output.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/model_io.h"
#include "../core/parallel.h"

/* One mesh of the shard per task. Each result is reported in mesh order, as soon as the meshes before it
 * are done, so what is printed is the same for any thread count; a mesh that fails is reported and the
 * others still run, so one bad file in a large batch costs only itself. */
typedef struct seg_job {
    const ps_model *m;
    const mesh_list *ml;
    size_t first, step, n; /* the shard: meshes first, first + step, ... (n of them) */
    const char *out;
    int labels_too, quiet;
    int *rc;             /* per mesh: EXIT_OK or its failure's exit code */
    unsigned char *done; /* per mesh: finished; then its line is in msg */
    size_t next;         /* the first mesh whose result is not printed yet */
    size_t failed;
    int first_rc; /* the first failure's exit code, in mesh order */
    pthread_mutex_t lock;
    char **msg; /* per mesh: its line, from when it is done until printed */
} seg_job;

static void segment_one(seg_job *J, size_t j)
{
    const char *path = J->ml->path[J->first + j * J->step];
    ps_error err;
    ps_error_clear(&err);
    ps_prepared sh;
    size_t nseg = 0;
    char line[sizeof err.msg + 4400];
    int rc = ps_prepare(path, &J->m->params, &sh, &err);
    if (rc == PS_OK) {
        size_t nf = sh.shape.mesh.nf;
        uint32_t *fl = malloc(2 * nf * sizeof *fl); /* the segments' ids, then each face's label */
        char stem[256];
        mesh_list_stem(path, stem, sizeof stem);
        if (!fl)
            rc = ps_fail(&err, PS_EFAIL, "%s: out of memory", path);
        else if (!(rc = ps_segment(J->m, &sh, NULL, NULL, fl, fl + nf, &err)))
            rc = seg_output_write(&sh.shape, fl, fl + nf, J->out, stem, J->labels_too, &nseg, &err);
        if (rc == PS_OK)
            snprintf(line, sizeof line, "segment: %s: %zu faces, %zu segments", path, nf, nseg);
        free(fl);
        ps_prepared_free(&sh);
    }
    if (rc != PS_OK)
        snprintf(line, sizeof line, "peakseg: %s", err.msg[0] ? err.msg : "unknown error");
    pthread_mutex_lock(&J->lock);
    J->rc[j] = rc == PS_OK ? EXIT_OK : cli_exit_code(&err);
    J->msg[j] = strdup(line); /* NULL without memory: the line is lost, the result is not */
    J->done[j] = 1;
    for (; J->next < J->n && J->done[J->next]; J->next++) {
        size_t k = J->next;
        if (J->rc[k] != EXIT_OK && !J->failed++)
            J->first_rc = J->rc[k];
        if (J->msg[k] && (J->rc[k] != EXIT_OK || !J->quiet))
            fprintf(stderr, "%s\n", J->msg[k]);
        free(J->msg[k]);
        J->msg[k] = NULL;
    }
    pthread_mutex_unlock(&J->lock);
}

static void segment_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    for (size_t j = b; j < e; j++)
        segment_one(ctx, j);
}

static int run(int argc, char **argv, const ps_globals *g)
{
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *model = NULL, *out = NULL, *category = NULL, *s, *v;
    char **pos = calloc((size_t)argc, sizeof *pos);
    size_t npos = 0;
    int is_opt, labels_too = 0;
    long shard_k = 1, shard_n = 1;
    /* the clean-up's three thresholds, given here, replace the model's for this batch: they act after the
     * networks and the cuts, so a model tuned for the benchmark can be cleaned harder without retraining */
    static const char *const cleanup_opt[] = {"--min-segment", "--merge-flat", "--split-crease"};
    ps_seg_params over;
    ps_seg_params_default(&over);
    int given[3] = {0, 0, 0};
    while ((s = cli_next(&a, &is_opt))) {
        int c = 0;
        while (is_opt && c < 3 && strcmp(s, cleanup_opt[c]) != 0)
            c++;
        if (!is_opt) {
            pos[npos++] = (char *)cli_input_path(s);
        } else if (c < 3) {
            if (cli_seg_option(&a, s, &over) < 0)
                goto usage;
            given[c] = 1;
        } else if (strcmp(s, "-m") == 0) {
            if (!(model = cli_input_path(cli_value(&a, s))))
                goto usage;
        } else if (strcmp(s, "-o") == 0) {
            if (!(out = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--labels") == 0) {
            labels_too = 1;
        } else if (strcmp(s, "--category") == 0) {
            if (!(category = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--shard") == 0) {
            char *end;
            if (!(v = cli_value(&a, s)))
                goto usage;
            shard_k = strtol(v, &end, 10);
            if (*end != '/' || (shard_n = strtol(end + 1, &end, 10), *end) || shard_n < 1 || shard_k < 1 ||
                shard_k > shard_n) {
                cli_error("--shard: expected K/N with 1 <= K <= N, got '%s'", v);
                goto usage;
            }
        } else {
            cli_error("segment: unknown option '%s'", s);
            goto usage;
        }
    }
    if (!model || !out || !npos) {
        cli_error("segment needs %s", !model ? "-m MODEL, a model from train, bench --models or the workstation"
                                    : !out  ? "-o DIR, the folder to write the segmentations into"
                                            : "the meshes to segment (files, or a folder)");
        goto usage;
    }
    ps_error err;
    ps_error_clear(&err);
    ps_model m;
    if (ps_model_read(model, &m, &err)) {
        free(pos);
        return cli_report(&err);
    }
    if (given[0])
        m.params.min_segment = over.min_segment;
    if (given[1])
        m.params.merge_flat = over.merge_flat;
    if (given[2])
        m.params.split_crease = over.split_crease;
    mesh_list ml;
    int mrc = mesh_list_category(pos, npos, category, "segment", &ml);
    if (mrc) {
        free(pos), ps_model_free(&m);
        return mrc;
    }
    free(pos);
    if (mesh_list_unique_stems(&ml, out)) {
        mesh_list_free(&ml), ps_model_free(&m);
        return EXIT_USAGE;
    }
    int rc = fs_mkdirs(out) ? EXIT_FAIL : EXIT_OK;
    if (rc == EXIT_OK && labels_too && seg_output_names(&m, out, &err)) /* the .labels files' legend */
        rc = cli_report(&err);
    /* the shard's meshes, one per worker (each on one thread inside: a mesh's work is mostly serial, and
     * METIS is one lock for all); with fewer meshes than threads, the threads go inside the meshes */
    size_t n = 0;
    for (size_t i = (size_t)shard_k - 1; i < ml.n; i += (size_t)shard_n)
        n++;
    int outer = g->threads < 1 ? 1 : (size_t)g->threads < n ? g->threads : (int)(n ? n : 1);
    m.params.threads = g->threads / outer > 1 ? g->threads / outer : 1;
    seg_job J = {.m = &m, .ml = &ml, .first = (size_t)shard_k - 1, .step = (size_t)shard_n, .n = n, .out = out,
                 .labels_too = labels_too, .quiet = g->quiet, .rc = calloc(n + 1, sizeof *J.rc), .done = calloc(n + 1, 1),
                 .lock = PTHREAD_MUTEX_INITIALIZER, .msg = calloc(n + 1, sizeof *J.msg)};
    const char **paths = malloc((n + 1) * sizeof *paths);
    size_t *order = malloc((n + 1) * sizeof *order);
    if (rc == EXIT_OK && (!J.rc || !J.done || !J.msg || !paths || !order)) {
        cli_error("out of memory");
        rc = EXIT_FAIL;
    }
    double t0 = cli_seconds();
    if (rc == EXIT_OK) {
        for (size_t j = 0; j < n; j++)
            paths[j] = ml.path[J.first + j * J.step];
        if (ps_largest_files_first(paths, n, order) == 0)
            ps_parallel_for_order(outer, n, order, segment_range, &J);
        else
            ps_parallel_for(outer, n, 1, segment_range, &J);
        if (J.failed) {
            fprintf(stderr, "peakseg: segment: %zu of %zu meshes failed (the others are written)\n", J.failed, n);
            rc = J.first_rc;
        } else if (!g->quiet) /* the run's end, where a batch's per-mesh lines have scrolled by */
            fprintf(stderr, "segment: %zu mesh%s written to %s in %.1f s\n", n, n == 1 ? "" : "es", out,
                    cli_seconds() - t0);
    }
    free(J.rc), free(J.done), free(J.msg), free(paths), free(order);
    pthread_mutex_destroy(&J.lock);
    mesh_list_free(&ml);
    ps_model_free(&m);
    return rc;
usage:
    free(pos);
    return cli_usage(&cmd_segment, 0);
}

const ps_command cmd_segment = {
    "segment", "segment new shapes of a category with a trained model",
    "-m MODEL MESH...|DIR -o DIR [--category NAME|all] [--labels] [--shard K/N]\n"
    "       [--min-segment X] [--merge-flat DEG] [--split-crease DEG]\n\n"
    "Writes DIR/<name>.seg (segment ids 0..S-1: connected pieces of equal label, PSB format) for every mesh,\n"
    "and with --labels DIR/<name>.labels (the semantic label of each face) and DIR/label-names.txt (each\n"
    "label's id and name: the names given in the workstation, label<ID> for the others). --shard K/N takes\n"
    "every N-th mesh starting with the K-th, so a batch scheduler can split a dataset across machines.\n"
    "Meshes run side by side, one per thread; the files and messages are the same for any thread count. A\n"
    "mesh that fails is reported and the others are still written (exit code: the first failure's).\n"
    "A model is made for one category: meshes of several PSB categories (by their ids in data/off) or COSEG\n"
    "sets are refused; --category NAME takes one category of a PSB tree, --category all every mesh.\n\n"
    "The model's clean-up (tuned in training, or `train`'s options) can be replaced for one run, with no\n"
    "retraining: --min-segment X merges pieces under X of the surface (0..0.5) into the neighbour with the\n"
    "longest border, --merge-flat DEG joins neighbours whose border is less concave than DEG, --split-crease\n"
    "DEG cuts segments along closed loops of edges more concave than DEG (0 turns each off). Bench-tuned\n"
    "models may keep pieces down to 0.1 % of the surface, which 1-RI rewards; a larger share leaves fewer,\n"
    "larger pieces, and can merge small real parts away (on PSB, --min-segment 0.01 gives 8.5 pieces a test\n"
    "shape against 10.3, at test 1-RI 0.093 against 0.090, most of the loss Table's).\n",
    run,
    NULL,
};
