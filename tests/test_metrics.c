/* test_metrics.c — PSB metrics on hand-computed cases, invariance under relabelling, the Hungarian
 * matching against brute force over all permutations. */
#include "shapes.h"
#include "testlib.h"

#include <string.h>

#include "../core/demo/creature.h"
#include "../core/hungarian.h"
#include "../core/metrics.h"

static void hand_computed(void)
{
    ps_scores s;
    ps_error e;
    ps_error_clear(&e);
    uint32_t a[4] = {0, 0, 1, 1}, b[4] = {0, 1, 0, 1}, one[4] = {7, 7, 7, 7};
    /* 6 pairs; a and b agree on none of the 4 pairs either keeps together: 4 / 6 */
    CHECK_NEAR(ps_rand_index(4, a, b), 4.0 / 6.0, 1e-12);
    CHECK_NEAR(ps_rand_index(4, a, a), 0.0, 0);
    CHECK_OK(ps_scores_compute(NULL, 4, a, one, &s, &e), &e);
    CHECK_NEAR(s.rand_index, 4.0 / 6.0, 1e-12); /* (2 + 6 - 2 * 2) / 6 */
    CHECK_NEAR(s.gce, 0.0, 1e-12); /* a refines "one": no error in that direction */
    CHECK_NEAR(s.lce, 0.0, 1e-12);
    CHECK_NEAR(s.hamming_rf, 0.0, 1e-12);
    CHECK_NEAR(s.hamming_rm, 0.5, 1e-12); /* the one segment's best match covers half of it */
    CHECK_NEAR(s.hamming, 0.25, 1e-12);
    CHECK_NEAR(s.accuracy, 0.5, 1e-12);
    CHECK(isnan(s.cut_discrepancy)); /* no mesh */
    CHECK_OK(ps_scores_compute(NULL, 4, a, b, &s, &e), &e);
    CHECK_NEAR(s.gce, 0.5, 1e-12); /* every face: half of its region lies outside the other's */
    CHECK_NEAR(s.lce, 0.5, 1e-12);
    CHECK_NEAR(s.accuracy, 0.5, 1e-12);
    /* 3 vs 2 segments, unequal sizes: a = {0,1,2 | 3,4 | 5}, b = {0,1 | 2,3,4,5} */
    uint32_t c[6] = {0, 0, 0, 1, 1, 2}, d[6] = {5, 5, 9, 9, 9, 9};
    /* sum C(a) = 3 + 1 + 0, sum C(b) = 1 + 6, cells (0,5)=2 (0,9)=1 (1,9)=2 (2,9)=1: sum C = 1 + 0 + 1 + 0 */
    CHECK_NEAR(ps_rand_index(6, c, d), (4.0 + 7.0 - 2 * 2.0) / 15.0, 1e-12);
}

