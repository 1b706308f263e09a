/* test_graphcut.c — max-flow equals the brute-force minimum cut on random small graphs; alpha-expansion
 * never raises the energy, is exact for two labels, and stays within 2x of the exhaustive optimum. */
#include "testlib.h"

#include <string.h>

#include "../core/alpha_expansion.h"
#include "../core/maxflow.h"

static uint64_t rs = 2026;
static double rnd(void)
{
    rs = rs * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rs >> 11) * 0x1.0p-53;
}

static void maxflow_brute(void)
{
    for (int trial = 0; trial < 300; trial++) {
        int n = 2 + trial % 11, ne = n + (int)(rnd() * 3 * n);
        double ts[16], tt[16], cap[128], rev[128];
        int ei[128], ej[128];
        ps_maxflow *g = ps_maxflow_new((size_t)n, (size_t)ne);
        for (int i = 0; i < n; i++) {
            /* integer capacities half the time, so ties (and exactly saturated arcs) are common */
            ts[i] = trial % 2 ? floor(rnd() * 4) : rnd() * 3 * (rnd() < 0.5);
            tt[i] = trial % 2 ? floor(rnd() * 4) : rnd() * 3 * (rnd() < 0.5);
            ps_maxflow_add_tweights(g, (size_t)i, ts[i], tt[i]);
        }
        for (int k = 0; k < ne; k++) {
            ei[k] = (int)(rnd() * n), ej[k] = (int)(rnd() * n);
            if (ei[k] == ej[k])
                ej[k] = (ej[k] + 1) % n;
            cap[k] = trial % 2 ? floor(rnd() * 3) : rnd() * 2;
            rev[k] = trial % 2 ? floor(rnd() * 3) : rnd() * 2 * (rnd() < 0.5);
            ps_maxflow_add_edge(g, (size_t)ei[k], (size_t)ej[k], cap[k], rev[k]);
        }
        double flow = ps_maxflow_solve(g);
        /* cut value of the returned partition, and the brute-force minimum over all 2^n partitions */
        double best = INFINITY, got = 0;
        for (unsigned mask = 0; mask <= (1u << n) - 1; mask++) { /* bit set = sink side */
            double c = 0;
            for (int i = 0; i < n; i++)
                c += (mask >> i & 1) ? ts[i] : tt[i];
            for (int k = 0; k < ne; k++) {
                int si = mask >> ei[k] & 1, sj = mask >> ej[k] & 1;
                if (!si && sj)
                    c += cap[k];
                if (si && !sj)
                    c += rev[k];
            }
            best = c < best ? c : best;
        }
        unsigned part = 0;
        for (int i = 0; i < n; i++)
            part |= (unsigned)ps_maxflow_is_sink(g, (size_t)i) << i;
        for (int i = 0; i < n; i++)
            got += (part >> i & 1) ? ts[i] : tt[i];
        for (int k = 0; k < ne; k++) {
            int si = part >> ei[k] & 1, sj = part >> ej[k] & 1;
            got += (!si && sj) ? cap[k] : (si && !sj) ? rev[k] : 0;
        }
        CHECK_NEAR(flow, best, 1e-9 * (1 + best));
        CHECK_NEAR(got, best, 1e-9 * (1 + best));
        ps_maxflow_free(g);
    }
}

static double exhaustive(const ps_mrf *m, uint32_t *best)
{
    size_t total = 1;
    for (size_t i = 0; i < m->n; i++)
        total *= m->k;
    double e = INFINITY;
    uint32_t l[12];
    for (size_t code = 0; code < total; code++) {
        size_t c = code;
        for (size_t i = 0; i < m->n; i++)
            l[i] = (uint32_t)(c % m->k), c /= m->k;
        double x = ps_mrf_energy(m, l);
        if (x < e) {
            e = x;
            memcpy(best, l, m->n * sizeof *l);
        }
    }
    return e;
}

static void expansion(void)
{
    int exact3 = 0, runs3 = 0;
    for (int trial = 0; trial < 200; trial++) {
        size_t n = 4 + (size_t)(trial % 5), k = 2 + (size_t)(trial % 2);
        double un[12 * 3], w[40];
        uint32_t edge[80];
        size_t ne = 0;
        for (size_t i = 0; i < n * k; i++)
            un[i] = rnd() * 2;
        for (size_t p = 0; p < n; p++) /* a ring plus random chords */
            edge[2 * ne] = (uint32_t)p, edge[2 * ne + 1] = (uint32_t)((p + 1) % n), w[ne] = rnd() * 1.5, ne++;
        for (int c = 0; c < 4; c++) {
            uint32_t p = (uint32_t)(rnd() * n), q = (uint32_t)(rnd() * n);
            if (p != q)
                edge[2 * ne] = p, edge[2 * ne + 1] = q, w[ne] = rnd(), ne++;
        }
        ps_mrf m = {n, k, un, ne, edge, w};
        uint32_t l[12], opt[12];
        for (size_t p = 0; p < n; p++)
            l[p] = (uint32_t)(rnd() * k);
        double e0 = ps_mrf_energy(&m, l), e;
        ps_error err;
        CHECK_OK(ps_alpha_expansion(&m, l, 20, &e, &err), &err);
        double eopt = exhaustive(&m, opt);
        CHECK(e <= e0 + 1e-12);
        CHECK_NEAR(e, ps_mrf_energy(&m, l), 1e-12);
        CHECK(e >= eopt - 1e-12);
        if (k == 2)
            CHECK_NEAR(e, eopt, 1e-9); /* one binary cut: exact */
        else {
            CHECK(e <= 2 * eopt + 1e-9);
            exact3 += fabs(e - eopt) < 1e-9, runs3++;
        }
    }
    printf("  3 labels: alpha-expansion found the exhaustive optimum in %d of %d problems\n", exact3, runs3);
    CHECK(exact3 * 10 >= runs3 * 8);
}

/* Expansions that cannot change anything are skipped inside a run; the run must equal sweeps done one
 * call at a time (a call never skips in its first sweep), labels and energy bit for bit. */
static void skipping_changes_nothing(void)
{
    for (int trial = 0; trial < 100; trial++) {
        size_t n = 40, k = 3 + (size_t)(trial % 4), ne = 0;
        double un[40 * 6], w[160];
        uint32_t edge[320];
        for (size_t i = 0; i < n * k; i++)
            un[i] = rnd() * 2;
        for (size_t p = 0; p < n; p++)
            for (int c = 0; c < 3; c++) {
                uint32_t q = (uint32_t)(rnd() * n);
                if (q != p)
                    edge[2 * ne] = (uint32_t)p, edge[2 * ne + 1] = q, w[ne] = rnd() * 0.8, ne++;
            }
        ps_mrf m = {n, k, un, ne, edge, w};
        uint32_t a[40], b[40];
        for (size_t p = 0; p < n; p++)
            a[p] = b[p] = (uint32_t)(rnd() * k);
        double ea, eb = ps_mrf_energy(&m, b);
        ps_error err;
        CHECK_OK(ps_alpha_expansion(&m, a, 8, &ea, &err), &err);
        for (int s = 0; s < 8; s++) {
            double start = eb;
            CHECK_OK(ps_alpha_expansion(&m, b, 1, &eb, &err), &err);
            if (start - eb <= 1e-9 * fabs(start))
                break;
        }
        CHECK(memcmp(a, b, sizeof a) == 0 && ea == eb);
    }
}

int main(void)
{
    RUN(maxflow_brute);
    RUN(expansion);
    RUN(skipping_changes_nothing);
    TEST_END();
}
