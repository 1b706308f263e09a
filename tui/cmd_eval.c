/* cmd_eval.c — `peakseg eval PRED.seg GT.seg...`: a prediction scored against one or more ground truths
 * (a PSB mesh's human segmentations), each and their mean, as the benchmark reports it. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/metrics.h"
#include "../core/seg_io.h"

static void json_str(const char *s)
{
    putchar('"');
    for (; *s; s++)
        if (*s == '"' || *s == '\\')
            printf("\\%c", *s);
        else if ((unsigned char)*s < 0x20)
            printf("\\u%04x", *s);
        else
            putchar(*s);
    putchar('"');
}

static void json_num(double x)
{
    if (isfinite(x))
        printf("%.6f", x);
    else
        printf("null");
}

/* One row of the table; a score that cannot be had (CD without --mesh or without cuts) reads "-", not nan. */
static void table_row(const char *name, const double *v, int nv)
{
    printf("%-40.40s", name);
    for (int i = 0; i < nv; i++)
        isfinite(v[i]) ? printf(" %8.4f", v[i]) : printf(" %8s", "-");
    putchar('\n');
}

static int run(int argc, char **argv, const ps_globals *g)
{
    (void)g;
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
            files[nfiles++] = s;
        } else if (strcmp(s, "--mesh") == 0) {
            if (!(mesh = cli_value(&a, s)))
                return EXIT_USAGE;
        } else if (strcmp(s, "--json") == 0) {
            json = 1;
        } else {
            cli_error("eval: unknown option '%s'", s);
            return cli_usage(&cmd_eval, 0);
        }
    }
    if (nfiles < 2)
        return cli_usage(&cmd_eval, 0);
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
        printf("{\"prediction\": ");
        json_str(files[0]);
        printf(", \"faces\": %zu, \"ground_truths\": [", nf);
    } else {
        printf("%-40s %8s %8s %8s %8s %8s %8s\n", "ground truth", "1-RI", "CD", "HD", "GCE", "LCE", "accuracy");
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
            printf("%s{\"file\": ", i > 1 ? ", " : "");
            json_str(files[i]);
            printf(", \"rand_index\": "), json_num(sc.rand_index);
            printf(", \"cut_discrepancy\": "), json_num(sc.cut_discrepancy);
            printf(", \"hamming\": "), json_num(sc.hamming);
            printf(", \"hamming_rm\": "), json_num(sc.hamming_rm);
            printf(", \"hamming_rf\": "), json_num(sc.hamming_rf);
            printf(", \"gce\": "), json_num(sc.gce);
            printf(", \"lce\": "), json_num(sc.lce);
            printf(", \"accuracy\": "), json_num(sc.accuracy);
            printf("}");
        } else {
            const double row[] = {sc.rand_index, sc.cut_discrepancy, sc.hamming, sc.gce, sc.lce, sc.accuracy};
            table_row(files[i], row, 6);
        }
    }
    free(pred);
    if (have_mesh)
        ps_shape_free(&sh);
    if (rc) {
        if (json)
            printf("]}\n");
        return cli_report(&err);
    }
    double k = nfiles - 1;
    double cd = ncd ? sum.cut_discrepancy / ncd : NAN;
    if (json) {
        printf("], \"mean\": {\"rand_index\": "), json_num(sum.rand_index / k);
        printf(", \"cut_discrepancy\": "), json_num(cd);
        printf(", \"hamming\": "), json_num(sum.hamming / k);
        printf(", \"gce\": "), json_num(sum.gce / k);
        printf(", \"lce\": "), json_num(sum.lce / k);
        printf(", \"accuracy\": "), json_num(sum.accuracy / k);
        printf("}}\n");
    } else {
        const double row[] = {sum.rand_index / k, cd, sum.hamming / k, sum.gce / k, sum.lce / k, sum.accuracy / k};
        table_row("mean", row, 6);
        if (!have_mesh)
            printf("(no --mesh: faces weigh alike, the prediction is not split into connected segments, no CD)\n");
    }
    return EXIT_OK;
}

const ps_command cmd_eval = {
    "eval", "score a segmentation against ground truths (PSB metrics, accuracy)",
    "PRED.seg GT.seg... [--mesh MESH] [--json]\n\n"
    "Scores PRED against each GT and their mean, as the Princeton Segmentation Benchmark does:\n"
    "1 - Rand index (face pairs, faces counted), cut discrepancy (mean geodesic distance between the two\n"
    "segmentations' cut vertices, over the mesh's average radius), Hamming distance (area weighted),\n"
    "global / local consistency error, and accuracy (area share whose label matches after the best\n"
    "one-to-one label matching, COSEG style). With --mesh, labels are first split into connected segments\n"
    "(a label on four legs becomes four segments) and areas weigh; without it faces weigh alike and CD is\n"
    "not computed. Every file needs one line per face of the mesh.\n",
    run,
    NULL,
};
