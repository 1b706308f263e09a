/* test_join.c — the label joins of the clean-up tuner against brute force: the score it reports equals 1 - RI
 * recomputed from scratch on the relabelled meshes; no further join of two touching groups would lower it
 * (each tried by relabelling and rescoring); a reference that is itself a join of the labels is recovered
 * exactly; permuting the label ids changes nothing but the ids. */
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/label_join.h"
#include "../core/metrics.h"
#include "../core/shape.h"
#include "shapes.h"

enum { NSH = 2 };

static ps_shape sh[NSH];

/* file-face labels: the nearest of ns seeds (triangle centroids) on the shape, seed j taking lab[j] */
static void voronoi(const ps_shape *s, const uint32_t *seed, const uint32_t *lab, size_t ns, uint32_t *out)
{
    for (size_t t = 0; t < s->mesh.nt; t++) {
        const double *c = s->geom.centroid + 3 * t;
        double best = INFINITY;
        for (size_t j = 0; j < ns; j++) {
            const double *q = s->geom.centroid + 3 * (size_t)seed[j];
            double d = (c[0] - q[0]) * (c[0] - q[0]) + (c[1] - q[1]) * (c[1] - q[1]) + (c[2] - q[2]) * (c[2] - q[2]);
            if (d < best)
                best = d, out[s->mesh.tri_face[t]] = lab[j];
        }
    }
}

static double scratch(const uint32_t *const *labels, const uint32_t *const *ref, const uint32_t *map)
{
    double sum = 0;
    for (int i = 0; i < NSH; i++) {
        size_t nf = sh[i].mesh.nf;
        uint32_t *l = malloc(nf * sizeof *l), *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        for (size_t f = 0; f < nf; f++)
            l[f] = map[labels[i][f]];
        ps_segments_from_labels(&sh[i], l, a);
        ps_segments_from_labels(&sh[i], ref[i], b);
        sum += ps_rand_index(nf, a, b) / NSH;
        free(l), free(a), free(b);
    }
    return sum;
}

static uint64_t rng = 12345;
static uint32_t next(uint32_t n)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)((rng >> 33) % n);
}

static void against_brute_force(void)
{
    enum { K = 9, SEEDS = 30, RSEEDS = 12 };
    uint32_t *lab[NSH], *ref[NSH];
    for (int i = 0; i < NSH; i++) {
        uint32_t seed[SEEDS], l[SEEDS];
        size_t nf = sh[i].mesh.nf;
        lab[i] = malloc(nf * sizeof **lab), ref[i] = malloc(nf * sizeof **ref);
        for (int j = 0; j < SEEDS; j++)
            seed[j] = next((uint32_t)sh[i].mesh.nt), l[j] = next(K);
        voronoi(&sh[i], seed, l, SEEDS, lab[i]);
        for (int j = 0; j < RSEEDS; j++)
            seed[j] = next((uint32_t)sh[i].mesh.nt), l[j] = (uint32_t)j;
        voronoi(&sh[i], seed, l, RSEEDS, ref[i]);
    }
    const ps_shape *sp[NSH] = {&sh[0], &sh[1]};
    uint32_t map[K], id[K];
    for (uint32_t l = 0; l < K; l++)
        id[l] = l;
    double score, none = scratch((const uint32_t *const *)lab, (const uint32_t *const *)ref, id);
    ps_error e;
    CHECK_OK(ps_label_join(sp, (const uint32_t *const *)lab, (const uint32_t *const *)ref, NSH, K, map, &score, &e), &e);
    double again = scratch((const uint32_t *const *)lab, (const uint32_t *const *)ref, map);
    size_t groups = 0;
    for (uint32_t l = 0; l < K; l++) {
        CHECK(map[l] <= l && map[map[l]] == map[l]); /* each group named by its smallest label */
        groups += map[l] == l;
    }
    printf("  %zu groups of %d labels; 1-RI %.4f without joins, %.4f with\n", groups, K, none, score);
    CHECK(fabs(again - score) < 1e-12);
    CHECK(score <= none && groups < K);
    for (uint32_t a = 0; a < K; a++) /* no join left that helps: brute force over every pair of groups */
        for (uint32_t b = a + 1; b < K; b++) {
            if (map[a] != a || map[b] != b)
                continue;
            uint32_t m2[K];
            for (uint32_t l = 0; l < K; l++)
                m2[l] = map[l] == b ? a : map[l];
            CHECK(scratch((const uint32_t *const *)lab, (const uint32_t *const *)ref, m2) >= score - 1e-9);
        }
    /* the same labels under other ids: the same score, the groups renamed alike */
    uint32_t perm[K] = {4, 7, 0, 8, 2, 6, 1, 3, 5}, *plab[NSH], pmap[K];
    for (int i = 0; i < NSH; i++) {
        plab[i] = malloc(sh[i].mesh.nf * sizeof **plab);
        for (size_t f = 0; f < sh[i].mesh.nf; f++)
            plab[i][f] = perm[lab[i][f]];
    }
    double pscore;
    CHECK_OK(ps_label_join(sp, (const uint32_t *const *)plab, (const uint32_t *const *)ref, NSH, K, pmap, &pscore, &e), &e);
    CHECK(fabs(pscore - score) < 1e-12);
    for (uint32_t a = 0; a < K; a++)
        for (uint32_t b = 0; b < K; b++)
            CHECK((map[a] == map[b]) == (pmap[perm[a]] == pmap[perm[b]]));
    for (int i = 0; i < NSH; i++)
        free(lab[i]), free(ref[i]), free(plab[i]);
}

