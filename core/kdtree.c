/* kdtree.c — see kdtree.h. Built with an explicit stack (children are laid out in pairs), queried
 * depth-first, the nearer child first, a far child skipped when its splitting plane is already farther
 * than the best distance found. */
#include "kdtree.h"
#include "dist2.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { LEAF = 8, MAX_DEPTH = 64 };

static double coord(const ps_kdtree *t, uint32_t i, size_t ax) { return t->x[(size_t)i * t->dim + ax]; }

/* Quickselect with a three-way partition (duplicates are common: patches of flat regions share features):
 * idx[lo..hi) reordered so that idx[m] holds the m-th smallest coordinate ax, those before it <= it and
 * those after >= it. */
static void select_nth(const ps_kdtree *t, uint32_t *idx, size_t lo, size_t hi, size_t m, size_t ax)
{
    while (hi - lo > 1) {
        double a = coord(t, idx[lo], ax), b = coord(t, idx[lo + (hi - lo) / 2], ax), c = coord(t, idx[hi - 1], ax);
        double piv = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b)); /* median of 3 */
        size_t lt = lo, i = lo, gt = hi; /* [lo, lt) < piv, [lt, i) == piv, [gt, hi) > piv */
        while (i < gt) {
            double v = coord(t, idx[i], ax);
            uint32_t s = idx[i];
            if (v < piv)
                idx[i++] = idx[lt], idx[lt++] = s;
            else if (v > piv)
                idx[i] = idx[--gt], idx[gt] = s;
            else
                i++;
        }
        if (m < lt)
            hi = lt;
        else if (m >= gt)
            lo = gt;
        else
            return;
    }
}

int ps_kdtree_build(ps_kdtree *t, const double *x, size_t dim, const uint32_t *idx, size_t n)
{
    memset(t, 0, sizeof *t);
    t->x = x, t->dim = dim, t->n = n;
    size_t cap = n + 2; /* every split leaves at least LEAF / 2 points a child: fewer than n / 2 nodes */
    t->idx = malloc((n + 1) * sizeof *t->idx), t->node = malloc(cap * sizeof *t->node);
    if (!t->idx || !t->node || n >= UINT32_MAX) {
        ps_kdtree_free(t);
        return -1;
    }
    if (n)
        memcpy(t->idx, idx, n * sizeof *idx);
    t->node[0] = (ps_kdnode){0, (uint32_t)n, 0, 0, 0};
    t->nnode = 1;
    uint32_t stack[MAX_DEPTH * 2];
    size_t sp = 0;
    stack[sp++] = 0;
    while (sp) {
        ps_kdnode *nd = &t->node[stack[--sp]];
        uint32_t begin = nd->begin, end = nd->end;
        if (end - begin <= LEAF)
            continue;
        size_t best = 0;
        double spread = -1;
        for (size_t a = 0; a < dim; a++) { /* the widest axis */
            double lo = INFINITY, hi = -INFINITY;
            for (uint32_t i = begin; i < end; i++) {
                double v = coord(t, t->idx[i], a);
                lo = v < lo ? v : lo, hi = v > hi ? v : hi;
            }
            if (hi - lo > spread)
                spread = hi - lo, best = a;
        }
        if (!(spread > 0)) /* every point at the same place: one leaf, whatever its size */
            continue;
        uint32_t mid = begin + (end - begin) / 2;
        select_nth(t, t->idx, begin, end, mid, best);
        nd->axis = (uint32_t)best, nd->split = coord(t, t->idx[mid], best);
        nd->left = (uint32_t)t->nnode;
        t->node[t->nnode++] = (ps_kdnode){begin, mid, 0, 0, 0};
        t->node[t->nnode++] = (ps_kdnode){mid, end, 0, 0, 0};
        stack[sp++] = nd->left, stack[sp++] = nd->left + 1; /* halving: depth at most log2 n */
    }
    return 0;
}

void ps_kdtree_free(ps_kdtree *t)
{
    free(t->idx), free(t->node);
    memset(t, 0, sizeof *t);
}

double ps_kdtree_nearest2(const ps_kdtree *t, const double *q, double best)
{
    if (!t->n)
        return best;
    struct {
        uint32_t node;
        double bound; /* a lower bound on the distance to any point under node */
    } stack[MAX_DEPTH * 2];
    size_t sp = 0;
    stack[sp].node = 0, stack[sp++].bound = 0;
    while (sp) {
        sp--;
        if (stack[sp].bound >= best) /* nothing under it can be nearer (equal does not change the minimum) */
            continue;
        const ps_kdnode *nd = &t->node[stack[sp].node];
        if (!nd->left) {
            for (uint32_t i = nd->begin; i < nd->end; i++) {
                double d = ps_dist2(q, t->x + (size_t)t->idx[i] * t->dim, t->dim);
                best = d < best ? d : best;
            }
            continue;
        }
        /* a point across the plane differs by at least |q - split| along the axis, and ps_dist2's sum of
         * non-negative terms, rounded, is never below one of them */
        double diff = q[nd->axis] - nd->split, pb = stack[sp].bound;
        uint32_t nearc = diff < 0 ? nd->left : nd->left + 1, farc = diff < 0 ? nd->left + 1 : nd->left;
        stack[sp].node = farc, stack[sp].bound = pb > diff * diff ? pb : diff * diff; /* popped after near */
        sp++;
        stack[sp].node = nearc, stack[sp].bound = pb;
        sp++;
    }
    return best;
}
