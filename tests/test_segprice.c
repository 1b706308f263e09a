/* test_segprice.c — the price per segment against a brute-force descent that scores every candidate step
 * by recomputing the whole energy and counting segments from scratch; and what any result must satisfy:
 * E + sigma * segments never rises, no single segment relabel lowers it further, sigma 0 changes nothing. */
#include "testlib.h"

#include <stdlib.h>
#include <string.h>

#include "../core/alpha_expansion.h"
#include "../core/segment_penalty.h"

static uint64_t rs = 77;
static double rnd(void)
{
    rs = rs * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rs >> 11) * 0x1.0p-53;
}

/* segments by flood fill over edges whose ends share a class; seg[i] numbered by lowest node */
static size_t segments(const ps_mrf *m, const uint32_t *cls, const uint32_t *lab, int *seg)
{
    size_t n = m->n, ns = 0;
    for (size_t i = 0; i < n; i++)
        seg[i] = -1;
    for (size_t s = 0; s < n; s++) {
        if (seg[s] >= 0)
            continue;
        seg[s] = (int)ns;
        for (int changed = 1; changed;) {
            changed = 0;
            for (size_t e = 0; e < m->ne; e++) {
                uint32_t a = m->edge[2 * e], b = m->edge[2 * e + 1];
                if (cls[lab[a]] != cls[lab[b]])
                    continue;
                if (seg[a] == (int)ns && seg[b] < 0)
                    seg[b] = (int)ns, changed = 1;
                else if (seg[b] == (int)ns && seg[a] < 0)
                    seg[a] = (int)ns, changed = 1;
            }
        }
        ns++;
    }
    return ns;
}

static double total(const ps_mrf *m, const uint32_t *cls, double sigma, const uint32_t *lab)
{
    int seg[64];
    return ps_mrf_energy(m, lab) + sigma * (double)segments(m, cls, lab, seg);
}

/* the best single step by brute force; returns 0 when none lowers the total */
static int brute_step(const ps_mrf *m, const uint32_t *cls, double sigma, uint32_t *lab)
{
    size_t n = m->n, k = m->k;
    int seg[64];
    size_t ns = segments(m, cls, lab, seg);
    double now = total(m, cls, sigma, lab), best = 0;
    int bs = -1;
    uint32_t bl = 0, trial[64];
    for (size_t s = 0; s < ns; s++)
        for (uint32_t l = 0; l < k; l++) {
            int beside = 0, own = 0;
            for (size_t e = 0; e < m->ne; e++) {
                uint32_t a = m->edge[2 * e], b = m->edge[2 * e + 1];
                if (seg[a] == (int)s && seg[b] != (int)s && cls[lab[b]] == cls[l])
                    beside = 1;
                if (seg[b] == (int)s && seg[a] != (int)s && cls[lab[a]] == cls[l])
                    beside = 1;
            }
            for (size_t i = 0; i < n; i++)
                own |= seg[i] == (int)s && cls[lab[i]] == cls[l];
            if (!beside || own)
                continue;
            memcpy(trial, lab, n * sizeof *lab);
            for (size_t i = 0; i < n; i++)
                if (seg[i] == (int)s)
                    trial[i] = l;
            double g = total(m, cls, sigma, trial) - now;
            if (g < best - 1e-9 * (1 + fabs(now)))
                best = g, bs = (int)s, bl = l;
        }
    if (bs < 0)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (seg[i] == bs)
            lab[i] = bl;
    return 1;
}

static void matches_brute_force(void)
{
    int worse = 0, differ = 0, steps = 0;
    for (int trial = 0; trial < 400; trial++) {
        size_t n = 4 + (size_t)(trial % 20), k = 2 + (size_t)(trial % 4), ne = 0;
        double un[64 * 5], w[256];
        uint32_t edge[512], lab[64], ref[64], cls[5];
        for (size_t i = 0; i < n * k; i++)
            un[i] = rnd() * 3;
        /* a path (connected) plus random chords */
        for (size_t i = 0; i + 1 < n; i++)
            edge[2 * ne] = (uint32_t)i, edge[2 * ne + 1] = (uint32_t)i + 1, w[ne++] = rnd();
        for (size_t c = 0; c < n / 2; c++) {
            uint32_t a = (uint32_t)(rnd() * (double)n), b = (uint32_t)(rnd() * (double)n);
            if (a != b)
                edge[2 * ne] = a, edge[2 * ne + 1] = b, w[ne++] = rnd() * 0.5;
        }
        for (size_t i = 0; i < n; i++)
            lab[i] = (uint32_t)(rnd() * (double)k);
        for (size_t l = 0; l < k; l++) /* every third trial joins the last label into the first */
            cls[l] = trial % 3 == 0 && l == k - 1 ? 0 : (uint32_t)l;
        ps_mrf m = {n, k, un, ne, edge, w};
        double sigma = trial % 5 == 0 ? 0 : 0.2 + rnd() * 3;
        memcpy(ref, lab, sizeof lab);
        double before = total(&m, cls, sigma, lab);
        ps_error e;
        CHECK_OK(ps_segment_penalty(&m, cls, sigma, lab, &e), &e);
        if (sigma == 0) {
            CHECK(memcmp(ref, lab, n * sizeof *lab) == 0);
            continue;
        }
        while (brute_step(&m, cls, sigma, ref))
            steps++;
        differ += memcmp(ref, lab, n * sizeof *lab) != 0;
        worse += total(&m, cls, sigma, lab) > before + 1e-9;
        uint32_t again[64];
        memcpy(again, lab, sizeof again);
        CHECK(brute_step(&m, cls, sigma, again) == 0); /* a local minimum of single-segment steps */
    }
    printf("  %d brute-force steps; %d results differ, %d raised the total\n", steps, differ, worse);
    CHECK(steps > 200 && differ == 0 && worse == 0);
}

/* relabelling the labels (a permutation) permutes the answer the same way, joins included */
static void label_permutation(void)
{
    size_t n = 30, k = 4, ne = 0;
    double un[30 * 4], up[30 * 4], w[64];
    uint32_t edge[128], lab[30], labp[30], perm[4] = {2, 0, 3, 1}, cls[4] = {0, 1, 2, 1}, clsp[4];
    for (size_t i = 0; i < n * k; i++)
        un[i] = rnd() * 2;
    for (size_t i = 0; i + 1 < n; i++)
        edge[2 * ne] = (uint32_t)i, edge[2 * ne + 1] = (uint32_t)i + 1, w[ne++] = rnd() * 0.3;
    for (size_t i = 0; i < n; i++)
        lab[i] = (uint32_t)(rnd() * 4), labp[i] = perm[lab[i]];
    for (size_t i = 0; i < n; i++)
        for (size_t l = 0; l < k; l++)
            up[i * k + perm[l]] = un[i * k + l];
    for (size_t l = 0; l < k; l++)
        clsp[perm[l]] = cls[l];
    ps_mrf m = {n, k, un, ne, edge, w}, mp = {n, k, up, ne, edge, w};
    ps_error e;
    CHECK_OK(ps_segment_penalty(&m, cls, 1.5, lab, &e), &e);
    CHECK_OK(ps_segment_penalty(&mp, clsp, 1.5, labp, &e), &e);
    int same = 1;
    for (size_t i = 0; i < n; i++)
        same &= labp[i] == perm[lab[i]];
    CHECK(same);
}

int main(void)
{
    RUN(matches_brute_force);
    RUN(label_permutation);
    TEST_END();
}
