/* test_engine.c — the method end to end on generated creatures: training and segmentation are
 * deterministic (any thread count), predictions beat the trivial one-segment answer, the model file
 * round-trips and refuses truncated, corrupt, foreign and newer files; an ensemble predicts its members' mean; a training shape's face level keeps
 * its patch labels without smoothness and never raises the energy with it; the clean-up tuner recovers a
 * clean-up that produced its references exactly and leaves the network alone, keeps what a plain
 * recomputation of its grid keeps (the best mean, then the share and smoothness within a tolerance of it
 * that leave the fewest pieces), and likewise label joins and a face-level smoothness; cross-validation folds never see their own shapes, the tuner scores shapes
 * segmented by their folds exactly, and a model adopting the folds' networks predicts the ensemble's mean;
 * the folds' tuning as `train --tune-folds` runs it scores what it reports and no worse than no tuning. */
#include "testlib.h"

#include <math.h>
#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

#include "../core/demo/creature.h"
#include "../core/ensemble.h"
#include "../core/hash.h"
#include "../core/metrics.h"
#include "../core/model_io.h"
#include "../core/tune_folds.h"
#include "../core/vec3.h"

enum { NTRAIN = 4, NTEST = 2 };

static ps_prepared sh[NTRAIN + NTEST];
static uint32_t *gt[NTRAIN + NTEST];

static void prepare_all(void)
{
    ps_seg_params p;
    ps_seg_params_default(&p);
    p.patches = 300;
    ps_error e;
    for (int i = 0; i < NTRAIN + NTEST; i++) {
        ps_creature c;
        CHECK_OK(ps_creature_make(11, i, 6000, 1, &c, &e), &e);
        gt[i] = malloc(c.mesh.nt * sizeof **gt);
        memcpy(gt[i], c.segment, c.mesh.nt * sizeof **gt);
        CHECK_OK(ps_prepare_mesh(&c.mesh, &p, &sh[i], &e), &e);
        if (i == 0) { /* on two threads, the over-segmentation beside the descriptors: the same shape */
            ps_seg_params p2 = p;
            p2.threads = 2;
            ps_creature c2; /* the prepared shape took the first one's mesh */
            ps_prepared two;
            CHECK_OK(ps_creature_make(11, i, 6000, 1, &c2, &e), &e);
            CHECK_OK(ps_prepare_mesh(&c2.mesh, &p2, &two, &e), &e);
            size_t nt = sh[0].shape.mesh.nt;
            CHECK(nt > 0 && two.shape.mesh.nt == nt && two.pg.np == sh[0].pg.np && two.pg.np > 100);
            CHECK(memcmp(two.pg.patch, sh[0].pg.patch, nt * sizeof *two.pg.patch) == 0);
            CHECK(memcmp(two.tri_feat, sh[0].tri_feat, nt * ps_n_descriptors * sizeof *two.tri_feat) == 0);
            CHECK(memcmp(two.pg.feat, sh[0].pg.feat, two.pg.np * two.pg.dim * sizeof *two.pg.feat) == 0);
            ps_prepared_free(&two);
            ps_creature_free(&c2);
        }
        ps_creature_free(&c);
    }
}

/* train_nets with a progress function; *rc_out (when given) gets ps_train's result instead of a check */
static int train_with(int threads, int nets, ps_progress_fn fn, void *ctx, int *rc_out, ps_model *m, uint32_t **labels_out)
{
    ps_seg_params p;
    ps_seg_params_default(&p);
    p.nets = nets;
    p.patches = 300;
    p.mlp.epochs = 15;
    p.iters = 2;
    p.prior_weight = 2; /* not the default, so the model file's round trip is seen to carry it */
    p.threads = threads;
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    dp.threads = threads;
    ps_joint j;
    ps_error e;
    if (ps_joint_build(sh, NTRAIN, &dp, &j, &e)) {
        CHECK_OK(1, &e);
        return -1;
    }
    uint32_t *lab = malloc(j.n * sizeof *lab);
    double *P;
    size_t k;
    ps_selection sel = {PS_SELECT_AUTO, 0, 0, NULL, 0, 12};
    CHECK_OK(ps_joint_label(&j, &sel, lab, &P, &k, &e), &e);
    int rc = ps_train(sh, &j, lab, P, k, &p, fn, ctx, m, &e);
    if (rc_out)
        *rc_out = rc;
    else
        CHECK_OK(rc, &e);
    free(P);
    ps_joint_free(&j);
    *labels_out = lab;
    return 0;
}

static int train_nets(int threads, int nets, ps_model *m, uint32_t **labels_out)
{
    return train_with(threads, nets, NULL, NULL, NULL, m, labels_out);
}

typedef struct calls {
    atomic_int polls, iterations; /* polls come from worker threads */
    int cancel_at;                /* > 0: that poll and every later one cancel */
} calls;

static int count_calls(void *ctx, int iter, size_t changed)
{
    (void)changed;
    calls *c = ctx;
    if (iter >= 0) {
        atomic_fetch_add(&c->iterations, 1);
        return 0;
    }
    int n = atomic_fetch_add(&c->polls, 1) + 1;
    return c->cancel_at > 0 && n >= c->cancel_at;
}

static int train(int threads, ps_model *m, uint32_t **labels_out) { return train_nets(threads, 1, m, labels_out); }

static int same_net(const ps_mlp *a, const ps_mlp *b)
{
    return a->nw == b->nw && a->in == b->in && memcmp(a->w, b->w, a->nw * sizeof *a->w) == 0 &&
           memcmp(a->mu, b->mu, (size_t)a->in * sizeof *a->mu) == 0 && memcmp(a->sd, b->sd, (size_t)a->in * sizeof *a->sd) == 0;
}

/* An ensemble of three: the same members for one thread or two, members that differ from each other,
 * predictions that are the members' mean (rows summing to 1), and a model file that carries all three. */