/* ten regions with their own labels; the reference joins two touching pairs of them: recovered exactly */
static void recovers_a_join(void)
{
    enum { K = 10 };
    uint32_t seed[K], l[K], *lab[NSH], *ref[NSH];
    for (int j = 0; j < K; j++)
        seed[j] = next((uint32_t)sh[0].mesh.nt), l[j] = (uint32_t)j;
    for (int i = 0; i < NSH; i++) {
        lab[i] = malloc(sh[i].mesh.nf * sizeof **lab), ref[i] = malloc(sh[i].mesh.nf * sizeof **ref);
        if (i > 0)
            for (int j = 0; j < K; j++)
                seed[j] = next((uint32_t)sh[i].mesh.nt);
        voronoi(&sh[i], seed, l, K, lab[i]);
    }
    /* two pairs of labels that touch on shape 0 */
    uint32_t pa[2] = {0, 0}, pb[2] = {0, 0};
    int np = 0;
    const ps_topology *t = &sh[0].topo;
    for (size_t a = 0; a < t->nt && np < 2; a++)
        for (uint32_t j = t->adj_start[a]; j < t->adj_start[a + 1] && np < 2; j++) {
            uint32_t x = lab[0][sh[0].mesh.tri_face[a]], y = lab[0][sh[0].mesh.tri_face[t->adj_tri[j]]];
            if (x != y && x != pa[0] && x != pb[0] && y != pa[0] && y != pb[0])
                pa[np] = x < y ? x : y, pb[np] = x < y ? y : x, np++;
        }
    CHECK(np == 2);
    for (int i = 0; i < NSH; i++)
        for (size_t f = 0; f < sh[i].mesh.nf; f++)
            ref[i][f] = lab[i][f] == pb[0] ? pa[0] : lab[i][f] == pb[1] ? pa[1] : lab[i][f];
    const ps_shape *sp[NSH] = {&sh[0], &sh[1]};
    uint32_t map[K];
    double score;
    ps_error e;
    CHECK_OK(ps_label_join(sp, (const uint32_t *const *)lab, (const uint32_t *const *)ref, NSH, K, map, &score, &e), &e);
    CHECK(score < 1e-15);
    CHECK(map[pb[0]] == pa[0] && map[pb[1]] == pa[1]);
    for (uint32_t x = 0; x < K; x++)
        CHECK(x == pb[0] || x == pb[1] || map[x] == x);
    CHECK(ps_label_join(sp, (const uint32_t *const *)lab, (const uint32_t *const *)ref, 0, K, map, &score, &e) == PS_EUSAGE);
    for (int i = 0; i < NSH; i++)
        free(lab[i]), free(ref[i]);
}

int main(void)
{
    ps_mesh m;
    ps_error e;
    shape_icosphere(&m, 1.0, 3);
    CHECK_OK(ps_shape_from_mesh(&m, &sh[0], &e), &e);
    shape_torus(&m, 2.0, 0.6, 48, 24);
    CHECK_OK(ps_shape_from_mesh(&m, &sh[1], &e), &e);
    RUN(against_brute_force);
    RUN(recovers_a_join);
    for (int i = 0; i < NSH; i++)
        ps_shape_free(&sh[i]);
    TEST_END();
}
