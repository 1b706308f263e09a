/* cmd_eval.c — `peakseg eval PRED.seg GT.seg...`: a prediction scored against one or more ground truths
 * (a PSB mesh's human segmentations), each and their mean, as the benchmark reports it. */
#include "cli.h"
#include "eval_folder.h"
#include "wrap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../core/metrics.h"
#include "../core/seg_io.h"

/* One row of the table; a score that cannot be had (CD without --mesh or without cuts) reads "-", not nan. */
static void table_row(FILE *out, const char *name, const double *v, int nv)
{
    /* a path longer than the column keeps its end, where files of one mesh differ (".../198_10.seg") */
    size_t len = strlen(name), tail = len;
    int cols = wrap_columns(name, len);
    if (cols > 40) {
        for (tail = 0; wrap_columns(name + len - tail, tail) < 37 || ((unsigned char)name[len - tail] & 0xC0) == 0x80;)
            tail++;
        fprintf(out, "...%s", name + len - tail);
        cols = 3 + wrap_columns(name + len - tail, tail);
    } else {
        fputs(name, out);
    }
    fprintf(out, "%*s", 40 - cols > 0 ? 40 - cols : 0, "");
    for (int i = 0; i < nv; i++)
        isfinite(v[i]) ? fprintf(out, " %8.4f", v[i]) : fprintf(out, " %8s", "-");
    fputc('\n', out);
}

static int run(int argc, char **argv, const ps_globals *g)
{
    FILE *out = g->out;
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *mesh = NULL, *s, *files[4096];
    int nfiles = 0, json = 0, is_opt;
    while ((s = cli_next(&a, &is_opt))) {
        if (!is_opt) {
            if (nfiles == 4096) {
                cli_error("eval: too many files");
                return EXIT_USAGE;
            }
            files[nfiles++] = cli_input_path(s);
        } else if (strcmp(s, "--mesh") == 0) {
            if (!(mesh = cli_input_path(cli_value(&a, s))))
                return EXIT_USAGE;
        } else if (strcmp(s, "--json") == 0) {
            json = 1;
        } else {
            cli_error("eval: unknown option '%s'", s);
            return cli_usage(&cmd_eval, 0);
        }
    }
    if (nfiles < 2) {
        cli_error("eval needs a prediction and at least one ground truth (or a folder of predictions and a tree)");
        return cli_usage(&cmd_eval, 0);
    }
    struct stat st;
    if (stat(files[0], &st) == 0 && S_ISDIR(st.st_mode)) { /* a folder of predictions against a tree */
        if (nfiles != 2 || mesh) {
            cli_error("eval: a folder of predictions takes one benchmark tree (PSB or a COSEG set) and no --mesh");
            return cli_usage(&cmd_eval, 0);
        }
        return eval_folder(files[0], files[1], json, g);
    }
    ps_error err;
    ps_error_clear(&err);
    ps_shape sh;
    int have_mesh = 0, rc;
    size_t nf = 0;
    if (mesh) {
        if ((rc = ps_shape_load(mesh, PS_READER_AUTO, &sh, &err)))
            return cli_report(&err);
        have_mesh = 1;
        nf = sh.mesh.nf;
    }
    uint32_t *pred;
    size_t n;
    if ((rc = ps_seg_read(files[0], nf, &pred, &n, &err))) {
        if (have_mesh)
            ps_shape_free(&sh);
        return cli_report(&err);
    }
    nf = n;
    ps_scores sum = {0};
    int ncd = 0;
    if (json) {
        fprintf(out, "{\"prediction\": ");
        cli_json_str(out, files[0]);
        fprintf(out, ", \"faces\": %zu, \"ground_truths\": [", nf);
    } else {
        fprintf(out, "%-40s %8s %8s %8s %8s %8s %8s\n", "ground truth", "1-RI", "CD", "HD", "GCE", "LCE", "accuracy");
    }
    for (int i = 1; i < nfiles; i++) {
        uint32_t *gt;
        if ((rc = ps_seg_read(files[i], nf, &gt, &n, &err)))
            break;
        ps_scores sc;
        rc = ps_scores_compute(have_mesh ? &sh : NULL, nf, pred, gt, &sc, &err);
        free(gt);
        if (rc)
            break;
        sum.rand_index += sc.rand_index, sum.hamming += sc.hamming, sum.gce += sc.gce, sum.lce += sc.lce;
        sum.accuracy += sc.accuracy;
        if (isfinite(sc.cut_discrepancy))
            sum.cut_discrepancy += sc.cut_discrepancy, ncd++;
        if (json) {
            fprintf(out, "%s{\"file\": ", i > 1 ? ", " : "");
            cli_json_str(out, files[i]);
            fprintf(out, ", \"rand_index\": "), cli_json_num(out, sc.rand_index);
            fprintf(out, ", \"cut_discrepancy\": "), cli_json_num(out, sc.cut_discrepancy);
            fprintf(out, ", \"hamming\": "), cli_json_num(out, sc.hamming);
            fprintf(out, ", \"hamming_rm\": "), cli_json_num(out, sc.hamming_rm);
            fprintf(out, ", \"hamming_rf\": "), cli_json_num(out, sc.hamming_rf);
            fprintf(out, ", \"gce\": "), cli_json_num(out, sc.gce);
            fprintf(out, ", \"lce\": "), cli_json_num(out, sc.lce);
            fprintf(out, ", \"accuracy\": "), cli_json_num(out, sc.accuracy);
            fprintf(out, "}");
        } else {
            const double row[] = {sc.rand_index, sc.cut_discrepancy, sc.hamming, sc.gce, sc.lce, sc.accuracy};
            table_row(out, files[i], row, 6);
        }
    }
    free(pred);
    if (have_mesh)
        ps_shape_free(&sh);
    if (rc) {
        if (json)
            fprintf(out, "]}\n");
        return cli_report(&err);
    }
    double k = nfiles - 1;
    double cd = ncd ? sum.cut_discrepancy / ncd : NAN;
    if (json) {
        fprintf(out, "], \"mean\": {\"rand_index\": "), cli_json_num(out, sum.rand_index / k);
        fprintf(out, ", \"cut_discrepancy\": "), cli_json_num(out, cd);
        fprintf(out, ", \"hamming\": "), cli_json_num(out, sum.hamming / k);
        fprintf(out, ", \"gce\": "), cli_json_num(out, sum.gce / k);
        fprintf(out, ", \"lce\": "), cli_json_num(out, sum.lce / k);
        fprintf(out, ", \"accuracy\": "), cli_json_num(out, sum.accuracy / k);
        fprintf(out, "}}\n");
    } else {
        const double row[] = {sum.rand_index / k, cd, sum.hamming / k, sum.gce / k, sum.lce / k, sum.accuracy / k};
        table_row(out, "mean", row, 6);
        if (!have_mesh)
            fprintf(out, "(no --mesh: faces weigh alike, the prediction is not split into connected segments, no CD)\n");
    }
    return EXIT_OK;
}

