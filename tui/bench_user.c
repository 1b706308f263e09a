/* bench_user.c — the benchmark's simulated user at the decision graph, as a person in the workstation works
 * it: the box corner moved over a grid of positions (quantiles of rho and delta, as the arrow keys step),
 * each box's preview scored exactly on patches against the intent, the best kept; and the per-shape
 * refinement on each shape's own graph. Every task writes only its own rows, so the pick is the serial one. */
#include "bench_user.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/label_vote.h"
#include "../core/parallel.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The box corners the simulated user tries on a decision graph: quantiles of rho and delta that halve the
 * points above them every few steps, as the workstation's arrow keys do (the 14-step grid of the first
 * version, scaled to `grid` steps). */
typedef struct corners {
    double *rho, *delta; /* sorted copies */
    size_t n;
    int grid;
} corners;

static int corners_init(corners *c, const ps_dpc *d, int grid)
{
    c->n = d->n, c->grid = grid;
    c->rho = malloc(d->n * sizeof *c->rho), c->delta = malloc(d->n * sizeof *c->delta);
    if (!c->rho || !c->delta) {
        free(c->rho), free(c->delta);
        return -1;
    }
    memcpy(c->rho, d->rho, d->n * sizeof *c->rho), memcpy(c->delta, d->delta, d->n * sizeof *c->delta);
    qsort(c->rho, d->n, sizeof *c->rho, cmp_double), qsort(c->delta, d->n, sizeof *c->delta, cmp_double);
    return 0;
}

static void corners_at(const corners *c, int a, int b, double *rho0, double *delta0)
{
    double step = 14.0 / c->grid, last = (double)(c->n - 1);
    *rho0 = c->rho[(size_t)((1 - pow(0.5, a * step * 0.7)) * last)];
    *delta0 = c->delta[(size_t)((1 - pow(0.5, b * step * 0.9 + 1)) * last)];
}

static void corners_free(corners *c) { free(c->rho), free(c->delta); }

/* One box corner of the user's grid per task: each worker assigns into its own rows and scores against its own
 * copies of the intents, and each cell's score goes to its own slot, so the pick is the serial one. */
typedef struct search_job {
    const ps_dpc *d;
    const ps_joint *j;
    const corners *cn;
    int grid;
    size_t s0, ns;       /* the shapes scored: shapes[t], or s0 + t, for t < ns; d's rows start at s0's */
    const size_t *shapes;
    ps_patch_rand **pr; /* per worker: its scorers of those shapes, in that order */
    uint32_t **lab;     /* per worker: d->n rows */
    double *score;      /* per cell: INFINITY when not tried */
    unsigned char *moved;
} search_job;

static void search_range(void *ctx, size_t b, size_t e, int w)
{
    const search_job *J = ctx;
    ps_error err;
    for (size_t c = b; c < e; c++) {
        double r0, d0;
        corners_at(J->cn, (int)c / J->grid, (int)c % J->grid, &r0, &d0);
        uint32_t cs[256];
        size_t k = ps_dpc_centers_box(J->d, r0, d0, cs, 256);
        J->score[c] = INFINITY, J->moved[c] = 0;
        if (k < 2 || k > 40)
            continue;
        J->moved[c] = 1;
        uint32_t *lab = J->lab[w];
        if (ps_dpc_assign(J->d, cs, k, lab, &err))
            continue;
        double sc = 0;
        for (size_t t = 0; t < J->ns; t++) { /* lab holds rows of this graph: shape i's start at offset[i] - offset[s0] */
            size_t i = J->shapes ? J->shapes[t] : J->s0 + t;
            sc += ps_patch_rand_score(&J->pr[w][t], lab + (J->j->offset[i] - J->j->offset[J->s0]), NULL) / (double)J->ns;
        }
        J->score[c] = sc;
    }
}

/* The simulated user on one decision graph d whose rows are those of j's shapes from s0 on: the box of the
 * grid x grid corner positions whose preview on the ns scored shapes (shapes[t], or s0 + t) matches their
 * intent best (shape t's as a patch-level scorer pr[t]), ties to the first corner in row order. Returns the
 * best preview score (INFINITY when out of memory or no box has 2..40 centres). lab[d->n]: scratch. */