static void ensemble(void)
{
    ps_error e0;
    ps_model a, b, one;
    uint32_t *la, *lb, *lo;
    if (train_nets(1, 3, &a, &la) || train_nets(2, 3, &b, &lb) || train_nets(1, 1, &one, &lo))
        return;
    for (int i = 0; i < 3; i++)
        CHECK(same_net(&a.mlp[i], &b.mlp[i]));
    CHECK(!same_net(&a.mlp[0], &a.mlp[1]) && !same_net(&a.mlp[1], &a.mlp[2]));
    CHECK(same_net(&a.mlp[0], &one.mlp[0])); /* the alternating network is the single model's own */
    /* progress: one call per alternation (up to 2; training stops when no label changes), and polls after
     * every epoch of every network (15 in the first round) and after each network of the ensemble (two
     * fresh, the warm one); the same networks as without polls. A poll that cancels stops training within
     * an epoch: the first one, before the first alternation ends; a late one, in the ensemble's networks,
     * each stopping at its next epoch */
    calls c = {0, 0, 0};
    ps_model polled;
    uint32_t *lp;
    if (train_with(2, 3, count_calls, &c, NULL, &polled, &lp))
        return;
    int npoll = atomic_load(&c.polls);
    printf("  progress: %d alternations, %d polls\n", atomic_load(&c.iterations), npoll);
    CHECK(atomic_load(&c.iterations) >= 1 && atomic_load(&c.iterations) <= 2 && npoll >= 15 + 2 * 30 + 3);
    for (int i = 0; i < 3; i++)
        CHECK(same_net(&a.mlp[i], &polled.mlp[i]));
    ps_model_free(&polled), free(lp);
    calls stop = {0, 0, 1};
    int rc = PS_OK;
    if (train_with(1, 3, count_calls, &stop, &rc, &polled, &lp))
        return;
    CHECK(rc == PS_EFAIL && atomic_load(&stop.polls) == 1 && atomic_load(&stop.iterations) == 0);
    free(lp);
    calls late = {0, 0, npoll - 20}; /* 20 polls before the end: the fresh networks are still training */
    if (train_with(2, 3, count_calls, &late, &rc, &polled, &lp))
        return;
    printf("  cancelled at poll %d of %d: %d polls in all\n", late.cancel_at, npoll, atomic_load(&late.polls));
    CHECK(rc == PS_EFAIL && atomic_load(&late.polls) <= late.cancel_at + 1); /* the other worker's poll at most */
    free(lp);
    size_t nrow = 0; /* training's labels come before the other members exist */
    for (int i = 0; i < NTRAIN; i++)
        nrow += sh[i].pg.np;
    CHECK(memcmp(la, lo, nrow * sizeof *la) == 0);
    const ps_patch_graph *g = &sh[NTRAIN].pg;
    double worst = 0, sumerr = 0;
    for (size_t q = 0; q < g->np; q++) {
        double pr[64], m[64] = {0}, x[64], s = 0;
        ps_model_predict(&a, g->feat + q * g->dim, pr);
        for (int i = 0; i < 3; i++) {
            ps_mlp_predict(&a.mlp[i], g->feat + q * g->dim, x);
            for (uint32_t l = 0; l < a.k; l++)
                m[l] += x[l] / 3;
        }
        for (uint32_t l = 0; l < a.k; l++)
            worst = fmax(worst, fabs(pr[l] - m[l])), s += pr[l];
        sumerr = fmax(sumerr, fabs(s - 1));
    }
    CHECK(worst < 1e-12 && sumerr < 1e-12);
    /* many rows at once, in blocks of 2048 on one to three threads: each row bit for bit the one-row call */
    size_t nr = 5000, dim = g->dim;
    double *rows = malloc(nr * dim * sizeof *rows), *one_at = malloc(nr * a.k * sizeof *one_at);
    for (size_t q = 0; q < nr; q++) {
        memcpy(rows + q * dim, g->feat + (q % g->np) * dim, dim * sizeof *rows);
        ps_model_predict(&a, rows + q * dim, one_at + q * a.k);
    }
    for (int t = 1; t <= 3; t++) {
        double *blk = malloc(nr * a.k * sizeof *blk);
        ps_model at = a; /* a shallow copy with another thread count */
        at.params.threads = t;
        CHECK_OK(ps_model_predict_rows(&at, rows, nr, blk, &e0), &e0);
        CHECK(memcmp(blk, one_at, nr * a.k * sizeof *blk) == 0);
        free(blk);
    }
    free(rows), free(one_at);
    char path[64];
    snprintf(path, sizeof path, "/tmp/peakseg-ens-%d.psm", (int)getpid());
    ps_error e;
    CHECK_OK(ps_model_write(&a, path, &e), &e);
    ps_model r;
    CHECK_OK(ps_model_read(path, &r, &e), &e);
    CHECK(r.params.nets == 3);
    for (int i = 0; i < 3; i++)
        CHECK(same_net(&r.mlp[i], &a.mlp[i]));
    CHECK(r.mlp[3].w == NULL);
    ps_model_free(&r);
    /* the clip, the disc radius and the weights round-trip; files of formats 5 to 10 hold networks of three
     * or four descriptors, so they are refused with what to do, not misread */
    one.params.feat.sdf_clip = 0.01, one.params.feat.gc_scale = 0.05, one.params.weight[3] = 0.7;
    one.params.weight[4] = 0.45;
    CHECK_OK(ps_model_write(&one, path, &e), &e);
    CHECK_OK(ps_model_read(path, &r, &e), &e);
    CHECK(r.params.feat.sdf_clip == 0.01 && r.params.feat.gc_scale == 0.05 && r.params.weight[3] == 0.7 &&
          r.params.weight[4] == 0.45);
    ps_model_free(&r);
    for (uint32_t ver = 5; ver <= 10; ver++) {
        CHECK_OK(ps_model_write(&one, path, &e), &e);
        FILE *f = fopen(path, "r+b");
        fseek(f, 8, SEEK_SET);
        fwrite(&ver, 4, 1, f); /* the version sits before the checksummed payload */
        fclose(f);
        CHECK(ps_model_read(path, &r, &e) == PS_EINPUT &&
              strstr(e.msg, ver < 9 ? "three descriptors" : "four descriptors") && strstr(e.msg, "train it again"));
    }
    unlink(path);
    free(la), free(lb), free(lo);
    ps_model_free(&a), ps_model_free(&b), ps_model_free(&one);
}