static void permutation_invariance(void)
{
    ps_creature cr;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_creature_make(3, 2, 6000, 1, &cr, &e), &e);
    size_t nf = cr.mesh.nf;
    uint32_t *gt = malloc(nf * sizeof *gt), *pred = malloc(nf * sizeof *pred), *perm = malloc(nf * sizeof *perm);
    memcpy(gt, cr.segment, nf * sizeof *gt);
    /* a prediction: the ground truth with parts merged and a band of faces mislabelled */
    for (size_t f = 0; f < nf; f++)
        pred[f] = cr.part[f] == PS_PART_LEG ? 100 : gt[f] + (f % 97 == 0 ? 1 : 0);
    static const uint32_t shuffle[] = {41, 7, 1000, 3, 999, 12, 5, 77, 2, 88, 13, 14, 15, 16, 17, 18, 19};
    for (size_t f = 0; f < nf; f++)
        perm[f] = pred[f] == 100 ? 4242 : shuffle[pred[f] % 17] * 31 + pred[f];
    ps_shape s;
    CHECK_OK(ps_shape_from_mesh(&cr.mesh, &s, &e), &e);
    ps_scores x, y, z;
    CHECK_OK(ps_scores_compute(&s, nf, pred, gt, &x, &e), &e);
    CHECK_OK(ps_scores_compute(&s, nf, perm, gt, &y, &e), &e);
    CHECK_NEAR(x.rand_index, y.rand_index, 1e-12);
    CHECK_NEAR(x.cut_discrepancy, y.cut_discrepancy, 1e-12);
    CHECK_NEAR(x.hamming, y.hamming, 1e-12);
    CHECK_NEAR(x.gce, y.gce, 1e-12);
    CHECK_NEAR(x.lce, y.lce, 1e-12);
    CHECK_NEAR(x.accuracy, y.accuracy, 1e-12);
    CHECK(x.rand_index > 0 && x.rand_index < 0.5 && x.cut_discrepancy > 0);
    /* symmetric metrics: swapping the arguments changes nothing */
    CHECK_OK(ps_scores_compute(&s, nf, gt, pred, &z, &e), &e);
    CHECK_NEAR(x.rand_index, z.rand_index, 1e-12);
    CHECK_NEAR(x.cut_discrepancy, z.cut_discrepancy, 1e-12);
    CHECK_NEAR(x.hamming, z.hamming, 1e-12);
    CHECK_NEAR(x.gce, z.gce, 1e-12);
    /* perfect prediction */
    CHECK_OK(ps_scores_compute(&s, nf, gt, gt, &z, &e), &e);
    CHECK(z.rand_index == 0 && z.cut_discrepancy == 0 && z.hamming == 0 && z.gce == 0 && z.accuracy == 1);
    /* one label on two separate pieces is split into two segments before scoring: two disjoint cubes
     * labelled alike score perfectly against the truth that names each cube */
    ps_mesh cubes;
    shape_two_cubes(&cubes);
    ps_shape cs;
    CHECK_OK(ps_shape_from_mesh(&cubes, &cs, &e), &e);
    uint32_t same[24], each[24];
    for (int f = 0; f < 24; f++)
        same[f] = 3, each[f] = (uint32_t)(f / 12);
    CHECK_OK(ps_scores_compute(&cs, 24, same, each, &z, &e), &e);
    CHECK(z.rand_index == 0 && z.hamming == 0 && z.gce == 0);
    CHECK_NEAR(z.accuracy, 0.5, 1e-12); /* accuracy is on labels: one label cannot match two */
    CHECK_NEAR(ps_rand_index(24, same, each), 12.0 * 12 / (24.0 * 23 / 2), 1e-12); /* unsplit: the 144 cross pairs */
    ps_shape_free(&cs);
    uint32_t *merged = NULL;
    free(merged), free(gt), free(pred), free(perm);
    ps_shape_free(&s);
    ps_creature_free(&cr);
}

static double brute(const double *w, int n, int m, int row, unsigned used)
{
    if (row == n)
        return 0;
    double best = brute(w, n, m, row + 1, used); /* row left unmatched (when n > m) */
    for (int j = 0; j < m; j++)
        if (!(used >> j & 1)) {
            double v = w[row * m + j] + brute(w, n, m, row + 1, used | 1u << j);
            best = v > best ? v : best;
        }
    return best;
}

/* The weight of w[n x m] that match picks, checking that no column is matched twice. */
static double matched_sum(const double *w, int n, int m, const long *match)
{
    unsigned seen = 0;
    double sum = 0;
    for (int i = 0; i < n; i++)
        if (match[i] >= 0) {
            CHECK(!(seen >> match[i] & 1));
            seen |= 1u << match[i];
            sum += w[i * m + match[i]];
        }
    return sum;
}

static void hungarian(void)
{
    uint64_t r = 99;
    for (int trial = 0; trial < 200; trial++) {
        int n = 1 + trial % 6, m = 1 + (trial / 6) % 6;
        double w[36];
        for (int i = 0; i < n * m; i++) {
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            w[i] = (double)(r >> 44) / (1 << 20) * (trial % 3 ? 1 : 10);
        }
        long match[6];
        double got = ps_hungarian_max(w, (size_t)n, (size_t)m, match);
        CHECK_NEAR(got, brute(w, n, m, 0, 0), 1e-9);
        CHECK_NEAR(matched_sum(w, n, m, match), got, 1e-9);
    }
    /* weights that are not numbers (a NaN once stalled the search for good): it ends, with a one-to-one
     * matching that is the brute-force best once each NaN or infinity is read as the lowest weight, 0 */
    for (int trial = 0; trial < 100; trial++) {
        int n = 2 + trial % 5, m = 2 + (trial / 5) % 5;
        double w[36], wb[36];
        for (int i = 0; i < n * m; i++) {
            r = r * 6364136223846793005ull + 1442695040888963407ull;
            int odd = (r >> 60) < 4;
            w[i] = odd ? ((r >> 58) & 1 ? NAN : (r >> 57) & 1 ? INFINITY : -INFINITY) : (double)(r >> 44) / (1 << 20);
            wb[i] = odd ? 0 : w[i];
        }
        long match[6];
        ps_hungarian_max(w, (size_t)n, (size_t)m, match);
        CHECK_NEAR(matched_sum(wb, n, m, match), brute(wb, n, m, 0, 0), 1e-9);
    }
}

int main(void)
{
    RUN(hand_computed);
    RUN(permutation_invariance);
    RUN(hungarian);
    TEST_END();
}