const ps_command cmd_eval = {
    "eval", "score a segmentation against ground truths (PSB metrics, accuracy)",
    "PRED.seg GT.seg... [--mesh MESH] [--json]\n"
    "       PRED_DIR ROOT [--json]\n\n"
    "Scores PRED against each GT and their mean, as the Princeton Segmentation Benchmark does:\n"
    "1 - Rand index (face pairs, faces counted), cut discrepancy (mean geodesic distance between the two\n"
    "segmentations' cut vertices, over the mesh's average radius), Hamming distance (area weighted),\n"
    "global / local consistency error, and accuracy (area share whose label matches after the best\n"
    "one-to-one label matching, COSEG style). With --mesh, labels are first split into connected segments\n"
    "(a label on four legs becomes four segments) and areas weigh; without it faces weigh alike and CD is\n"
    "not computed. Every file needs one line per face of the mesh.\n"
    "\n"
    "With a folder, every prediction in it, PRED_DIR/<id>.seg or PRED_DIR/<folder>/<id>.seg (as segment -o and\n"
    "bench --out write them), is scored against its mesh's humans under ROOT, a PSB tree (data/off/<id>.off,\n"
    "data/seg/Benchmark/<id>/<id>_<k>.seg) or a COSEG set (shapes/<id>.off, gt/<id>.seg), each exactly as\n"
    "'eval PRED GT... --mesh MESH' scores it; then the mean of each PSB category (or the set) and of all. On a\n"
    "COSEG set, a <id>.labels beside the prediction (segment --labels, bench --out) is what accuracy compares.\n",
    run,
    NULL,
};