static void end_to_end(void)
{
    ps_model a, b;
    uint32_t *la, *lb;
    if (train(1, &a, &la) || train(2, &b, &lb))
        return;
    CHECK(a.k == b.k && a.mlp[0].nw == b.mlp[0].nw && memcmp(a.mlp[0].w, b.mlp[0].w, a.mlp[0].nw * sizeof *a.mlp[0].w) == 0);
    ps_error e;
    double ours = 0, trivial = 0;
    for (int i = NTRAIN; i < NTRAIN + NTEST; i++) {
        size_t nf = sh[i].shape.mesh.nf;
        uint32_t *fl = malloc(nf * sizeof *fl), *f2 = malloc(nf * sizeof *f2), *sg = malloc(nf * sizeof *sg);
        uint32_t *one = calloc(nf, sizeof *one);
        CHECK_OK(ps_segment(&a, &sh[i], NULL, NULL, fl, NULL, &e), &e);
        CHECK_OK(ps_segment(&b, &sh[i], NULL, NULL, f2, NULL, &e), &e);
        CHECK(memcmp(fl, f2, nf * sizeof *fl) == 0);
        for (size_t f = 0; f < nf; f++)
            CHECK(fl[f] < a.k);
        ps_segments_from_labels(&sh[i].shape, fl, sg);
        ours += ps_rand_index(nf, sg, gt[i]) / NTEST;
        trivial += ps_rand_index(nf, one, gt[i]) / NTEST;
        free(fl), free(f2), free(sg), free(one);
    }
    printf("  test 1-RI %.4f (one segment everywhere: %.4f)\n", ours, trivial);
    CHECK(ours < trivial);
    /* the model file */
    char path[64];
    snprintf(path, sizeof path, "/tmp/peakseg-model-%d.psm", (int)getpid());
    a.params.split_crease = 0.25; /* not the default, so the round trip is seen to carry it */
    a.params.seg_price = 7.5;
    CHECK_OK(ps_model_write(&a, path, &e), &e);
    ps_model r;
    CHECK_OK(ps_model_read(path, &r, &e), &e);
    CHECK(r.k == a.k && r.mlp[0].nw == a.mlp[0].nw && memcmp(r.mlp[0].w, a.mlp[0].w, a.mlp[0].nw * sizeof *a.mlp[0].w) == 0);
    CHECK(r.params.patches == a.params.patches && r.params.lambda == a.params.lambda && r.feat_sigma == a.feat_sigma);
    CHECK(r.params.prior_weight == a.params.prior_weight && r.params.merge_flat == a.params.merge_flat);
    CHECK(r.params.split_crease == 0.25 && r.params.seg_price == 7.5);
    ps_model_free(&r);
    FILE *f = fopen(path, "rb");
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *raw = malloc((size_t)len);
    CHECK(fread(raw, 1, (size_t)len, f) == (size_t)len);
    fclose(f);
    struct { long cut; long flip; unsigned version; const char *expect; } cases[] = {
        {len / 2, -1, 0, "truncated"}, {len, len / 2, 0, "corrupt"}, {len, 0, 0, "not a peakseg model"},
        {len, -1, 99, "model format version 99"}, {10, -1, 0, "truncated"}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        unsigned char *bad = malloc((size_t)len);
        memcpy(bad, raw, (size_t)len);
        if (cases[c].flip >= 0)
            bad[cases[c].flip] ^= 0x5A;
        if (cases[c].version)
            memcpy(bad + 8, &cases[c].version, 4);
        f = fopen(path, "wb");
        fwrite(bad, 1, (size_t)cases[c].cut, f);
        fclose(f);
        int rc = ps_model_read(path, &r, &e);
        if (!(rc == PS_EINPUT && strstr(e.msg, cases[c].expect)))
            fprintf(stderr, "  model case %zu: rc %d '%s'\n", c, rc, e.msg);
        CHECK(rc == PS_EINPUT && strstr(e.msg, cases[c].expect));
        free(bad);
    }
    /* corrupt payloads under a valid checksum, so the reader's own checks are what stands between them and
     * the networks: bytes and words set to odd values anywhere in the payload; each file reads or is refused
     * as bad input naming it, never a crash (ASan in CI) */
    {
        uint64_t plen;
        memcpy(&plen, raw + 12, 8);
        CHECK(plen + 28 == (uint64_t)len);
        unsigned char *bad = malloc((size_t)len);
        uint64_t x = 0x9E3779B97F4A7C15ull;
        int reads = 0, refused = 0, other = 0;
        static const uint32_t words[] = {0, 1, 2, 3, 0xFFFFFFFFu, 0x7FFFFFFFu, 0x80000000u, 256, 257, 33, 1u << 20};
        for (int it = 0; it < 3000; it++) {
            memcpy(bad, raw, (size_t)len);
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            /* half of them in the first 800 bytes: label names, parameters, the first network's header */
            size_t at = 20 + (size_t)((x >> 8) % ((x >> 20) & 1 && plen > 800 ? 800 : plen));
            if (x & 1) {
                bad[at] = (unsigned char)(x >> 40);
            } else {
                at = 20 + ((at - 20) & ~(size_t)3);
                uint32_t w = words[(x >> 32) % (sizeof words / sizeof words[0])];
                memcpy(bad + at, &w, at + 4 <= 20 + plen ? 4 : 20 + plen - at);
            }
            uint64_t sum = ps_fnv1a64(PS_FNV1A_INIT, bad + 20, (size_t)plen);
            memcpy(bad + 20 + plen, &sum, 8);
            f = fopen(path, "wb");
            fwrite(bad, 1, (size_t)len, f);
            fclose(f);
            int rc = ps_model_read(path, &r, &e);
            if (rc == PS_OK)
                reads++, ps_model_free(&r);
            else if (rc == PS_EINPUT && strstr(e.msg, path))
                refused++;
            else
                other++, fprintf(stderr, "  corrupt payload at %zu: rc %d '%s'\n", at, rc, e.msg);
        }
        printf("  3000 corrupt payloads: %d read, %d refused\n", reads, refused);
        CHECK(other == 0 && refused > 100);
        free(bad);
    }
    /* a well-formed model of more labels than PS_MAX_LABELS (which would overrun the prediction's
     * buffers) is refused as corrupt; one of exactly PS_MAX_LABELS reads */
    for (uint32_t k = PS_MAX_LABELS; k <= PS_MAX_LABELS + 1; k++) {
        ps_model big;
        memset(&big, 0, sizeof big);
        ps_seg_params_default(&big.params);
        big.k = k, big.feat_sigma = 1;
        CHECK_OK(ps_mlp_init(&big.mlp[0], (int)ps_net_inputs(0, ps_n_descriptors), 4, (int)k, 3, &e), &e);
        CHECK_OK(ps_model_write(&big, path, &e), &e);
        int rc = ps_model_read(path, &r, &e);
        if (k <= PS_MAX_LABELS) {
            CHECK_OK(rc, &e);
            CHECK(r.k == k);
            ps_model_free(&r);
        } else {
            CHECK(rc == PS_EINPUT && strstr(e.msg, "corrupt model (bad header fields)"));
        }
        ps_model_free(&big);
    }
    /* numbers no training writes, under a valid checksum: a feature scale that is not positive and finite
     * (every pairwise weight would be NaN), an input mean that is not finite, an input scale that is not
     * above 1e-12; each is refused naming what is wrong, where before each segmented into nonsense */
    {
        static const double sigmas[] = {0, -1, NAN, INFINITY};
        for (size_t c = 0; c < sizeof sigmas / sizeof sigmas[0]; c++) {
            ps_model w = a;
            w.feat_sigma = sigmas[c];
            CHECK_OK(ps_model_write(&w, path, &e), &e);
            CHECK(ps_model_read(path, &r, &e) == PS_EINPUT && strstr(e.msg, "corrupt model (bad header fields)"));
        }
        static const double scales[][2] = {{NAN, 1}, {INFINITY, 1}, {0, 0}, {0, -1}, {0, 1e-13}, {0, INFINITY}, {0, NAN}};
        for (size_t c = 0; c < sizeof scales / sizeof scales[0]; c++) {
            ps_mlp *n = &a.mlp[0];
            double mu = n->mu[1], sd = n->sd[1];
            n->mu[1] = scales[c][0] == 0 ? mu : scales[c][0], n->sd[1] = scales[c][1];
            CHECK_OK(ps_model_write(&a, path, &e), &e);
            n->mu[1] = mu, n->sd[1] = sd;
            CHECK(ps_model_read(path, &r, &e) == PS_EINPUT && strstr(e.msg, "an input scale that is not a positive one"));
        }
        CHECK_OK(ps_model_write(&a, path, &e), &e); /* and the model as trained still reads */
        CHECK_OK(ps_model_read(path, &r, &e), &e);
        ps_model_free(&r);
    }
    /* label names: a model nobody named is written as before ("label<l>") and reads back with no names;
     * names given round-trip, the others stay "label<l>"; a name that is not one is refused as corrupt */
    CHECK_OK(ps_model_write(&a, path, &e), &e);
    unsigned char *plain = NULL;
    size_t plain_len = 0;
    {
        FILE *g = fopen(path, "rb");
        fseek(g, 0, SEEK_END);
        plain_len = (size_t)ftell(g);
        fseek(g, 0, SEEK_SET);
        plain = malloc(plain_len);
        CHECK(fread(plain, 1, plain_len, g) == plain_len);
        fclose(g);
    }
    CHECK(plain_len == (size_t)len && memcmp(plain, raw, plain_len) == 0);
    CHECK_OK(ps_model_read(path, &r, &e), &e);
    char nb[PS_LABEL_NAME_MAX];
    CHECK(r.names == NULL && strcmp(ps_model_label_name(&r, 1, nb), "label1") == 0);
    ps_model_free(&r);
    CHECK(ps_label_name_ok("palm") && ps_label_name_ok("left-leg_2.b") && !ps_label_name_ok("") &&
          !ps_label_name_ok("two words") && !ps_label_name_ok("0123456789012345678901234567890123"));
    a.names = calloc((size_t)a.k * PS_LABEL_NAME_MAX, 1);
    strcpy(a.names, "palm"); /* label 0 named, the others not */
    CHECK_OK(ps_model_write(&a, path, &e), &e);
    CHECK_OK(ps_model_read(path, &r, &e), &e);
    CHECK(r.names && strcmp(ps_model_label_name(&r, 0, nb), "palm") == 0 &&
          strcmp(ps_model_label_name(&r, 1, nb), "label1") == 0);
    ps_model_free(&r);
    strcpy(a.names + PS_LABEL_NAME_MAX, "no good"); /* written as it is, refused when read */
    CHECK_OK(ps_model_write(&a, path, &e), &e);
    CHECK(ps_model_read(path, &r, &e) == PS_EINPUT && strstr(e.msg, "label name"));
    free(a.names), a.names = NULL;
    /* a copy under new names (the workstation's renaming of a trained model): the same networks, so the same
     * file as the original given those names; names only past k leave it unnamed, byte for byte */
    {
        ps_model c;
        char nm[3][PS_LABEL_NAME_MAX] = {"", "legs", "tail"};
        CHECK_OK(ps_model_copy(&c, &a, &e), &e);
        CHECK_OK(ps_model_set_names(&c, (const char(*)[PS_LABEL_NAME_MAX])nm, 3, &e), &e);
        CHECK(c.names && c.names[0] == 0 && strcmp(c.names + PS_LABEL_NAME_MAX, "legs") == 0);
        ps_model_free(&a); /* the copy owns its networks: the original's are gone */
        CHECK_OK(ps_model_copy(&a, &c, &e), &e);
        ps_model_free(&c);
        CHECK_OK(ps_model_set_names(&a, NULL, 0, &e), &e);
        CHECK(a.names == NULL);
        CHECK_OK(ps_model_write(&a, path, &e), &e);
        FILE *g = fopen(path, "rb");
        unsigned char *back = malloc(plain_len + 1);
        CHECK(fread(back, 1, plain_len + 1, g) == plain_len && memcmp(back, plain, plain_len) == 0);
        fclose(g), free(back);
        char (*past)[PS_LABEL_NAME_MAX] = calloc(a.k + 1, sizeof *past);
        strcpy(past[a.k], "beyond"); /* a label the model does not have */
        CHECK_OK(ps_model_set_names(&a, (const char(*)[PS_LABEL_NAME_MAX])past, a.k + 1, &e), &e);
        CHECK(a.names == NULL);
        free(past);
    }
    free(plain);
    unlink(path);
    free(raw), free(la), free(lb);
    ps_model_free(&a), ps_model_free(&b);
}

