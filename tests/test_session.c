/* test_session.c — the workstation's session file (tui/label/session.c) against two oracles: a document
 * saved and reopened is the same document, and session.txt is a fixed point of open-then-save; then
 * two thousand deterministic mutations of a valid file (lines dropped, doubled, cut, characters changed,
 * lines of every kind added with odd numbers) each open cleanly or are refused as bad input with the
 * file and line, never a crash, and whatever opens saves to a file that reopens to the same text. */
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../core/hash.h"
#include "../tui/label/session.h"
#include "testlib.h"

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *t = malloc((size_t)n + 1);
    if (t && fread(t, 1, (size_t)n, f) != (size_t)n)
        n = 0;
    if (t)
        t[n] = 0;
    fclose(f);
    *len = (size_t)n;
    return t;
}

static void spit(const char *path, const char *t, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (f) {
        fwrite(t, 1, n, f);
        fclose(f);
    }
}

/* Opens dir's session, saves it, and returns the saved text (NULL when the open failed: *rc says why). */
static char *open_save(const char *dir, int *rc, ps_error *e)
{
    lb_session s;
    lb_doc d;
    int resumed;
    *rc = lb_session_open(&s, &d, dir, NULL, 0, NULL, &resumed, e);
    if (*rc)
        return NULL;
    int src = lb_session_save(&s, &d, e);
    CHECK_OK(src, e);
    lb_doc_free(&d);
    lb_session_close(&s);
    char path[4400];
    snprintf(path, sizeof path, "%s/session.txt", dir);
    size_t n;
    return slurp(path, &n);
}

static uint64_t rng = 88172645463325252ull;
static uint32_t next(void) /* xorshift64: the same mutations on every machine */
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (uint32_t)(rng >> 11);
}

static char sdir[4200], *paths[3];
enum { NPATHS = 3 };

static void test_round_trip(void)
{
    const char *dir = sdir;
    size_t n = NPATHS;
    lb_session s;
    lb_doc d;
    int resumed;
    ps_error e;
    ps_seg_params p;
    ps_seg_params_default(&p);
    p.nets = 3, p.tune_folds = 2;
    CHECK_OK(lb_session_open(&s, &d, dir, paths, n, &p, &resumed, &e), &e);
    CHECK(!resumed && s.ns == n);
    /* a document with something in every field the file holds */
    d.per_shape = 1, d.match_means = 1, d.log_axes = 0, d.cur = 2;
    d.joint.rho0 = 12.5, d.joint.delta0 = 0.125;
    d.own[1].rho0 = 3.25, d.own[1].delta0 = 0.0625;
    d.view.azimuth = 45, d.view.elevation = -10, d.view.zoom = 1.5;
    lb_relabel r = {2, {4, 0}, {7, 1}};
    CHECK(lb_doc_set_relabel(&d, 1, &r) == 0);
    CHECK(lb_doc_set_name(&d, 0, "palm") == 0 && lb_doc_set_name(&d, 3, "wrist") == 0);
    CHECK(lb_doc_set_name(&d, 3, "") == 0 && lb_doc_set_name(&d, 3, "wrist") == 0); /* removed, then back */
    CHECK_OK(lb_session_save(&s, &d, &e), &e);
    char legend[4400];
    snprintf(legend, sizeof legend, "%s/labels/label-names.txt", dir);
    size_t ln;
    char *lt = slurp(legend, &ln);
    CHECK(lt && strcmp(lt, "0\tpalm\n3\twrist\n") == 0);
    free(lt);
    lb_session_close(&s);

    lb_session s2;
    lb_doc d2;
    CHECK_OK(lb_session_open(&s2, &d2, dir, NULL, 0, NULL, &resumed, &e), &e);
    CHECK(resumed && s2.ns == n && s2.params.nets == 3 && s2.params.tune_folds == 2);
    CHECK(d2.per_shape == 1 && d2.match_means == 1 && d2.log_axes == 0 && d2.cur == 2);
    CHECK(d2.joint.rho0 == 12.5 && d2.joint.delta0 == 0.125 && d2.own[1].rho0 == 3.25 && d2.own[1].delta0 == 0.0625);
    CHECK(d2.own[0].rho0 < 0 && d2.view.azimuth == 45 && d2.view.elevation == -10 && d2.view.zoom == 1.5);
    CHECK(d2.rel[0] == NULL && d2.rel[1] && d2.rel[1]->n == 2 && d2.rel[1]->cluster[0] == 4 &&
          d2.rel[1]->label[0] == 7 && d2.rel[1]->cluster[1] == 0 && d2.rel[1]->label[1] == 1);
    CHECK(d2.nnames == 4 && strcmp(lb_doc_name(&d2, 0), "palm") == 0 && !lb_doc_name(&d2, 1) &&
          strcmp(lb_doc_name(&d2, 3), "wrist") == 0 && !lb_doc_name(&d2, 9));
    for (size_t i = 0; i < n; i++) { /* the session's own names for its meshes: their stems */
        char want[16];
        snprintf(want, sizeof want, "m%zu", i);
        CHECK(strcmp(s2.stem[i], want) == 0 && strstr(s2.path[i], want));
    }
    /* a copy is a deep one: changing it leaves the original as it was */
    lb_doc c;
    CHECK(lb_doc_copy(&c, &d2) == 0);
    lb_relabel none = {0, {0}, {0}};
    CHECK(lb_doc_set_relabel(&c, 1, &none) == 0 && lb_doc_set_name(&c, 0, "") == 0);
    CHECK(c.rel[1] == NULL && d2.rel[1] && d2.rel[1]->n == 2 && strcmp(lb_doc_name(&d2, 0), "palm") == 0);
    lb_doc_free(&c);
    /* no names left: the legend goes */
    CHECK(lb_doc_set_name(&d2, 0, "") == 0 && lb_doc_set_name(&d2, 3, "") == 0 && d2.nnames == 0 && !d2.names);
    CHECK_OK(lb_session_save(&s2, &d2, &e), &e);
    CHECK(access(legend, F_OK) != 0);
    CHECK(lb_doc_set_name(&d2, 0, "palm") == 0 && lb_doc_set_name(&d2, 3, "wrist") == 0);
    CHECK_OK(lb_session_save(&s2, &d2, &e), &e);
    lb_doc_free(&d2), lb_doc_free(&d);
    lb_session_close(&s2);
}

