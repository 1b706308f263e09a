/* dpc.c — work split in fixed chunks of points (the density, in dpc_density.c, in pairs of tiles of points):
 * every result is computed from the same sums in the same order whatever the thread count. d_c comes from
 * the pairwise distance distribution (dpc_cutoff.c). */
#include "dpc.h"
#include "dpc_cutoff.h"
#include "dpc_density.h"
#include "dist2.h"
#include "kdtree.h"
#include "parallel.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

void ps_dpc_params_default(ps_dpc_params *p)
{
    p->kernel = PS_DPC_CUTOFF;
    p->neighbour_rate = 0.02;
    p->threads = 1;
}

void ps_dpc_free(ps_dpc *d)
{
    if (!d)
        return;
    free(d->rho), free(d->delta), free(d->nh), free(d->order);
    memset(d, 0, sizeof *d);
}

static double dist(const double *a, const double *b, size_t dim)
{
    double s = 0;
    for (size_t k = 0; k < dim; k++)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    return sqrt(s);
}

typedef struct job {
    const double *x;
    size_t n, dim;
    const ps_dpc_params *p;
    ps_dpc *d;
} job;

/* i is denser than k: higher rho, ties to the lower index */
static int denser(const ps_dpc *d, size_t k, size_t i) { return d->rho[k] > d->rho[i] || (d->rho[k] == d->rho[i] && k < i); }

/* A uniform grid over the first (up to) three coordinates, for the nearest-denser search: cells are
 * visited ring by ring outward from a point's own, and the search stops once the best distance found is
 * below what any point of the next ring can reach. The distances are brute force's own ps_dist2 and ties go to
 * the lower index as there, so the result is identical; only the points looked at change. */
typedef struct grid {
    int g[3];        /* cells per axis (1 on axes the points do not have) */
    double lo[3], h; /* origin and cell size */
    uint32_t *start; /* cells + 1: CSR offsets into pts */
    uint32_t *pts;   /* n: points by cell, ascending inside each */
    uint32_t *cell;  /* n: each point's cell */
} grid;

static void grid_free(grid *g) { free(g->start), free(g->pts), free(g->cell); }

static int grid_axis(const grid *g, int a, double v)
{
    double c = floor((v - g->lo[a]) / g->h);
    return c < 0 ? 0 : c >= g->g[a] ? g->g[a] - 1 : (int)c;
}

/* about two points a cell over the bounding box, at most 64 cells an axis */
static int grid_build(grid *g, const double *x, size_t n, size_t dim)
{
    memset(g, 0, sizeof *g);
    size_t ax = dim < 3 ? dim : 3;
    double hi[3] = {0, 0, 0}, ext = 0;
    for (size_t a = 0; a < 3; a++)
        g->lo[a] = 0, g->g[a] = 1;
    for (size_t a = 0; a < ax; a++) {
        g->lo[a] = hi[a] = x[a];
        for (size_t i = 1; i < n; i++)
            g->lo[a] = fmin(g->lo[a], x[i * dim + a]), hi[a] = fmax(hi[a], x[i * dim + a]);
        ext = fmax(ext, hi[a] - g->lo[a]);
    }
    double per = ceil(pow((double)n / 2, 1.0 / (double)(ax ? ax : 1)));
    per = per < 1 ? 1 : per > 64 ? 64 : per;
    g->h = ext > 0 ? ext / per : 1;
    size_t cells = 1;
    for (size_t a = 0; a < ax; a++) {
        double c = floor((hi[a] - g->lo[a]) / g->h) + 1;
        g->g[a] = c > 65 ? 65 : (int)c;
        cells *= (size_t)g->g[a];
    }
    g->start = calloc(cells + 1, sizeof *g->start);
    g->pts = malloc((n + 1) * sizeof *g->pts), g->cell = malloc((n + 1) * sizeof *g->cell);
    if (!g->start || !g->pts || !g->cell)
        return -1;
    for (size_t i = 0; i < n; i++) {
        int c[3] = {0, 0, 0};
        for (size_t a = 0; a < ax; a++)
            c[a] = grid_axis(g, (int)a, x[i * dim + a]);
        g->cell[i] = (uint32_t)(((size_t)c[2] * (size_t)g->g[1] + (size_t)c[1]) * (size_t)g->g[0] + (size_t)c[0]);
        g->start[g->cell[i] + 1]++;
    }
    for (size_t c = 0; c < cells; c++)
        g->start[c + 1] += g->start[c];
    uint32_t *fill = malloc((cells + 1) * sizeof *fill);
    if (!fill)
        return -1;
    memcpy(fill, g->start, cells * sizeof *fill);
    for (size_t i = 0; i < n; i++) /* in index order: each cell's points ascend */
        g->pts[fill[g->cell[i]]++] = (uint32_t)i;
    free(fill);
    return 0;
}

