/* test_dpc.c — density peaks on well-separated Gaussian blobs (the centres are found, each blob becomes
 * one cluster, by the automatic rule and by a box), the decision graph against a naive re-computation,
 * soft probabilities that sum to 1 and agree with the hard labels, cluster rows folded onto labels, d_c
 * against sorting every sampled distance, and thread-count invariance. */
#include "testlib.h"

#include <math.h>
#include <string.h>

#include "../core/dpc.h"
#include "../core/dpc_cutoff.h"
#include "../core/dist2.h"
#include "../core/dpc_density.h"
#include "../core/kdtree.h"
#include "../core/metrics.h"
#include "../core/segmenter.h"

static uint64_t rs = 7;
static double gauss(void)
{
    double u = 0;
    for (int i = 0; i < 12; i++) {
        rs = rs * 6364136223846793005ull + 1442695040888963407ull;
        u += (double)(rs >> 11) * 0x1.0p-53;
    }
    return u - 6;
}

enum { BLOBS = 5, PER = 160, DIM = 3 };

static void make_blobs(double *x, uint32_t *truth)
{
    static const double c[BLOBS][DIM] = {{0, 0, 0}, {6, 0, 0}, {0, 6, 0}, {0, 0, 6}, {6, 6, 6}};
    for (int b = 0; b < BLOBS; b++)
        for (int i = 0; i < PER; i++) {
            int p = b * PER + i;
            for (int k = 0; k < DIM; k++)
                x[p * DIM + k] = c[b][k] + 0.7 * gauss();
            truth[p] = (uint32_t)b;
        }
}

static void blobs(void)
{
    size_t n = BLOBS * PER;
    double *x = malloc(n * DIM * sizeof *x);
    uint32_t truth[BLOBS * PER], lab[BLOBS * PER], centres[32];
    make_blobs(x, truth);
    ps_dpc_params p;
    ps_dpc_params_default(&p);
    ps_dpc d;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_dpc_compute(x, n, DIM, &p, &d, &e), &e);
    size_t k = ps_dpc_centers_auto(&d, 20, centres, 32);
    CHECK(k == BLOBS);
    CHECK_OK(ps_dpc_assign(&d, centres, k, lab, &e), &e);
    CHECK(ps_rand_index(n, lab, truth) == 0);
    /* one centre in each blob */
    unsigned seen = 0;
    for (size_t c = 0; c < k; c++)
        seen |= 1u << truth[centres[c]];
    CHECK(seen == (1u << BLOBS) - 1);
    /* the box the user would draw: the lowest rho and delta among those centres */
    double r0 = INFINITY, d0 = INFINITY;
    for (size_t c = 0; c < k; c++)
        r0 = fmin(r0, d.rho[centres[c]]), d0 = fmin(d0, d.delta[centres[c]]);
    uint32_t boxed[32];
    CHECK(ps_dpc_centers_box(&d, r0, d0, boxed, 32) == BLOBS);
    CHECK(ps_dpc_centers_box(&d, r0, 1e9, boxed, 32) == 0);
    /* soft probabilities: rows sum to 1, the hard label has the largest share for all but border points */
    double *P = malloc(n * k * sizeof *P);
    CHECK_OK(ps_dpc_soft(&d, x, lab, k, P, &e), &e);
    size_t agree = 0;
    for (size_t i = 0; i < n; i++) {
        double sum = 0;
        size_t arg = 0;
        for (size_t l = 0; l < k; l++) {
            sum += P[i * k + l];
            if (P[i * k + l] > P[i * k + arg])
                arg = l;
            CHECK(P[i * k + l] >= 0);
        }
        CHECK_NEAR(sum, 1.0, 1e-12);
        agree += arg == lab[i];
    }
    CHECK(agree == n);
    /* thread count changes nothing */
    ps_dpc d2;
    p.threads = 2;
    CHECK_OK(ps_dpc_compute(x, n, DIM, &p, &d2, &e), &e);
    CHECK(memcmp(d.rho, d2.rho, n * sizeof *d.rho) == 0 && memcmp(d.delta, d2.delta, n * sizeof *d.delta) == 0);
    CHECK(d.threads == 1 && d2.threads == 2);
    double *P2 = malloc(n * k * sizeof *P2); /* rows in chunks of 64 on two threads, 800 rows: 13 chunks */
    CHECK_OK(ps_dpc_soft(&d2, x, lab, k, P2, &e), &e);
    CHECK(memcmp(P, P2, n * k * sizeof *P) == 0);
    ps_dpc_free(&d2);
    free(P), free(P2), free(x);
    ps_dpc_free(&d);
}

