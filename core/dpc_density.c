/* dpc_density.c — pairs of tiles of points are the parallel tasks; inside one, a point's row runs over the
 * other tile four points at a time in GCC/Clang vector lanes (no intrinsics). The coordinates are copied
 * column-wise so a lane loads its four points' coordinate at once (AVX-512: eight, as two fours). Lane
 * arithmetic is the scalar arithmetic (core/ builds without fused multiply-add) and the lane and summation
 * order is fixed, so AVX-512, AVX2 and the generic build give the same bits. exp is a polynomial, not libm's: libm's scalar exp on
 * nearly every pair was a fifth of a benchmark run. */
#include "dpc_density.h"
#include "parallel.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define LANES 4

typedef double vd __attribute__((vector_size(LANES * sizeof(double))));
typedef int64_t vi __attribute__((vector_size(LANES * sizeof(int64_t))));
typedef uint64_t vu __attribute__((vector_size(LANES * sizeof(uint64_t))));

typedef struct dens_job {
    const double *xt; /* dim * (n + 2 LANES): coordinates column by column, each column padded */
    size_t n, dim, tile, nt, stride;
    double cut2, inv_dc2; /* cut2: the count's bound, sqrt(d2) < dc exactly when d2 < cut2 */
    double *g, *cnt;           /* n * nt partial sums: Gaussian terms and neighbour counts */
    double *scratch;           /* per worker: a tile's column sums, 2 * (tile + 2 LANES) */
} dens_job;

/* One step: point i against the lanes' points from k (those at ke or beyond masked out): the Gaussian
 * terms within 6 dc into *e, the neighbours closer than dc into *c (1 or 0). exp(-v), v in [0, 36], to about
 * 2e-16 relative: 2^-(v log2 e) split into an integer n (rounded by adding 1.5 * 2^52) and f in [-1/2, 1/2];
 * 2^f by its Taylor series in f ln 2 to degree 12 (remainder below 2e-16; Estrin's scheme, whose short
 * dependency chains keep the lanes busy), then n added to the exponent. VD is 4 or 8 lanes: a lane's
 * arithmetic is the same either way. */
#define DENSITY_STEP(NAME, VD, VI, VU, IOTA, ATTR)                                                             \
    ATTR static inline void NAME(const dens_job *D, size_t i, size_t k, size_t ke, VD *e, VD *c)               \
    {                                                                                                          \
        const VD zero = {0}, far = zero + 36, big = zero + 0x1.8p52;                                           \
        size_t S = D->stride;                                                                                  \
        VD d2 = zero;                                                                                          \
        for (size_t q = 0; q < D->dim; q++) {                                                                  \
            VD xk, xi = zero + D->xt[q * S + i];                                                               \
            memcpy(&xk, D->xt + q * S + k, sizeof xk);                                                         \
            d2 += (xk - xi) * (xk - xi);                                                                       \
        }                                                                                                      \
        VI idx = (VI)IOTA + (int64_t)k;                                                                        \
        VI in = idx < (int64_t)ke;                                                                             \
        VD v = d2 * D->inv_dc2;                                                                                \
        VI near = v < far;                                                                                     \
        v = (VD)(((VI)v & near) | ((VI)far & ~near));                                                          \
        VD t = v * -1.4426950408889634, rn = (t + big) - big;                                                  \
        VD z = (t - rn) * 0.6931471805599453, z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;                         \
        VD q0 = (z + 1) + (z * (1.0 / 6) + 0.5) * z2;                                                          \
        VD q1 = (z * (1.0 / 120) + (1.0 / 24)) + (z * (1.0 / 5040) + (1.0 / 720)) * z2;                        \
        VD q2 = (z * (1.0 / 362880) + (1.0 / 40320)) + (z * (1.0 / 39916800) + (1.0 / 3628800)) * z2;          \
        VD p = (q0 + q1 * z4) + (q2 + z4 * (1.0 / 479001600)) * z8;                                            \
        /* unsigned: n < 0 wraps, and no negative number is shifted */                                         \
        p = (VD)((VU)p + (((VU)(t + big) - (VU)big) << 52));                                                   \
        *e = (VD)((VI)p & near & in);                                                                          \
        *c = (VD)((VI)(zero + 1) & (d2 < D->cut2) & in);                                                       \
    }

#define IOTA4 {0, 1, 2, 3}
#define IOTA8 {0, 1, 2, 3, 4, 5, 6, 7}

/* The eight points from k as two steps of four, so the two exp chains overlap... */
#define TWO_STEPS4(SUF)                                                                                        \
    step_##SUF(D, i, k, ke, &e[0], &c[0]);                                                                     \
    step_##SUF(D, i, k + LANES, ke, &e[1], &c[1]);
/* ...or as one step of eight lanes, split into the same two halves */
#define ONE_STEP8(SUF)                                                                                         \
    {                                                                                                          \
        vd8 e8, c8;                                                                                            \
        step_##SUF(D, i, k, ke, &e8, &c8);                                                                     \
        memcpy(e, &e8, sizeof e8), memcpy(c, &c8, sizeof c8);                                                  \
    }