/* Labellings keep the fingerprint of the mesh they were made on, and a file of the first version (none)
 * still reads, its mesh taken as the file's; lb_blob_fits tells a labelling of another mesh. */
static void test_blobs(void)
{
    char dir[4300];
    snprintf(dir, sizeof dir, "%s-blobs", sdir);
    lb_session s;
    lb_doc d;
    int resumed;
    ps_error e;
    ps_seg_params p;
    ps_seg_params_default(&p);
    CHECK_OK(lb_session_open(&s, &d, dir, paths, NPATHS, &p, &resumed, &e), &e);
    lb_blob *b = lb_blob_new(2, 2, 3, 1, s.next_serial++);
    b->patch[0] = 0, b->patch[1] = 1, b->P[0] = b->P[3] = 0.75, b->P[1] = b->P[2] = 0.25;
    /* face 2 a piece of label 1 split off at a crease: a segment id of its own */
    b->face[0] = 0, b->face[1] = 1, b->face[2] = 2, b->mesh = 0x123456789abcdefull;
    b->label[0] = 0, b->label[1] = 1, b->label[2] = 1;
    d.lab[0] = b;
    CHECK_OK(lb_session_save(&s, &d, &e), &e);
    char path[4500];
    snprintf(path, sizeof path, "%s/blobs/%llu.lab", dir, (unsigned long long)b->serial);
    lb_doc_free(&d);
    lb_session_close(&s);
    lb_doc d2;
    CHECK_OK(lb_session_open(&s, &d2, dir, NULL, 0, NULL, &resumed, &e), &e);
    CHECK(d2.lab[0] && d2.lab[0]->mesh == 0x123456789abcdefull && d2.lab[0]->face[2] == 2 && d2.lab[0]->label[2] == 1 &&
          d2.lab[0]->label[0] == 0 && d2.lab[0]->P[3] == 0.75);
    ps_prepared sh;
    memset(&sh, 0, sizeof sh);
    sh.shape.mesh.nf = 3, sh.pg.np = 2;
    CHECK(lb_blob_fits(d2.lab[0], &sh, 0x123456789abcdefull) && !lb_blob_fits(d2.lab[0], &sh, 42));
    sh.pg.np = 3;
    CHECK(!lb_blob_fits(d2.lab[0], &sh, 0x123456789abcdefull)); /* other patches */
    sh.pg.np = 2, sh.shape.mesh.nf = 4;
    CHECK(!lb_blob_fits(d2.lab[0], &sh, 0x123456789abcdefull)); /* other faces */
    lb_doc_free(&d2);
    lb_session_close(&s);
    size_t len;
    char *t = slurp(path, &len);
    /* ids out of range under a valid checksum (a file edited or written by a bug): a patch's label of k, a
     * probability that is NaN or negative, a face's segment of nf, a face's label of PS_MAX_LABELS; each
     * refused naming the file, where a label of k once crashed training on the session */
    CHECK(t && len == 120); /* header 48, patches 8, P 32, faces 12, labels 12, checksum 8 */
    if (t && len == 120) {
        static const struct { size_t at; int is_double; double v; const char *what; } bad[] = {
            {52, 0, 2, "a patch's label"}, {64, 1, NAN, "a patch's probability"}, {56, 1, -0.25, "a patch's probability"},
            {96, 0, 3, "a face's segment"}, {104, 0, PS_MAX_LABELS, "a face's label"}};
        for (size_t c = 0; c < sizeof bad / sizeof bad[0]; c++) {
            char *u = malloc(len);
            memcpy(u, t, len);
            if (bad[c].is_double)
                memcpy(u + bad[c].at, &bad[c].v, 8);
            else {
                uint32_t w = (uint32_t)bad[c].v;
                memcpy(u + bad[c].at, &w, 4);
            }
            uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, u, len - 8);
            memcpy(u + len - 8, &h, 8);
            spit(path, u, len);
            free(u);
            CHECK(lb_session_open(&s, &d2, dir, NULL, 0, NULL, &resumed, &e) == PS_EINPUT && strstr(e.msg, path) &&
                  strstr(e.msg, "corrupt labelling") && strstr(e.msg, bad[c].what));
        }
        spit(path, t, len); /* as saved, it reads again */
        CHECK_OK(lb_session_open(&s, &d2, dir, NULL, 0, NULL, &resumed, &e), &e);
        lb_doc_free(&d2);
        lb_session_close(&s);
    }
    /* the same labelling as version 2 wrote it: no labels after the faces, so the segment ids show */
    size_t head = 8 + 4 + 24 + 4;
    CHECK(t && len > head + 16 + 12 + 8);
    if (t && len > head + 16 + 12 + 8) {
        uint32_t ver = 2;
        memcpy(t + 8, &ver, 4);
        len -= 12; /* the three labels before the checksum */
        uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, t, len - 8);
        memcpy(t + len - 8, &h, 8);
        spit(path, t, len);
        CHECK_OK(lb_session_open(&s, &d2, dir, NULL, 0, NULL, &resumed, &e), &e);
        CHECK(d2.lab[0] && d2.lab[0]->mesh == 0x123456789abcdefull && d2.lab[0]->face[2] == 2 &&
              d2.lab[0]->label[2] == 2 && d2.lab[0]->P[0] == 0.75);
        lb_doc_free(&d2);
        lb_session_close(&s);
        /* and as version 1 wrote it: no fingerprint after the header either */
        ver = 1;
        memcpy(t + 8, &ver, 4);
        memmove(t + head, t + head + 8, len - head - 8);
        len -= 8;
        h = ps_fnv1a64(PS_FNV1A_INIT, t, len - 8);
        memcpy(t + len - 8, &h, 8);
        spit(path, t, len);
        CHECK_OK(lb_session_open(&s, &d2, dir, NULL, 0, NULL, &resumed, &e), &e);
        CHECK(d2.lab[0] && d2.lab[0]->mesh == 0 && d2.lab[0]->face[1] == 1 && d2.lab[0]->label[1] == 1 &&
              d2.lab[0]->P[0] == 0.75);
        CHECK(lb_blob_fits(d2.lab[0], &sh, 42) == 0 && (sh.shape.mesh.nf = 3, lb_blob_fits(d2.lab[0], &sh, 42)));
        lb_doc_free(&d2);
        lb_session_close(&s);
    }
    free(t);
    /* ps_mesh_fingerprint: the positions and counts, not the triangles */
    double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t tri[3] = {0, 1, 2}, tri2[3] = {0, 2, 1}, tf[1] = {0};
    ps_mesh m = {3, v, 1, tri, tf, 1}, m2 = {3, v, 1, tri2, tf, 1};
    uint64_t f1 = ps_mesh_fingerprint(&m);
    CHECK(f1 != 0 && f1 == ps_mesh_fingerprint(&m2));
    v[4] = 0.5;
    CHECK(ps_mesh_fingerprint(&m) != f1);
}

