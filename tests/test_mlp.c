/* test_mlp.c — the MLP learns two interleaved spirals (not linearly separable), is deterministic for a
 * seed, learns from soft targets too, and its blocked mini-batch training gives bit for bit the weights
 * of a textbook one-sample-at-a-time trainer written here (and batched prediction the one-row one's). */
#include "testlib.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/mlp.h"
#include "../core/mlp_gemm.h"

static void spirals(void)
{
    enum { N = 400 };
    double x[2 * N * 2];
    uint32_t y[2 * N];
    for (int i = 0; i < N; i++)
        for (int c = 0; c < 2; c++) {
            double t = 0.5 + 3.0 * M_PI * i / N, sgn = c ? -1 : 1;
            x[2 * (2 * i + c)] = sgn * t * cos(t) / 10 + 5; /* offset and scale: standardisation must cope */
            x[2 * (2 * i + c) + 1] = sgn * t * sin(t) / 10 - 3;
            y[2 * i + c] = (uint32_t)c;
        }
    ps_mlp m, m2;
    ps_error e;
    ps_error_clear(&e);
    ps_mlp_train_params p;
    ps_mlp_train_params_default(&p);
    p.epochs = 400;
    p.batch = 32;
    CHECK_OK(ps_mlp_init(&m, 2, 64, 2, 5, &e), &e);
    CHECK_OK(ps_mlp_train(&m, x, y, NULL, NULL, 2 * N, &p, &e), &e);
    int right = 0;
    for (int i = 0; i < 2 * N; i++) {
        double pr[2];
        ps_mlp_predict(&m, x + 2 * i, pr);
        right += (pr[1] > pr[0]) == (int)y[i];
    }
    printf("  two spirals: %d of %d right\n", right, 2 * N);
    CHECK(right >= 2 * N * 98 / 100);
    CHECK_OK(ps_mlp_init(&m2, 2, 64, 2, 5, &e), &e);
    CHECK_OK(ps_mlp_train(&m2, x, y, NULL, NULL, 2 * N, &p, &e), &e);
    CHECK(memcmp(m.w, m2.w, m.nw * sizeof *m.w) == 0);
    ps_mlp_free(&m), ps_mlp_free(&m2);
}

static void soft_targets(void)
{
    /* three classes by the sign pattern of x, taught by soft targets peaked on the true class */
    enum { N = 300 };
    double x[N * 2], t[N * 3];
    uint32_t truth[N];
    uint64_t s = 3;
    for (int i = 0; i < N; i++) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        x[2 * i] = (double)(s >> 11) * 0x1.0p-53 * 2 - 1;
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        x[2 * i + 1] = (double)(s >> 11) * 0x1.0p-53 * 2 - 1;
        truth[i] = x[2 * i] < 0 ? 0u : x[2 * i + 1] < 0 ? 1u : 2u;
        for (int c = 0; c < 3; c++)
            t[3 * i + c] = (uint32_t)c == truth[i] ? 0.8 : 0.1;
    }
    ps_mlp m;
    ps_error e;
    ps_mlp_train_params p;
    ps_mlp_train_params_default(&p);
    p.epochs = 150;
    CHECK_OK(ps_mlp_init(&m, 2, 64, 3, 9, &e), &e);
    CHECK_OK(ps_mlp_train(&m, x, NULL, t, NULL, N, &p, &e), &e);
    int right = 0;
    for (int i = 0; i < N; i++) {
        double pr[3];
        ps_mlp_predict(&m, x + 2 * i, pr);
        int arg = pr[1] > pr[0] ? 1 : 0;
        arg = pr[2] > pr[arg] ? 2 : arg;
        right += (uint32_t)arg == truth[i];
        CHECK_NEAR(pr[0] + pr[1] + pr[2], 1.0, 1e-12);
    }
    CHECK(right >= N * 95 / 100);
    CHECK(ps_mlp_train(&m, x, truth, t, NULL, N, &p, &e) == PS_EUSAGE);
    ps_mlp_free(&m);
}

