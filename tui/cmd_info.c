/* cmd_info.c — `peakseg info MESH`: what the file holds and what loading it had to repair. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

#include "../core/shape.h"

static int run(int argc, char **argv, const ps_globals *g)
{
    FILE *out = g->out;
    cli_args a;
    cli_args_init(&a, argc, argv);
    const char *path = NULL, *s;
    int json = 0, is_opt;
    ps_reader reader = PS_READER_AUTO;
    while ((s = cli_next(&a, &is_opt))) {
        if (!is_opt) {
            if (path) {
                cli_error("info: one mesh at a time");
                return cli_usage(&cmd_info, 0);
            }
            path = cli_input_path(s);
        } else if (strcmp(s, "--json") == 0) {
            json = 1;
        } else if (strcmp(s, "--reader") == 0) {
            const char *v = cli_value(&a, s);
            if (!v || !cli_reader(v, &reader))
                return EXIT_USAGE;
        } else {
            cli_error("info: unknown option '%s'", s);
            return cli_usage(&cmd_info, 0);
        }
    }
    if (!path) {
        cli_error("info needs a MESH");
        return cli_usage(&cmd_info, 0);
    }
    ps_error err;
    ps_error_clear(&err);
    ps_mesh m;
    ps_reader used;
    int rc = ps_mesh_load(path, reader, &used, &m, &err);
    if (rc)
        return cli_report(&err);
    size_t dup = ps_shape_duplicate_vertices(&m), iso = ps_topology_isolated_vertices(&m);
    size_t nv = m.nv, nf = m.nf;
    ps_shape sh;
    rc = ps_shape_from_mesh(&m, &sh, &err);
    if (rc)
        return cli_report(&err);
    double lo[3], hi[3];
    ps_mesh_bbox(&sh.mesh, lo, hi);
    size_t degf = ps_shape_degenerate_faces(&sh);
    long euler = (long)nv - (long)iso - (long)sh.topo.ne + (long)sh.mesh.nt;
    int closed = sh.topo.n_boundary_edges == 0 && sh.topo.n_nonmanifold_edges == 0;
    ps_format f = ps_format_from_path(path);
    const char *fmt = ps_format_name(f == PS_FMT_UNKNOWN ? PS_FMT_OFF : f); /* loaded without one: OFF content */
    const char *rd = used == PS_READER_NATIVE ? "native" : "openmesh";
    if (json) {
        fprintf(out, "{\"file\": ");
        cli_json_str(out, path);
        fprintf(out, ", \"format\": \"%s\", \"reader\": \"%s\", \"vertices\": %zu, \"faces\": %zu, \"triangles\": %zu, "
               "\"edges\": %zu, \"bbox_min\": [%.9g, %.9g, %.9g], \"bbox_max\": [%.9g, %.9g, %.9g], "
               "\"components\": %zu, \"boundary_edges\": %zu, \"nonmanifold_edges\": %zu, \"degenerate_faces\": %zu, "
               "\"degenerate_triangles\": %zu, \"duplicate_vertices\": %zu, \"isolated_vertices\": %zu, "
               "\"euler_characteristic\": %ld, \"closed\": %s, \"area\": %.9g, "
               "\"orientation\": {\"triangles_flipped\": %zu, \"components_inverted\": %zu, "
               "\"components_nonorientable\": %zu, \"components_open\": %zu}}\n",
               fmt, rd, nv, nf, sh.mesh.nt, sh.topo.ne, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2], sh.topo.ncomp,
               sh.topo.n_boundary_edges, sh.topo.n_nonmanifold_edges, degf, sh.geom.n_degenerate, dup, iso, euler,
               closed ? "true" : "false", sh.geom.total_area, sh.orient.tris_flipped, sh.orient.comps_inverted,
               sh.orient.comps_nonorientable, sh.orient.comps_open);
    } else {
        fprintf(out, "file               %s (%s, %s reader)\n", path, fmt, rd);
        fprintf(out, "vertices           %zu\n", nv);
        fprintf(out, "faces              %zu (%zu triangle%s)\n", nf, sh.mesh.nt, sh.mesh.nt == 1 ? "" : "s");
        fprintf(out, "edges              %zu\n", sh.topo.ne);
        fprintf(out, "bounding box       [%.6g, %.6g, %.6g] .. [%.6g, %.6g, %.6g]\n", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
        fprintf(out, "surface area       %.6g\n", sh.geom.total_area);
        fprintf(out, "components         %zu\n", sh.topo.ncomp);
        fprintf(out, "boundary edges     %zu%s\n", sh.topo.n_boundary_edges, sh.topo.n_boundary_edges ? " (open mesh)" : "");
        fprintf(out, "non-manifold edges %zu%s\n", sh.topo.n_nonmanifold_edges,
               sh.topo.n_nonmanifold_edges ? " (treated as cuts)" : "");
        fprintf(out, "degenerate faces   %zu%s\n", degf, degf ? " (features taken from neighbours)" : "");
        fprintf(out, "duplicate vertices %zu%s\n", dup, dup ? " (not merged: faces keep the file's indices)" : "");
        fprintf(out, "isolated vertices  %zu\n", iso);
        fprintf(out, "euler char.        %ld%s\n", euler, closed && sh.topo.ncomp == 1 ? "" : "");
        if (closed && sh.topo.ncomp == 1)
            fprintf(out, "genus              %ld\n", (2 - euler) / 2);
        fprintf(out, "orientation        ");
        if (!sh.orient.tris_flipped && !sh.orient.comps_nonorientable)
            fprintf(out, "consistent and outward, unchanged");
        else
            fprintf(out, "%zu triangles flipped (%zu components were inside out)", sh.orient.tris_flipped,
                   sh.orient.comps_inverted);
        if (sh.orient.comps_nonorientable)
            fprintf(out, "; %zu non-orientable components left as found", sh.orient.comps_nonorientable);
        if (sh.orient.comps_open)
            fprintf(out, "; outside of %zu open components guessed from signed volume", sh.orient.comps_open);
        fprintf(out, "\n");
    }
    ps_shape_free(&sh);
    return EXIT_OK;
}

const ps_command cmd_info = {
    "info", "counts, bounding box, topology and repairs of a mesh file",
    "MESH [--json] [--reader auto|native|openmesh]\n\n"
    "Loads MESH (.off, .obj, .ply, .stl) and reports its vertices, faces, edges, bounding box, connected\n"
    "components, boundary and non-manifold edges, degenerate faces, duplicate and isolated vertices, and\n"
    "what orientation repair changed (consistent winding per component, inside-out components flipped).\n\n"
    "  --json      one JSON object on stdout\n"
    "  --reader    OFF parser: native (default for OFF) or openmesh; other formats always use OpenMesh\n",
    run,
    NULL,
};
