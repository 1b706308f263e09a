/* tune_cleanup.c — one patch-level segmentation per shape and price, a face level per candidate, then only
 * the cheap steps: the label joins are scored from segment tables, the grid by clean-ups of the kept
 * segmentations, so the whole costs ns patch cuts and ns * candidates face cuts, not ns times the grid. Shapes run in parallel; each writes its own row of scores, summed
 * in shape order afterwards, so the choice is the same for any thread count. */
#include "tune_cleanup.h"
#include "label_join.h"
#include "metrics.h"
#include "merge_flat.h"
#include "merge_small.h"
#include "parallel.h"
#include "split_creases.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double share[] = PS_CLEANUP_SHARES, flat_deg[] = PS_CLEANUP_FLAT_DEG, split_deg[] = PS_CLEANUP_SPLIT_DEG,
                    face_gammas[] = PS_CLEANUP_FACE_GAMMA, seg_prices[] = PS_CLEANUP_SEG_PRICE;
enum {
    NS = sizeof share / sizeof share[0],
    NF = sizeof flat_deg / sizeof flat_deg[0] * (sizeof split_deg / sizeof split_deg[0]), /* flat x split pairs */
    NSPLIT = sizeof split_deg / sizeof split_deg[0],
    NG_MAX = sizeof face_gammas / sizeof face_gammas[0] * (sizeof seg_prices / sizeof seg_prices[0])
};

typedef struct job {
    const ps_model *raw_m;     /* the model with no clean-up and no joins */
    const ps_model *const *by; /* NULL, or per shape the model whose networks segment it */
    const ps_seg_params *keep; /* its parameters as trained */
    const ps_prepared *sh;
    const uint32_t *const *ref;
    size_t ns, ng;
    const double *gam, *price; /* ng candidates: face-level smoothness and segment price, price-major */
    uint32_t **raw;    /* ng * ns: each shape's segmentation by raw_m at each candidate, then with its joins */
    uint32_t **map;    /* ng: the joins kept at each candidate (label -> label), NULL for none */
    double *sc;        /* ns rows of ng * NS * NF */
    double *pc;        /* the same: pieces each choice leaves */
    int *rc;           /* ns */
    ps_error *err;
} job;

static int segment_one(const job *j, size_t i)
{
    const ps_prepared *s = &j->sh[i];
    size_t nt = s->shape.mesh.nt, k = j->raw_m->k;
    ps_model rm = *j->raw_m; /* a shallow copy: with shape i's networks when they are another model's */
    if (j->by && j->by[i])
        memcpy(rm.mlp, j->by[i]->mlp, sizeof rm.mlp), rm.params.nets = j->by[i]->params.nets;
    uint32_t *pl = malloc((s->pg.np + 1) * sizeof *pl);
    /* the patch level and the network's face predictions do not depend on the candidate: made once */
    double *pred = j->ng > 1 ? malloc((nt * k + 1) * sizeof *pred) : NULL;
    unsigned char *have = j->ng > 1 ? calloc(nt + 1, 1) : NULL;
    int rc = pl && (j->ng < 2 || (pred && have)) ? PS_OK : ps_fail(&j->err[i], PS_EFAIL, "out of memory");
    for (size_t g = 0; rc == PS_OK && g < j->ng; g++) {
        ps_model q = rm;
        q.params.face_gamma = j->gam[g], q.params.seg_price = j->price[g];
        if (g == 0 || j->price[g] != j->price[g - 1]) /* the patch level, once a price */
            rc = ps_segment_patches(&q, s, NULL, NULL, pl, &j->err[i]);
        if (rc == PS_OK)
            rc = ps_segment_faces_cached(&q, s, pl, pred, have, j->raw[g * j->ns + i], NULL, &j->err[i]);
    }
    free(pl), free(pred), free(have);
    return rc;
}

static void segment_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const job *j = ctx;
    for (size_t i = b; i < e; i++)
        j->rc[i] = segment_one(j, i);
}

static double pairs(double x) { return x * (x - 1) / 2; }

/* One shape's reference segments against the segments of a labelling, as cells (segment, reference
 * segment, faces), grouped by segment; the Rand index of any merge of the segments then costs the cells,
 * not the faces. Counts are whole numbers, exact in a double, so the index is bit for bit the one
 * ps_rand_index computes on the merged labelling's faces. */
