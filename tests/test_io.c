/* test_io.c — mesh file round trips in all four formats, the native and OpenMesh OFF readers agreeing,
 * polygon triangulation, and bad files: each must fail with PS_EINPUT and a message naming the file
 * (and the line, for text formats), quickly and without a giant allocation. */
#include "shapes.h"
#include "testlib.h"

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "../core/io/mesh_write.h"
#include "../core/seg_io.h"
#include "../core/shape.h"

static char dir[64];

static const char *put(const char *name, const char *data, size_t len)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    fwrite(data, 1, len, f);
    fclose(f);
    return path;
}

static void round_trip(void)
{
    const char *ext[] = {"off", "obj", "ply", "stl"};
    for (int k = 0; k < 4; k++) {
        ps_mesh m, r;
        shape_icosphere(&m, 1.5, 2);
        char path[256];
        snprintf(path, sizeof path, "%s/sphere.%s", dir, ext[k]);
        ps_error e;
        ps_error_clear(&e);
        CHECK_OK(ps_mesh_write(&m, path, &e), &e);
        CHECK_OK(ps_mesh_load(path, PS_READER_AUTO, NULL, &r, &e), &e);
        CHECK(r.nt == m.nt && r.nf == m.nt);
        CHECK(r.nv == m.nv); /* STL: OpenMesh merges equal points, which here gives back the same count */
        /* text formats are exact through the native OFF reader; OpenMesh reads single precision */
        double tol = k == 0 ? 0.0 : 1e-6;
        double worst = 0;
        for (size_t t = 0; t < m.nt && t < r.nt; t++)
            for (int c = 0; c < 3; c++)
                for (int d = 0; d < 3; d++) {
                    double a = m.v[3 * (size_t)m.tri[3 * t + c] + d], b = r.v[3 * (size_t)r.tri[3 * t + c] + d];
                    if (fabs(a - b) > worst)
                        worst = fabs(a - b);
                }
        printf("  %s: %zu triangles, largest coordinate difference %.3g\n", ext[k], r.nt, worst);
        CHECK(worst <= tol);
        ps_mesh_free(&m), ps_mesh_free(&r);
    }
}

/* A UTF-8 byte-order mark before an OFF or a .seg (Windows editors write one) is skipped, so the file reads
 * as without it; one anywhere else is still an error, at its line. */
static void byte_order_mark(void)
{
    static const char off[] = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    char bom[sizeof off + 3] = "\xEF\xBB\xBF";
    memcpy(bom + 3, off, sizeof off);
    ps_mesh a, b;
    ps_error e;
    CHECK_OK(ps_mesh_load(put("plain.off", off, sizeof off - 1), PS_READER_NATIVE, NULL, &a, &e), &e);
    CHECK_OK(ps_mesh_load(put("bom.off", bom, sizeof bom - 1), PS_READER_NATIVE, NULL, &b, &e), &e);
    CHECK(a.nv == b.nv && a.nt == b.nt && !memcmp(a.v, b.v, a.nv * 3 * sizeof *a.v) &&
          !memcmp(a.tri, b.tri, a.nt * 3 * sizeof *a.tri));
    ps_mesh_free(&a), ps_mesh_free(&b);
    uint32_t *l;
    size_t n;
    CHECK_OK(ps_seg_read(put("bom.seg", "\xEF\xBB\xBF" "3\n1\n2\n", 9), 3, &l, &n, &e), &e);
    CHECK(n == 3 && l[0] == 3 && l[1] == 1 && l[2] == 2);
    free(l);
    CHECK(ps_seg_read(put("mid.seg", "3\n\xEF\xBB\xBF" "1\n2\n", 9), 3, &l, &n, &e) == PS_EINPUT &&
          strstr(e.msg, "mid.seg:2:"));
}

/* A path without a known extension (/dev/stdin, a process substitution) is read when its content is OFF,
 * through a pipe too, and reads as the same file named .off; any other content, or asking OpenMesh for it
 * (which opens the path again by extension), is refused naming the path. */