/* The energy the face level minimises, recomputed here from its definition: each face's unary from its
 * patch's label and the network's own prediction for the face, and the crease-weighted border. */
static double face_energy(const ps_model *m, const ps_prepared *s, const uint32_t *pl, const uint32_t *fl)
{
    const ps_topology *t = &s->shape.topo;
    size_t nt = s->shape.mesh.nt, dim = s->pg.dim;
    double mean_area = s->shape.geom.total_area / (double)nt, un = 0, pw = 0, len_sum = 0;
    size_t ne = 0;
    double pr[64];
    for (size_t f = 0; f < nt; f++) {
        ps_model_predict(m, s->tri_feat + f * dim, pr);
        uint32_t l = fl[s->shape.mesh.tri_face[f]], lp = pl[s->pg.patch[f]];
        double p = 0.6 * (l == lp) + 0.4 * pr[l];
        un += s->shape.geom.area[f] / mean_area * -log(p > 1e-6 ? p : 1e-6);
        for (uint32_t j = t->adj_start[f]; j < t->adj_start[f + 1]; j++) {
            uint32_t u = t->adj_tri[j], e = t->adj_edge[j];
            if (u <= f)
                continue;
            double len = v3_dist(s->shape.mesh.v + 3 * (size_t)t->edge_v[2 * e], s->shape.mesh.v + 3 * (size_t)t->edge_v[2 * e + 1]);
            len_sum += len, ne++;
            if (fl[s->shape.mesh.tri_face[u]] != l)
                pw += len * ps_crease_cost(s->shape.geom.dihedral[j]);
        }
    }
    return un + pw * m->params.face_gamma / (len_sum / (double)ne);
}

/* A training shape's final patch labels through the face level: with no smoothness it is exactly the
 * patch labels on the faces (a face's own patch always wins its unary); with smoothness it moves borders
 * and never raises the energy above that of the patch labels, recomputed from the definition. */
static void training_faces(void)
{
    ps_model m;
    uint32_t *lab;
    if (train(1, &m, &lab))
        return;
    ps_error e;
    size_t off = 0, moved = 0;
    m.params.min_segment = 0, m.params.merge_flat = 0; /* the clean-up is not part of the energy */
    for (int i = 0; i < NTRAIN; i++) {
        const ps_prepared *s = &sh[i];
        size_t nf = s->shape.mesh.nf;
        uint32_t *fl = malloc(nf * sizeof *fl), *pf = malloc(nf * sizeof *pf);
        ps_patch_to_faces(s, lab + off, pf);
        double g = m.params.face_gamma;
        m.params.face_gamma = 0;
        CHECK_OK(ps_segment_faces(&m, s, lab + off, fl, NULL, &e), &e);
        CHECK(memcmp(fl, pf, nf * sizeof *fl) == 0);
        m.params.face_gamma = g;
        CHECK_OK(ps_segment_faces(&m, s, lab + off, fl, NULL, &e), &e);
        double e0 = face_energy(&m, s, lab + off, pf), e1 = face_energy(&m, s, lab + off, fl);
        CHECK(e1 <= e0 * (1 + 1e-12));
        for (size_t f = 0; f < nf; f++)
            moved += fl[f] != pf[f];
        off += s->pg.np;
        free(fl), free(pf);
    }
    printf("  face level moved %zu faces of the training shapes\n", moved);
    CHECK(moved > 0);
    free(lab);
    ps_model_free(&m);
}

/* mean 1 - RI of the model's segmentations of every shape against ref */
static double model_score(const ps_model *m, uint32_t *const *ref)
{
    ps_error e;
    double sum = 0;
    for (int i = 0; i < NTRAIN + NTEST; i++) {
        size_t nf = sh[i].shape.mesh.nf;
        uint32_t *fl = malloc(nf * sizeof *fl), *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        CHECK_OK(ps_segment(m, &sh[i], NULL, NULL, fl, NULL, &e), &e);
        ps_segments_from_labels(&sh[i].shape, fl, a), ps_segments_from_labels(&sh[i].shape, ref[i], b);
        sum += ps_rand_index(nf, a, b) / (NTRAIN + NTEST);
        free(fl), free(a), free(b);
    }
    return sum;
}

/* references: the segmentations of every shape by model q (file-face labels, allocated) */
static void make_refs(const ps_model *q, uint32_t **ref)
{
    ps_error e;
    for (int i = 0; i < NTRAIN + NTEST; i++) {
        ref[i] = malloc(sh[i].shape.mesh.nf * sizeof **ref);
        CHECK_OK(ps_segment(q, &sh[i], NULL, NULL, ref[i], NULL, &e), &e);
    }
}

/* The tuner's choice recomputed the plain way. cleanup_grid segments each shape once with no clean-up (at
 * each face-level smoothness of the grid when `smooth`, else at the model's), then runs ps_finish_labels at
 * every point of the grid in the tuner's order, scored and counted face by face. oracle_pick takes the best
 * mean 1 - RI, then of its flat merge and split under the other shares and smoothnesses, within tol of it,
 * the fewest pieces, the lower mean, the earlier point; *plain gets the best mean's point, so a caller can
 * tell whether the tolerance moved the choice. */
typedef struct grid_pick {
    double gamma, share, flat, split, score, pieces;
} grid_pick;

enum { ORACLE_MAX = 4 * 4 * 3 * 6 }; /* smoothnesses x shares x flat thresholds x splits */

/* all[*np_out]: the grid's points, scored */
static void cleanup_grid(const ps_model *m, uint32_t *const *ref, int smooth, grid_pick *all, size_t *np_out)
{
    static const double shares[] = PS_CLEANUP_SHARES, flats[] = PS_CLEANUP_FLAT_DEG, splits[] = PS_CLEANUP_SPLIT_DEG,
                        gammas[] = PS_CLEANUP_FACE_GAMMA;
    enum {
        NA = sizeof shares / sizeof shares[0], NB = sizeof flats / sizeof flats[0],
        NC = sizeof splits / sizeof splits[0],
        NG = sizeof gammas / sizeof gammas[0]
    };
    ps_error e;
    uint32_t *rs[NTRAIN + NTEST];
    for (int i = 0; i < NTRAIN + NTEST; i++) {
        rs[i] = malloc(sh[i].shape.mesh.nf * sizeof **rs);
        ps_segments_from_labels(&sh[i].shape, ref[i], rs[i]);
    }
    _Static_assert(NG * NA * NB * NC <= ORACLE_MAX, "the oracle's grid outgrew its array");
    size_t n = 0;
    for (int g = 0; g < (smooth ? NG : 1); g++) {
        ps_model raw = *m;
        raw.params.min_segment = 0, raw.params.merge_flat = 0, raw.params.split_crease = 0;
        if (smooth)
            raw.params.face_gamma = gammas[g];
        uint32_t *rawl[NTRAIN + NTEST];
        for (int i = 0; i < NTRAIN + NTEST; i++) {
            rawl[i] = malloc(sh[i].shape.mesh.nf * sizeof **rawl);
            CHECK_OK(ps_segment(&raw, &sh[i], NULL, NULL, rawl[i], NULL, &e), &e);
        }
        for (int a = 0; a < NA; a++)
            for (int b = 0; b < NB; b++)
                for (int c = 0; c < NC; c++, n++) {
                    ps_seg_params q = raw.params;
                    q.min_segment = shares[a], q.merge_flat = flats[b] * M_PI / 180;
                    q.split_crease = splits[c] * M_PI / 180;
                    all[n] = (grid_pick){raw.params.face_gamma, shares[a], flats[b], splits[c], 0, 0};
                    for (int i = 0; i < NTRAIN + NTEST; i++) { /* in shape order, as the tuner sums */
                        size_t nf = sh[i].shape.mesh.nf;
                        uint32_t *fl = malloc(nf * sizeof *fl), *seg = malloc(nf * sizeof *seg);
                        memcpy(fl, rawl[i], nf * sizeof *fl);
                        CHECK_OK(ps_finish_labels(&sh[i].shape, fl, &q, NULL, &e), &e);
                        size_t np = ps_segments_from_labels(&sh[i].shape, fl, seg);
                        all[n].score += ps_rand_index(nf, seg, rs[i]) / (NTRAIN + NTEST);
                        all[n].pieces += (double)np / (NTRAIN + NTEST);
                        free(fl), free(seg);
                    }
                }
        for (int i = 0; i < NTRAIN + NTEST; i++)
            free(rawl[i]);
    }
    for (int i = 0; i < NTRAIN + NTEST; i++)
        free(rs[i]);
    *np_out = n;
}