typedef struct cells {
    size_t nr, ncell;
    double sb, npairs; /* the reference's pairs, all pairs of faces */
    uint32_t *start;   /* ns + 1: segment k's cells */
    uint32_t *ref;     /* ncell */
    double *cnt;       /* ncell */
    double *size;      /* ns: faces */
    double *tmp;       /* nr: scratch, all 0 between uses */
    uint32_t *seen;    /* nr: scratch */
    uint32_t *order, *gstart; /* ns, ns + 1: scratch for grouping segments by piece */
    double *gsize;     /* ns: scratch */
} cells;

static void cells_free(cells *c)
{
    free(c->start), free(c->ref), free(c->cnt), free(c->size), free(c->tmp), free(c->seen), free(c->order);
    free(c->gstart), free(c->gsize);
    memset(c, 0, sizeof *c);
}

/* rs: reference segments 0..nr-1 per face */
static int cells_build(const ps_seg_graph *g, const uint32_t *rs, size_t nr, cells *c)
{
    size_t nf = g->nf, ns = g->ns;
    memset(c, 0, sizeof *c);
    c->nr = nr;
    c->start = calloc(ns + 2, sizeof *c->start), c->size = calloc(ns + 1, sizeof *c->size);
    c->tmp = calloc(nr + 1, sizeof *c->tmp), c->seen = malloc((nr + 1) * sizeof *c->seen);
    c->order = malloc((ns + 1) * sizeof *c->order), c->gstart = malloc((ns + 2) * sizeof *c->gstart);
    c->gsize = calloc(ns + 1, sizeof *c->gsize);
    uint32_t *byseg = malloc((nf + 1) * sizeof *byseg), *pos = calloc(ns + 1, sizeof *pos);
    double *rsz = calloc(nr + 1, sizeof *rsz);
    c->ref = malloc((nf + 1) * sizeof *c->ref), c->cnt = malloc((nf + 1) * sizeof *c->cnt);
    int ok = c->start && c->size && c->tmp && c->seen && c->order && c->gstart && c->gsize && byseg && pos && rsz &&
             c->ref && c->cnt;
    if (ok) {
        for (size_t f = 0; f < nf; f++)
            c->size[g->seg[f]] += 1, rsz[rs[f]] += 1;
        /* faces bucketed by segment (counting sort) */
        size_t acc = 0;
        for (size_t k = 0; k < ns; k++)
            pos[k] = (uint32_t)acc, acc += (size_t)c->size[k];
        for (size_t f = 0; f < nf; f++)
            byseg[pos[g->seg[f]]++] = (uint32_t)f;
        size_t b = 0;
        for (size_t k = 0; k < ns; k++) {
            c->start[k] = (uint32_t)c->ncell;
            size_t nseen = 0, e = b + (size_t)c->size[k];
            for (; b < e; b++) {
                uint32_t r = rs[byseg[b]];
                if (c->tmp[r] == 0)
                    c->seen[nseen++] = r;
                c->tmp[r] += 1;
            }
            for (size_t q = 0; q < nseen; q++) {
                c->ref[c->ncell] = c->seen[q], c->cnt[c->ncell++] = c->tmp[c->seen[q]];
                c->tmp[c->seen[q]] = 0;
            }
        }
        c->start[ns] = (uint32_t)c->ncell;
        for (size_t r = 0; r < nr; r++)
            c->sb += pairs(rsz[r]);
        c->npairs = pairs((double)nf);
    }
    free(byseg), free(pos), free(rsz);
    if (!ok)
        cells_free(c);
    return ok ? 0 : -1;
}