static void no_extension(void)
{
    static const char off[] = "\xEF\xBB\xBF# made by hand\n\nCOFF\n3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n";
    ps_mesh a, b, c;
    ps_error e;
    CHECK_OK(ps_mesh_load(put("tri.off", off, sizeof off - 1), PS_READER_AUTO, NULL, &a, &e), &e);
    ps_reader used = PS_READER_OPENMESH;
    CHECK_OK(ps_mesh_load(put("tri", off, sizeof off - 1), PS_READER_AUTO, &used, &b, &e), &e);
    CHECK(used == PS_READER_NATIVE && a.nv == b.nv && a.nt == b.nt && !memcmp(a.v, b.v, a.nv * 3 * sizeof *a.v));
    int fd[2];
    CHECK(pipe(fd) == 0);
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        _exit(write(fd[1], off, sizeof off - 1) == (ssize_t)(sizeof off - 1) ? 0 : 1);
    }
    close(fd[1]);
    char path[64];
    snprintf(path, sizeof path, "/dev/fd/%d", fd[0]);
    CHECK_OK(ps_mesh_load(path, PS_READER_AUTO, NULL, &c, &e), &e);
    CHECK(c.nt == a.nt && !memcmp(c.v, a.v, a.nv * 3 * sizeof *a.v));
    close(fd[0]);
    waitpid(pid, NULL, 0);
    ps_mesh_free(&a), ps_mesh_free(&b), ps_mesh_free(&c);
    static const char ply[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const char *pp = put("tri-ply", ply, sizeof ply - 1);
    CHECK(ps_mesh_load(pp, PS_READER_AUTO, NULL, &a, &e) == PS_EINPUT && strstr(e.msg, "tri-ply: unknown mesh extension") &&
          strstr(e.msg, "not OFF"));
    printf("  %s\n", e.msg);
    CHECK(ps_mesh_load(put("tri", off, sizeof off - 1), PS_READER_OPENMESH, NULL, &a, &e) == PS_EINPUT &&
          strstr(e.msg, "unknown mesh extension"));
    /* a header-less OFF (the counts first) is legal with the extension but not recognised without one */
    static const char bare[] = "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    CHECK_OK(ps_mesh_load(put("bare.off", bare, sizeof bare - 1), PS_READER_AUTO, NULL, &a, &e), &e);
    ps_mesh_free(&a);
    CHECK(ps_mesh_load(put("bare", bare, sizeof bare - 1), PS_READER_AUTO, NULL, &a, &e) == PS_EINPUT);
}

static void readers_agree(void)
{
    /* a quad, an L-shaped hexagon (non-convex) and a triangle, with comments and colours to skip */
    /* (OpenMesh's OFF reader does not accept '#' comments; the native one does, tested below) */
    const char *off = "OFF\n10 3 0\n"
                      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                      "2 0 0\n4 0 0\n4 1 0\n3 1 0\n3 2 0\n2 2 0\n"
                      "4 0 1 2 3\n6 4 5 6 7 8 9\n3 0 1 3\n";
    const char *path = put("poly.off", off, strlen(off));
    ps_mesh a, b;
    ps_error e;
    ps_error_clear(&e);
    CHECK_OK(ps_mesh_load(path, PS_READER_NATIVE, NULL, &a, &e), &e);
    CHECK_OK(ps_mesh_load(path, PS_READER_OPENMESH, NULL, &b, &e), &e);
    CHECK(a.nf == 3 && a.nt == 2 + 4 + 1);
    CHECK(a.nt == b.nt && a.nv == b.nv);
    for (size_t t = 0; t < a.nt && t < b.nt; t++) {
        CHECK(a.tri_face[t] == b.tri_face[t]);
        for (int c = 0; c < 3; c++)
            CHECK(a.tri[3 * t + c] == b.tri[3 * t + c]);
    }
    uint32_t expect_face[7] = {0, 0, 1, 1, 1, 1, 2};
    for (size_t t = 0; t < 7 && t < a.nt; t++)
        CHECK(a.tri_face[t] == expect_face[t]);
    /* the L-hexagon's triangles cover its area (3) exactly: no triangle outside it */
    double area = 0;
    for (size_t t = 2; t < 6; t++) {
        const double *p = a.v + 3 * (size_t)a.tri[3 * t], *q = a.v + 3 * (size_t)a.tri[3 * t + 1],
                     *r = a.v + 3 * (size_t)a.tri[3 * t + 2];
        area += 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
    }
    CHECK_NEAR(area, 3.0, 1e-12);
    ps_mesh_free(&a), ps_mesh_free(&b);
    /* the native reader also takes comments, colours after a face and a header on one line */
    const char *off2 = "OFF 4 2 0 # counts\n# a comment line\n0 0 0\n1 0 0 # x\n1 1 0\n\n0 1 0\n3 0 1 2 255 0 0\n3 0 2 3 0.5 0.5 0.5 1\n";
    path = put("comments.off", off2, strlen(off2));
    CHECK_OK(ps_mesh_load(path, PS_READER_NATIVE, NULL, &a, &e), &e);
    CHECK(a.nv == 4 && a.nt == 2 && a.tri[5] == 3);
    ps_mesh_free(&a);
}

typedef struct bad {
    const char *name, *data;
    size_t len; /* 0: strlen */
    const char *expect; /* substring of the message */
} bad;