/* The oracle: mini-batch Adam written the textbook way, one sample at a time, every dot product over
 * the weight matrices W[out][in] as stored, each sum from its bias (or 0) in increasing index order and
 * each gradient summed over the batch in sample order. Same seeded shuffle as the library. */
static uint64_t ref_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static void ref_train(ps_mlp *m, const double *x, const uint32_t *y, const double *target, const double *weight,
                      size_t n, const ps_mlp_train_params *p)
{
    int I = m->in, H = m->hidden, O = m->out;
    for (int i = 0; i < I; i++) {
        double s = 0, s2 = 0;
        for (size_t r = 0; r < n; r++)
            s += x[r * I + i];
        double mu = s / (double)n;
        for (size_t r = 0; r < n; r++)
            s2 += (x[r * I + i] - mu) * (x[r * I + i] - mu);
        m->mu[i] = mu;
        m->sd[i] = sqrt(s2 / (double)n) > 1e-12 ? sqrt(s2 / (double)n) : 1.0;
    }
    double *w = m->w, *W1 = w, *c1 = W1 + H * I, *W2 = c1 + H, *c2 = W2 + H * H, *W3 = c2 + H, *c3 = W3 + O * H;
    double *g = calloc(m->nw, sizeof *g), *mom = calloc(m->nw, sizeof *mom), *vel = calloc(m->nw, sizeof *vel);
    double *G1 = g, *g1 = G1 + H * I, *G2 = g1 + H, *g2 = G2 + H * H, *G3 = g2 + H, *g3 = G3 + O * H;
    double z[16], h1[80], h2[80], pr[16], d3[16], d2[80], d1[80];
    size_t *ord = malloc(n * sizeof *ord);
    uint64_t s = p->seed ^ 0xA5A5A5A5ull;
    for (size_t r = 0; r < n; r++)
        ord[r] = r;
    double b1 = 0.9, b2 = 0.999, b1t = 1, b2t = 1;
    for (int ep = 0; ep < p->epochs; ep++) {
        for (size_t r = n - 1; r > 0; r--) {
            size_t k = (size_t)(ref_next(&s) % (r + 1)), t = ord[r];
            ord[r] = ord[k], ord[k] = t;
        }
        for (size_t b0 = 0; b0 < n; b0 += (size_t)p->batch) {
            size_t be = b0 + (size_t)p->batch < n ? b0 + (size_t)p->batch : n;
            memset(g, 0, m->nw * sizeof *g);
            double wsum = 0;
            for (size_t bi = b0; bi < be; bi++) {
                size_t r = ord[bi];
                double wr = weight ? weight[r] : 1.0;
                wsum += wr;
                for (int i = 0; i < I; i++)
                    z[i] = (x[r * I + i] - m->mu[i]) / m->sd[i];
                for (int j = 0; j < H; j++) {
                    double a = c1[j];
                    for (int i = 0; i < I; i++)
                        a += W1[j * I + i] * z[i];
                    h1[j] = a > 0 ? a : 0;
                }
                for (int j = 0; j < H; j++) {
                    double a = c2[j];
                    for (int i = 0; i < H; i++)
                        a += W2[j * H + i] * h1[i];
                    h2[j] = a > 0 ? a : 0;
                }
                double mx = -INFINITY, sum = 0;
                for (int o = 0; o < O; o++) {
                    double a = c3[o];
                    for (int i = 0; i < H; i++)
                        a += W3[o * H + i] * h2[i];
                    pr[o] = a, mx = a > mx ? a : mx;
                }
                for (int o = 0; o < O; o++)
                    sum += (pr[o] = exp(pr[o] - mx));
                for (int o = 0; o < O; o++)
                    d3[o] = wr * (pr[o] / sum - (target ? target[r * O + o] : (uint32_t)o == y[r] ? 1.0 : 0.0));
                for (int j = 0; j < H; j++) {
                    double a = 0;
                    for (int o = 0; o < O; o++)
                        a += W3[o * H + j] * d3[o];
                    d2[j] = h2[j] > 0 ? a : 0;
                }
                for (int j = 0; j < H; j++) {
                    double a = 0;
                    for (int k = 0; k < H; k++)
                        a += W2[k * H + j] * d2[k];
                    d1[j] = h1[j] > 0 ? a : 0;
                }
                for (int o = 0; o < O; o++) {
                    g3[o] += d3[o];
                    for (int i = 0; i < H; i++)
                        G3[o * H + i] += d3[o] * h2[i];
                }
                for (int k = 0; k < H; k++) {
                    g2[k] += d2[k];
                    for (int i = 0; i < H; i++)
                        G2[k * H + i] += d2[k] * h1[i];
                }
                for (int k = 0; k < H; k++) {
                    g1[k] += d1[k];
                    for (int i = 0; i < I; i++)
                        G1[k * I + i] += d1[k] * z[i];
                }
            }
            b1t *= b1, b2t *= b2;
            for (size_t k = 0; k < m->nw; k++) {
                double gk = g[k] / (wsum > 0 ? wsum : 1) + p->l2 * w[k];
                mom[k] = b1 * mom[k] + (1 - b1) * gk;
                vel[k] = b2 * vel[k] + (1 - b2) * gk * gk;
                w[k] -= p->lr * (mom[k] / (1 - b1t)) / (sqrt(vel[k] / (1 - b2t)) + 1e-8);
            }
        }
    }
    ps_mlp_sync(m);
    free(g), free(mom), free(vel), free(ord);
}

