/* cmd_features.c — `peakseg features MESH`: the descriptor table as TSV, one row per file face. */
#include "cli.h"
#include "fsutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/atomic_file.h"
#include "../core/features/features.h"

static void write_tsv(FILE *f, const double *vals, size_t nf)
{
    fputs("face", f);
    for (size_t d = 0; d < ps_n_descriptors; d++)
        fprintf(f, "\t%s", ps_descriptors[d].name);
    fputc('\n', f);
    for (size_t i = 0; i < nf; i++) {
        fprintf(f, "%zu", i);
        for (size_t d = 0; d < ps_n_descriptors; d++)
            fprintf(f, "\t%.9g", vals[i * ps_n_descriptors + d]);
        fputc('\n', f);
    }
}

static int run(int argc, char **argv, const ps_globals *g)
{
    char obuf[32];
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *path = NULL, *out = NULL, *s, *v;
    int is_opt;
    ps_reader reader = PS_READER_AUTO;
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.threads = g->threads;
    while ((s = cli_next(&a, &is_opt))) {
        long n;
        if (!is_opt) {
            if (path) {
                cli_error("features: one mesh at a time");
                return cli_usage(&cmd_features, 0);
            }
            path = cli_input_path(s);
        } else if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0) {
            if (!(out = cli_output_path(cli_value(&a, s), g, obuf, sizeof obuf)))
                return EXIT_USAGE;
        } else if (strcmp(s, "--raw") == 0) {
            p.raw = 1;
        } else if (strcmp(s, "--rays") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 1, 512, &n))
                return EXIT_USAGE;
            p.sdf_rays = (int)n;
        } else if (strcmp(s, "--cone") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_double(s, v, 1, 179, &p.sdf_cone_deg))
                return EXIT_USAGE;
        } else if (strcmp(s, "--agd-sources") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 1, 100000, &n))
                return EXIT_USAGE;
            p.agd_sources = (int)n;
        } else if (strcmp(s, "--sdf-clip") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_double(s, v, 0, 0.49, &p.sdf_clip))
                return EXIT_USAGE;
        } else if (strcmp(s, "--gc-scale") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_double(s, v, 0, 0.5, &p.gc_scale))
                return EXIT_USAGE;
        } else if (strcmp(s, "--reader") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_reader(v, &reader))
                return EXIT_USAGE;
        } else {
            cli_error("features: unknown option '%s'", s);
            return cli_usage(&cmd_features, 0);
        }
    }
    if (!path) {
        cli_error("features needs a MESH");
        return cli_usage(&cmd_features, 0);
    }
    if (out && fs_file_writable(out)) /* before the features of a large mesh, not after */
        return EXIT_FAIL;
    ps_error err;
    ps_error_clear(&err);
    ps_shape sh;
    int rc = ps_shape_load(path, reader, &sh, &err);
    if (rc)
        return cli_report(&err);
    size_t nd = ps_n_descriptors;
    double *tri = malloc((sh.mesh.nt * nd + 1) * sizeof *tri), *face = malloc((sh.mesh.nf * nd + 1) * sizeof *face);
    if (!tri || !face) {
        free(tri), free(face), ps_shape_free(&sh);
        cli_error("%s: out of memory", path);
        return EXIT_FAIL;
    }
    rc = ps_features_compute(&sh, &p, tri, &err);
    if (!rc) {
        ps_features_per_face(&sh, tri, nd, face);
        if (out) {
            ps_afile af;
            rc = ps_afile_open(&af, out, &err);
            if (!rc) {
                write_tsv(af.f, face, sh.mesh.nf);
                rc = ps_afile_commit(&af, &err);
            }
        } else {
            write_tsv(g->out, face, sh.mesh.nf);
            if (fflush(g->out) != 0)
                rc = ps_fail(&err, PS_EFAIL, "stdout: write failed");
        }
    }
    free(tri), free(face), ps_shape_free(&sh);
    return rc ? cli_report(&err) : EXIT_OK;
}

const ps_command cmd_features = {
    "features", "per-face AGD, SDF, GC, anisotropy and tube of a mesh as TSV",
    "MESH [-o FILE] [--raw] [--rays N] [--cone DEG] [--agd-sources K] [--sdf-clip Q]\n"
    "       [--gc-scale R] [--reader R]\n\n"
    "Writes one row per face of the file (polygons included): face, agd, sdf, gc, aniso, tube,\n"
    "tab-separated, with a header line. Values are normalised (per shape; the tube by a fixed map) unless --raw\n"
    "(see README, 'Features').\n\n"
    "  -o FILE          write to FILE (atomically) instead of stdout\n"
    "  --raw            unnormalised values in mesh units (AGD, SDF: length; GC: 1/length^2; the anisotropy\n"
    "                   and the tube: none)\n"
    "  --rays N         SDF rays per face (default 30)\n"
    "  --cone DEG       SDF full cone angle (default 120)\n"
    "  --agd-sources K  farthest-point sources for AGD (default 64)\n"
    "  --sdf-clip Q     share of the area clipped at each end of SDF's range before its log scale\n"
    "                   (default 0: plain min-max)\n"
    "  --gc-scale R     GC averaged over geodesic discs of radius R * sqrt(area) (default 0: per vertex)\n"
    "  --reader R       OFF parser: auto, native or openmesh\n",
    run,
    NULL,
};
