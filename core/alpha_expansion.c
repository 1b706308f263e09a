/* alpha_expansion.c — the move graph of Kolmogorov and Zabih (2004): node on the sink side = take alpha.
 * A move is kept only if it lowers the exactly recomputed energy, so floating-point ties cannot cycle. */
#include "alpha_expansion.h"
#include "maxflow.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double ps_mrf_energy(const ps_mrf *m, const uint32_t *l)
{
    double e = 0;
    for (size_t p = 0; p < m->n; p++)
        e += m->unary[p * m->k + l[p]];
    for (size_t i = 0; i < m->ne; i++)
        if (l[m->edge[2 * i]] != l[m->edge[2 * i + 1]])
            e += m->w[i];
    return e;
}

/* cost e0 when node p keeps its label (source side), e1 when it takes alpha (sink side) */
static void unary(ps_maxflow *g, size_t p, double e0, double e1)
{
    /* the cut pays the source arc when p ends on the sink side, the sink arc otherwise */
    ps_maxflow_add_tweights(g, p, e1, e0);
}

static int expand(const ps_mrf *m, uint32_t *l, uint32_t alpha, uint32_t *trial)
{
    ps_maxflow *g = ps_maxflow_new(m->n, m->ne);
    if (!g)
        return -1;
    for (size_t p = 0; p < m->n; p++) {
        double keep = m->unary[p * m->k + l[p]], take = m->unary[p * m->k + alpha];
        if (l[p] == alpha)
            take = keep;
        unary(g, p, keep, take);
    }
    for (size_t i = 0; i < m->ne; i++) {
        uint32_t p = m->edge[2 * i], q = m->edge[2 * i + 1];
        double w = m->w[i];
        /* E(x_p, x_q) with x = 1 taking alpha: A = E(0,0), B = E(0,1), C = E(1,0), D = E(1,1) = 0 */
        double A = l[p] != l[q] ? w : 0, B = l[p] != alpha ? w : 0, C = alpha != l[q] ? w : 0;
        /* E = A + (C - A) x_p + (0 - C) x_q + (B + C - A) (1 - x_p) x_q */
        if (C - A > 0)
            unary(g, p, 0, C - A);
        else
            unary(g, p, A - C, 0);
        unary(g, q, C, 0); /* (0 - C) x_q  ==  C (1 - x_q) - C */
        double pq = B + C - A;
        if (pq > 0 && ps_maxflow_add_edge(g, p, q, pq, 0) != 0) {
            ps_maxflow_free(g);
            return -1;
        }
    }
    if (ps_maxflow_solve(g) < 0) {
        ps_maxflow_free(g);
        return -1;
    }
    for (size_t p = 0; p < m->n; p++)
        trial[p] = ps_maxflow_is_sink(g, p) ? alpha : l[p];
    ps_maxflow_free(g);
    return 0;
}

int ps_alpha_expansion(const ps_mrf *m, uint32_t *labels, int max_sweeps, double *energy, ps_error *err)
{
    uint32_t *trial = malloc((m->n + 1) * sizeof *trial);
    if (!trial)
        return ps_fail(err, PS_EFAIL, "out of memory for alpha-expansion");
    /* when = the expansion's number in the run: an expansion of alpha rejected after the last accepted move
     * would see the same labels again and be rejected again, so it is skipped (the result is unchanged) */
    long *when = malloc((m->k + 1) * sizeof *when), seq = 0, changed = -1;
    if (!when) {
        free(trial);
        return ps_fail(err, PS_EFAIL, "out of memory for alpha-expansion");
    }
    for (size_t a = 0; a < m->k; a++)
        when[a] = -1;
    double e = ps_mrf_energy(m, labels);
    int rc = PS_OK;
    for (int s = 0; s < max_sweeps; s++) {
        double start = e;
        for (uint32_t a = 0; a < m->k; a++, seq++) {
            if (when[a] > changed)
                continue;
            when[a] = seq;
            if (expand(m, labels, a, trial) != 0) {
                rc = ps_fail(err, PS_EFAIL, "out of memory in a graph cut of %zu nodes", m->n);
                goto done;
            }
            double et = ps_mrf_energy(m, trial);
            if (et < e) {
                e = et, changed = seq;
                memcpy(labels, trial, m->n * sizeof *labels);
            }
        }
        if (start - e <= 1e-9 * fabs(start))
            break;
    }
done:
    free(trial), free(when);
    if (energy)
        *energy = e;
    return rc;
}