/* shapes chosen so no dimension is a multiple of the library's register blocks (4 rows, 8 outputs) and
 * the last batch is short; hard labels with row weights, and soft targets */
static void matches_textbook(void)
{
    struct { int in, hidden, out, batch; size_t n; int soft; } cs[] = {
        {7, 64, 5, 64, 203, 0}, {3, 13, 2, 5, 50, 1}, {12, 21, 9, 16, 97, 0}, {1, 8, 3, 1, 9, 1}, {15, 64, 16, 64, 64, 0},
    };
    for (size_t c = 0; c < sizeof cs / sizeof *cs; c++) {
        int I = cs[c].in, O = cs[c].out;
        size_t n = cs[c].n;
        double *x = malloc(n * I * sizeof *x), *t = malloc(n * O * sizeof *t), *wt = malloc(n * sizeof *wt);
        uint32_t *y = malloc(n * sizeof *y);
        uint64_t s = 11 + c;
        for (size_t r = 0; r < n; r++) {
            double tot = 0;
            for (int i = 0; i < I; i++)
                x[r * I + i] = (double)(ref_next(&s) >> 11) * 0x1.0p-53 * 4 - 1 + i;
            for (int o = 0; o < O; o++)
                tot += (t[r * O + o] = (double)(ref_next(&s) >> 11) * 0x1.0p-53 + 0.01);
            for (int o = 0; o < O; o++)
                t[r * O + o] /= tot;
            y[r] = (uint32_t)(ref_next(&s) % (uint64_t)O);
            wt[r] = 0.25 + (double)(ref_next(&s) >> 11) * 0x1.0p-53;
        }
        ps_mlp a, b;
        ps_error e;
        ps_mlp_train_params p;
        ps_mlp_train_params_default(&p);
        p.epochs = 7, p.batch = cs[c].batch, p.seed = 40 + c;
        CHECK_OK(ps_mlp_init(&a, I, cs[c].hidden, O, 3 + c, &e), &e);
        CHECK_OK(ps_mlp_init(&b, I, cs[c].hidden, O, 3 + c, &e), &e);
        if (cs[c].soft)
            CHECK_OK(ps_mlp_train(&a, x, NULL, t, NULL, n, &p, &e), &e);
        else
            CHECK_OK(ps_mlp_train(&a, x, y, NULL, wt, n, &p, &e), &e);
        ref_train(&b, x, cs[c].soft ? NULL : y, cs[c].soft ? t : NULL, cs[c].soft ? NULL : wt, n, &p);
        CHECK(memcmp(a.w, b.w, a.nw * sizeof *a.w) == 0);
        CHECK(memcmp(a.wt, b.wt, a.nw * sizeof *a.wt) == 0);
        double pa[16], pb[16], *rows = malloc(n * O * sizeof *rows);
        ps_mlp_predict(&a, x, pa), ps_mlp_predict(&b, x, pb);
        CHECK(memcmp(pa, pb, (size_t)O * sizeof *pa) == 0);
        /* the batched prediction is the one-row prediction, row by row, bit for bit */
        CHECK_OK(ps_mlp_predict_rows(&a, x, n, rows, &e), &e);
        int same = 1;
        for (size_t r = 0; r < n; r++) {
            ps_mlp_predict(&a, x + r * I, pa);
            same &= memcmp(pa, rows + r * O, (size_t)O * sizeof *pa) == 0;
        }
        CHECK(same);
        free(rows);
        ps_mlp_free(&a), ps_mlp_free(&b);
        free(x), free(t), free(wt), free(y);
    }
}