static void bad_files(void)
{
    static char stl_short[200];
    memset(stl_short, 0, sizeof stl_short);
    stl_short[80] = 5; /* says 5 triangles, holds 2 */
    const bad cases[] = {
        {"empty.off", "", 0, "empty file"},
        {"nocounts.off", "OFF\n", 0, ":2: expected vertex and face counts"},
        {"shortv.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", 0, "vertices"},
        {"shortf.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 0, "faces"},
        {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", 0, ":4: vertex 1 has a non-finite"},
        {"inf.off", "OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n", 0, ":4:"},
        {"word.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", 0, ":4: vertex 1: expected 3 numbers"},
        {"split.off", "OFF\n3 1 0\n0 0\n0\n1 0 0\n0 1 0\n3 0 1 2\n", 0, ":3: vertex 0: expected 3 numbers"},
        {"splitf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n2\n", 0, ":6: face 0: expected 3 vertex indices"},
        {"garbage.off", "\x01\x02garbage", 0, "not an OFF file"},
        {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", 0, ":6: face 0 refers to vertex 5"},
        {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", 0, ":6: face 0 refers to vertex -1"},
        {"huge.off", "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 0, "more than the"},
        {"gon.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n99999999 0 1 2\n", 0, "declares 99999999 vertices"},
        {"twogon.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 0, ":6: face 0 has 2 vertices"},
        {"nofaces.off", "OFF\n0 0 0\n", 0, "empty"},
        {"negcount.off", "OFF\n-3 1 0\n", 0, "negative counts"},
        {"binary.off", "OFF BINARY\n\0\0\0\3", 15, "binary OFF is not supported"},
        {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 0, ":4: face refers to vertex 4"},
        {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 0, ":4: face refers to vertex 0"},
        {"short.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 0, ":1: vertex needs three numbers"},
        {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", 0, ":2: non-finite"},
        {"empty.obj", "# nothing\n", 0, "empty"},
        {"ff.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf\ff /-1\n", 0, ":4: control character 0x0c"},
        {"crkey.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf\r/-1 1 2\n", 0, ":4: face: expected a vertex index"},
        {"trunc2.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 30\nproperty float x\nproperty float y\n"
                       "property float z\nend_header\n\1\2\3\4\5\6\7\10\11\12\13\14\15\16\17\20\21\22\23\24\25\26\27\30\31\32\33\34\35\36\37\40\41\42\43\44\45\46\47\50\51\52\53\54\55\56\57\60\61\62\63\64\65\66\67\70\71\72",
         0, "truncated"},
        {"trunc.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 10\nproperty list uchar int vertex_indices\nend_header\n\1\2\3",
         0, "declares 1000 records"},
        {"hugecount.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n",
         0, "declares 1000000000000"},
        {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", 0, "lacks x, y, z"},
        {"notply.ply", "plx\n", 0, "no 'ply' magic"},
        /* a header line is one record: OpenMesh looped forever on a name taken from the next line */
        {"noname.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float\n"
                       "z element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
         0, ":6: property without a name"},
        {"extra.ply", "ply\nformat ascii 1.0\nelement vertex 3 face\nproperty float x\nproperty float y\nproperty float z\n"
                      "end_header\n0 0 0\n1 0 0\n0 1 0\n",
         0, ":3: unexpected 'face' at the end of a PLY header line"},
        {"trunc.stl", stl_short, sizeof stl_short, "does not match its triangle count"},
        {"facet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n", 0,
         ":2: facet has 2 vertices"},
        {"tiny.stl", "abc", 0, "not an STL file"},
        {"mesh.xyz", "0.5 1 2\n", 0, "unknown mesh extension"}, /* OFF content would be read (no_extension) */
        {"nul.off", "OFF\n3 1 0\n0 0 0\n1 0\0 0\n0 1 0\n3 0 1 2\n", 34, ":4: NUL byte"},
        {"nul.obj", "v 0 0 0\0\nv 1 0 0\n", 17, "NUL byte"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const bad *c = &cases[i];
        const char *path = put(c->name, c->data, c->len ? c->len : strlen(c->data));
        for (int r = 0; r < 2; r++) {
            ps_reader rd = r ? PS_READER_OPENMESH : PS_READER_AUTO;
            if (r && strcmp(c->name, "nocounts.off") == 0)
                continue; /* canonical-layout refusal comes first there; covered by noncanonical below */
            ps_mesh m;
            ps_error e;
            ps_error_clear(&e);
            clock_t t0 = clock();
            int rc = ps_mesh_load(path, rd, NULL, &m, &e);
            double secs = (double)(clock() - t0) / CLOCKS_PER_SEC;
            int ok = rc == PS_EINPUT && strstr(e.msg, c->name) && strstr(e.msg, c->expect) && secs < 1.0;
            if (!ok)
                fprintf(stderr, "  %s (%s reader): rc %d, %.2fs, message '%s', expected '%s'\n", c->name,
                        r ? "openmesh" : "auto", rc, secs, e.msg, c->expect);
            CHECK(ok);
            if (rc == PS_OK)
                ps_mesh_free(&m);
        }
    }
    ps_mesh m;
    ps_error e;
    ps_error_clear(&e);
    const char *nc = "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const char *ncp = put("noncanonical.off", nc, strlen(nc));
    CHECK(ps_mesh_load(ncp, PS_READER_NATIVE, NULL, &m, &e) == PS_OK);
    ps_mesh_free(&m);
    CHECK(ps_mesh_load(ncp, PS_READER_OPENMESH, NULL, &m, &e) == PS_EINPUT && strstr(e.msg, "use the native reader"));
    /* no edge count: OpenMesh would take it from the next line and read every vertex shifted (one face of
     * two lost here, silently; 24 GB for the fuzzer's file) */
    const char *n2 = "OFF\n4 2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";
    const char *n2p = put("twocounts.off", n2, strlen(n2));
    CHECK(ps_mesh_load(n2p, PS_READER_NATIVE, NULL, &m, &e) == PS_OK && m.nf == 2);
    ps_mesh_free(&m);
    CHECK(ps_mesh_load(n2p, PS_READER_OPENMESH, NULL, &m, &e) == PS_EINPUT && strstr(e.msg, "three counts"));
    CHECK(ps_mesh_load("/nonexistent/x.off", PS_READER_AUTO, NULL, &m, &e) == PS_EINPUT && strstr(e.msg, "cannot open"));
    char sub[128];
    snprintf(sub, sizeof sub, "%s/adir.off", dir);
    mkdir(sub, 0700);
    CHECK(ps_mesh_load(sub, PS_READER_AUTO, NULL, &m, &e) == PS_EINPUT && strstr(e.msg, "is a directory"));
    /* a pipe: read to its end natively; OpenMesh, which would open it a second time, refuses it */
    char fifo[128];
    snprintf(fifo, sizeof fifo, "%s/piped.off", dir);
    CHECK(mkfifo(fifo, 0600) == 0);
    pid_t pid = fork();
    if (pid == 0) { /* the writer: the two-face tetrahedron part above, in one go */
        alarm(10);
        FILE *w = fopen(fifo, "wb");
        _exit(w && fputs(n2, w) >= 0 && fclose(w) == 0 ? 0 : 1);
    }
    CHECK(ps_mesh_load(fifo, PS_READER_NATIVE, NULL, &m, &e) == PS_OK && m.nf == 2 && m.nv == 4);
    ps_mesh_free(&m);
    int status = 1;
    waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    CHECK(ps_mesh_load(fifo, PS_READER_OPENMESH, NULL, &m, &e) == PS_EINPUT && strstr(e.msg, "not a regular file"));
}

static void regressions(void)
{
    /* every input the fuzzer ever crashed on stays here and must load or fail cleanly */
    const char *src = getenv("TESTS_SRC");
    if (!src)
        return;
    char list[512];
    snprintf(list, sizeof list, "%s/fuzz/regressions", src);
    DIR *d = opendir(list);
    int n = 0;
    struct dirent *de;
    while (d && (de = readdir(d))) {
        if (de->d_name[0] == '.')
            continue;
        /* a fuzzer input: the first byte picks the format, the rest is the file (see fuzz_mesh.c) */
        char path[800];
        snprintf(path, sizeof path, "%s/%s", list, de->d_name);
        FILE *f = fopen(path, "rb");
        static unsigned char buf[1 << 20];
        size_t len = f ? fread(buf, 1, sizeof buf, f) : 0;
        if (f)
            fclose(f);
        if (len < 1)
            continue;
        static const char *ext[] = {"off", "obj", "ply", "stl"};
        char name[64];
        snprintf(name, sizeof name, "regression.%s", ext[buf[0] & 3]);
        const char *tmp = put(name, (const char *)buf + 1, len - 1);
        for (int r = 0; r < 2; r++) {
            ps_shape s;
            ps_error e;
            ps_error_clear(&e);
            int rc = ps_shape_load(tmp, r ? PS_READER_OPENMESH : PS_READER_AUTO, &s, &e);
            CHECK(rc == PS_OK || rc == PS_EINPUT);
            if (rc == PS_OK)
                ps_shape_free(&s);
        }
        n++;
    }
    if (d)
        closedir(d);
    printf("  %d regression inputs\n", n);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/peakseg-io.XXXXXX");
    if (!mkdtemp(dir))
        return 1;
    RUN(round_trip);
    RUN(byte_order_mark);
    RUN(no_extension);
    RUN(readers_agree);
    RUN(bad_files);
    RUN(regressions);
    if (tl_remove_tree(dir) != 0)
        return 1;
    TEST_END();
}