static double search(const ps_dpc *d, const ps_joint *j, ps_patch_rand *pr, size_t s0, const size_t *shapes, size_t ns,
                     int grid, int threads, uint32_t *lab, ps_selection *sel, int *moves)
{
    double best = INFINITY, r0, d0;
    corners cn;
    if (corners_init(&cn, d, grid))
        return INFINITY;
    enum { MAX_WORKERS = 64 }; /* the grid runs on at most this many threads */
    size_t cells = (size_t)grid * (size_t)grid;
    int nw = threads < 1 ? 1 : threads > MAX_WORKERS ? MAX_WORKERS : threads;
    nw = (size_t)nw > cells ? (int)cells : nw;
    ps_patch_rand *prw[MAX_WORKERS] = {pr};
    uint32_t *labw[MAX_WORKERS] = {lab};
    double *score = malloc((cells + 1) * sizeof *score);
    unsigned char *moved = malloc(cells + 1);
    int ok = score && moved;
    ps_error e;
    for (int w = 1; ok && w < nw; w++) { /* the other workers' copies */
        prw[w] = calloc(ns + 1, sizeof *prw[w]), labw[w] = malloc((d->n + 1) * sizeof *labw[w]);
        ok = prw[w] && labw[w];
        for (size_t i = 0; ok && i < ns; i++)
            ok = ps_patch_rand_clone(&prw[w][i], &pr[i], &e) == PS_OK;
    }
    if (ok) {
        search_job J = {d, j, &cn, grid, s0, ns, shapes, prw, labw, score, moved};
        ps_parallel_for(nw, cells, 1, search_range, &J);
        for (size_t c = 0; c < cells; c++) {
            *moves += moved[c];
            if (score[c] < best) {
                best = score[c];
                corners_at(&cn, (int)c / grid, (int)c % grid, &r0, &d0);
                sel->mode = PS_SELECT_BOX, sel->rho0 = r0, sel->delta0 = d0;
            }
        }
    }
    for (int w = 1; w < nw; w++) {
        for (size_t i = 0; prw[w] && i < ns; i++)
            ps_patch_rand_free(&prw[w][i]);
        free(prw[w]), free(labw[w]);
    }
    free(score), free(moved);
    corners_free(&cn);
    return best;
}

double bench_user_search(const ps_dpc *d, const ps_joint *j, ps_patch_rand *pr, size_t s0, size_t s1, int grid,
                         int threads, uint32_t *lab, ps_selection *sel, int *moves)
{
    return search(d, j, pr + s0, s0, NULL, s1 - s0, grid, threads, lab, sel, moves);
}

double bench_user_search_shapes(const ps_dpc *d, const ps_joint *j, ps_patch_rand *pr, const size_t *shapes, size_t ns,
                                int grid, int threads, uint32_t *lab, ps_selection *sel, int *moves)
{
    return search(d, j, pr, 0, shapes, ns, grid, threads, lab, sel, moves);
}

enum { REFINE_MAX_CLUSTERS = 200 }; /* a shape's own box with more centres than this is not tried */

/* Per-shape refinement of a joint labelling: shape i's own decision graph d clusters its patches; each
 * cluster takes the joint label most of its area has, so label ids stay the category's while borders follow
 * the shape's own clusters. The user keeps, per shape, the box (or the joint labelling itself) whose preview
 * matches its intent best. jl: the shape's joint labels, replaced in place; the kept box's clusters and their
 * labels go to kept_cl[n] and kept_map[*kept_kc] (*kept_kc = 0 when the joint labelling stays). Returns the
 * best score. */
/* Clusters cl[np] (kc of them) of a shape onto the category's k labels: each the label whose mean feature
 * cat[k * dim] is nearest its own mean, as the workstation's `v` does (one-to-one Hungarian matching was
 * measured worse: it forces alike clusters, a hand's fingers, onto different labels). */