/* The density over tiles of points (pairs computed once, several tiles and a partial last one here)
 * against the per-point sums of the definition: the cutoff count exactly (the integer part), the
 * Gaussian to rounding, and bit for bit the same for one thread or three and for the generic kernel. */
static void tiled_density(void)
{
    size_t n = 1100;
    double *x = malloc(n * 3 * sizeof *x);
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
            x[3 * i + c] = gauss() + (i % 3 == 0 ? 4.0 : 0.0); /* two clumps */
    for (int kern = 0; kern < 2; kern++) {
        ps_dpc_params p;
        ps_dpc_params_default(&p);
        p.kernel = kern ? PS_DPC_GAUSSIAN : PS_DPC_CUTOFF;
        ps_dpc d, d3;
        ps_error e;
        CHECK_OK(ps_dpc_compute(x, n, 3, &p, &d, &e), &e);
        p.threads = 3;
        CHECK_OK(ps_dpc_compute(x, n, 3, &p, &d3, &e), &e);
        CHECK(memcmp(d.rho, d3.rho, n * sizeof *d.rho) == 0);
        double worst = 0;
        size_t badcount = 0;
        for (size_t i = 0; i < n; i++) {
            double g = 0;
            size_t cnt = 0;
            for (size_t k = 0; k < n; k++) {
                if (k == i)
                    continue;
                double dd = sqrt(pow(x[3 * i] - x[3 * k], 2) + pow(x[3 * i + 1] - x[3 * k + 1], 2) +
                                 pow(x[3 * i + 2] - x[3 * k + 2], 2));
                g += exp(-dd * dd / (d.dc * d.dc));
                cnt += dd < d.dc;
            }
            double want = kern ? g : (double)cnt + g / (double)(n + 1);
            worst = fmax(worst, fabs(d.rho[i] - want) / fmax(1, want));
            badcount += !kern && (size_t)floor(d.rho[i]) != cnt;
        }
        CHECK(worst < 1e-12 && badcount == 0);
        /* the generic kernel and AVX2's (where the CPU has it) give the bits of the widest one's */
        double *rg = malloc(n * sizeof *rg);
        for (int isa = PS_DENSITY_GENERIC; isa <= PS_DENSITY_AVX2; isa++) {
            CHECK(ps_dpc_density_kernel(x, n, 3, d.dc, kern, 2, isa, rg) == 0);
            CHECK(memcmp(rg, d.rho, n * sizeof *rg) == 0);
        }
        free(rg);
        ps_dpc_free(&d), ps_dpc_free(&d3);
    }
    free(x);
}

static void naive_graph(void)
{
    /* rho and delta by the definitions, written out independently */
    size_t n = 120;
    double x[120 * 2];
    for (size_t i = 0; i < 2 * n; i++)
        x[i] = gauss();
    ps_dpc_params p;
    ps_dpc_params_default(&p);
    p.kernel = PS_DPC_GAUSSIAN;
    ps_dpc d;
    ps_error e;
    CHECK_OK(ps_dpc_compute(x, n, 2, &p, &d, &e), &e);
    size_t within = 0;
    for (size_t i = 0; i < n; i++) {
        double rho = 0;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double dd = hypot(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]);
            rho += exp(-dd * dd / (d.dc * d.dc));
            within += dd < d.dc;
        }
        CHECK_NEAR(d.rho[i], rho, 1e-9);
    }
    /* d_c: the average point has 2 % of the others within it (up to the pair at the percentile) */
    CHECK_NEAR((double)within / (double)n / (double)(n - 1), 0.02, 0.002);
    for (size_t i = 0; i < n; i++) {
        double best = INFINITY, far = 0;
        for (size_t j = 0; j < n; j++) {
            if (j == i)
                continue;
            double dd = hypot(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]);
            far = fmax(far, dd);
            if (d.rho[j] > d.rho[i] || (d.rho[j] == d.rho[i] && j < i))
                best = fmin(best, dd);
        }
        CHECK_NEAR(d.delta[i], isfinite(best) ? best : far, 1e-12);
    }
    for (size_t r = 1; r < n; r++)
        CHECK(d.rho[d.order[r - 1]] >= d.rho[d.order[r]]);
    ps_dpc_free(&d);
}