static void oracle_pick(const grid_pick *all, size_t n, double tol, grid_pick *pick, grid_pick *plain)
{
    size_t best = 0, k = 0;
    for (size_t c = 1; c < n; c++)
        if (all[c].score < all[best].score)
            best = c;
    k = best;
    for (size_t c = 0; c < n; c++)
        if (all[c].flat == all[best].flat && all[c].split == all[best].split && all[c].score <= all[best].score + tol &&
            (all[c].pieces < all[k].pieces || (all[c].pieces == all[k].pieces && all[c].score < all[k].score)))
            k = c;
    *pick = all[k], *plain = all[best];
}

static int same_pick(const ps_model *m, const grid_pick *g)
{
    return m->params.face_gamma == g->gamma && m->params.min_segment == g->share &&
           fabs(m->params.merge_flat * 180 / M_PI - g->flat) < 1e-9 &&
           fabs(m->params.split_crease * 180 / M_PI - g->split) < 1e-9;
}

/* The tuner against the oracle on references from three clean-ups of the model and on the ground truth, at
 * no tolerance, the default and a wide one, with the model's smoothness and choosing it too; the wide one
 * must move the choice somewhere in each, or the check of the rule would prove nothing. */
static void tune_cleanup_oracle(void)
{
    ps_model m;
    uint32_t *lab;
    if (train(1, &m, &lab))
        return;
    free(lab);
    ps_error e;
    /* the last: the ground truth, which no clean-up reproduces */
    static const double cases[][3] = {{0.001, 0, 0}, {0.005, 2, 5}, {0.02, 4, 0}, {-1, 0, 0}};
    const double tols[] = {0, PS_CLEANUP_TOLERANCE, 0.02};
    int moved[2] = {0, 0};
    for (size_t t = 0; t < sizeof cases / sizeof cases[0]; t++) {
        ps_model q = m;
        q.params.min_segment = cases[t][0], q.params.merge_flat = cases[t][1] * M_PI / 180;
        q.params.split_crease = cases[t][2] * M_PI / 180;
        uint32_t *ref[NTRAIN + NTEST];
        if (cases[t][0] >= 0)
            make_refs(&q, ref);
        for (int i = 0; cases[t][0] < 0 && i < NTRAIN + NTEST; i++) {
            ref[i] = malloc(sh[i].shape.mesh.nf * sizeof **ref);
            memcpy(ref[i], gt[i], sh[i].shape.mesh.nf * sizeof **ref);
        }
        for (int smooth = 0; smooth < 2; smooth++) {
            static grid_pick all[ORACLE_MAX];
            size_t n = 0;
            cleanup_grid(&m, ref, smooth, all, &n);
            for (size_t u = 0; u < sizeof tols / sizeof tols[0]; u++) {
                grid_pick want, plain;
                oracle_pick(all, n, tols[u], &want, &plain);
                int what = smooth ? PS_TUNE_FACE_GAMMA : 0;
                ps_model t1 = m;
                double score = 1;
                CHECK_OK(ps_tune_cleanup_tol(&t1, NULL, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, what, tols[u],
                                             &score, &e), &e);
                printf("  references %zu, %s, tolerance %g: best %g, %g, %g, %g (1-RI %.4g, %.3g pieces); kept %g, %g, "
                       "%g, %g (1-RI %.4g, %.3g pieces)\n", t, smooth ? "smoothness tuned" : "smoothness kept", tols[u],
                       plain.gamma, plain.share, plain.flat, plain.split, plain.score, plain.pieces, want.gamma, want.share,
                       want.flat, want.split, want.score, want.pieces);
                CHECK(same_pick(&t1, &want) && score == want.score);
                CHECK(want.score <= plain.score + tols[u] && want.pieces <= plain.pieces);
                if (tols[u] == PS_CLEANUP_TOLERANCE) { /* the default is what the plain entry point keeps */
                    ps_model t2 = m;
                    double s2 = 2;
                    CHECK_OK(ps_tune_cleanup(&t2, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, what, &s2, &e), &e);
                    CHECK(same_pick(&t2, &want) && s2 == score);
                }
                moved[smooth] += want.pieces < plain.pieces;
            }
        }
        for (int i = 0; i < NTRAIN + NTEST; i++)
            free(ref[i]);
    }
    CHECK(moved[0] > 0 && moved[1] > 0);
    ps_model_free(&m);
}

static void tune_cleanup(void)
{
    ps_model m;
    uint32_t *lab;
    if (train(1, &m, &lab))
        return;
    free(lab);
    ps_error e;
    /* references: the model's own segmentations with a clean-up of the grid that is not the model's */
    ps_model q = m;
    q.params.min_segment = 0.02, q.params.merge_flat = 4 * M_PI / 180;
    uint32_t *ref[NTRAIN + NTEST];
    make_refs(&q, ref);
    /* the model's own clean-up does not reproduce them, or the test would prove nothing */
    double before = model_score(&m, ref);
    CHECK(before > 1e-6 / (NTRAIN + NTEST));
    double *w0 = malloc(m.mlp[0].nw * sizeof *w0), score = 1;
    memcpy(w0, m.mlp[0].w, m.mlp[0].nw * sizeof *w0);
    ps_model m2 = m; /* the same search on two threads: the same choice and score, bit for bit */
    m2.params.threads = 2;
    double score2 = 1;
    CHECK_OK(ps_tune_cleanup(&m2, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &score2, &e), &e);
    CHECK_OK(ps_tune_cleanup(&m, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &score, &e), &e);
    CHECK(score2 == score && m2.params.min_segment == m.params.min_segment && m2.params.merge_flat == m.params.merge_flat);
    printf("  tuned clean-up: share %g, flat %g degrees, 1-RI %.2g (the model's own clean-up: %.2g)\n",
           m.params.min_segment, m.params.merge_flat * 180 / M_PI, score, before);
    CHECK(score < 1e-12); /* the references' own clean-up (or one equal on these shapes) is found */
    for (int i = 0; i < NTRAIN + NTEST; i++) { /* and what it keeps reproduces them */
        size_t nf = sh[i].shape.mesh.nf;
        uint32_t *fl = malloc(nf * sizeof *fl), *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        CHECK_OK(ps_segment(&m, &sh[i], NULL, NULL, fl, NULL, &e), &e);
        ps_segments_from_labels(&sh[i].shape, fl, a), ps_segments_from_labels(&sh[i].shape, ref[i], b);
        CHECK(ps_rand_index(nf, a, b) < 1e-12);
        free(fl), free(a), free(b), free(ref[i]);
    }
    CHECK(memcmp(w0, m.mlp[0].w, m.mlp[0].nw * sizeof *w0) == 0 && m.params.lambda == q.params.lambda);
    double ms = m.params.min_segment;
    CHECK(ps_tune_cleanup(&m, sh, 0, NULL, 0, NULL, &e) == PS_EUSAGE && m.params.min_segment == ms);
    free(w0);
    ps_model_free(&m);
}

/* Cross-validation folds: the same networks on one thread or two; a fold's networks depend only on the
 * shapes outside it (relabelling its own shapes leaves it bit for bit, and changes the others); bad fold
 * counts are refused. The tuner given every shape's own model is the plain tuner; given folds, its score is
 * what segmenting each shape with its fold under the chosen clean-up gives, recomputed here. */
