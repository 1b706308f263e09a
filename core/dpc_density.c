/* dpc_density.c — pairs of tiles of points are the parallel tasks; inside one, a point's row runs over the
 * other tile four points at a time in GCC/Clang vector lanes (no intrinsics). The coordinates are copied
 * column-wise so a lane loads its four points' coordinate at once. Lane arithmetic is the scalar
 * arithmetic (no fused multiply-add on either target) and the lane and summation order is fixed, so AVX2
 * and the generic build give the same bits. exp is a polynomial, not libm's: libm's scalar exp on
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

typedef struct dens_job {
    const double *xt; /* dim * (n + LANES): coordinates column by column, each column padded */
    size_t n, dim, tile, nt, stride;
    double dc2, cut2, inv_dc2; /* cut2: the count's bound, sqrt(d2) < dc exactly when d2 < cut2 */
    double *g, *cnt;           /* n * nt partial sums: Gaussian terms and neighbour counts */
    double *scratch;           /* per worker: a tile's column sums, 2 * (tile + LANES) */
} dens_job;

#define DENSITY_TILES(SUF, ATTR)                                                                               \
    ATTR static void tiles_##SUF(void *ctx, size_t b0, size_t e0, int w)                                       \
    {                                                                                                          \
        dens_job *D = ctx;                                                                                     \
        size_t n = D->n, dim = D->dim, nt = D->nt, T = D->tile, S = D->stride;                                 \
        double *colg = D->scratch + (size_t)w * 2 * (T + LANES), *colc = colg + T + LANES;                     \
        const vd far = {36, 36, 36, 36}, zero = {0, 0, 0, 0};                                                  \
        for (size_t t = b0; t < e0; t++) {                                                                     \
            /* task t: the t-th pair of tiles (a, b), a <= b, in row order */                                  \
            size_t a = 0, rem = t;                                                                             \
            while (rem >= nt - a)                                                                              \
                rem -= nt - a, a++;                                                                            \
            size_t b = a + rem, k0 = b * T;                                                                    \
            size_t ie = (a + 1) * T < n ? (a + 1) * T : n, ke = (b + 1) * T < n ? (b + 1) * T : n;             \
            memset(colg, 0, 2 * (T + LANES) * sizeof *colg);                                                   \
            for (size_t i = a * T; i < ie; i++) {                                                              \
                vd rg = zero, rc = zero;                                                                       \
                for (size_t k = a == b ? i + 1 : k0; k < ke; k += LANES) {                                     \
                    vd d2 = zero;                                                                              \
                    for (size_t c = 0; c < dim; c++) {                                                         \
                        vd xk, xi = zero + D->xt[c * S + i];                                                   \
                        memcpy(&xk, D->xt + c * S + k, sizeof xk);                                             \
                        d2 += (xk - xi) * (xk - xi);                                                           \
                    }                                                                                          \
                    vi idx = {(int64_t)k, (int64_t)k + 1, (int64_t)k + 2, (int64_t)k + 3};                     \
                    vi in = idx < (int64_t)ke;                                                                 \
                    vd v = d2 * D->inv_dc2;                                                                    \
                    vi near = (v < far) & in;                                                                  \
                    vd vc = (vd)(((vi)v & (v < far)) | ((vi)far & ~(v < far)));                                \
                    /* exp(-vc), vc in [0, 36], to about 1e-14 relative: exp(-vc/64) by its Taylor series   \
                     * to degree 14 (the remainder is below 2e-16 on [0, 0.5625]), then squared six times */ \
                    vd y = vc * -(1.0 / 64), p = y * (1.0 / 14) + 1;                                           \
                    for (int q = 13; q >= 1; q--)                                                              \
                        p = p * y * (1.0 / q) + 1;                                                             \
                    for (int s = 0; s < 6; s++)                                                                \
                        p = p * p;                                                                             \
                    vd e = (vd)((vi)p & near);                                                                 \
                    vd c = (vd)((vi)(zero + 1) & (d2 < D->cut2) & in);                                         \
                    rg += e, rc += c;                                                                          \
                    vd cg, cc;                                                                                 \
                    memcpy(&cg, colg + (k - k0), sizeof cg), memcpy(&cc, colc + (k - k0), sizeof cc);          \
                    cg += e, cc += c;                                                                          \
                    memcpy(colg + (k - k0), &cg, sizeof cg), memcpy(colc + (k - k0), &cc, sizeof cc);          \
                }                                                                                              \
                D->g[i * nt + b] += (rg[0] + rg[1]) + (rg[2] + rg[3]);                                         \
                D->cnt[i * nt + b] += (rc[0] + rc[1]) + (rc[2] + rc[3]);                                       \
            }                                                                                                  \
            for (size_t k = k0; k < ke; k++)                                                                   \
                D->g[k * nt + a] += colg[k - k0], D->cnt[k * nt + a] += colc[k - k0];                          \
        }                                                                                                      \
    }

DENSITY_TILES(generic, )

typedef void (*tiles_fn)(void *, size_t, size_t, int);

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
DENSITY_TILES(avx2, __attribute__((target("avx2"))))
static tiles_fn pick(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") ? tiles_avx2 : tiles_generic;
}
#else
static tiles_fn pick(void) { return tiles_generic; }
#endif

int ps_dpc_density(const double *x, size_t n, size_t dim, double dc, int gaussian, int threads, double *rho)
{
    size_t T = n / 128 + 1 > 256 ? n / 128 + 1 : 256, nt = (n + T - 1) / T, S = n + LANES;
    double cut2 = dc * dc;
    while (sqrt(cut2) < dc) /* the least d2 with sqrt(d2) >= dc: counts agree with the scalar test */
        cut2 = nextafter(cut2, INFINITY);
    while (cut2 > 0 && sqrt(nextafter(cut2, 0)) >= dc)
        cut2 = nextafter(cut2, 0);
    dens_job D = {calloc(dim * S, sizeof(double)), n, dim, T, nt, S, dc * dc, cut2, 1 / (dc * dc),
                  calloc(n * nt, sizeof(double)), calloc(n * nt, sizeof(double)),
                  malloc((size_t)(threads > 1 ? threads : 1) * 2 * (T + LANES) * sizeof(double))};
    if (!D.xt || !D.g || !D.cnt || !D.scratch) {
        free((void *)D.xt), free(D.g), free(D.cnt), free(D.scratch);
        return -1;
    }
    double *xt = (double *)D.xt;
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < dim; c++)
            xt[c * S + i] = x[i * dim + c];
    ps_parallel_for(threads, nt * (nt + 1) / 2, 1, pick(), &D);
    for (size_t i = 0; i < n; i++) {
        double g = 0, cnt = 0;
        for (size_t b = 0; b < nt; b++)
            g += D.g[i * nt + b], cnt += D.cnt[i * nt + b];
        rho[i] = gaussian ? g : cnt + g / (double)(n + 1);
    }
    free(xt), free(D.g), free(D.cnt), free(D.scratch);
    return 0;
}
