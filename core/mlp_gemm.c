/* mlp_gemm.c — one kernel body per element type, instantiated per instruction set by a macro. CB outputs sit
 * in GCC/Clang vector lanes (no intrinsics), RB rows share each loaded row of B. A lane's arithmetic is the
 * scalar arithmetic (division and square root are correctly rounded), and no target here has fused
 * multiply-add, so the rounding is that of the scalar loop. Training runs in float: twice the lanes per
 * register, and the network's inputs are standardised, so float's 24 bits lose nothing a fit can see. */
#include "mlp_gemm.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define GEMM_KERNELS(SUF, RB, CB, ATTR)                                                                        \
    typedef double vec_##SUF __attribute__((vector_size(CB * sizeof(double))));                                \
                                                                                                               \
    ATTR static void mm_##SUF(const double *restrict A, int rows, int K, const double *restrict B, int N,      \
                              const double *restrict bias, double *restrict C)                                 \
    {                                                                                                          \
        int r = 0;                                                                                             \
        for (; r + RB <= rows; r += RB) {                                                                      \
            int j0 = 0;                                                                                        \
            for (; j0 + CB <= N; j0 += CB) {                                                                   \
                vec_##SUF acc[RB], b0 = {0};                                                                   \
                if (bias)                                                                                      \
                    memcpy(&b0, bias + j0, sizeof b0);                                                         \
                for (int a = 0; a < RB; a++)                                                                   \
                    acc[a] = b0;                                                                               \
                for (int k = 0; k < K; k++) {                                                                  \
                    vec_##SUF b;                                                                               \
                    memcpy(&b, B + (size_t)k * N + j0, sizeof b);                                              \
                    for (int a = 0; a < RB; a++)                                                               \
                        acc[a] += A[(size_t)(r + a) * K + k] * b;                                              \
                }                                                                                              \
                for (int a = 0; a < RB; a++)                                                                   \
                    memcpy(C + (size_t)(r + a) * N + j0, &acc[a], sizeof acc[a]);                              \
            }                                                                                                  \
            for (int a = 0; a < RB; a++)                                                                       \
                for (int j = j0; j < N; j++) {                                                                 \
                    double s = bias ? bias[j] : 0;                                                             \
                    for (int k = 0; k < K; k++)                                                                \
                        s += A[(size_t)(r + a) * K + k] * B[(size_t)k * N + j];                                \
                    C[(size_t)(r + a) * N + j] = s;                                                            \
                }                                                                                              \
        }                                                                                                      \
        for (; r < rows; r++)                                                                                  \
            for (int j = 0; j < N; j++) {                                                                      \
                double s = bias ? bias[j] : 0;                                                                 \
                for (int k = 0; k < K; k++)                                                                    \
                    s += A[(size_t)r * K + k] * B[(size_t)k * N + j];                                          \
                C[(size_t)r * N + j] = s;                                                                      \
            }                                                                                                  \
    }                                                                                                          \

/* The training products in float. A block is RB rows by CB lanes; at the edges it has fewer (rb, cb at run
 * time): the lanes past cb hold zeros that are never stored, so an output layer of 3 labels or an input of 5
 * descriptors still runs in lanes, and each stored lane is summed as the scalar loop would sum it. */
#define FBLOCK_MM(SUF, RB, CB, RB_, CB_)                                                                               \
    {                                                                                                          \
        vecf_##SUF acc[RB], b0 = {0};                                                                          \
        for (int l = 0; bias && l < (CB_); l++)                                                                \
            b0[l] = bias[j0 + l];                                                                              \
        for (int a = 0; a < (RB_); a++)                                                                        \
            acc[a] = b0;                                                                                       \
        for (int k = 0; k < K; k++) {                                                                          \
            vecf_##SUF b = {0};                                                                                \
            if ((CB_) == CB)                                                                                   \
                memcpy(&b, B + (size_t)k * N + j0, sizeof b);                                                  \
            else                                                                                               \
                for (int l = 0; l < (CB_); l++)                                                                \
                    b[l] = B[(size_t)k * N + j0 + l];                                                          \
            for (int a = 0; a < (RB_); a++)                                                                    \
                acc[a] += A[(size_t)(r + a) * K + k] * b;                                                      \
        }                                                                                                      \
        for (int a = 0; a < (RB_); a++)                                                                        \
            for (int l = 0; l < (CB_); l++)                                                                    \
                C[(size_t)(r + a) * N + j0 + l] = acc[a][l];                                                   \
    }