/* The Rand index (1 - RI) between the reference and the pieces root[] makes of the segments */
static double cells_rand_index(const cells *c, size_t ns, const uint32_t *root)
{
    if (c->npairs <= 0)
        return NAN;
    for (size_t k = 0; k <= ns; k++)
        c->gstart[k] = 0;
    for (size_t k = 0; k < ns; k++)
        c->gstart[root[k] + 1]++, c->gsize[root[k]] += c->size[k];
    for (size_t k = 0; k < ns; k++)
        c->gstart[k + 1] += c->gstart[k];
    for (size_t k = 0; k < ns; k++) /* segments in piece order; each piece's start moves to its end */
        c->order[c->gstart[root[k]]++] = (uint32_t)k;
    double sa = 0, sab = 0;
    size_t b = 0;
    for (size_t p = 0; p < ns; p++) {
        size_t e = c->gstart[p]; /* after the fill, gstart[p] is piece p's end */
        if (e == b)
            continue;
        sa += pairs(c->gsize[p]);
        c->gsize[p] = 0;
        size_t nseen = 0;
        for (; b < e; b++) {
            uint32_t k = c->order[b];
            for (uint32_t q = c->start[k]; q < c->start[k + 1]; q++) {
                uint32_t r = c->ref[q];
                if (c->tmp[r] == 0)
                    c->seen[nseen++] = r;
                c->tmp[r] += c->cnt[q];
            }
        }
        for (size_t q = 0; q < nseen; q++)
            sab += pairs(c->tmp[c->seen[q]]), c->tmp[c->seen[q]] = 0;
    }
    return (sa + c->sb - 2 * sab) / c->npairs;
}

static int grid_one(const job *j, size_t i)
{
    const ps_prepared *s = &j->sh[i];
    size_t nf = s->shape.mesh.nf;
    uint32_t *split = malloc((nf + 1) * sizeof *split), *flat = malloc((nf + 1) * sizeof *flat);
    uint32_t *psplit = malloc((nf + 1) * sizeof *psplit), *pflat = malloc((nf + 1) * sizeof *pflat);
    uint32_t *rs = malloc((nf + 1) * sizeof *rs), *root = NULL;
    int rc = split && flat && psplit && pflat && rs ? PS_OK : ps_fail(&j->err[i], PS_EFAIL, "out of memory");
    size_t nr = rc == PS_OK ? ps_segments_from_labels(&s->shape, j->ref[i], rs) : 0;
    for (size_t g = 0; rc == PS_OK && g < j->ng; g++) {
        uint32_t *raw = j->raw[g * j->ns + i];
        if (j->map[g])
            for (size_t f = 0; f < nf; f++)
                raw[f] = j->map[g][raw[f]];
        /* ps_finish_labels step by step (split, flat merge, small merge), each step once per choice of the
         * steps before it: the same labels as calling it for every combination, at a fraction of the cost.
         * The small merges of one flat-merged labelling share its segment graph and its table against the
         * reference and run as one merge through the rising thresholds, so each costs the segments, not
         * the faces. */
        double *row = j->sc + (i * j->ng + g) * NS * NF, *prow = j->pc + (i * j->ng + g) * NS * NF;
        for (int c = 0; rc == PS_OK && c < NSPLIT; c++) {
            memcpy(split, raw, nf * sizeof *split);
            if (split_deg[c] > 0 && (rc = ps_split_creases(&s->shape, split, split_deg[c] * M_PI / 180, NULL, &j->err[i])))
                break;
            /* a step whose labels equal the previous choice's scores as that one did: copied, not redone */
            if (c > 0 && memcmp(split, psplit, nf * sizeof *split) == 0) {
                for (int b = 0; b < NF / NSPLIT; b++)
                    for (int a = 0; a < NS; a++)
                        row[a * NF + b * NSPLIT + c] = row[a * NF + b * NSPLIT + c - 1],
                        prow[a * NF + b * NSPLIT + c] = prow[a * NF + b * NSPLIT + c - 1];
                continue;
            }
            memcpy(psplit, split, nf * sizeof *split);
            for (int b = 0; rc == PS_OK && b < NF / NSPLIT; b++) {
                memcpy(flat, split, nf * sizeof *flat);
                if (flat_deg[b] > 0 && (rc = ps_merge_flat_borders(&s->shape, flat, flat_deg[b] * M_PI / 180, &j->err[i])))
                    break;
                if (b > 0 && memcmp(flat, pflat, nf * sizeof *flat) == 0) {
                    for (int a = 0; a < NS; a++)
                        row[a * NF + b * NSPLIT + c] = row[a * NF + (b - 1) * NSPLIT + c],
                        prow[a * NF + b * NSPLIT + c] = prow[a * NF + (b - 1) * NSPLIT + c];
                    continue;
                }
                memcpy(pflat, flat, nf * sizeof *flat);
                ps_seg_graph sg;
                cells tab;
                if ((rc = ps_seg_graph_build(&s->shape, flat, &sg, &j->err[i])))
                    break;
                uint32_t *r2 = realloc(root, (NS * sg.ns + 1) * sizeof *root);
                root = r2 ? r2 : root;
                if (!r2 || cells_build(&sg, rs, nr, &tab)) {
                    ps_seg_graph_free(&sg);
                    rc = ps_fail(&j->err[i], PS_EFAIL, "out of memory");
                    break;
                }
                rc = ps_seg_graph_merge_levels(&sg, share, NS, s->shape.geom.total_area, root, NULL, &j->err[i]);
                for (int a = 0; rc == PS_OK && a < NS; a++) {
                    const uint32_t *ra = root + (size_t)a * sg.ns;
                    size_t np = 0;
                    for (size_t k = 0; k < sg.ns; k++)
                        np += ra[k] == k;
                    row[a * NF + b * NSPLIT + c] = cells_rand_index(&tab, sg.ns, ra);
                    prow[a * NF + b * NSPLIT + c] = (double)np;
                }
                cells_free(&tab);
                ps_seg_graph_free(&sg);
            }
        }
    }
    free(split), free(flat), free(psplit), free(pflat), free(rs), free(root);
    return rc;
}