typedef struct nd_job {
    job *j;
    const grid *g;
} nd_job;

static void nearest_denser(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const nd_job *nj = ctx;
    job *j = nj->j;
    const grid *g = nj->g;
    ps_dpc *d = j->d;
    int rmax = 0;
    for (int a = 0; a < 3; a++)
        rmax = g->g[a] > rmax ? g->g[a] : rmax;
    for (size_t i = b; i < e; i++) {
        double best = INFINITY, far = 0;
        uint32_t arg = UINT32_MAX;
        uint32_t ci = g->cell[i];
        int c[3] = {(int)(ci % (uint32_t)g->g[0]), (int)(ci / (uint32_t)g->g[0] % (uint32_t)g->g[1]),
                    (int)(ci / (uint32_t)g->g[0] / (uint32_t)g->g[1])};
        for (int r = 0; r <= rmax; r++) {
            for (int dz = -r; dz <= r; dz++) {
                int z = c[2] + dz;
                if (z < 0 || z >= g->g[2])
                    continue;
                for (int dy = -r; dy <= r; dy++) {
                    int y = c[1] + dy;
                    if (y < 0 || y >= g->g[1])
                        continue;
                    int shell = dz == -r || dz == r || dy == -r || dy == r;
                    for (int dx = -r; dx <= r; dx += shell || r == 0 ? 1 : 2 * r) { /* only the ring's cells */
                        int xx = c[0] + dx;
                        if (xx < 0 || xx >= g->g[0])
                            continue;
                        size_t cell = ((size_t)z * (size_t)g->g[1] + (size_t)y) * (size_t)g->g[0] + (size_t)xx;
                        for (uint32_t q = g->start[cell]; q < g->start[cell + 1]; q++) {
                            uint32_t k = g->pts[q];
                            if (k == i || !denser(d, k, i))
                                continue;
                            double dd2 = ps_dist2(j->x + i * j->dim, j->x + (size_t)k * j->dim, j->dim);
                            if (dd2 < best || (dd2 == best && k < arg))
                                best = dd2, arg = k;
                        }
                    }
                }
            }
            /* every point beyond this ring is at least r cells' widths away on some axis (less a hair for
             * rounding in the cell of a point on a cell face) */
            double reach = (double)r * g->h * (1 - 1e-9);
            if (arg != UINT32_MAX && best < reach * reach)
                break;
        }
        best = sqrt(best);
        if (arg == UINT32_MAX) /* the densest point: its delta is the largest distance */
            for (size_t k = 0; k < j->n; k++)
                if (k != i) {
                    double dd = dist(j->x + i * j->dim, j->x + k * j->dim, j->dim);
                    far = dd > far ? dd : far;
                }
        d->delta[i] = arg == UINT32_MAX ? far : best;
        d->nh[i] = arg;
    }
}

typedef struct rank {
    double rho;
    uint32_t i;
} rank;

static int by_density(const void *a, const void *b) /* decreasing rho, ties to the lower index */
{
    const rank *x = a, *y = b;
    if (x->rho != y->rho)
        return x->rho > y->rho ? -1 : 1;
    return (x->i > y->i) - (x->i < y->i);
}