/* sdir's session.txt: its path into path, and its text (NULL when it cannot be read) */
static char *session_text(char *path, size_t cap, size_t *len)
{
    snprintf(path, cap, "%s/session.txt", sdir);
    return slurp(path, len);
}

static void test_mutations(void)
{
    const char *dir = sdir;
    char path[4400];
    size_t len;
    char *good = session_text(path, sizeof path, &len);
    CHECK(good && len > 0);
    if (!good)
        return;
    char *orig = malloc(len); /* to put back: the lines below are cut in place */
    if (orig)
        memcpy(orig, good, len);
    /* the file as lines */
    char *lines[256];
    size_t nl = 0;
    for (char *p = good; *p && nl < 256;) {
        lines[nl++] = p;
        char *q = strchr(p, '\n');
        if (!q)
            break;
        *q = 0, p = q + 1;
    }
    static const char *const extra[] = {
        "relabel 1 3:4", "relabel 2 0:1 0:2", "relabel 99 0:1", "relabel 0 -1:3", "relabel 1 5:300", "relabel 1",
        "relabel 0 1:2 junk", "name 5 thumb", "name 0 palm", "name 300 x", "name 1 two words", "name -1 x",
        "name 2 0123456789012345678901234567890123456789", "shape 9 1 1 - - x /nowhere", "box nan nan", "box inf 1",
        "view 1e308 -1e308 0", "view 30 20 0", "view 30 90 1", "view nan 20 1", "current 99999999999999999999", "param nets 0", "param nets 9", "param tune-folds 1",
        "mode sideways", "model 123456", "next -5", "match", "", "   ", "\t", "relabel 1 4294967296:1",
        "name 4 a\tb", "relabel 0 0:0 1:1 2:2 3:3 4:4 5:5 6:6 7:7 8:8 9:9 10:10 11:11 12:12 13:13 14:14 15:15 16:16"};
    static const char alphabet[] = " :-0123456789x\t.e";
    char *buf = malloc(len * 3 + 4096);
    int opened = 0, refused = 0;
    for (int it = 0; it < 2000 && buf; it++) {
        size_t o = 0, kind = next() % 6, at = next() % nl, cut = (size_t)next();
        for (size_t l = 0; l < nl; l++) {
            const char *ln = lines[l];
            size_t m = strlen(ln);
            if (kind == 0 && l == at)
                continue; /* a line dropped */
            if (kind == 2 && l == at && m) { /* a character changed, dropped or added */
                size_t c = next() % m;
                memcpy(buf + o, ln, c), o += c;
                int how = (int)(next() % 3);
                if (how != 1)
                    buf[o++] = alphabet[next() % (sizeof alphabet - 1)];
                size_t rest = how == 2 ? c : c + 1;
                if (rest < m)
                    memcpy(buf + o, ln + rest, m - rest), o += m - rest;
                buf[o++] = '\n';
                continue;
            }
            memcpy(buf + o, ln, m), o += m, buf[o++] = '\n';
            if (kind == 1 && l == at)
                memcpy(buf + o, ln, m), o += m, buf[o++] = '\n'; /* a line doubled */
            if (kind == 4 && l == at) { /* a line of any kind, with odd values */
                const char *x = extra[next() % (sizeof extra / sizeof extra[0])];
                size_t xm = strlen(x);
                memcpy(buf + o, x, xm), o += xm, buf[o++] = '\n';
            }
        }
        if (kind == 3)
            o = o ? cut % o : 0; /* the file cut short */
        if (kind == 5 && o) /* no final newline */
            o--;
        spit(path, buf, o);
        ps_error e;
        int rc;
        char *t1 = open_save(dir, &rc, &e);
        if (!t1) {
            /* bad input, naming the file: session.txt and its line, or a model or blob it names */
            int named = rc == PS_EINPUT && strstr(e.msg, dir) != NULL;
            if (!named)
                fprintf(stderr, "  mutation %d (kind %zu): rc %d '%s'\n", it, kind, rc, e.msg);
            CHECK(named);
            if (getenv("SESSION_TEST_VERBOSE"))
                fprintf(stderr, "  refused: %s\n", e.msg);
            refused++;
            continue;
        }
        opened++;
        char *t2 = open_save(dir, &rc, &e); /* the saved file is a fixed point */
        CHECK(t2 && strcmp(t1, t2) == 0);
        if (!t2)
            fprintf(stderr, "  mutation %d (kind %zu) saved a file that does not reopen: %s\n", it, kind, e.msg);
        if (t2 && strcmp(t1, t2) != 0 && getenv("SESSION_TEST_VERBOSE"))
            fprintf(stderr, "  mutation %d (kind %zu) saved\n%s  and then\n%s", it, kind, t1, t2);
        free(t1), free(t2);
    }
    printf("  2000 mutations: %d opened (and saved to a fixed point), %d refused\n", opened, refused);
    CHECK(opened > 100 && refused > 100); /* both sides were exercised */
    if (orig)
        spit(path, orig, len);
    free(buf), free(good), free(orig);
}