/* Eight points an iteration; their terms are still added in index order, four lanes to a row sum. */
#define DENSITY_TILES(SUF, ATTR, STEPS)                                                                        \
    ATTR static void tiles_##SUF(void *ctx, size_t b0, size_t e0, int w)                                       \
    {                                                                                                          \
        dens_job *D = ctx;                                                                                     \
        size_t n = D->n, nt = D->nt, T = D->tile;                                                              \
        double *colg = D->scratch + (size_t)w * 2 * (T + 2 * LANES), *colc = colg + T + 2 * LANES;             \
        const vd zero = {0, 0, 0, 0};                                                                          \
        for (size_t t = b0; t < e0; t++) {                                                                     \
            /* task t: the t-th pair of tiles (a, b), a <= b, in row order */                                  \
            size_t a = 0, rem = t;                                                                             \
            while (rem >= nt - a)                                                                              \
                rem -= nt - a, a++;                                                                            \
            size_t b = a + rem, k0 = b * T;                                                                    \
            size_t ie = (a + 1) * T < n ? (a + 1) * T : n, ke = (b + 1) * T < n ? (b + 1) * T : n;             \
            memset(colg, 0, 2 * (T + 2 * LANES) * sizeof *colg);                                               \
            for (size_t i = a * T; i < ie; i++) {                                                              \
                vd rg = zero, rc = zero;                                                                       \
                for (size_t k = a == b ? i + 1 : k0; k < ke; k += 2 * LANES) {                                 \
                    vd e[2], c[2], cg, cc;                                                                     \
                    STEPS(SUF)                                                                                 \
                    for (int h = 0; h < 2; h++) {                                                              \
                        double *pg = colg + (k - k0) + h * LANES, *pc = colc + (k - k0) + h * LANES;           \
                        rg += e[h], rc += c[h];                                                                \
                        memcpy(&cg, pg, sizeof cg), memcpy(&cc, pc, sizeof cc);                                \
                        cg += e[h], cc += c[h];                                                                \
                        memcpy(pg, &cg, sizeof cg), memcpy(pc, &cc, sizeof cc);                                \
                    }                                                                                          \
                }                                                                                              \
                D->g[i * nt + b] += (rg[0] + rg[1]) + (rg[2] + rg[3]);                                         \
                D->cnt[i * nt + b] += (rc[0] + rc[1]) + (rc[2] + rc[3]);                                       \
            }                                                                                                  \
            for (size_t k = k0; k < ke; k++)                                                                   \
                D->g[k * nt + a] += colg[k - k0], D->cnt[k * nt + a] += colc[k - k0];                          \
        }                                                                                                      \
    }

typedef double vd8 __attribute__((vector_size(2 * LANES * sizeof(double))));
typedef int64_t vi8 __attribute__((vector_size(2 * LANES * sizeof(int64_t))));
typedef uint64_t vu8 __attribute__((vector_size(2 * LANES * sizeof(uint64_t))));

DENSITY_STEP(step_generic, vd, vi, vu, IOTA4, )
DENSITY_TILES(generic, , TWO_STEPS4)

typedef void (*tiles_fn)(void *, size_t, size_t, int);

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
DENSITY_STEP(step_avx2, vd, vi, vu, IOTA4, __attribute__((target("avx2"))))
DENSITY_TILES(avx2, __attribute__((target("avx2"))), TWO_STEPS4)
DENSITY_STEP(step_avx512, vd8, vi8, vu8, IOTA8, __attribute__((target("avx512f"))))
DENSITY_TILES(avx512, __attribute__((target("avx512f"))), ONE_STEP8)
static tiles_fn pick(int isa)
{
    __builtin_cpu_init();
    if (isa >= PS_DENSITY_AVX512 && __builtin_cpu_supports("avx512f"))
        return tiles_avx512;
    if (isa >= PS_DENSITY_AVX2 && __builtin_cpu_supports("avx2"))
        return tiles_avx2;
    return tiles_generic;
}
#else
static tiles_fn pick(int isa)
{
    (void)isa;
    return tiles_generic;
}
#endif

int ps_dpc_density(const double *x, size_t n, size_t dim, double dc, int gaussian, int threads, double *rho)
{
    return ps_dpc_density_kernel(x, n, dim, dc, gaussian, threads, PS_DENSITY_AVX512, rho);
}

int ps_dpc_density_kernel(const double *x, size_t n, size_t dim, double dc, int gaussian, int threads, int isa,
                          double *rho)
{
    size_t T = n / 128 + 1 > 256 ? n / 128 + 1 : 256, nt = (n + T - 1) / T, S = n + 2 * LANES;
    double cut2 = dc * dc;
    while (sqrt(cut2) < dc) /* the least d2 with sqrt(d2) >= dc: counts agree with the scalar test */
        cut2 = nextafter(cut2, INFINITY);
    while (cut2 > 0 && sqrt(nextafter(cut2, 0)) >= dc)
        cut2 = nextafter(cut2, 0);
    dens_job D = {calloc(dim * S + 1, sizeof(double)), n, dim, T, nt, S, cut2, 1 / (dc * dc),
                  calloc(n * nt, sizeof(double)), calloc(n * nt, sizeof(double)),
                  malloc((size_t)(threads > 1 ? threads : 1) * 2 * (T + 2 * LANES) * sizeof(double))};
    if (!D.xt || !D.g || !D.cnt || !D.scratch) {
        free((void *)D.xt), free(D.g), free(D.cnt), free(D.scratch);
        return -1;
    }
    double *xt = (double *)D.xt;
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < dim; c++)
            xt[c * S + i] = x[i * dim + c];
    ps_parallel_for(threads, nt * (nt + 1) / 2, 1, pick(isa), &D);
    for (size_t i = 0; i < n; i++) {
        double g = 0, cnt = 0;
        for (size_t b = 0; b < nt; b++)
            g += D.g[i * nt + b], cnt += D.cnt[i * nt + b];
        rho[i] = gaussian ? g : cnt + g / (double)(n + 1);
    }
    free(xt), free(D.g), free(D.cnt), free(D.scratch);
    return 0;
}