static void folds(void)
{
    ps_model m;
    uint32_t *lab;
    if (train(1, &m, &lab))
        return;
    ps_error e;
    ps_joint j;
    CHECK_OK(ps_joint_rows(sh, NTRAIN, &j, &e), &e);
    ps_model fa[2], fb[2], fc[2], m2 = m;
    m2.params.threads = 2;
    CHECK_OK(ps_train_folds(&m, sh, &j, lab, 2, 2, 0, NULL, NULL, fa, &e), &e);
    CHECK_OK(ps_train_folds(&m2, sh, &j, lab, 2, 2, 0, NULL, NULL, fb, &e), &e);
    for (int f = 0; f < 2; f++) {
        CHECK(fa[f].k == m.k && fa[f].feat_sigma == m.feat_sigma && fa[f].params.nets == 2);
        CHECK(same_net(&fa[f].mlp[0], &fb[f].mlp[0]) && same_net(&fa[f].mlp[1], &fb[f].mlp[1]));
        CHECK(!same_net(&fa[f].mlp[0], &fa[f].mlp[1]));
    }
    uint32_t *poison = malloc(j.n * sizeof *poison);
    memcpy(poison, lab, j.n * sizeof *poison);
    for (size_t s = 0; s < NTRAIN; s += 2) /* the shapes of fold 0 */
        for (size_t i = j.offset[s]; i < j.offset[s + 1]; i++)
            poison[i] = (poison[i] + 1) % m.k;
    CHECK_OK(ps_train_folds(&m, sh, &j, poison, 2, 2, 0, NULL, NULL, fc, &e), &e);
    CHECK(same_net(&fa[0].mlp[0], &fc[0].mlp[0]) && same_net(&fa[0].mlp[1], &fc[0].mlp[1]));
    CHECK(!same_net(&fa[1].mlp[0], &fc[1].mlp[0]));
    ps_model bad[NTRAIN + 1];
    CHECK(ps_train_folds(&m, sh, &j, lab, 1, 1, 0, NULL, NULL, bad, &e) == PS_EUSAGE);
    CHECK(ps_train_folds(&m, sh, &j, lab, NTRAIN + 1, 1, 0, NULL, NULL, bad, &e) == PS_EUSAGE);
    CHECK(ps_train_folds(&m, sh, &j, lab, 2, PS_TRAIN_NETS + 1, 0, NULL, NULL, bad, &e) == PS_EUSAGE);

    ps_model q = m; /* references as in tune_cleanup */
    q.params.min_segment = 0.02, q.params.merge_flat = 4 * M_PI / 180;
    uint32_t *ref[NTRAIN + NTEST];
    make_refs(&q, ref);
    const ps_model *own[NTRAIN + NTEST], *by[NTRAIN + NTEST];
    for (int i = 0; i < NTRAIN + NTEST; i++)
        own[i] = &m, by[i] = i < NTRAIN ? &fa[i % 2] : NULL;
    ps_model t1 = m, t2 = m, t3 = m;
    double s1 = 1, s2 = 2, s3 = 3;
    CHECK_OK(ps_tune_cleanup(&t1, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &s1, &e), &e);
    CHECK_OK(ps_tune_cleanup_by(&t2, own, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &s2, &e), &e);
    CHECK(s1 == s2 && t1.params.min_segment == t2.params.min_segment && t1.params.merge_flat == t2.params.merge_flat &&
          t1.params.split_crease == t2.params.split_crease);
    CHECK_OK(ps_tune_cleanup_by(&t3, by, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &s3, &e), &e);
    double again = 0;
    for (int i = 0; i < NTRAIN + NTEST; i++) {
        size_t nf = sh[i].shape.mesh.nf;
        ps_model r = t3;
        if (by[i])
            memcpy(r.mlp, by[i]->mlp, sizeof r.mlp), r.params.nets = by[i]->params.nets;
        uint32_t *fl = malloc(nf * sizeof *fl), *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        CHECK_OK(ps_segment(&r, &sh[i], NULL, NULL, fl, NULL, &e), &e);
        ps_segments_from_labels(&sh[i].shape, fl, a), ps_segments_from_labels(&sh[i].shape, ref[i], b);
        again += ps_rand_index(nf, a, b) / (NTRAIN + NTEST);
        free(fl), free(a), free(b);
    }
    printf("  tuned on folds: 1-RI %.4g (recomputed %.4g); on the model itself %.4g\n", s3, again, s1);
    CHECK(fabs(again - s3) < 1e-12 && s3 > s1); /* the folds never saw the shapes the model made the refs of */
    ps_model other = fa[1];
    other.k = m.k + 1;
    by[1] = &other;
    CHECK(ps_tune_cleanup_by(&t3, by, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &s3, &e) == PS_EUSAGE);
    for (int i = 0; i < NTRAIN + NTEST; i++)
        free(ref[i]);

    /* the folds' networks adopted into the model: an ensemble of 1 + 2 + 2 that predicts the count-weighted
     * mean of the three models; a mismatched or too large adoption leaves both sides unchanged; the model
     * file carries an ensemble larger than one training trains (1 + 6 * 2 = 13 networks) */
    const ps_patch_graph *g = &sh[NTRAIN].pg;
    double *want = malloc(g->np * m.k * sizeof *want);
    for (size_t q = 0; q < g->np; q++) {
        double p0[64], p1[64], p2[64];
        ps_model_predict(&m, g->feat + q * g->dim, p0);
        ps_model_predict(&fa[0], g->feat + q * g->dim, p1), ps_model_predict(&fa[1], g->feat + q * g->dim, p2);
        for (uint32_t l = 0; l < m.k; l++)
            want[q * m.k + l] = (p0[l] + 2 * p1[l] + 2 * p2[l]) / 5;
    }
    ps_model wrong = fa[0];
    wrong.k = m.k + 1;
    CHECK(ps_model_adopt(&m, &wrong, &e) == PS_EUSAGE && m.params.nets == 1 && wrong.params.nets == 2);
    ps_model full = m;
    full.params.nets = PS_MAX_NETS - 1;
    CHECK(ps_model_adopt(&full, &fa[0], &e) == PS_EUSAGE && full.params.nets == PS_MAX_NETS - 1 &&
          fa[0].params.nets == 2 && fa[0].mlp[1].w);
    const double *w1 = fa[0].mlp[1].w;
    CHECK_OK(ps_model_adopt(&m, &fa[0], &e), &e);
    CHECK_OK(ps_model_adopt(&m, &fa[1], &e), &e);
    CHECK(m.params.nets == 5 && fa[0].params.nets == 0 && !fa[0].mlp[0].w && m.mlp[2].w == w1);
    double worst = 0;
    for (size_t q = 0; q < g->np; q++) {
        double pr[64];
        ps_model_predict(&m, g->feat + q * g->dim, pr);
        for (uint32_t l = 0; l < m.k; l++)
            worst = fmax(worst, fabs(pr[l] - want[q * m.k + l]));
    }
    CHECK(worst < 1e-12);
    for (int f = 0; f < 2; f++) {
        CHECK_OK(ps_model_adopt(&m, &fb[f], &e), &e);
        CHECK_OK(ps_model_adopt(&m, &fc[f], &e), &e);
    }
    CHECK(m.params.nets == 13);
    char path[64];
    snprintf(path, sizeof path, "/tmp/peakseg-adopt-%d.psm", (int)getpid());
    ps_model back;
    CHECK_OK(ps_model_write(&m, path, &e), &e);
    CHECK_OK(ps_model_read(path, &back, &e), &e);
    CHECK(back.params.nets == 13);
    for (int i = 0; i < 13; i++)
        CHECK(same_net(&back.mlp[i], &m.mlp[i]));
    ps_model_free(&back);
    unlink(path);
    free(want);
    for (int f = 0; f < 2; f++)
        ps_model_free(&fa[f]), ps_model_free(&fb[f]), ps_model_free(&fc[f]);
    free(poison), free(lab);
    ps_joint_free(&j);
    ps_model_free(&m);
}

/* mean 1 - RI against ref of training shape s segmented with m's clean-up and the networks of folds[s % 2] */
static double fold_score(const ps_model *m, const ps_model *folds, uint32_t *const *ref)
{
    ps_error e;
    double sum = 0;
    for (int s = 0; s < NTRAIN; s++) {
        size_t nf = sh[s].shape.mesh.nf;
        ps_model r = *m;
        memcpy(r.mlp, folds[s % 2].mlp, sizeof r.mlp), r.params.nets = folds[s % 2].params.nets;
        uint32_t *fl = malloc(nf * sizeof *fl), *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        CHECK_OK(ps_segment(&r, &sh[s], NULL, NULL, fl, NULL, &e), &e);
        ps_segments_from_labels(&sh[s].shape, fl, a), ps_segments_from_labels(&sh[s].shape, ref[s], b);
        sum += ps_rand_index(nf, a, b) / NTRAIN;
        free(fl), free(a), free(b);
    }
    return sum;
}

static int cancel_at_once(void *ctx, int step, size_t changed)
{
    (void)changed;
    *(int *)ctx = step;
    return 1;
}

