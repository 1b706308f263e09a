/* test_vote.c — the weighted-majority mapping of clusters onto reference labels: a hand-computed case,
 * ties to the lower label, invariance under permuting the reference labels (the map permutes alike) and
 * under scaling the weights, and errors for ids out of range. */
#include "testlib.h"

#include "../core/label_vote.h"

static void hand_case(void)
{
    /* cluster 0: label 1 weighs 3 against label 0's 2; cluster 1: label 2 alone; cluster 2: a 1-1 tie;
     * cluster 3: empty */
    uint32_t cl[] = {0, 0, 0, 1, 2, 2};
    uint32_t ref[] = {0, 1, 1, 2, 2, 1};
    double w[] = {2, 1.5, 1.5, 1, 1, 1};
    uint32_t map[4];
    ps_error e;
    CHECK_OK(ps_label_vote(cl, ref, w, 6, 4, 3, map, &e), &e);
    CHECK(map[0] == 1 && map[1] == 2 && map[2] == 1 && map[3] == 0);
    /* unweighted: cluster 0 now 2 votes for label 1 against 1 */
    CHECK_OK(ps_label_vote(cl, ref, NULL, 6, 4, 3, map, &e), &e);
    CHECK(map[0] == 1);
}

static void invariances(void)
{
    enum { N = 500, KC = 17, K = 6 };
    uint32_t cl[N], ref[N], pref[N], map[KC], pmap[KC], smap[KC];
    double w[N], sw[N];
    uint32_t perm[K] = {3, 5, 0, 1, 4, 2};
    uint64_t s = 99;
    for (int i = 0; i < N; i++) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        cl[i] = (uint32_t)((s >> 33) % KC);
        ref[i] = (cl[i] * 7 + (uint32_t)((s >> 40) % 3)) % K; /* clusters lean towards one label */
        w[i] = 0.25 + (double)((s >> 20) % 1000) / 1000.0;
        sw[i] = 8 * w[i]; /* a power of two: exact */
        pref[i] = perm[ref[i]];
    }
    ps_error e;
    CHECK_OK(ps_label_vote(cl, ref, w, N, KC, K, map, &e), &e);
    CHECK_OK(ps_label_vote(cl, pref, w, N, KC, K, pmap, &e), &e);
    CHECK_OK(ps_label_vote(cl, ref, sw, N, KC, K, smap, &e), &e);
    for (int c = 0; c < KC; c++) {
        CHECK(pmap[c] == perm[map[c]]);
        CHECK(smap[c] == map[c]);
    }
}

static void errors(void)
{
    uint32_t cl[] = {0, 3}, ref[] = {0, 1}, map[3];
    ps_error e;
    CHECK(ps_label_vote(cl, ref, NULL, 2, 3, 2, map, &e) == PS_EUSAGE);
    CHECK(ps_label_vote(cl, ref, NULL, 2, 4, 0, map, &e) == PS_EUSAGE);
}

int main(void)
{
    RUN(hand_case);
    RUN(invariances);
    RUN(errors);
    TEST_END();
}
