/* mlp_gemm.c — one kernel body, instantiated per instruction set by a macro. CB outputs sit in GCC/Clang
 * vector lanes (no intrinsics), RB rows share each loaded row of B. A lane's arithmetic is the scalar
 * arithmetic (division and square root are correctly rounded), and core/ builds with -ffp-contract=off
 * (AVX-512 brings fused multiply-add), so the rounding is that of the scalar loop. */
#include "mlp_gemm.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* One tile of C: rows r..r+rb-1 (rb <= 8) by the lanes of VT from column j0, each summed from its bias
 * over k in order. Inlined with a constant rb where the caller has one. */
#define MM_TILE(NAME, VT, ATTR)                                                                                \
    ATTR static inline __attribute__((always_inline)) void NAME(const double *restrict A, int r, int rb, int K, \
                                                                const double *restrict B, int N,               \
                                                                const double *restrict bias,                   \
                                                                double *restrict C, int j0)                    \
    {                                                                                                          \
        VT acc[8], b0 = {0};                                                                                   \
        if (bias)                                                                                              \
            memcpy(&b0, bias + j0, sizeof b0);                                                                 \
        for (int a = 0; a < rb; a++)                                                                           \
            acc[a] = b0;                                                                                       \
        for (int k = 0; k < K; k++) {                                                                          \
            VT b;                                                                                              \
            memcpy(&b, B + (size_t)k * N + j0, sizeof b);                                                      \
            for (int a = 0; a < rb; a++)                                                                       \
                acc[a] += A[(size_t)(r + a) * K + k] * b;                                                      \
        }                                                                                                      \
        for (int a = 0; a < rb; a++)                                                                           \
            memcpy(C + (size_t)(r + a) * N + j0, &acc[a], sizeof acc[a]);                                      \
    }

/* The transposed product's tile: C rows m0..m0+rb-1 by the lanes of VT from column n0, summed over r. */
#define MMT_TILE(NAME, VT, ATTR)                                                                               \
    ATTR static inline __attribute__((always_inline)) void NAME(const double *restrict A, int rows, int M,     \
                                                                int m0, int rb, const double *restrict B,      \
                                                                int N, double *restrict C, int n0)             \
    {                                                                                                          \
        VT acc[8];                                                                                             \
        for (int a = 0; a < rb; a++)                                                                           \
            acc[a] = (VT){0};                                                                                  \
        for (int r = 0; r < rows; r++) {                                                                       \
            VT b;                                                                                              \
            memcpy(&b, B + (size_t)r * N + n0, sizeof b);                                                      \
            for (int a = 0; a < rb; a++)                                                                       \
                acc[a] += A[(size_t)r * M + m0 + a] * b;                                                       \
        }                                                                                                      \
        for (int a = 0; a < rb; a++)                                                                           \
            memcpy(C + (size_t)(m0 + a) * N + n0, &acc[a], sizeof acc[a]);                                     \
    }

/* Both products for one instruction set: RB rows of C share each loaded row of B; columns go in tiles of
 * CB lanes, then of CB / 2 lanes, then one at a time, so narrow outputs (a few labels, a few inputs) stay
 * in vector lanes. Leftover rows take the same tiles with fewer rows. */
