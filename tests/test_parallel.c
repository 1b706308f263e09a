/* test_parallel.c — the parallel loop hands out every item exactly once, in the order asked for (seen on
 * one thread), and the heaviest-first order sorts by weight with ties to the lower index. */
#include "testlib.h"

#include <string.h>

#include "../core/parallel.h"

typedef struct visit {
    int count[64];          /* each item's own slot: written by the one worker that runs it */
    int record;             /* on one thread only: the order items ran in */
    size_t seq[64], nseq;
} visit;

static void touch(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    visit *v = ctx;
    for (size_t i = b; i < e; i++) {
        v->count[i]++;
        if (v->record && v->nseq < 64)
            v->seq[v->nseq++] = i;
    }
}

static void heaviest_first(void)
{
    double w[5] = {3, 1, 3, 5, 0};
    size_t order[5], want[5] = {3, 0, 2, 1, 4};
    CHECK(ps_heaviest_first(w, 5, order) == 0);
    CHECK(memcmp(order, want, sizeof want) == 0);
}

static void ordered_loop(void)
{
    double w[50];
    size_t order[50];
    for (int i = 0; i < 50; i++)
        w[i] = (double)((i * 37) % 11);
    CHECK(ps_heaviest_first(w, 50, order) == 0);
    for (int t = 1; t <= 4; t++) {
        visit v;
        memset(&v, 0, sizeof v);
        v.record = t == 1;
        ps_parallel_for_order(t, 50, order, touch, &v);
        int once = 1;
        for (int i = 0; i < 50; i++)
            once &= v.count[i] == 1;
        CHECK(once);
        if (t == 1)
            CHECK(v.nseq == 50 && memcmp(v.seq, order, sizeof order) == 0);
    }
}

int main(void)
{
    RUN(heaviest_first);
    RUN(ordered_loop);
    TEST_END();
}