static void match_means(const ps_prepared *s, const uint32_t *cl, size_t kc, const double *cat, size_t k, uint32_t *map)
{
    size_t dim = s->pg.dim, np = s->pg.np;
    double *m = calloc(kc * dim + 1, sizeof *m), *w = calloc(kc + 1, sizeof *w);
    for (size_t l = 0; l < kc; l++)
        map[l] = 0;
    if (m && w) {
        for (size_t q = 0; q < np; q++) {
            w[cl[q]] += 1;
            for (size_t d = 0; d < dim; d++)
                m[cl[q] * dim + d] += s->pg.feat[q * dim + d];
        }
        for (size_t l = 0; l < kc; l++) {
            double best = INFINITY;
            for (size_t c = 0; c < k; c++) {
                double x2 = 0;
                for (size_t d = 0; d < dim; d++) {
                    double x = (w[l] > 0 ? m[l * dim + d] / w[l] : 0) - cat[c * dim + d];
                    x2 += x * x;
                }
                if (x2 < best) /* labels no other shape has (infinite means) never win */
                    best = x2, map[l] = (uint32_t)c;
            }
        }
    }
    free(m), free(w);
}

static double refine_shape(const ps_dpc *d, const ps_prepared *s, ps_patch_rand *pr, size_t k, int grid, uint32_t *jl,
                           const double *cat, uint32_t *kept_cl, uint32_t *kept_map, size_t *kept_kc, int *moves)
{
    *kept_kc = 0;
    size_t n = d->n;
    double best = ps_patch_rand_score(pr, jl, NULL), r0, d0;
    uint32_t *cl = malloc(n * sizeof *cl), *cand = malloc(n * sizeof *cand), *keep = malloc(n * sizeof *keep);
    uint32_t map[256];
    corners cn;
    if (!cl || !cand || !keep || corners_init(&cn, d, grid)) {
        free(cl), free(cand), free(keep);
        return best;
    }
    memcpy(keep, jl, n * sizeof *keep);
    ps_error e;
    for (int a = 0; a < grid; a++)
        for (int b = 0; b < grid; b++) {
            corners_at(&cn, a, b, &r0, &d0);
            uint32_t cs[256];
            size_t kc = ps_dpc_centers_box(d, r0, d0, cs, 256);
            if (kc < 2 || kc > REFINE_MAX_CLUSTERS || ps_dpc_assign(d, cs, kc, cl, &e) ||
                ps_label_vote(cl, jl, s->pg.area, n, kc, k, map, &e))
                continue;
            for (int how = 0; how < (cat ? 2 : 1); how++) { /* the vote, then (with cat) matching on means */
                if (how == 1)
                    match_means(s, cl, kc, cat, k, map);
                (*moves)++;
                for (size_t q = 0; q < n; q++)
                    cand[q] = map[cl[q]];
                double sc = ps_patch_rand_score(pr, cand, NULL);
                if (sc < best) {
                    best = sc, memcpy(keep, cand, n * sizeof *keep);
                    memcpy(kept_cl, cl, n * sizeof *kept_cl), memcpy(kept_map, map, kc * sizeof *kept_map), *kept_kc = kc;
                }
            }
        }
    memcpy(jl, keep, n * sizeof *jl);
    corners_free(&cn);
    free(cl), free(cand), free(keep);
    return best;
}

/* The per-shape refinement of a joint labelling, one training shape per task: its own decision graph, the
 * box the user keeps there, and its soft rows. Each task reads the joint labels as they were (jl0) and
 * writes only its own shape's rows of lab and P. */
typedef struct refine_job {
    const ps_prepared *sh;
    const ps_joint *j;
    ps_patch_rand *pr;
    const ps_dpc_params *dp;
    size_t k;
    int grid;
    const uint32_t *jl0;
    const double *sum, *cnt; /* --refine-means: the label sums and counts over every shape (else NULL) */
    uint32_t *lab;
    double *P;
    double *prev;
    int *moves, *rc;
    ps_error *err;
} refine_job;