/* ps_tune_folds as `train --tune-folds` runs it: its score is what the folds it trains give under the
 * clean-up it chose, recomputed here against the training's own segmentations (what a NULL reference
 * means), and no worse than the untuned clean-up on those folds (the grid holds it) by more than the
 * tolerance the tuner gives fewer pieces; the same on two
 * threads; the folds' networks join the model's; bad fold counts, an ensemble past PS_MAX_NETS and a
 * cancel leave the model unchanged. */
static void tune_folds(void)
{
    ps_model m, t, u, w;
    uint32_t *lab, *lt, *lu, *lw;
    if (train(1, &m, &lab) || train(1, &t, &lt) || train(1, &u, &lu) || train(1, &w, &lw))
        return;
    ps_error e;
    ps_joint j;
    CHECK_OK(ps_joint_rows(sh, NTRAIN, &j, &e), &e);
    uint32_t *own[NTRAIN];
    for (int s = 0; s < NTRAIN; s++) {
        own[s] = malloc(sh[s].shape.mesh.nf * sizeof **own);
        CHECK_OK(ps_segment_faces(&m, &sh[s], lab + j.offset[s], own[s], NULL, &e), &e);
    }
    ps_model fa[2];
    CHECK_OK(ps_train_folds(&m, sh, &j, lab, 2, 2, 0, NULL, NULL, fa, &e), &e);
    double st = -1, su = -2, untuned = fold_score(&m, fa, own);
    int what = PS_TUNE_JOINS | PS_TUNE_FACE_GAMMA;
    CHECK_OK(ps_tune_folds(&t, sh, &j, lt, 2, 2, 0, NULL, what, 1, NULL, NULL, &st, &e), &e);
    u.params.threads = 2;
    CHECK_OK(ps_tune_folds(&u, sh, &j, lu, 2, 2, 0, (const uint32_t *const *)own, what, 1, NULL, NULL, &su, &e), &e);
    const uint32_t *mixed[NTRAIN] = {own[0], NULL, own[2], NULL}; /* NULL entries: the trained labels */
    double sw = -3;
    CHECK_OK(ps_tune_folds(&w, sh, &j, lw, 2, 2, 0, mixed, what, 1, NULL, NULL, &sw, &e), &e);
    CHECK(sw == st && w.params.face_gamma == t.params.face_gamma && w.params.min_segment == t.params.min_segment &&
          w.params.nets == 5);
    double again = fold_score(&t, fa, own);
    printf("  tuned on 2 folds against the training's own segmentations: 1-RI %.4g (recomputed %.4g, untuned %.4g)\n",
           st, again, untuned);
    CHECK(fabs(again - st) < 1e-12 && st <= untuned + PS_CLEANUP_TOLERANCE + 1e-12 && st == su);
    CHECK(t.params.nets == 1 + 2 * 2 && u.params.nets == 5 && t.params.face_gamma == u.params.face_gamma &&
          t.params.min_segment == u.params.min_segment && t.params.merge_flat == u.params.merge_flat &&
          t.params.split_crease == u.params.split_crease && (t.join == NULL) == (u.join == NULL));
    for (uint32_t l = 0; t.join && u.join && l < t.k; l++)
        CHECK(t.join[l] == u.join[l]);
    for (int i = 0; i < 5; i++)
        CHECK(same_net(&t.mlp[i], &u.mlp[i]));
    CHECK(same_net(&t.mlp[1], &fa[0].mlp[0]) && same_net(&t.mlp[4], &fa[1].mlp[1]));

    double ms = m.params.min_segment, fg = m.params.face_gamma;
    CHECK(ps_tune_folds(&m, sh, &j, lab, 1, 2, 0, NULL, what, 1, NULL, NULL, NULL, &e) == PS_EUSAGE);
    CHECK(ps_tune_folds(&m, sh, &j, lab, NTRAIN + 1, 2, 0, NULL, what, 1, NULL, NULL, NULL, &e) == PS_EUSAGE);
    CHECK(ps_tune_folds(&m, sh, &j, lab, 4, 8, 0, NULL, what, 1, NULL, NULL, NULL, &e) == PS_EUSAGE &&
          strstr(e.msg, "at most 32"));
    int step = -2; /* the first call is a poll while the folds' networks train: the cancel stops them */
    CHECK(ps_tune_folds(&m, sh, &j, lab, 2, 1, 0, NULL, what, 1, cancel_at_once, &step, NULL, &e) == PS_EFAIL &&
          strstr(e.msg, "cancelled") && step == -1);
    CHECK(m.params.nets == 1 && !m.join && m.params.min_segment == ms && m.params.face_gamma == fg);
    m.params.tune_folds = 0; /* ps_train_tune does nothing then */
    CHECK_OK(ps_train_tune(&m, sh, &j, lab, NULL, NULL, NULL, &e), &e);
    CHECK(m.params.nets == 1 && !m.join);
    for (int s = 0; s < NTRAIN; s++)
        free(own[s]);
    for (int f = 0; f < 2; f++)
        ps_model_free(&fa[f]);
    ps_joint_free(&j);
    ps_model_free(&m), ps_model_free(&t), ps_model_free(&u), ps_model_free(&w);
    free(lab), free(lt), free(lu), free(lw);
}

/* References made by the model with two touching labels joined: the tuner joins those two, scores better
 * than without joins, reports what segmenting with the tuned model gives, on any thread count; the model
 * file carries the joins and segments alike after a round trip. */
static void tune_joins(void)
{
    ps_model m;
    uint32_t *lab;
    if (train(1, &m, &lab))
        return;
    free(lab);
    ps_error e;
    size_t nf0 = sh[0].shape.mesh.nf;
    uint32_t *fl = malloc(nf0 * sizeof *fl), a = 0, b = 0;
    CHECK_OK(ps_segment(&m, &sh[0], NULL, NULL, fl, NULL, &e), &e);
    const ps_topology *t = &sh[0].shape.topo;
    for (size_t x = 0; x < t->nt && a == b; x++) /* the first two labels that touch on shape 0 */
        for (uint32_t j = t->adj_start[x]; j < t->adj_start[x + 1] && a == b; j++) {
            uint32_t u = fl[sh[0].shape.mesh.tri_face[x]], v = fl[sh[0].shape.mesh.tri_face[t->adj_tri[j]]];
            if (u != v)
                a = u < v ? u : v, b = u < v ? v : u;
        }
    free(fl);
    CHECK(a != b);
    ps_model q = m;
    q.join = malloc(m.k * sizeof *q.join);
    for (uint32_t l = 0; l < m.k; l++)
        q.join[l] = l == b ? a : l;
    uint32_t *ref[NTRAIN + NTEST];
    make_refs(&q, ref);
    free(q.join);
    ps_model plain = m, two = m;
    double s_plain = 1, s_join = 1, s_two = 1;
    CHECK_OK(ps_tune_cleanup(&plain, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &s_plain, &e), &e);
    two.params.threads = 2;
    CHECK_OK(ps_tune_cleanup(&two, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, PS_TUNE_JOINS, &s_two, &e), &e);
    CHECK_OK(ps_tune_cleanup(&m, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, PS_TUNE_JOINS, &s_join, &e), &e);
    printf("  joins: label %u into %u; 1-RI %.4f with joins, %.4f without\n", b, a, s_join, s_plain);
    CHECK(m.join && m.join[b] == a && s_join < s_plain);
    CHECK(two.join && memcmp(two.join, m.join, m.k * sizeof *m.join) == 0 && s_two == s_join);
    CHECK(two.params.min_segment == m.params.min_segment && two.params.merge_flat == m.params.merge_flat);
    free(two.join);
    CHECK(fabs(model_score(&m, ref) - s_join) < 1e-12); /* what it reports is what segmenting gives */
    char path[64];
    snprintf(path, sizeof path, "/tmp/peakseg-join-%d.psm", (int)getpid());
    CHECK_OK(ps_model_write(&m, path, &e), &e);
    ps_model r;
    CHECK_OK(ps_model_read(path, &r, &e), &e);
    CHECK(r.join && memcmp(r.join, m.join, m.k * sizeof *m.join) == 0);
    CHECK(fabs(model_score(&r, ref) - s_join) < 1e-12);
    unlink(path);
    ps_model_free(&r);
    for (int i = 0; i < NTRAIN + NTEST; i++)
        free(ref[i]);
    ps_model_free(&m);
}