int ps_dpc_compute(const double *x, size_t n, size_t dim, const ps_dpc_params *p, ps_dpc *d, ps_error *err)
{
    memset(d, 0, sizeof *d);
    if (n < 2)
        return ps_fail(err, PS_EUSAGE, "density peaks need at least 2 points (got %zu)", n);
    if (!(p->neighbour_rate > 0 && p->neighbour_rate < 1))
        return ps_fail(err, PS_EUSAGE, "neighbour rate must be in (0, 1) (got %g)", p->neighbour_rate);
    d->n = n, d->dim = dim, d->threads = p->threads;
    d->rho = malloc(n * sizeof *d->rho), d->delta = malloc(n * sizeof *d->delta);
    d->nh = malloc(n * sizeof *d->nh), d->order = malloc(n * sizeof *d->order);
    if (!d->rho || !d->delta || !d->nh || !d->order ||
        ps_dpc_cutoff(x, n, dim, p->neighbour_rate, p->threads, &d->dc)) {
        ps_dpc_free(d);
        return ps_fail(err, PS_EFAIL, "out of memory for density peaks of %zu points", n);
    }
    if (!(d->dc > 0)) { /* many identical points: fall back to a scale that still separates the rest */
        double far = 0;
        for (size_t i = 1; i < n; i++)
            far = fmax(far, dist(x, x + i * dim, dim));
        d->dc = far > 0 ? 1e-3 * far : 1.0;
    }
    job j = {x, n, dim, p, d};
    if (ps_dpc_density(x, n, dim, d->dc, p->kernel == PS_DPC_GAUSSIAN, p->threads, d->rho)) {
        ps_dpc_free(d);
        return ps_fail(err, PS_EFAIL, "out of memory for density peaks of %zu points", n);
    }
    grid g;
    if (grid_build(&g, x, n, dim)) {
        grid_free(&g);
        ps_dpc_free(d);
        return ps_fail(err, PS_EFAIL, "out of memory for density peaks of %zu points", n);
    }
    nd_job nj = {&j, &g};
    ps_parallel_for(p->threads, n, 64, nearest_denser, &nj);
    grid_free(&g);
    rank *rk = malloc(n * sizeof *rk);
    if (!rk) {
        ps_dpc_free(d);
        return ps_fail(err, PS_EFAIL, "out of memory for density peaks of %zu points", n);
    }
    for (size_t i = 0; i < n; i++)
        rk[i] = (rank){d->rho[i], (uint32_t)i};
    qsort(rk, n, sizeof *rk, by_density);
    for (size_t i = 0; i < n; i++)
        d->order[i] = rk[i].i;
    free(rk);
    return PS_OK;
}

typedef struct gam {
    double g;
    uint32_t i;
} gam;

static int by_gamma(const void *a, const void *b)
{
    const gam *x = a, *y = b;
    if (x->g != y->g)
        return x->g > y->g ? -1 : 1;
    return (x->i > y->i) - (x->i < y->i);
}

/* gamma = (rho / max rho) (delta / max delta) of every point, sorted decreasingly; NULL when out of memory */
static gam *gammas(const ps_dpc *d)
{
    gam *g = malloc(d->n * sizeof *g);
    if (!g)
        return NULL;
    double mr = 0, md = 0;
    for (size_t i = 0; i < d->n; i++)
        mr = fmax(mr, d->rho[i]), md = fmax(md, d->delta[i]);
    for (size_t i = 0; i < d->n; i++)
        g[i] = (gam){(mr > 0 ? d->rho[i] / mr : 0) * (md > 0 ? d->delta[i] / md : 0), (uint32_t)i};
    qsort(g, d->n, sizeof *g, by_gamma);
    return g;
}