#define FBLOCK_MMT(SUF, RB, CB, RB_, CB_)                                                                              \
    {                                                                                                          \
        vecf_##SUF acc[RB];                                                                                    \
        for (int a = 0; a < (RB_); a++)                                                                        \
            acc[a] = (vecf_##SUF){0};                                                                          \
        for (int r = 0; r < rows; r++) {                                                                       \
            vecf_##SUF b = {0};                                                                                \
            if ((CB_) == CB)                                                                                   \
                memcpy(&b, B + (size_t)r * N + n0, sizeof b);                                                  \
            else                                                                                               \
                for (int l = 0; l < (CB_); l++)                                                                \
                    b[l] = B[(size_t)r * N + n0 + l];                                                          \
            for (int a = 0; a < (RB_); a++)                                                                    \
                acc[a] += A[(size_t)r * M + m0 + a] * b;                                                       \
        }                                                                                                      \
        for (int a = 0; a < (RB_); a++)                                                                        \
            for (int l = 0; l < (CB_); l++)                                                                    \
                C[(size_t)(m0 + a) * N + n0 + l] = acc[a][l];                                                  \
    }

#define GEMMF_KERNELS(SUF, RB, CB, ATTR)                                                                       \
    typedef float vecf_##SUF __attribute__((vector_size(CB * sizeof(float))));                                \
                                                                                                               \
    ATTR static void mmf_##SUF(const float *restrict A, int rows, int K, const float *restrict B, int N,       \
                               const float *restrict bias, float *restrict C)                                 \
    {                                                                                                          \
        for (int r = 0; r < rows; r += RB) {                                                                   \
            int rb = rows - r < RB ? rows - r : RB;                                                            \
            for (int j0 = 0; j0 < N; j0 += CB) {                                                               \
                int cb = N - j0 < CB ? N - j0 : CB;                                                            \
                if (rb == RB && cb == CB)                                                                      \
                    FBLOCK_MM(SUF, RB, CB, RB, CB)                                                                     \
                else                                                                                           \
                    FBLOCK_MM(SUF, RB, CB, rb, cb)                                                                     \
            }                                                                                                  \
        }                                                                                                      \
    }                                                                                                          \
                                                                                                               \
    ATTR static void mmtf_##SUF(const float *restrict A, int rows, int M, const float *restrict B, int N,      \
                                double *restrict C, double *restrict sum)                                      \
    {                                                                                                          \
        for (int m = 0; m < M; m++) {                                                                          \
            float s = 0;                                                                                       \
            for (int r = 0; r < rows; r++)                                                                     \
                s += A[(size_t)r * M + m];                                                                     \
            sum[m] = s;                                                                                        \
        }                                                                                                      \
        for (int m0 = 0; m0 < M; m0 += RB) {                                                                   \
            int rb = M - m0 < RB ? M - m0 : RB;                                                                \
            for (int n0 = 0; n0 < N; n0 += CB) {                                                               \
                int cb = N - n0 < CB ? N - n0 : CB;                                                            \
                if (rb == RB && cb == CB)                                                                      \
                    FBLOCK_MMT(SUF, RB, CB, RB, CB)                                                                    \
                else                                                                                           \
                    FBLOCK_MMT(SUF, RB, CB, rb, cb)                                                                    \
            }                                                                                                  \
        }                                                                                                      \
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
 * 8 rows x 4 lanes for AVX2; AVX-512's 8 lanes were no faster. Float: one register's lanes, 4 and 8. */
GEMM_KERNELS(generic, 8, 2, )
GEMMF_KERNELS(generic, 8, 4, )
ADAM_KERNEL(generic, )

ps_gemm ps_gemm_generic(void) { return (ps_gemm){mm_generic, mmf_generic, mmtf_generic, adam_generic, "generic"}; }

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
GEMM_KERNELS(avx2, 8, 4, __attribute__((target("avx2"))))
GEMMF_KERNELS(avx2, 8, 8, __attribute__((target("avx2"))))
ADAM_KERNEL(avx2, __attribute__((target("avx2"))))

ps_gemm ps_gemm_pick(void)
{
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2"))
        return (ps_gemm){mm_avx2, mmf_avx2, mmtf_avx2, adam_avx2, "avx2"};
    return ps_gemm_generic();
}
#else
ps_gemm ps_gemm_pick(void) { return ps_gemm_generic(); }
#endif