static void per_shape_consistent(void)
{
    /* two "shapes": the same blobs, the second in a shuffled order; each on its own decision graph, its
     * clusters must be matched to the same labels point for point */
    size_t n = BLOBS * PER;
    double *x = malloc(2 * n * DIM * sizeof *x);
    uint32_t truth[BLOBS * PER], perm[BLOBS * PER];
    make_blobs(x, truth);
    for (size_t i = 0; i < n; i++)
        perm[i] = (uint32_t)((i * 337) % n); /* 337 is coprime with 800: a permutation */
    for (size_t i = 0; i < n; i++)
        memcpy(x + (n + i) * DIM, x + perm[i] * DIM, DIM * sizeof *x);
    size_t offset[3] = {0, n, 2 * n};
    ps_joint j = {2, 2 * n, DIM, offset, x, {0}};
    ps_dpc d[2];
    ps_dpc_params p;
    ps_dpc_params_default(&p);
    ps_error e;
    CHECK_OK(ps_dpc_compute(x, n, DIM, &p, &d[0], &e), &e);
    CHECK_OK(ps_dpc_compute(x + n * DIM, n, DIM, &p, &d[1], &e), &e);
    ps_selection sel[2] = {{PS_SELECT_AUTO, 0, 0, NULL, 0, 20}, {PS_SELECT_AUTO, 0, 0, NULL, 0, 20}};
    uint32_t *lab = malloc(2 * n * sizeof *lab);
    double *P;
    size_t k;
    CHECK_OK(ps_label_per_shape(&j, d, sel, lab, &P, &k, &e), &e);
    CHECK(k == BLOBS);
    size_t same = 0;
    for (size_t i = 0; i < n; i++)
        same += lab[n + i] == lab[perm[i]];
    CHECK(same == n);
    CHECK(ps_rand_index(n, lab, truth) == 0);
    for (size_t i = 0; i < 2 * n; i++) {
        double sum = 0;
        for (size_t l = 0; l < k; l++)
            sum += P[i * k + l];
        CHECK_NEAR(sum, 1.0, 1e-9);
    }
    free(P), free(lab), free(x);
    ps_dpc_free(&d[0]), ps_dpc_free(&d[1]);
}

/* The nearest denser point (delta and its index) against the definition searched over every point, on
 * clumped points with exact duplicates (equal distances: the lower index must win, as everywhere), in one,
 * three and five dimensions and on a flat set (one axis constant), at two thread counts. */