size_t ps_dpc_centers_box(const ps_dpc *d, double rho0, double delta0, uint32_t *centers, size_t cap)
{
    /* only the points in the box are sorted: the workstation calls this on every key press */
    double mr = 0, md = 0;
    size_t k = 0;
    for (size_t i = 0; i < d->n; i++) {
        mr = fmax(mr, d->rho[i]), md = fmax(md, d->delta[i]);
        k += d->rho[i] >= rho0 && d->delta[i] >= delta0;
    }
    gam *g = malloc((k + 1) * sizeof *g);
    if (!g)
        return 0;
    k = 0;
    for (size_t i = 0; i < d->n; i++)
        if (d->rho[i] >= rho0 && d->delta[i] >= delta0)
            g[k++] = (gam){(mr > 0 ? d->rho[i] / mr : 0) * (md > 0 ? d->delta[i] / md : 0), (uint32_t)i};
    qsort(g, k, sizeof *g, by_gamma);
    for (size_t c = 0; c < k && c < cap; c++)
        centers[c] = g[c].i;
    free(g);
    /* the densest point must lead a cluster: every chain ends there */
    uint32_t top = d->order[0];
    int has = 0;
    for (size_t c = 0; c < k && c < cap; c++)
        has |= centers[c] == top;
    if (k && !has) {
        if (k < cap) {
            memmove(centers + 1, centers, k * sizeof *centers);
        } else {
            memmove(centers + 1, centers, (cap - 1) * sizeof *centers);
        }
        centers[0] = top;
        k++;
    }
    return k;
}

size_t ps_dpc_centers_auto(const ps_dpc *d, size_t kmax, uint32_t *centers, size_t cap)
{
    gam *g = gammas(d);
    if (!g)
        return 0;
    if (kmax > d->n - 1)
        kmax = d->n - 1;
    size_t k = 2;
    double gap = -1;
    for (size_t r = 1; r < kmax; r++) { /* k = r + 1 centres when the gap after position r is largest */
        double gp = g[r].g - g[r + 1].g;
        if (gp > gap)
            gap = gp, k = r + 1;
    }
    size_t out = 0;
    for (size_t r = 0; r < k && out < cap; r++)
        centers[out++] = g[r].i;
    free(g);
    /* the densest point has the largest delta, so it is first in gamma in all but degenerate cases */
    int has = 0;
    for (size_t c = 0; c < out; c++)
        has |= centers[c] == d->order[0];
    if (!has && out)
        centers[out - 1] = d->order[0];
    return out;
}

int ps_dpc_assign(const ps_dpc *d, const uint32_t *centers, size_t k, uint32_t *label, ps_error *err)
{
    for (size_t i = 0; i < d->n; i++)
        label[i] = UINT32_MAX;
    for (size_t c = 0; c < k; c++)
        label[centers[c]] = (uint32_t)c;
    if (label[d->order[0]] == UINT32_MAX)
        return ps_fail(err, PS_EUSAGE, "the densest point must be a centre (select a box that reaches it)");
    for (size_t r = 0; r < d->n; r++) { /* denser points are labelled first */
        uint32_t i = d->order[r];
        if (label[i] == UINT32_MAX)
            label[i] = label[d->nh[i]];
    }
    return PS_OK;
}

int ps_dpc_soft(const ps_dpc *d, const double *x, const uint32_t *label, size_t k, double *P, ps_error *err)
{
    return ps_dpc_soft_rows(d, x, label, k, 0, d->n, P, err);
}

typedef struct soft_job {
    const ps_dpc *d;
    const double *x;
    const uint32_t *label;
    size_t k, r0;
    double *P;
    atomic_int oom;
    const struct ps_kdtree *tree; /* k trees, one per label's points; NULL: a full scan per row */
} soft_job;

static void soft_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    soft_job *S = ctx;
    const ps_dpc *d = S->d;
    const double *x = S->x;
    size_t k = S->k;
    double *near = malloc((k + 1) * sizeof *near);
    if (!near) {
        atomic_store(&S->oom, 1);
        return;
    }
    double s2 = 2 * d->dc * d->dc;
    for (size_t i = S->r0 + b; i < S->r0 + e; i++) {
        for (size_t l = 0; l < k; l++)
            near[l] = INFINITY;
        if (S->tree) /* the same minima as the scan below, bit for bit (kdtree.h) */
            for (size_t l = 0; l < k; l++)
                near[l] = ps_kdtree_nearest2(&S->tree[l], x + i * d->dim, INFINITY);
        else
            for (size_t j = 0; j < d->n; j++) { /* squared distances: the kernel needs no square root */
                double dd = j == i ? 0 : ps_dist2(x + i * d->dim, x + j * d->dim, d->dim);
                if (dd < near[S->label[j]])
                    near[S->label[j]] = dd;
            }
        /* relative to the nearest cluster, so exp never underflows for all of them at once */
        double m = INFINITY, sum = 0;
        double *row = S->P + (i - S->r0) * k;
        for (size_t l = 0; l < k; l++)
            m = fmin(m, near[l]);
        for (size_t l = 0; l < k; l++) {
            double ex = isfinite(near[l]) ? exp(-(near[l] - m) / s2) : 0;
            row[l] = ex;
            sum += ex;
        }
        for (size_t l = 0; l < k; l++)
            row[l] /= sum;
    }
    free(near);
}