/* one kernel set against the portable one, on sizes that leave remainders in every block direction (full
 * and half tiles, fewer rows than a block, outputs narrower than a tile), bit for bit */
static void gemm_kernels_agree_with(ps_gemm f)
{
    ps_gemm g = ps_gemm_generic();
    int dims[][3] = {{64, 6, 64}, {13, 7, 5}, {1, 1, 1}, {9, 64, 3}, {17, 3, 33}, {8, 8, 8},
                     {64, 64, 9}, {64, 9, 64}, {61, 4, 12}, {7, 5, 6}, {64, 64, 4}, {3, 16, 15}};
    uint64_t s = 5;
    for (size_t c = 0; c < sizeof dims / sizeof *dims; c++) {
        int R = dims[c][0], K = dims[c][1], N = dims[c][2];
        double *A = malloc((size_t)R * K * sizeof *A), *B = malloc((size_t)K * N * sizeof *B);
        double *Bt = malloc((size_t)R * N * sizeof *Bt), *bias = malloc((size_t)N * sizeof *bias);
        double *c1 = malloc((size_t)R * N * sizeof *c1), *c2 = malloc((size_t)R * N * sizeof *c2);
        double *t1 = malloc((size_t)K * N * sizeof *t1), *t2 = malloc((size_t)K * N * sizeof *t2), s1[64], s2[64];
        for (int i = 0; i < R * K; i++)
            A[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-53 - 0.5;
        for (int i = 0; i < K * N; i++)
            B[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-50 - 4;
        for (int i = 0; i < R * N; i++)
            Bt[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-53 * 3;
        for (int i = 0; i < N; i++)
            bias[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-53;
        for (int wb = 0; wb < 2; wb++) {
            f.mm(A, R, K, B, N, wb ? bias : NULL, c1);
            g.mm(A, R, K, B, N, wb ? bias : NULL, c2);
            CHECK(memcmp(c1, c2, (size_t)R * N * sizeof *c1) == 0);
        }
        double naive = bias[N - 1]; /* the last output, summed by hand in order */
        for (int k = 0; k < K; k++)
            naive += A[(size_t)(R - 1) * K + k] * B[(size_t)k * N + N - 1];
        CHECK(c1[(size_t)R * N - 1] == naive);
        f.mmt(A, R, K, Bt, N, t1, s1);
        g.mmt(A, R, K, Bt, N, t2, s2);
        CHECK(memcmp(t1, t2, (size_t)K * N * sizeof *t1) == 0 && memcmp(s1, s2, (size_t)K * sizeof *s1) == 0);
        double nt = 0, ns = 0;
        for (int r = 0; r < R; r++)
            nt += A[(size_t)r * K + K - 1] * Bt[(size_t)r * N + N - 1], ns += A[(size_t)r * K + K - 1];
        CHECK(t1[(size_t)K * N - 1] == nt && s1[K - 1] == ns);
        free(A), free(B), free(Bt), free(bias), free(c1), free(c2), free(t1), free(t2);
    }
    /* the Adam step too, on a length that leaves a remainder */
    enum { NA = 37 };
    double w1[NA], w2[NA], gg[NA], m1[NA], m2[NA], v1[NA], v2[NA];
    for (int i = 0; i < NA; i++) {
        w1[i] = w2[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-53 - 0.5;
        gg[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-50 - 4;
        m1[i] = m2[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-53 * 0.1;
        v1[i] = v2[i] = (double)(ref_next(&s) >> 11) * 0x1.0p-53 * 0.01;
    }
    f.adam(w1, gg, m1, v1, NA, 3.0, 1e-4, 3e-3, 1 - 0.9 * 0.9, 1 - 0.999 * 0.999);
    g.adam(w2, gg, m2, v2, NA, 3.0, 1e-4, 3e-3, 1 - 0.9 * 0.9, 1 - 0.999 * 0.999);
    CHECK(memcmp(w1, w2, sizeof w1) == 0 && memcmp(m1, m2, sizeof m1) == 0 && memcmp(v1, v2, sizeof v1) == 0);
}

/* every kernel set this CPU runs (AVX-512 and AVX2 where it has them) against the portable one */
static void gemm_kernels_agree(void)
{
    ps_gemm k[4];
    int n = ps_gemm_supported(k, 4);
    CHECK(n >= 1 && strcmp(k[0].name, ps_gemm_pick().name) == 0 && strcmp(k[n - 1].name, "generic") == 0);
    for (int i = 0; i < n; i++) {
        printf("  kernels %s%s\n", k[i].name, i == 0 ? " (in use)" : "");
        gemm_kernels_agree_with(k[i]);
    }
}

/* Weights no training makes but a model file can hold (finite, near DBL_MAX): logits overflow to infinity,
 * and the rows come out uniform, never NaN, one row at a time or in batches; a sane network is unchanged. */
static void overflowing_weights(void)
{
    ps_mlp m;
    ps_error e;
    CHECK_OK(ps_mlp_init(&m, 2, 8, 3, 7, &e), &e);
    const double x[6] = {0.1, 0.9, 0.5, 0.5, 1, 0};
    double before[9], p[9], q[9];
    CHECK_OK(ps_mlp_predict_rows(&m, x, 3, before, &e), &e);
    double *keep = malloc(m.nw * sizeof *keep);
    memcpy(keep, m.w, m.nw * sizeof *keep);
    for (size_t i = 0; i < m.nw; i++)
        m.w[i] *= 1e307;
    ps_mlp_sync(&m);
    CHECK_OK(ps_mlp_predict_rows(&m, x, 3, p, &e), &e);
    for (int r = 0; r < 3; r++) {
        ps_mlp_predict(&m, x + 2 * r, q + 3 * r);
        double s = 0;
        for (int o = 0; o < 3; o++) {
            CHECK(isfinite(p[3 * r + o]) && isfinite(q[3 * r + o]));
            s += p[3 * r + o];
        }
        CHECK_NEAR(s, 1, 1e-12);
    }
    memcpy(m.w, keep, m.nw * sizeof *keep);
    ps_mlp_sync(&m);
    CHECK_OK(ps_mlp_predict_rows(&m, x, 3, p, &e), &e);
    CHECK(memcmp(p, before, sizeof p) == 0);
    free(keep);
    ps_mlp_free(&m);
}

int main(void)
{
    RUN(spirals);
    RUN(overflowing_weights);
    RUN(soft_targets);
    RUN(matches_textbook);
    RUN(gemm_kernels_agree);
    TEST_END();
}