static void nearest_denser_exact(void)
{
    size_t dims[] = {1, 3, 5, 3};
    for (int c = 0; c < 4; c++) {
        size_t n = 2500, dim = dims[c];
        double *x = malloc(n * dim * sizeof *x);
        for (size_t i = 0; i < n; i++)
            for (size_t k = 0; k < dim; k++) {
                double clump = (double)(i % 7) * (k % 2 ? 3 : -2);
                x[i * dim + k] = i % 5 == 4 ? x[(i - 1) * dim + k] /* a duplicate of the previous point */
                                 : c == 3 && k == 2 ? 1.5                    /* flat along the last axis */
                                                    : clump + 0.4 * gauss() * (1 + (double)(i % 3));
            }
        for (int threads = 1; threads <= 2; threads++) {
            ps_dpc_params p;
            ps_dpc_params_default(&p);
            p.threads = threads;
            ps_dpc d;
            ps_error e;
            CHECK_OK(ps_dpc_compute(x, n, dim, &p, &d, &e), &e);
            size_t bad = 0, densest = 0;
            for (size_t i = 0; i < n; i++) {
                double best = INFINITY, far = 0;
                uint32_t arg = UINT32_MAX;
                for (size_t k = 0; k < n; k++) {
                    if (k == i)
                        continue;
                    double s2 = 0;
                    for (size_t a = 0; a < dim; a++)
                        s2 += (x[i * dim + a] - x[k * dim + a]) * (x[i * dim + a] - x[k * dim + a]);
                    far = fmax(far, sqrt(s2));
                    if ((d.rho[k] > d.rho[i] || (d.rho[k] == d.rho[i] && k < i)) && s2 < best)
                        best = s2, arg = (uint32_t)k;
                }
                densest += arg == UINT32_MAX;
                bad += d.nh[i] != arg || d.delta[i] != (arg == UINT32_MAX ? far : sqrt(best));
            }
            CHECK(bad == 0 && densest == 1);
            ps_dpc_free(&d);
        }
        free(x);
    }
}

/* The soft rows from the per-label kd-trees (taken when rows x points exceed 4M) against a full scan
 * written out here, bit for bit: clumped points with duplicates and a flat axis, in 1, 3 and 6
 * dimensions, for 1 and 2 threads; and the tree alone against a scan for queries near and far. */
static void soft_trees_exact(void)
{
    size_t dims[] = {1, 3, 6};
    for (int c = 0; c < 3; c++) {
        size_t n = 3000, dim = dims[c], k = 4 + (size_t)c;
        double *x = malloc(n * dim * sizeof *x);
        uint32_t *lab = malloc(n * sizeof *lab);
        for (size_t i = 0; i < n; i++) {
            for (size_t a = 0; a < dim; a++)
                x[i * dim + a] = i % 5 == 4 ? x[(i - 1) * dim + a]
                                 : a == 1 ? 0.25 /* flat */ : (double)(i % k) * 2 + 0.5 * gauss();
            lab[i] = (uint32_t)((i % k + (i % 11 == 0)) % k); /* mostly by clump, some strays */
        }
        ps_dpc d;
        memset(&d, 0, sizeof d);
        d.n = n, d.dim = dim, d.dc = 0.7;
        double *P = malloc(n * k * sizeof *P), *near = malloc(k * sizeof *near);
        size_t bad = 0;
        for (int threads = 1; threads <= 2; threads++) {
            d.threads = threads;
            ps_error e;
            CHECK_OK(ps_dpc_soft(&d, x, lab, k, P, &e), &e);
            for (size_t i = 0; i < n; i++) {
                for (size_t l = 0; l < k; l++)
                    near[l] = INFINITY;
                for (size_t j = 0; j < n; j++) {
                    double s2 = 0;
                    for (size_t a = 0; a < dim; a++)
                        s2 += (x[i * dim + a] - x[j * dim + a]) * (x[i * dim + a] - x[j * dim + a]);
                    near[lab[j]] = fmin(near[lab[j]], s2);
                }
                double m = INFINITY, sum = 0, row[16];
                for (size_t l = 0; l < k; l++)
                    m = fmin(m, near[l]);
                for (size_t l = 0; l < k; l++)
                    sum += row[l] = exp(-(near[l] - m) / (2 * d.dc * d.dc));
                for (size_t l = 0; l < k; l++)
                    bad += P[i * k + l] != row[l] / sum;
            }
        }
        CHECK(bad == 0);
        /* the tree alone: all points, queries at the points, between them and far outside */
        uint32_t *all = malloc(n * sizeof *all);
        for (size_t i = 0; i < n; i++)
            all[i] = (uint32_t)i;
        ps_kdtree t;
        CHECK(ps_kdtree_build(&t, x, dim, all, n) == 0);
        size_t wrong = 0;
        double q[6];
        for (size_t r = 0; r < 600; r++) {
            for (size_t a = 0; a < dim; a++)
                q[a] = r < 200 ? x[(r * 13 % n) * dim + a] : (r < 400 ? 1 : 40) * gauss() + (double)(r % k);
            double best = INFINITY;
            for (size_t j = 0; j < n; j++)
                best = fmin(best, ps_dist2(q, x + j * dim, dim));
            wrong += ps_kdtree_nearest2(&t, q, INFINITY) != best || ps_kdtree_nearest2(&t, q, best / 2) != best / 2;
        }
        CHECK(wrong == 0);
        ps_kdtree_free(&t);
        ps_kdtree empty;
        CHECK(ps_kdtree_build(&empty, x, dim, all, 0) == 0 && ps_kdtree_nearest2(&empty, q, INFINITY) == INFINITY);
        ps_kdtree_free(&empty);
        free(all), free(x), free(lab), free(P), free(near);
    }
}

