/* test_overseg.c — over-segmentation: about the asked number of patches, every one connected, areas
 * balanced, borders biased towards concave creases; one triangle per patch when asked for more. */
#include "shapes.h"
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/demo/creature.h"
#include "../core/overseg.h"

static void creature_patches(void)
{
    ps_creature c;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_creature_make(2, 1, 15000, 1, &c, &e), &e);
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&c.mesh, &s, &e), &e);
    size_t nt = s.mesh.nt, np = 0;
    uint32_t *patch = malloc(nt * sizeof *patch), *copy = malloc(nt * sizeof *copy);
    CHECK_OK(ps_overseg(&s, 750, patch, &np, &e), &e);
    printf("  %zu triangles -> %zu patches\n", nt, np);
    CHECK(np >= 700 && np <= 800);
    memcpy(copy, patch, nt * sizeof *patch);
    CHECK(ps_patches_make_connected(&s, copy, np) == np); /* already connected: nothing to split */
    double *area = calloc(np, sizeof *area), mean = s.geom.total_area / (double)np, worst = 0;
    for (size_t t = 0; t < nt; t++)
        area[patch[t]] += s.geom.area[t];
    for (size_t p = 0; p < np; p++)
        worst = fmax(worst, area[p] / mean);
    printf("  largest patch %.2f x the mean area\n", worst);
    CHECK(worst < 3.0);
    /* borders follow concave creases more often than edges at large are concave */
    double border = 0, border_concave = 0, all = 0, all_concave = 0;
    for (size_t t = 0; t < nt; t++)
        for (uint32_t j = s.topo.adj_start[t]; j < s.topo.adj_start[t + 1]; j++) {
            int concave = s.geom.dihedral[j] < -0.2;
            all += 1, all_concave += concave;
            if (patch[s.topo.adj_tri[j]] != patch[t])
                border += 1, border_concave += concave;
        }
    printf("  concave share: %.3f of border edges, %.3f of all edges\n", border_concave / border, all_concave / all);
    CHECK(border_concave / border > 1.5 * all_concave / all);
    free(area), free(patch), free(copy);
    ps_shape_free(&s);
    ps_creature_free(&c);
}

static void small_cases(void)
{
    ps_mesh m;
    shape_two_cubes(&m);
    ps_shape s;
    ps_error e;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    uint32_t patch[24];
    size_t np;
    CHECK_OK(ps_overseg(&s, 100, patch, &np, &e), &e);
    CHECK(np == 24);
    CHECK_OK(ps_overseg(&s, 2, patch, &np, &e), &e); /* one per cube */
    CHECK(np == 2 && patch[0] != patch[12]);
    CHECK(ps_overseg(&s, 0, patch, &np, &e) == PS_EUSAGE);
    ps_shape_free(&s);
}

/* Few triangles a patch and areas spanning 10^6: area weights leave METIS most parts empty (289 patches of
 * 750 on this disk), and the count is made up by partitioning again by triangle count */
static void uneven_small_mesh(void)
{
    ps_mesh m;
    shape_graded_disk(&m, 25, 80, 1.35);
    ps_shape s;
    ps_error e;
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    size_t nt = s.mesh.nt, np = 0, np2 = 0;
    double amin = INFINITY, amax = 0;
    for (size_t t = 0; t < nt; t++)
        amin = fmin(amin, s.geom.area[t]), amax = fmax(amax, s.geom.area[t]);
    printf("  %zu triangles, areas %.3g..%.3g\n", nt, amin, amax);
    CHECK(nt == 3920 && amax / amin > 1e6);
    uint32_t *patch = malloc(nt * sizeof *patch), *again = malloc(nt * sizeof *again);
    CHECK_OK(ps_overseg(&s, 750, patch, &np, &e), &e);
    printf("  %zu patches of 750 asked\n", np);
    CHECK(np >= 700 && np <= 800);
    CHECK(ps_patches_make_connected(&s, patch, np) == np);
    CHECK_OK(ps_overseg(&s, 750, again, &np2, &e), &e);
    CHECK(np2 == np && memcmp(patch, again, nt * sizeof *patch) == 0);
    free(patch), free(again);
    ps_shape_free(&s);
    /* 760 triangles for 750 patches: METIS fills 148 by area, and by count stays further from 750 than one
     * triangle a patch (760) */
    shape_graded_disk(&m, 10, 40, 1.5);
    CHECK_OK(ps_shape_from_mesh(&m, &s, &e), &e);
    nt = s.mesh.nt;
    patch = malloc(nt * sizeof *patch);
    CHECK_OK(ps_overseg(&s, 750, patch, &np, &e), &e);
    printf("  %zu triangles -> %zu patches of 750 asked\n", nt, np);
    CHECK(nt == 760 && np == nt);
    for (size_t t = 0; t < nt; t++)
        CHECK(patch[t] == t);
    free(patch);
    ps_shape_free(&s);
}

int main(void)
{
    RUN(creature_patches);
    RUN(uneven_small_mesh);
    RUN(small_cases);
    TEST_END();
}