#define GEMM_KERNELS(SUF, RB, CB, ATTR)                                                                        \
    _Static_assert(RB >= 1 && RB <= 8, "a tile holds 1 to 8 rows");                                            \
    typedef double vec_##SUF __attribute__((vector_size(CB * sizeof(double))));                                \
    typedef double half_##SUF __attribute__((vector_size((CB > 1 ? CB / 2 : 1) * sizeof(double))));            \
    MM_TILE(mmw_##SUF, vec_##SUF, ATTR)                                                                        \
    MM_TILE(mmh_##SUF, half_##SUF, ATTR)                                                                       \
    MMT_TILE(mmtw_##SUF, vec_##SUF, ATTR)                                                                      \
    MMT_TILE(mmth_##SUF, half_##SUF, ATTR)                                                                     \
                                                                                                               \
    ATTR static inline __attribute__((always_inline)) void mm_strip_##SUF(                                     \
        const double *restrict A, int r, int rb, int K, const double *restrict B, int N,                       \
        const double *restrict bias, double *restrict C)                                                       \
    {                                                                                                          \
        const int W = CB, HW = CB > 1 ? CB / 2 : 1;                                                            \
        int j0 = 0;                                                                                            \
        for (; j0 + W <= N; j0 += W)                                                                           \
            mmw_##SUF(A, r, rb, K, B, N, bias, C, j0);                                                         \
        for (; HW < W && j0 + HW <= N; j0 += HW)                                                               \
            mmh_##SUF(A, r, rb, K, B, N, bias, C, j0);                                                         \
        for (int a = 0; a < rb; a++)                                                                           \
            for (int j = j0; j < N; j++) {                                                                     \
                double s = bias ? bias[j] : 0;                                                                 \
                for (int k = 0; k < K; k++)                                                                    \
                    s += A[(size_t)(r + a) * K + k] * B[(size_t)k * N + j];                                    \
                C[(size_t)(r + a) * N + j] = s;                                                                \
            }                                                                                                  \
    }                                                                                                          \
                                                                                                               \
    ATTR static void mm_##SUF(const double *restrict A, int rows, int K, const double *restrict B, int N,      \
                              const double *restrict bias, double *restrict C)                                 \
    {                                                                                                          \
        int r = 0;                                                                                             \
        for (; r + RB <= rows; r += RB)                                                                        \
            mm_strip_##SUF(A, r, RB, K, B, N, bias, C);                                                        \
        if (r < rows)                                                                                          \
            mm_strip_##SUF(A, r, rows - r, K, B, N, bias, C);                                                  \
    }                                                                                                          \
                                                                                                               \
    ATTR static inline __attribute__((always_inline)) void mmt_strip_##SUF(                                    \
        const double *restrict A, int rows, int M, int m0, int rb, const double *restrict B, int N,            \
        double *restrict C)                                                                                    \
    {                                                                                                          \
        const int W = CB, HW = CB > 1 ? CB / 2 : 1;                                                            \
        int n0 = 0;                                                                                            \
        for (; n0 + W <= N; n0 += W)                                                                           \
            mmtw_##SUF(A, rows, M, m0, rb, B, N, C, n0);                                                       \
        for (; HW < W && n0 + HW <= N; n0 += HW)                                                               \
            mmth_##SUF(A, rows, M, m0, rb, B, N, C, n0);                                                       \
        for (int a = 0; a < rb; a++)                                                                           \
            for (int n = n0; n < N; n++) {                                                                     \
                double s = 0;                                                                                  \
                for (int r = 0; r < rows; r++)                                                                 \
                    s += A[(size_t)r * M + m0 + a] * B[(size_t)r * N + n];                                     \
                C[(size_t)(m0 + a) * N + n] = s;                                                               \
            }                                                                                                  \
    }                                                                                                          \
                                                                                                               \
    ATTR static void mmt_##SUF(const double *restrict A, int rows, int M, const double *restrict B, int N,     \
                               double *restrict C, double *restrict sum)                                       \
    {                                                                                                          \
        int m = 0;                                                                                             \
        for (; m + CB <= M; m += CB) { /* column sums in lanes, each in row order */                           \
            vec_##SUF s = {0};                                                                                 \
            for (int r = 0; r < rows; r++) {                                                                   \
                vec_##SUF x;                                                                                   \
                memcpy(&x, A + (size_t)r * M + m, sizeof x);                                                   \
                s += x;                                                                                        \
            }                                                                                                  \
            memcpy(sum + m, &s, sizeof s);                                                                     \
        }                                                                                                      \
        for (; m < M; m++) {                                                                                   \
            double s = 0;                                                                                      \
            for (int r = 0; r < rows; r++)                                                                     \
                s += A[(size_t)r * M + m];                                                                     \
            sum[m] = s;                                                                                        \
        }                                                                                                      \
        int m0 = 0;                                                                                            \
        for (; m0 + RB <= M; m0 += RB)                                                                         \
            mmt_strip_##SUF(A, rows, M, m0, RB, B, N, C);                                                      \
        if (m0 < M)                                                                                            \
            mmt_strip_##SUF(A, rows, M, m0, M - m0, B, N, C);                                                  \
    }

#define ADAM_KERNEL(SUF, ATTR)                                                                                 \
    ATTR static void adam_##SUF(double *restrict w, const double *restrict g, double *restrict mom,             \
                                double *restrict vel, size_t n, double div, double l2, double lr, double c1,    \
                                double c2)                                                                      \
    {                                                                                                          \
        const double b1 = PS_ADAM_B1, b2 = PS_ADAM_B2;                                                         \
        for (size_t k = 0; k < n; k++) {                                                                       \
            double gr = g[k] / div + l2 * w[k];                                                                \
            mom[k] = b1 * mom[k] + (1 - b1) * gr;                                                              \
            vel[k] = b2 * vel[k] + (1 - b2) * gr * gr;                                                         \
            w[k] -= lr * (mom[k] / c1) / (sqrt(vel[k] / c2) + 1e-8);                                           \
        }                                                                                                      \
    }

/* block sizes measured on a 64-wide hidden layer (bench in BENCHMARKS.md): 8 rows x 2 lanes for SSE2,
 * 8 x 4 for AVX2, 8 x 8 for AVX-512 (twice AVX2's speed on a Zen 5, whose 512-bit units are full width) */
GEMM_KERNELS(generic, 8, 2, )
ADAM_KERNEL(generic, )

ps_gemm ps_gemm_generic(void) { return (ps_gemm){mm_generic, mmt_generic, adam_generic, "generic"}; }

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
GEMM_KERNELS(avx2, 8, 4, __attribute__((target("avx2"))))
ADAM_KERNEL(avx2, __attribute__((target("avx2"))))
GEMM_KERNELS(avx512, 8, 8, __attribute__((target("avx512f"))))
ADAM_KERNEL(avx512, __attribute__((target("avx512f"))))

int ps_gemm_supported(ps_gemm *out, int cap)
{
    __builtin_cpu_init();
    int n = 0;
    if (n < cap && __builtin_cpu_supports("avx512f"))
        out[n++] = (ps_gemm){mm_avx512, mmt_avx512, adam_avx512, "avx512"};
    if (n < cap && __builtin_cpu_supports("avx2"))
        out[n++] = (ps_gemm){mm_avx2, mmt_avx2, adam_avx2, "avx2"};
    if (n < cap)
        out[n++] = ps_gemm_generic();
    return n;
}
#else
int ps_gemm_supported(ps_gemm *out, int cap)
{
    if (cap < 1)
        return 0;
    out[0] = ps_gemm_generic();
    return 1;
}
#endif

ps_gemm ps_gemm_pick(void)
{
    ps_gemm k[1];
    ps_gemm_supported(k, 1);
    return k[0];
}
