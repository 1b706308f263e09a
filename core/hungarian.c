/* hungarian.c — the shortest-augmenting-path form with potentials (Jonker-Volgenant style) on a square
 * cost matrix padded with zeros, costs = max weight - weight. */
#include "hungarian.h"

#include <math.h>
#include <stdlib.h>

/* A weight as the search sees it: within +-1e100, so costs and potentials stay finite, and one that is not
 * finite as the lowest (a NaN would stall the search: no column ever compares smaller). */
static double weight(double x, double lowest)
{
    return isfinite(x) ? fmin(fmax(x, -1e100), 1e100) : lowest;
}

double ps_hungarian_max(const double *w, size_t rows, size_t cols, long *match)
{
    size_t n = rows > cols ? rows : cols;
    double wmax = 0, wmin = 0;
    for (size_t i = 0; i < rows * cols; i++)
        if (isfinite(w[i]))
            wmax = fmax(wmax, weight(w[i], 0)), wmin = fmin(wmin, weight(w[i], 0));
    /* 1-based arrays as in the classic formulation */
    double *u = calloc(n + 1, sizeof *u), *v = calloc(n + 1, sizeof *v), *minv = malloc((n + 1) * sizeof *minv);
    size_t *p = calloc(n + 1, sizeof *p), *way = calloc(n + 1, sizeof *way);
    unsigned char *used = malloc(n + 1);
    if (!u || !v || !minv || !p || !way || !used) {
        free(u), free(v), free(minv), free(p), free(way), free(used);
        return -1;
    }
#define COST(i, j) ((i) <= rows && (j) <= cols ? wmax - weight(w[((i)-1) * cols + ((j)-1)], wmin) : wmax)
    for (size_t i = 1; i <= n; i++) {
        p[0] = i;
        size_t j0 = 0;
        for (size_t j = 0; j <= n; j++)
            minv[j] = INFINITY, used[j] = 0;
        do {
            used[j0] = 1;
            size_t i0 = p[j0], j1 = 0;
            double delta = INFINITY;
            for (size_t j = 1; j <= n; j++) {
                if (used[j])
                    continue;
                double cur = COST(i0, j) - u[i0] - v[j];
                if (cur < minv[j])
                    minv[j] = cur, way[j] = j0;
                if (minv[j] < delta)
                    delta = minv[j], j1 = j;
            }
            for (size_t j = 0; j <= n; j++) {
                if (used[j])
                    u[p[j]] += delta, v[j] -= delta;
                else
                    minv[j] -= delta;
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {
            size_t j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0);
    }
#undef COST
    double total = 0;
    for (size_t r = 0; r < rows; r++)
        match[r] = -1;
    for (size_t j = 1; j <= n; j++) {
        size_t i = p[j];
        if (i >= 1 && i <= rows && j <= cols) {
            match[i - 1] = (long)(j - 1);
            total += w[(i - 1) * cols + (j - 1)];
        }
    }
    free(u), free(v), free(minv), free(p), free(way), free(used);
    return total;
}