int ps_dpc_soft_index_build(const ps_dpc *d, const double *x, const uint32_t *label, size_t k, ps_dpc_soft_index *out,
                            ps_error *err)
{
    out->k = k;
    out->tree = calloc(k + 1, sizeof *out->tree);
    uint32_t *idx = malloc((d->n + 1) * sizeof *idx);
    size_t *start = calloc(k + 2, sizeof *start);
    int ok = idx && start && out->tree;
    for (size_t j = 0; ok && j < d->n; j++) /* the points of each label, in index order */
        start[label[j] + 2]++;
    for (size_t l = 0; ok && l < k; l++)
        start[l + 2] += start[l + 1];
    for (size_t j = 0; ok && j < d->n; j++)
        idx[start[label[j] + 1]++] = (uint32_t)j;
    for (size_t l = 0; ok && l < k; l++)
        ok = ps_kdtree_build(&out->tree[l], x, d->dim, idx + start[l], start[l + 1] - start[l]) == 0;
    free(idx), free(start);
    if (!ok) {
        ps_dpc_soft_index_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    return PS_OK;
}

void ps_dpc_soft_index_free(ps_dpc_soft_index *ix)
{
    for (size_t l = 0; ix->tree && l < ix->k; l++)
        ps_kdtree_free(&ix->tree[l]);
    free(ix->tree);
    ix->tree = NULL, ix->k = 0;
}

int ps_dpc_soft_rows_ix(const ps_dpc *d, const double *x, const uint32_t *label, size_t k,
                        const ps_dpc_soft_index *ix, size_t r0, size_t r1, double *P, ps_error *err)
{
    if (r0 > r1 || r1 > d->n)
        return ps_fail(err, PS_EUSAGE, "rows %zu..%zu outside 0..%zu", r0, r1, d->n);
    if (ix && ix->k != k)
        return ps_fail(err, PS_EUSAGE, "an index of %zu labels for %zu", ix->k, k);
    soft_job S = {d, x, label, k, r0, P, 0, ix ? ix->tree : NULL};
    ps_dpc_soft_index own = {NULL, 0};
    /* a full scan per row costs rows x n; the trees, n log n once */
    if (!ix && (double)(r1 - r0) * (double)d->n > 4e6) {
        if (ps_dpc_soft_index_build(d, x, label, k, &own, err))
            return err->code;
        S.tree = own.tree;
    }
    ps_parallel_for(d->threads, r1 - r0, 64, soft_range, &S);
    ps_dpc_soft_index_free(&own);
    return atomic_load(&S.oom) ? ps_fail(err, PS_EFAIL, "out of memory") : PS_OK;
}

int ps_dpc_soft_rows(const ps_dpc *d, const double *x, const uint32_t *label, size_t k, size_t r0, size_t r1,
                     double *P, ps_error *err)
{
    return ps_dpc_soft_rows_ix(d, x, label, k, NULL, r0, r1, P, err);
}

void ps_dpc_fold(const double *Pc, size_t n, size_t kc, const uint32_t *map, size_t k, double *P)
{
    for (size_t i = 0; i < n; i++) {
        double *row = P + i * k, sum = 0;
        for (size_t l = 0; l < k; l++)
            row[l] = 0;
        for (size_t c = 0; c < kc; c++)
            row[map[c]] = fmax(row[map[c]], Pc[i * kc + c]);
        for (size_t l = 0; l < k; l++)
            sum += row[l];
        for (size_t l = 0; l < k; l++)
            row[l] = sum > 0 ? row[l] / sum : 1.0 / (double)k;
    }
}