static void grid_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    const job *j = ctx;
    for (size_t i = b; i < e; i++)
        j->rc[i] = grid_one(j, i);
}

int ps_tune_cleanup(ps_model *m, const ps_prepared *sh, size_t ns, const uint32_t *const *ref, int what,
                    double *score, ps_error *err)
{
    return ps_tune_cleanup_by(m, NULL, sh, ns, ref, what, score, err);
}

int ps_tune_cleanup_by(ps_model *m, const ps_model *const *by, const ps_prepared *sh, size_t ns,
                       const uint32_t *const *ref, int what, double *score, ps_error *err)
{
    return ps_tune_cleanup_tol(m, by, sh, ns, ref, what, PS_CLEANUP_TOLERANCE, score, err);
}

int ps_tune_cleanup_tol(ps_model *m, const ps_model *const *by, const ps_prepared *sh, size_t ns,
                        const uint32_t *const *ref, int what, double tolerance, double *score, ps_error *err)
{
    if (ns == 0)
        return ps_fail(err, PS_EUSAGE, "no shapes to tune the clean-up on");
    for (size_t i = 0; by && i < ns; i++)
        if (by[i] && by[i]->k != m->k)
            return ps_fail(err, PS_EUSAGE, "shape %zu's model has %u labels, the tuned one %u", i, by[i]->k, m->k);
    double gam[NG_MAX], price[NG_MAX];
    size_t ng = 0, npr = what & PS_TUNE_SEG_PRICE ? sizeof seg_prices / sizeof seg_prices[0] : 1;
    size_t nga = what & PS_TUNE_FACE_GAMMA ? sizeof face_gammas / sizeof face_gammas[0] : 1;
    for (size_t a = 0; a < npr; a++)
        for (size_t g = 0; g < nga; g++, ng++) {
            price[ng] = what & PS_TUNE_SEG_PRICE ? seg_prices[a] : m->params.seg_price;
            gam[ng] = what & PS_TUNE_FACE_GAMMA ? face_gammas[g] : m->params.face_gamma;
        }
    double *sc = calloc(ns * ng * NS * NF, sizeof *sc), *pc = calloc(ns * ng * NS * NF, sizeof *pc);
    int *rcs = calloc(ns, sizeof *rcs);
    ps_error *errs = calloc(ns, sizeof *errs);
    uint32_t **raw = calloc(ns * ng, sizeof *raw), *map[NG_MAX] = {NULL};
    const ps_shape **shp = malloc(ns * sizeof *shp);
    /* the largest shapes first, so none is left to one worker at the end */
    size_t *order = malloc((ns + 1) * sizeof *order);
    double *size = malloc((ns + 1) * sizeof *size);
    int rc = sc && pc && rcs && errs && raw && shp && order && size ? PS_OK : PS_EFAIL;
    for (size_t i = 0; rc == PS_OK && i < ns; i++)
        size[i] = (double)sh[i].shape.mesh.nt;
    if (rc == PS_OK && ps_heaviest_first(size, ns, order))
        rc = PS_EFAIL;
    for (size_t i = 0; rc == PS_OK && i < ns * ng; i++)
        if (!(raw[i] = malloc((sh[i % ns].shape.mesh.nf + 1) * sizeof **raw)))
            rc = PS_EFAIL;
    for (size_t g = 0; rc == PS_OK && (what & PS_TUNE_JOINS) && g < ng; g++)
        if (!(map[g] = malloc(((size_t)m->k + 1) * sizeof **map)))
            rc = PS_EFAIL;
    if (rc != PS_OK)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    ps_model raw_m = *m; /* a shallow copy: the network is only read */
    raw_m.params.min_segment = 0, raw_m.params.merge_flat = 0, raw_m.params.split_crease = 0;
    raw_m.join = what & PS_TUNE_JOINS ? NULL : m->join; /* joins are chosen afresh, or the model's kept */
    job j = {&raw_m, by, &m->params, sh, ref, ns, ng, gam, price, raw, map, sc, pc, rcs, errs};
    if (rc == PS_OK) {
        ps_parallel_for_order(m->params.threads, ns, order, segment_range, &j);
        rc = ps_first_error(j.rc, j.err, ns, err);
    }
    for (size_t g = 0; rc == PS_OK && (what & PS_TUNE_JOINS) && g < ng; g++) {
        for (size_t i = 0; i < ns; i++)
            shp[i] = &sh[i].shape;
        rc = ps_label_join(shp, (const uint32_t *const *)(raw + g * ns), ref, ns, m->k, map[g], NULL, err);
    }
    if (rc == PS_OK) {
        ps_parallel_for_order(m->params.threads, ns, order, grid_range, &j);
        rc = ps_first_error(j.rc, j.err, ns, err);
    }
    if (rc == PS_OK) {
        size_t nc = ng * NS * NF, best = 0;
        double *total = calloc(2 * nc, sizeof *total), *pieces = total ? total + nc : NULL;
        if (!total)
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        for (size_t i = 0; total && i < ns; i++) /* in shape order: the same sums for any thread count */
            for (size_t c = 0; c < nc; c++)
                total[c] += sc[i * nc + c] / (double)ns, pieces[c] += pc[i * nc + c] / (double)ns;
        for (size_t c = 1; total && c < nc; c++)
            if (total[c] < total[best])
                best = c;
        /* 1 - RI barely sees a crumb, a user does: the best choice's price, flat merge and split (which
         * decide what parts there are) under the other shares and face-level smoothnesses (which only
         * merge small pieces or straighten borders), the one within the tolerance that leaves the fewest
         * pieces */
        size_t pick = best;
        for (size_t c = 0; total && c < nc; c++) {
            int same_parts = price[c / (NS * NF)] == price[best / (NS * NF)] && c % NF == best % NF;
            if (same_parts && total[c] <= total[best] + tolerance &&
                (pieces[c] < pieces[pick] || (pieces[c] == pieces[pick] && total[c] < total[pick])))
                pick = c;
        }
        best = pick;
        if (total) {
            size_t g = best / (NS * NF), ab = best % (NS * NF);
            m->params.face_gamma = gam[g], m->params.seg_price = price[g];
            m->params.min_segment = share[ab / NF], m->params.merge_flat = flat_deg[ab % NF / NSPLIT] * M_PI / 180;
            m->params.split_crease = split_deg[ab % NF % NSPLIT] * M_PI / 180;
            if (score)
                *score = total[best];
            if (what & PS_TUNE_JOINS) { /* the model keeps its joins only when there are some */
                size_t moved = 0;
                for (uint32_t l = 0; l < m->k; l++)
                    moved += map[g][l] != l;
                free(m->join);
                m->join = NULL;
                if (moved)
                    m->join = map[g], map[g] = NULL;
            }
        }
        free(total);
    }
    for (size_t i = 0; raw && i < ns * ng; i++)
        free(raw[i]);
    for (size_t g = 0; g < NG_MAX; g++)
        free(map[g]);
    free(sc), free(pc), free(rcs), free(errs), free(raw), free(shp), free(order), free(size);
    return rc;
}