/* A shape's stem names its files in labels/, predicted/, png/ and reference/: a stem with a '/' (which
 * would write outside the session) or one that another shape has is refused at its line. */
static void test_stems(void)
{
    const char *dir = sdir;
    char path[4400];
    size_t len;
    char *good = session_text(path, sizeof path, &len);
    CHECK(good && strstr(good, "\nshape 1 "));
    if (!good || !strstr(good, "\nshape 1 "))
        return;
    char stem0[64] = "", *buf = malloc(len + 4096);
    sscanf(strstr(good, "\nshape 0 "), "\nshape 0 %*s %*s %*s %*s %63s", stem0);
    static const char *const bad[] = {"../escape", "a/b", "/abs", NULL};
    for (int c = 0; c < 4; c++) {
        const char *stem = bad[c] ? bad[c] : stem0; /* last: shape 1 named as shape 0 */
        const char *line = strstr(good, bad[c] ? "\nshape 0 " : "\nshape 1 ") + 1;
        /* the stem is the sixth word of the line */
        const char *p = line;
        for (int w = 0; w < 6; w++)
            p = strchr(p, ' ') + 1;
        const char *q = strchr(p, ' ');
        size_t o = (size_t)(p - good);
        memcpy(buf, good, o);
        o += (size_t)sprintf(buf + o, "%s", stem);
        memcpy(buf + o, q, len - (size_t)(q - good)), o += len - (size_t)(q - good);
        spit(path, buf, o);
        ps_error e;
        int rc;
        char *t = open_save(dir, &rc, &e);
        CHECK(!t && rc == PS_EINPUT && strstr(e.msg, "session.txt:") && strstr(e.msg, "cannot read"));
        free(t);
    }
    spit(path, good, len);
    ps_error e;
    int rc;
    char *t = open_save(dir, &rc, &e); /* and the file as saved opens */
    CHECK(t != NULL);
    free(t), free(buf), free(good);
}

int main(void)
{
    char dir[] = "/tmp/peakseg-session-test.XXXXXX";
    if (!mkdtemp(dir))
        return 1;
    static char mesh[NPATHS][4200];
    for (int i = 0; i < NPATHS; i++) { /* the session only names its meshes */
        snprintf(mesh[i], sizeof mesh[i], "%s/m%d.off", dir, i);
        spit(mesh[i], "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 35);
        paths[i] = mesh[i];
    }
    snprintf(sdir, sizeof sdir, "%s/s", dir);
    RUN(test_round_trip);
    RUN(test_blobs);
    RUN(test_mutations);
    RUN(test_stems);
    if (tl_remove_tree(dir) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return tl_failures ? 1 : 0;
}