static int refine_one(const refine_job *r, size_t i)
{
    const ps_joint *j = r->j;
    size_t o = j->offset[i], ni = j->offset[i + 1] - o, k = r->k, dim = j->dim, kc = 0;
    uint32_t *kcl = malloc((ni + 1) * sizeof *kcl), kmap[256];
    double *Pc = malloc((ni * REFINE_MAX_CLUSTERS + 1) * sizeof *Pc), *cat = NULL;
    int rc = kcl && Pc ? PS_OK : ps_fail(&r->err[i], PS_EFAIL, "out of memory");
    if (rc == PS_OK && r->sum) { /* the other shapes' label means: the category's sums less this shape's */
        double *cnt = malloc((k + 1) * sizeof *cnt);
        if (!(cat = malloc((k * dim + 1) * sizeof *cat)) || !cnt)
            rc = ps_fail(&r->err[i], PS_EFAIL, "out of memory");
        if (rc == PS_OK) {
            memcpy(cat, r->sum, k * dim * sizeof *cat), memcpy(cnt, r->cnt, k * sizeof *cnt);
            for (size_t q = o; q < o + ni; q++) {
                cnt[r->jl0[q]] -= 1;
                for (size_t d = 0; d < dim; d++)
                    cat[r->jl0[q] * dim + d] -= j->x[q * dim + d];
            }
            for (size_t l = 0; l < k; l++)
                for (size_t d = 0; d < dim; d++)
                    cat[l * dim + d] = cnt[l] > 0 ? cat[l * dim + d] / cnt[l] : INFINITY;
        }
        free(cnt);
    }
    ps_dpc_params dp = *r->dp;
    dp.threads = 1; /* the shapes are the parallel work */
    ps_dpc own;
    memset(&own, 0, sizeof own);
    if (rc == PS_OK && (rc = ps_dpc_compute(j->x + o * dim, ni, dim, &dp, &own, &r->err[i])) == PS_OK) {
        r->prev[i] = refine_shape(&own, &r->sh[i], &r->pr[i], k, r->grid, r->lab + o, cat, kcl, kmap, &kc, &r->moves[i]);
        if (kc && (rc = ps_dpc_soft(&own, j->x + o * dim, kcl, kc, Pc, &r->err[i])) == PS_OK)
            ps_dpc_fold(Pc, ni, kc, kmap, k, r->P + o * k);
        ps_dpc_free(&own);
    }
    free(kcl), free(Pc), free(cat);
    return rc;
}

static void refine_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const refine_job *r = ctx;
    for (size_t i = b; i < e; i++)
        r->rc[i] = refine_one(r, i);
}

int bench_user_refine(const ps_prepared *sh, const ps_joint *j, ps_patch_rand *pr, const ps_dpc_params *dp, size_t k,
                      int grid, int means, int nt, int threads, uint32_t *lab, double *P, double *preview, int *moves,
                      ps_error *err)
{
    int rc = PS_OK;
    /* the category's label means over the joint labels (each shape's own patches left out) */
    double *sum = means ? calloc(k * j->dim + 1, sizeof *sum) : NULL;
    double *cnt = means ? calloc(k + 1, sizeof *cnt) : NULL;
    uint32_t *jl0 = malloc((j->n + 1) * sizeof *jl0);
    refine_job rj = {sh, j, pr, dp, k, grid, jl0, sum, cnt, lab, P, NULL, NULL, NULL, NULL};
    rj.prev = calloc((size_t)nt, sizeof *rj.prev), rj.moves = calloc((size_t)nt, sizeof *rj.moves);
    rj.rc = calloc((size_t)nt, sizeof *rj.rc), rj.err = calloc((size_t)nt, sizeof *rj.err);
    if (!jl0 || !rj.prev || !rj.moves || !rj.rc || !rj.err || (means && (!sum || !cnt)))
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    if (rc == PS_OK) {
        memcpy(jl0, lab, j->n * sizeof *lab);
        for (size_t q = 0; sum && q < j->n; q++) {
            cnt[lab[q]] += 1;
            for (size_t dd = 0; dd < j->dim; dd++)
                sum[lab[q] * j->dim + dd] += j->x[q * j->dim + dd];
        }
        ps_parallel_for(threads, (size_t)nt, 1, refine_range, &rj);
    }
    double prev = 0;
    for (int i = 0; rc == PS_OK && i < nt; i++) { /* in shape order: the same for any thread count */
        if (rj.rc[i]) {
            rc = rj.rc[i], *err = rj.err[i];
            break;
        }
        prev += rj.prev[i] / nt, *moves += rj.moves[i];
    }
    free(sum), free(cnt), free(jl0), free(rj.prev), free(rj.moves), free(rj.rc), free(rj.err);
    if (rc == PS_OK)
        *preview = prev;
    return rc;
}
