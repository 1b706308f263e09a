/* cmd_segment.c — `peakseg segment -m MODEL MESH...`: new shapes of the category, segmented by the model. */
#include "cli.h"
#include "fsutil.h"
#include "mesh_list.h"
#include "seg_output.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/model_io.h"

static int run(int argc, char **argv, const ps_globals *g)
{
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *model = NULL, *out = NULL, *s, *v;
    char **pos = calloc((size_t)argc, sizeof *pos);
    size_t npos = 0;
    int is_opt, labels_too = 0;
    long shard_k = 1, shard_n = 1;
    while ((s = cli_next(&a, &is_opt))) {
        if (!is_opt) {
            pos[npos++] = (char *)s;
        } else if (strcmp(s, "-m") == 0) {
            if (!(model = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "-o") == 0) {
            if (!(out = cli_value(&a, s)))
                goto usage;
        } else if (strcmp(s, "--labels") == 0) {
            labels_too = 1;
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
    if (!model || !out || !npos)
        goto usage;
    ps_error err;
    ps_error_clear(&err);
    ps_model m;
    if (ps_model_read(model, &m, &err)) {
        free(pos);
        return cli_report(&err);
    }
    mesh_list ml;
    if (mesh_list_expand(pos, npos, &ml)) {
        free(pos), ps_model_free(&m);
        return EXIT_INPUT;
    }
    free(pos);
    int rc = fs_mkdirs(out) ? EXIT_FAIL : EXIT_OK;
    if (rc == EXIT_OK && labels_too && seg_output_names(&m, out, &err)) /* the .labels files' legend */
        rc = cli_report(&err);
    m.params.threads = g->threads;
    for (size_t i = (size_t)shard_k - 1; rc == EXIT_OK && i < ml.n; i += (size_t)shard_n) {
        ps_prepared sh;
        if (ps_prepare(ml.path[i], &m.params, &sh, &err)) {
            rc = cli_report(&err);
            break;
        }
        size_t nf = sh.shape.mesh.nf, nseg = 0;
        uint32_t *fl = malloc(2 * nf * sizeof *fl); /* the segments' ids, then each face's label */
        char stem[256];
        mesh_list_stem(ml.path[i], stem, sizeof stem);
        if (!fl) {
            cli_error("out of memory");
            rc = EXIT_FAIL;
        } else if (ps_segment(&m, &sh, NULL, NULL, fl, fl + nf, &err) ||
                   seg_output_write(&sh.shape, fl, fl + nf, out, stem, labels_too, &nseg, &err)) {
            rc = cli_report(&err);
        } else if (!g->quiet) {
            fprintf(stderr, "segment: %s: %zu faces, %zu segments\n", ml.path[i], nf, nseg);
        }
        free(fl);
        ps_prepared_free(&sh);
    }
    mesh_list_free(&ml);
    ps_model_free(&m);
    return rc;
usage:
    free(pos);
    return cli_usage(&cmd_segment, 0);
}

const ps_command cmd_segment = {
    "segment", "segment new shapes of a category with a trained model",
    "-m MODEL MESH...|DIR -o DIR [--labels] [--shard K/N]\n\n"
    "Writes DIR/<name>.seg (segment ids 0..S-1: connected pieces of equal label, PSB format) for every mesh,\n"
    "and with --labels DIR/<name>.labels (the semantic label of each face) and DIR/label-names.txt (each\n"
    "label's id and name: the names given in the workstation, label<ID> for the others). --shard K/N takes\n"
    "every N-th mesh starting with the K-th, so a batch scheduler can split a dataset across machines.\n",
    run,
    NULL,
};
