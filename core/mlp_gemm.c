/* mlp_gemm.c — one kernel body, instantiated per instruction set by a macro. CB outputs sit in GCC/Clang
 * vector lanes (no intrinsics), RB rows share each loaded row of B. A lane's arithmetic is the scalar
 * arithmetic (division and square root are correctly rounded), and no target here has fused multiply-add,
 * so the rounding is that of the scalar loop. */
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
                                                                                                               \
    ATTR static void mmt_##SUF(const double *restrict A, int rows, int M, const double *restrict B, int N,     \
                               double *restrict C, double *restrict sum)                                       \
    {                                                                                                          \
        for (int m = 0; m < M; m++) {                                                                          \
            double s = 0;                                                                                      \
            for (int r = 0; r < rows; r++)                                                                     \
                s += A[(size_t)r * M + m];                                                                     \
            sum[m] = s;                                                                                        \
        }                                                                                                      \
        int m0 = 0;                                                                                            \
        for (; m0 + RB <= M; m0 += RB) {                                                                       \
            int n0 = 0;                                                                                        \
            for (; n0 + CB <= N; n0 += CB) {                                                                   \
                vec_##SUF acc[RB];                                                                             \
                for (int a = 0; a < RB; a++)                                                                   \
                    acc[a] = (vec_##SUF){0};                                                                   \
                for (int r = 0; r < rows; r++) {                                                               \
                    vec_##SUF b;                                                                               \
                    memcpy(&b, B + (size_t)r * N + n0, sizeof b);                                              \
                    for (int a = 0; a < RB; a++)                                                               \
                        acc[a] += A[(size_t)r * M + m0 + a] * b;                                               \
                }                                                                                              \
                for (int a = 0; a < RB; a++)                                                                   \
                    memcpy(C + (size_t)(m0 + a) * N + n0, &acc[a], sizeof acc[a]);                             \
            }                                                                                                  \
            for (int a = 0; a < RB; a++)                                                                       \
                for (int n = n0; n < N; n++) {                                                                 \
                    double s = 0;                                                                              \
                    for (int r = 0; r < rows; r++)                                                             \
                        s += A[(size_t)r * M + m0 + a] * B[(size_t)r * N + n];                                 \
                    C[(size_t)(m0 + a) * N + n] = s;                                                           \
                }                                                                                              \
        }                                                                                                      \
        for (; m0 < M; m0++)                                                                                   \
            for (int n = 0; n < N; n++) {                                                                      \
                double s = 0;                                                                                  \
                for (int r = 0; r < rows; r++)                                                                 \
                    s += A[(size_t)r * M + m0] * B[(size_t)r * N + n];                                         \
                C[(size_t)m0 * N + n] = s;                                                                     \
            }                                                                                                  \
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
 * 8 rows x 4 lanes for AVX2; AVX-512's 8 lanes were no faster */
GEMM_KERNELS(generic, 8, 2, )
ADAM_KERNEL(generic, )

ps_gemm ps_gemm_generic(void) { return (ps_gemm){mm_generic, mmt_generic, adam_generic, "generic"}; }

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
GEMM_KERNELS(avx2, 8, 4, __attribute__((target("avx2"))))
ADAM_KERNEL(avx2, __attribute__((target("avx2"))))

ps_gemm ps_gemm_pick(void)
{
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2"))
        return (ps_gemm){mm_avx2, mmt_avx2, adam_avx2, "avx2"};
    return ps_gemm_generic();
}
#else
ps_gemm ps_gemm_pick(void) { return ps_gemm_generic(); }
#endif
