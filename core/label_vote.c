/* label_vote.c — a dense kc x k table of weights: both counts are at most a few hundred. */
#include "label_vote.h"

#include <stdlib.h>

int ps_label_vote(const uint32_t *cluster, const uint32_t *ref, const double *weight, size_t n, size_t kc, size_t k,
                  uint32_t *map, ps_error *err)
{
    if (k == 0)
        return ps_fail(err, PS_EUSAGE, "no reference labels to vote for");
    double *v = calloc(kc * k + 1, sizeof *v);
    if (!v)
        return ps_fail(err, PS_EFAIL, "out of memory");
    for (size_t i = 0; i < n; i++) {
        if (cluster[i] >= kc || ref[i] >= k) {
            free(v);
            return ps_fail(err, PS_EUSAGE, "item %zu: cluster %u or label %u out of range (%zu, %zu)", i, cluster[i],
                           ref[i], kc, k);
        }
        v[(size_t)cluster[i] * k + ref[i]] += weight ? weight[i] : 1.0;
    }
    for (size_t c = 0; c < kc; c++) {
        uint32_t m = 0;
        for (uint32_t l = 1; l < k; l++)
            if (v[c * k + l] > v[c * k + m])
                m = l;
        map[c] = m;
    }
    free(v);
    return PS_OK;
}
