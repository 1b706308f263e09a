/* cmd_demo_data.c — `peakseg demo-data DIR`: the generated "Creature" category in the PSB layout, so
 * every command and test has data without a download. */
#include "cli.h"
#include "fsutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/atomic_file.h"
#include "../core/demo/creature.h"
#include "../core/io/mesh_write.h"
#include "../core/seg_io.h"

static int run(int argc, char **argv, const ps_globals *g)
{
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *dir = NULL, *s, *v;
    int is_opt;
    long count = 20, seed = 1, faces = 0;
    int coseg = 0; /* --layout coseg: shapes/<id>.off and gt/<id>.seg, the part types from 1 */
    while ((s = cli_next(&a, &is_opt))) {
        if (!is_opt) {
            if (dir) {
                cli_error("demo-data: one output folder");
                return cli_usage(&cmd_demo_data, 0);
            }
            dir = s;
        } else if (strcmp(s, "--count") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 1, 10000, &count))
                return EXIT_USAGE;
        } else if (strcmp(s, "--seed") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 0, 2147483647L, &seed))
                return EXIT_USAGE;
        } else if (strcmp(s, "--layout") == 0) {
            if (!(v = cli_value(&a, s)))
                return EXIT_USAGE;
            if (strcmp(v, "psb") != 0 && strcmp(v, "coseg") != 0) {
                cli_error("--layout: psb or coseg, not '%s'", v);
                return EXIT_USAGE;
            }
            coseg = strcmp(v, "coseg") == 0;
        } else if (strcmp(s, "--faces") == 0) {
            if (!(v = cli_value(&a, s)) || !cli_int(s, v, 5000, 30000, &faces))
                return EXIT_USAGE;
        } else {
            cli_error("demo-data: unknown option '%s'", s);
            return cli_usage(&cmd_demo_data, 0);
        }
    }
    if (!dir) {
        cli_error("demo-data needs the DIR to write the category into");
        return cli_usage(&cmd_demo_data, 0);
    }
    char path[4096];
    snprintf(path, sizeof path, coseg ? "%s/shapes" : "%s/data/off", dir);
    if (fs_mkdirs(path))
        return EXIT_FAIL;
    snprintf(path, sizeof path, coseg ? "%s/gt" : "%s/data/labels", dir);
    if (fs_mkdirs(path))
        return EXIT_FAIL;
    ps_error err;
    ps_error_clear(&err);
    for (long i = 0; i < count; i++) {
        long id = i + 1;
        ps_creature c;
        /* face counts spread over 8K..22K unless fixed, varied by index */
        int target = faces ? (int)faces : 8000 + (int)((i * 7919 + seed * 104729) % 14000);
        int rc = ps_creature_make((uint64_t)seed, (int)i, target, g->threads, &c, &err);
        if (rc)
            return cli_report(&err);
        snprintf(path, sizeof path, coseg ? "%s/shapes/%ld.off" : "%s/data/off/%ld.off", dir, id);
        rc = ps_mesh_write(&c.mesh, path, &err);
        if (!rc && coseg) { /* COSEG's ground truth: a semantic label per face, from 1 */
            for (size_t f = 0; f < c.mesh.nt; f++)
                c.part[f]++;
            snprintf(path, sizeof path, "%s/gt/%ld.seg", dir, id);
            rc = ps_seg_write(path, c.part, c.mesh.nt, &err);
        } else if (!rc) {
            snprintf(path, sizeof path, "%s/data/seg/Benchmark/%ld", dir, id);
            if (fs_mkdirs(path)) {
                ps_creature_free(&c);
                return EXIT_FAIL;
            }
            snprintf(path, sizeof path, "%s/data/seg/Benchmark/%ld/%ld_0.seg", dir, id, id);
            rc = ps_seg_write(path, c.segment, c.mesh.nt, &err);
        }
        if (!rc && !coseg) {
            snprintf(path, sizeof path, "%s/data/labels/%ld.labels", dir, id);
            rc = ps_seg_write(path, c.part, c.mesh.nt, &err);
        }
        if (g->progress)
            fprintf(stderr, "\rdemo-data: %ld/%ld  ", id, count);
        else if (!g->quiet)
            fprintf(stderr, "demo-data: %ld.off: %zu faces, %d legs, %zu segments\n", id, c.mesh.nt, c.nlegs, c.nseg);
        ps_creature_free(&c);
        if (rc)
            return cli_report(&err);
    }
    if (g->progress)
        fputc('\n', stderr);
    snprintf(path, sizeof path, coseg ? "%s/gt/part_names.txt" : "%s/data/labels/part_names.txt", dir);
    ps_afile af;
    int rc = ps_afile_open(&af, path, &err);
    if (!rc) {
        for (int k = 0; k < PS_PART_COUNT; k++)
            fprintf(af.f, "%d\t%s\n", k + coseg, ps_part_names[k]);
        rc = ps_afile_commit(&af, &err);
    }
    return rc ? cli_report(&err) : EXIT_OK;
}

const ps_command cmd_demo_data = {
    "demo-data", "generate the demo category (procedural creatures) in the PSB layout",
    "DIR [--count 20] [--seed S] [--faces N] [--layout psb|coseg]\n\n"
    "Writes DIR/data/off/<id>.off (ids 1..count), the ground truth DIR/data/seg/Benchmark/<id>/<id>_0.seg\n"
    "(one segment per part instance: body, head, each leg, tail, each ear) and DIR/data/labels/<id>.labels\n"
    "(part type per face; names in DIR/data/labels/part_names.txt). Creatures are smooth unions of\n"
    "ellipsoids and capsules with 4-8 legs, polygonised into closed manifold meshes of 5K-30K faces.\n"
    "The same seed always gives the same files.\n\n"
    "  --count N   creatures to write (default 20)\n"
    "  --seed S    random seed (default 1)\n"
    "  --faces N   aim every mesh at N faces (5000..30000; default: varied 8K..22K)\n"
    "  --layout coseg  COSEG's layout instead: DIR/shapes/<id>.off and DIR/gt/<id>.seg, the part type of\n"
    "              each face from 1 (body 1, head 2, leg 3, tail 4, ear 5; DIR/gt/part_names.txt)\n",
    run,
    NULL,
};