/* References made by the model at another face-level smoothness of the candidates: the tuner finds one
 * that reproduces them, which the trained smoothness does not. */
static void tune_smooth(void)
{
    ps_model m;
    uint32_t *lab;
    if (train(1, &m, &lab))
        return;
    free(lab);
    ps_error e;
    ps_model q = m;
    q.params.face_gamma = 4;
    uint32_t *ref[NTRAIN + NTEST];
    make_refs(&q, ref);
    ps_model plain = m;
    double s_plain = 1, s_smooth = 1;
    CHECK_OK(ps_tune_cleanup(&plain, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &s_plain, &e), &e);
    CHECK_OK(ps_tune_cleanup(&m, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, PS_TUNE_FACE_GAMMA, &s_smooth, &e), &e);
    printf("  smoothness %g kept (trained %g): 1-RI %.4f, %.4f without choosing it\n", m.params.face_gamma,
           plain.params.face_gamma, s_smooth, s_plain);
    CHECK(s_smooth < 1e-12 && s_plain > 1e-6 && m.params.face_gamma > plain.params.face_gamma);
    CHECK(fabs(model_score(&m, ref) - s_smooth) < 1e-12);
    for (int i = 0; i < NTRAIN + NTEST; i++)
        free(ref[i]);
    ps_model_free(&m);
}

/* references made by the model with a price per segment: the price tuning finds that price (the references
 * become reachable exactly), choosing no price cannot, and the kept model segments as the tuner scored.
 * The trained model is made unsure first, averaged with three untrained networks, so that the price
 * relabels some of its segments. */
static void tune_price(void)
{
    ps_model m;
    uint32_t *lab;
    if (train(1, &m, &lab))
        return;
    free(lab);
    ps_error e;
    ps_model fresh = m;
    fresh.join = NULL;
    for (int i = 0; i < 3; i++)
        CHECK_OK(ps_mlp_init(&fresh.mlp[i], m.mlp[0].in, m.mlp[0].hidden, m.mlp[0].out, 100 + (uint64_t)i, &e), &e);
    fresh.params.nets = 3;
    CHECK_OK(ps_model_adopt(&m, &fresh, &e), &e);
    ps_model_free(&fresh);
    ps_model q = m;
    q.params.seg_price = 30;
    uint32_t *ref[NTRAIN + NTEST];
    make_refs(&q, ref);
    ps_model plain = m;
    double s_plain = 1, s_price = 1;
    CHECK_OK(ps_tune_cleanup(&plain, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, 0, &s_plain, &e), &e);
    CHECK_OK(ps_tune_cleanup(&m, sh, NTRAIN + NTEST, (const uint32_t *const *)ref, PS_TUNE_SEG_PRICE, &s_price, &e), &e);
    printf("  segment price %g kept: 1-RI %.4f, %.4f without choosing it\n", m.params.seg_price, s_price, s_plain);
    CHECK(s_price < 1e-12 && s_plain > 1e-6 && m.params.seg_price == 30 && plain.params.seg_price == 0);
    CHECK(fabs(model_score(&m, ref) - s_price) < 1e-12);
    for (int i = 0; i < NTRAIN + NTEST; i++)
        free(ref[i]);
    ps_model_free(&m);
}

/* every parameter the check knows, one out of range at a time, is named; the defaults pass */
static void params_check(void)
{
    ps_seg_params d, p;
    ps_seg_params_default(&d);
    ps_error e;
    CHECK_OK(ps_seg_params_check(&d, &e), &e);
#define SPOIL(field, value, name)                                                                          \
    p = d, p.field = value;                                                                                 \
    CHECK(ps_seg_params_check(&p, &e) == PS_EINPUT && strstr(e.msg, "parameter " name " out of range"));
    SPOIL(patches, 0, "patches")
    SPOIL(lambda, -1, "lambda")
    SPOIL(gamma, NAN, "gamma")
    SPOIL(face_gamma, 1e9, "face-gamma")
    SPOIL(rep, (ps_patch_rep)7, "rep")
    SPOIL(min_segment, 0.6, "min-segment")
    SPOIL(merge_flat, -0.1, "merge-flat")
    SPOIL(split_crease, 4, "split-crease")
    SPOIL(seg_price, -1, "segment-price")
    SPOIL(prior_weight, INFINITY, "prior-weight")
    SPOIL(context, 2, "context")
    SPOIL(tune_folds, 1, "tune-folds")
    SPOIL(tune_folds, PS_MAX_FOLDS + 1, "tune-folds")
    p = d, p.nets = 8, p.tune_folds = 3; /* 8 + 3 x 8 = 32 networks: the most a model holds */
    CHECK_OK(ps_seg_params_check(&p, &e), &e);
    p.tune_folds = 4; /* 40 */
    CHECK(ps_seg_params_check(&p, &e) == PS_EINPUT && strstr(e.msg, "parameter tune-folds out of range"));
    SPOIL(feat.sdf_rays, 0, "sdf-rays")
    SPOIL(feat.agd_sources, 0, "agd-sources")
    SPOIL(feat.sdf_clip, 0.5, "sdf-clip")
    SPOIL(feat.sdf_clip, -0.01, "sdf-clip")
    SPOIL(feat.gc_scale, 0.6, "gc-scale")
    SPOIL(feat.gc_scale, NAN, "gc-scale")
#undef SPOIL
}

static void bad_selection(void)
{
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    ps_joint j;
    ps_error e;
    CHECK_OK(ps_joint_build(sh, NTRAIN, &dp, &j, &e), &e);
    uint32_t *lab = malloc(j.n * sizeof *lab);
    double *P;
    size_t k;
    ps_selection one = {PS_SELECT_BOX, 0, 1e30, NULL, 0, 0}; /* a box above every point */
    CHECK(ps_joint_label(&j, &one, lab, &P, &k, &e) == PS_EUSAGE && strstr(e.msg, "at least 2"));
    uint32_t c[2] = {0, (uint32_t)j.n + 5};
    ps_selection badc = {PS_SELECT_CENTERS, 0, 0, c, 2, 0};
    CHECK(ps_joint_label(&j, &badc, lab, &P, &k, &e) == PS_EUSAGE);
    /* the densest patch twice: two labels for one centre, the second owning nothing */
    uint32_t dup[3] = {j.dpc.order[0], j.dpc.order[1], j.dpc.order[0]};
    ps_selection dupc = {PS_SELECT_CENTERS, 0, 0, dup, 3, 0};
    CHECK(ps_joint_label(&j, &dupc, lab, &P, &k, &e) == PS_EUSAGE && strstr(e.msg, "given twice (the 1st and the 3rd)"));
    /* training rows a caller got wrong (a session's labelling written by hand or by a bug): a label of k or
     * more, a P that is no probability, k out of range; refused before anything indexes by them */
    ps_selection box = {PS_SELECT_AUTO, 0, 0, NULL, 0, 0};
    CHECK_OK(ps_joint_label(&j, &box, lab, &P, &k, &e), &e);
    ps_seg_params p;
    ps_seg_params_default(&p);
    p.mlp.epochs = 1, p.iters = 1;
    ps_model m;
    lab[j.n / 2] = (uint32_t)k;
    CHECK(ps_train(sh, &j, lab, P, k, &p, NULL, NULL, &m, &e) == PS_EUSAGE && strstr(e.msg, "label"));
    lab[j.n / 2] = 0, P[3] = NAN;
    CHECK(ps_train(sh, &j, lab, P, k, &p, NULL, NULL, &m, &e) == PS_EUSAGE && strstr(e.msg, "not a probability"));
    P[3] = 0.5;
    CHECK(ps_train(sh, &j, lab, P, 1, &p, NULL, NULL, &m, &e) == PS_EUSAGE && strstr(e.msg, "2..256 labels"));
    free(P);
    free(lab);
    ps_joint_free(&j);
}

int main(void)
{
    prepare_all();
    RUN(end_to_end);
    RUN(ensemble);
    RUN(training_faces);
    RUN(tune_cleanup);
    RUN(tune_cleanup_oracle);
    RUN(folds);
    RUN(tune_folds);
    RUN(tune_joins);
    RUN(tune_smooth);
    RUN(tune_price);
    RUN(params_check);
    RUN(bad_selection);
    for (int i = 0; i < NTRAIN + NTEST; i++)
        ps_prepared_free(&sh[i]), free(gt[i]);
    TEST_END();
}
