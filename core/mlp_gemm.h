/* mlp_gemm.h — the two small matrix products a mini-batch of the MLP needs, register-blocked, and the Adam
 * step, run on the widest SIMD the CPU offers. Every output is summed from its start value in increasing index order,
 * as a scalar loop would, so each kernel gives bit for bit the same numbers on every CPU. */
#ifndef PS_MLP_GEMM_H
#define PS_MLP_GEMM_H

#include <stddef.h>

/* Adam's moment decays */
#define PS_ADAM_B1 0.9
#define PS_ADAM_B2 0.999

typedef struct ps_gemm {
    /* C[r][j] = bias[j] + sum_k A[r][k] * B[k][j], r < rows, j < N, k = 0..K-1 (bias NULL: from 0) */
    void (*mm)(const double *A, int rows, int K, const double *B, int N, const double *bias, double *C);
    /* C[m][n] = sum_r A[r][m] * B[r][n] and sum[m] = sum_r A[r][m], r = 0..rows-1 (A rows x M, B rows x N) */
    void (*mmt)(const double *A, int rows, int M, const double *B, int N, double *C, double *sum);
    /* one Adam step on n weights: gr = g / div + l2 * w; mom, vel updated; w -= lr * mom^ / (sqrt(vel^) + 1e-8)
     * with the bias corrections c1 = 1 - PS_ADAM_B1^t, c2 = 1 - PS_ADAM_B2^t */
    void (*adam)(double *w, const double *g, double *mom, double *vel, size_t n, double div, double l2, double lr,
                 double c1, double c2);
    const char *name; /* "avx512", "avx2" or "generic" */
} ps_gemm;

/* The kernels for this CPU (checked at each call: cheap, and no global state). */
ps_gemm ps_gemm_pick(void);

/* Every kernel set this CPU can run, widest first, at most cap of them: the first is ps_gemm_pick's.
 * Returns how many. What tests compare with the portable set. */
int ps_gemm_supported(ps_gemm *out, int cap);

/* The portable kernels, whatever the CPU: what tests compare the fast ones with. */
ps_gemm ps_gemm_generic(void);

#endif
