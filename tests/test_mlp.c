/* test_mlp.c — the MLP learns two interleaved spirals (not linearly separable), is deterministic for a
 * seed, and learns from soft targets too. */
#include "testlib.h"

#include <string.h>

#include "../core/mlp.h"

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

int main(void)
{
    RUN(spirals);
    RUN(soft_targets);
    TEST_END();
}