/* Cluster rows folded onto labels equal the soft rows of the labels themselves (each label's nearest
 * point), and keep every point's own label its most probable even where several clusters share the other
 * label. Five blobs cut into 12 clusters, 10 of them mapped onto label 0 and one each onto 1 and 2. */
static void fold_onto_labels(void)
{
    size_t n = BLOBS * PER;
    double *x = malloc(n * DIM * sizeof *x);
    uint32_t truth[BLOBS * PER], cl[BLOBS * PER], lab[BLOBS * PER], centres[32];
    make_blobs(x, truth);
    ps_dpc_params p;
    ps_dpc_params_default(&p);
    ps_dpc d;
    ps_error e;
    CHECK_OK(ps_dpc_compute(x, n, DIM, &p, &d, &e), &e);
    /* the 12 largest gamma: more centres than blobs, so blobs split into several clusters */
    double *g = malloc(n * sizeof *g);
    for (size_t i = 0; i < n; i++)
        g[i] = d.rho[i] * d.delta[i];
    size_t kc = 12;
    for (size_t c = 0; c < kc; c++) {
        size_t best = 0;
        for (size_t i = 1; i < n; i++)
            if (g[i] > g[best])
                best = i;
        centres[c] = (uint32_t)best, g[best] = -1;
    }
    CHECK_OK(ps_dpc_assign(&d, centres, kc, cl, &e), &e);
    uint32_t map[12];
    for (size_t c = 0; c < kc; c++)
        map[c] = c < 10 ? 0 : (uint32_t)(c - 9);
    for (size_t i = 0; i < n; i++)
        lab[i] = map[cl[i]];
    const size_t k = 3;
    double *Pc = malloc(n * kc * sizeof *Pc), *P = malloc(n * k * sizeof *P), *Q = malloc(n * k * sizeof *Q);
    CHECK_OK(ps_dpc_soft(&d, x, cl, kc, Pc, &e), &e);
    ps_dpc_fold(Pc, n, kc, map, k, P);
    CHECK_OK(ps_dpc_soft(&d, x, lab, k, Q, &e), &e);
    double worst = 0, sumerr = 0;
    size_t own = 0, summed_loses = 0;
    for (size_t i = 0; i < n; i++) {
        double sum = 0, s1 = 0;
        for (size_t l = 0; l < k; l++)
            worst = fmax(worst, fabs(P[i * k + l] - Q[i * k + l])), sum += P[i * k + l];
        sumerr = fmax(sumerr, fabs(sum - 1));
        size_t arg = 0;
        for (size_t l = 1; l < k; l++)
            arg = P[i * k + l] > P[i * k + arg] ? l : arg;
        own += arg == lab[i];
        /* the summed rows this replaces: label 0's ten clusters outweigh a small cluster's own label */
        double s0 = 0;
        for (size_t c = 0; c < kc; c++) {
            if (map[c] == 0)
                s0 += Pc[i * kc + c];
            else if (map[c] == lab[i])
                s1 += Pc[i * kc + c];
        }
        summed_loses += lab[i] != 0 && s0 > s1;
    }
    CHECK(worst < 1e-12 && sumerr < 1e-12);
    CHECK(own == n);
    printf("  summed rows would take %zu of %zu points off labels 1 and 2\n", summed_loses, n);
    /* a one-to-one map changes nothing */
    uint32_t id[12];
    for (size_t c = 0; c < kc; c++)
        id[c] = (uint32_t)c;
    double *R = malloc(n * kc * sizeof *R);
    ps_dpc_fold(Pc, n, kc, id, kc, R);
    double w2 = 0;
    for (size_t i = 0; i < n * kc; i++)
        w2 = fmax(w2, fabs(R[i] - Pc[i]));
    CHECK(w2 < 1e-15);
    free(x), free(g), free(Pc), free(P), free(Q), free(R);
    ps_dpc_free(&d);
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The cutoff as the one-array method computes it: every sampled squared distance, sorted. */
static double *sorted_sample(const double *x, size_t n)
{
    size_t m = ps_dpc_cutoff_pairs(n), k = 0;
    double *pd = malloc(m * sizeof *pd);
    if (m == n * (n - 1) / 2) {
        for (size_t i = 0; i < n; i++)
            for (size_t j = i + 1; j < n; j++) {
                double s = 0;
                for (int q = 0; q < DIM; q++)
                    s += (x[i * DIM + q] - x[j * DIM + q]) * (x[i * DIM + q] - x[j * DIM + q]);
                pd[k++] = s;
            }
    } else {
        uint64_t r = 0x9E3779B97F4A7C15ull;
        while (k < m) {
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            size_t i = (r >> 33) % n;
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            size_t j = (r >> 33) % n;
            if (i == j)
                continue;
            double s = 0;
            for (int q = 0; q < DIM; q++)
                s += (x[i * DIM + q] - x[j * DIM + q]) * (x[i * DIM + q] - x[j * DIM + q]);
            pd[k++] = s;
        }
    }
    qsort(pd, m, sizeof *pd, by_value);
    return pd;
}

/* Exactly the order statistic, for all pairs (small n) and for the sampled stream, whose few draws of
 * i == j are made up for after the parallel chunks (n = 3000: about 1300 of them; sampling starts at 2829);
 * also with most points
 * identical, so one bucket holds nearly every distance. */
static void cutoff_exact(void)
{
    size_t sizes[] = {2, 7, 300, 3000};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++) {
        size_t n = sizes[s];
        double *x = malloc(n * DIM * sizeof *x);
        for (int variant = 0; variant < 2; variant++) {
            for (size_t i = 0; i < n * DIM; i++)
                x[i] = variant && i % 5 ? 0.25 : gauss();
            double rates[] = {0.02, 0.5, 0.999}, *pd = sorted_sample(x, n);
            for (int q = 0; q < 3; q++) {
                double want = sqrt(pd[(size_t)(rates[q] * (double)(ps_dpc_cutoff_pairs(n) - 1))]);
                for (int t = 1; t <= 3; t++) {
                    double got = -1;
                    CHECK(ps_dpc_cutoff(x, n, DIM, rates[q], t, &got) == 0);
                    if (got != want)
                        fprintf(stderr, "n %zu variant %d rate %g threads %d: %.17g, sorting %.17g\n", n, variant,
                                rates[q], t, got, want);
                    CHECK(got == want);
                }
            }
            free(pd);
        }
        free(x);
    }
    CHECK(ps_dpc_cutoff_pairs(2829) == 4000000 && ps_dpc_cutoff_pairs(2828) == 2828u * 2827 / 2);
}

int main(void)
{
    RUN(blobs);
    RUN(nearest_denser_exact);
    RUN(soft_trees_exact);
    RUN(per_shape_consistent);
    RUN(naive_graph);
    RUN(tiled_density);
    RUN(fold_onto_labels);
    RUN(cutoff_exact); /* last: the other cases' points come from the shared generator's earlier draws */
    TEST_END();
}
