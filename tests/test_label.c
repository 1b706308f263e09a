/* test_label.c — the workstation's pieces that need no terminal: the braille plotter (dot layout against
 * Unicode's numbering, clipping, one colour per cell by majority), keystroke scripts (names, round trip
 * through --record's names, errors with line and column), the prepared-shape cache (a hit equals a fresh
 * preparation bit for bit; a corrupt entry is recomputed), soft probabilities of a row range, and the
 * overlays' word wrap (rows fit, words kept in order, greedy, hanging under the key column, UTF-8 whole). */
#include "testlib.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../core/dpc.h"
#include "../core/prep_cache.h"
#include "../core/io/mesh_write.h"
#include "../tui/label/braille.h"
#include "../tui/label/keys.h"
#include "../tui/wrap.h"
#include "shapes.h"

static void braille_layout(void)
{
    /* Unicode braille: dots 1-3 down the left column (bits 0-2), 4-6 down the right (bits 3-5), 7 and 8
     * below (bits 6, 7). U+28FF is all eight. */
    CHECK(lb_braille_bit(0, 0) == 0x01 && lb_braille_bit(0, 1) == 0x02 && lb_braille_bit(0, 2) == 0x04);
    CHECK(lb_braille_bit(1, 0) == 0x08 && lb_braille_bit(1, 1) == 0x10 && lb_braille_bit(1, 2) == 0x20);
    CHECK(lb_braille_bit(0, 3) == 0x40 && lb_braille_bit(1, 3) == 0x80);
    lb_braille b;
    CHECK(lb_braille_init(&b, 3, 2) == 0);
    for (int y = 0; y < 4; y++)
        for (int x = 0; x < 2; x++)
            lb_braille_set(&b, 2 + x, 4 + y, 5); /* all of cell (1, 1) */
    char g[4];
    lb_braille_glyph(&b, 1, 1, 0, g);
    CHECK(strcmp(g, "\xe2\xa3\xbf") == 0); /* U+28FF */
    lb_braille_set(&b, 0, 0, 1);
    lb_braille_glyph(&b, 0, 0, 0, g);
    CHECK(strcmp(g, "\xe2\xa0\x81") == 0); /* U+2801: dot 1 only */
    lb_braille_set(&b, 5, 7, 2);            /* bottom-right dot of the last cell: dot 8 */
    CHECK(lb_braille_mask(&b, 2, 1) == 0x80);
    lb_braille_glyph(&b, 2, 0, 0, g);
    CHECK(strcmp(g, " ") == 0);
    lb_braille_glyph(&b, 1, 1, 1, g); /* ASCII fallback by dot count */
    CHECK(strcmp(g, "#") == 0);
    lb_braille_glyph(&b, 0, 0, 1, g);
    CHECK(strcmp(g, ".") == 0);
    lb_braille_free(&b);
}

static void braille_clipping(void)
{
    lb_braille b;
    CHECK(lb_braille_init(&b, 2, 2) == 0);
    int pts[][2] = {{-1, 0}, {0, -1}, {4, 0}, {0, 8}, {1000000, 5}, {-7, -7}};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++)
        lb_braille_set(&b, pts[i][0], pts[i][1], 0);
    for (int y = 0; y < 2; y++)
        for (int x = 0; x < 2; x++)
            CHECK(lb_braille_mask(&b, x, y) == 0 && lb_braille_colour(&b, x, y) == -1);
    lb_braille_set(&b, 3, 7, 0); /* the last dot inside */
    CHECK(lb_braille_mask(&b, 1, 1) == 0x80);
    CHECK(lb_braille_mask(&b, 9, 9) == 0); /* out-of-range queries are empty, not a crash */
    lb_braille_free(&b);
}

static void braille_colour(void)
{
    lb_braille b;
    CHECK(lb_braille_init(&b, 1, 1) == 0);
    lb_braille_set(&b, 0, 0, 7);
    lb_braille_set(&b, 1, 0, 3);
    lb_braille_set(&b, 0, 1, 3);
    CHECK(lb_braille_colour(&b, 0, 0) == 3); /* the majority */
    lb_braille_set(&b, 1, 1, 7);
    CHECK(lb_braille_colour(&b, 0, 0) == 3); /* a tie goes to the lower index */
    lb_braille_set(&b, 0, 2, 7);
    CHECK(lb_braille_colour(&b, 0, 0) == 7);
    lb_braille_set(&b, 0, 3, 999); /* out-of-range colours are clamped, never written out of bounds */
    CHECK(lb_braille_colour(&b, 0, 0) == 7);
    lb_braille_clear(&b);
    CHECK(lb_braille_colour(&b, 0, 0) == -1 && lb_braille_mask(&b, 0, 0) == 0);
    lb_braille_free(&b);
}

static void keys_parse(void)
{
    const char *s = "ab<Left><S-Up><C-r><Esc>\n<Space><Enter><lt><Resize:60x20><s-tab><PageDown>";
    lb_keys k;
    char msg[200];
    CHECK(lb_keys_parse(s, strlen(s), &k, msg, sizeof msg) == 0);
    int want[] = {'a', 'b', LB_K_LEFT, LB_K_UP + LB_K_SHIFT, 18, LB_K_ESC, ' ', LB_K_ENTER, '<', LB_K_RESIZE,
                  LB_K_BTAB, LB_K_PGDN};
    CHECK(k.n == sizeof want / sizeof want[0]);
    for (size_t i = 0; i < k.n && i < sizeof want / sizeof want[0]; i++)
        CHECK(k.k[i].code == want[i]);
    CHECK(k.n > 9 && k.k[9].w == 60 && k.k[9].h == 20);
    /* names round-trip: what --record writes parses back to the same keys */
    char buf[2000] = "";
    for (size_t i = 0; i < k.n; i++) {
        char n[32];
        strcat(buf, lb_key_name(k.k[i], n, sizeof n));
    }
    lb_keys k2;
    CHECK(lb_keys_parse(buf, strlen(buf), &k2, msg, sizeof msg) == 0);
    CHECK(k2.n == k.n);
    for (size_t i = 0; i < k.n && i < k2.n; i++)
        CHECK(k.k[i].code == k2.k[i].code && k.k[i].w == k2.k[i].w && k.k[i].h == k2.k[i].h);
    lb_keys_free(&k), lb_keys_free(&k2);
}

static void keys_errors(void)
{
    lb_keys k;
    char msg[200];
    const char *bad[] = {"ab\n <Foo>", "<Left", "<C-1>", "<Resize:5x5>", "x\ty", "<S-a>"};
    const char *where[] = {"2:2:", "1:1:", "1:1:", "1:1:", "1:2:", "1:1:"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        msg[0] = 0;
        CHECK(lb_keys_parse(bad[i], strlen(bad[i]), &k, msg, sizeof msg) == -1);
        CHECK(strncmp(msg, where[i], strlen(where[i])) == 0);
        CHECK(k.n == 0 && k.k == NULL);
    }
    lb_keys_parse("<Foo>", 5, &k, msg, sizeof msg);
    CHECK(strstr(msg, "unknown key <Foo>") != NULL);
}

/* Scripts made of random fragments of the syntax: each parses, and then what --record would write parses
 * back to the same keys, or is refused with "LINE:COL: " and no keys. */
static void keys_random(void)
{
    static const char *const frag[] = {"<", ">", "S-", "C-", "Left", "Up", "Resize:", "60", "x", "20", "Enter",
                                       "lt", "a", "Z", " ", "\n", "\r", "\t", "\xc3\xa9", "\xe2\x96", "0", "-",
                                       "Tab", "F1", "PageDown", "<Esc>", "<C-r>", "q", "999999999999"};
    uint64_t x = 0x2545F4914F6CDD1Dull;
    int good = 0, bad = 0;
    for (int it = 0; it < 5000; it++) {
        char text[400];
        size_t n = 0;
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        int parts = 1 + (int)(x % 12);
        for (int q = 0; q < parts; q++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            const char *f = frag[(x >> 16) % (sizeof frag / sizeof frag[0])];
            size_t m = strlen(f);
            memcpy(text + n, f, m), n += m;
        }
        lb_keys k;
        char msg[200];
        msg[0] = 0;
        if (lb_keys_parse(text, n, &k, msg, sizeof msg) == 0) {
            good++;
            char rec[8000] = "";
            for (size_t i = 0; i < k.n; i++) {
                char nm[32];
                strcat(rec, lb_key_name(k.k[i], nm, sizeof nm));
            }
            lb_keys k2;
            int rc = lb_keys_parse(rec, strlen(rec), &k2, msg, sizeof msg);
            CHECK(rc == 0 && k2.n == k.n);
            for (size_t i = 0; rc == 0 && i < k.n && i < k2.n; i++)
                CHECK(k.k[i].code == k2.k[i].code && k.k[i].w == k2.k[i].w && k.k[i].h == k2.k[i].h);
            if (rc == 0)
                lb_keys_free(&k2);
            lb_keys_free(&k);
        } else {
            bad++;
            unsigned line, col;
            int used = 0;
            CHECK(sscanf(msg, "%u:%u: %n", &line, &col, &used) == 2 && used > 0 && line >= 1 && col >= 1);
            CHECK(k.n == 0 && k.k == NULL);
        }
    }
    printf("  5000 random scripts: %d parsed and round-tripped, %d refused at a line and column\n", good, bad);
    CHECK(good > 500 && bad > 500);
}

static void prep_cache_equals_fresh(void)
{
    char dir[] = "/tmp/peakseg-test-cacheXXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char mesh[256];
    snprintf(mesh, sizeof mesh, "%s/torus.off", dir);
    ps_mesh m;
    ps_error e;
    shape_torus(&m, 1.0, 0.35, 48, 24);
    CHECK_OK(ps_mesh_write(&m, mesh, &e), &e);
    ps_mesh_free(&m);
    ps_seg_params p;
    ps_seg_params_default(&p);
    p.patches = 60;
    ps_prepared a, b, c;
    int hit = -1;
    uint64_t k1 = 0, k2 = 0;
    CHECK_OK(ps_prepare(mesh, &p, &a, &e), &e);
    CHECK_OK(ps_prepare_cached(mesh, &p, dir, &b, &hit, &k1, &e), &e);
    CHECK(hit == 0);
    CHECK_OK(ps_prepare_cached(mesh, &p, dir, &c, &hit, &k2, &e), &e);
    CHECK(hit == 1 && k1 == k2 && k1 != 0);
    size_t nt = a.shape.mesh.nt, nd = ps_n_descriptors;
    CHECK(b.pg.np == a.pg.np && c.pg.np == a.pg.np && c.pg.ne == a.pg.ne);
    CHECK(memcmp(a.tri_feat, c.tri_feat, nt * nd * sizeof *a.tri_feat) == 0);
    CHECK(memcmp(a.pg.patch, c.pg.patch, nt * sizeof *a.pg.patch) == 0);
    CHECK(memcmp(a.pg.feat, c.pg.feat, a.pg.np * nd * sizeof *a.pg.feat) == 0);
    CHECK(memcmp(a.pg.smooth, c.pg.smooth, a.pg.ne * sizeof *a.pg.smooth) == 0);
    ps_prepared_free(&c);
    /* another parameter is another key */
    p.patches = 61;
    CHECK(ps_prep_key(mesh, &p, &e) != k1);
    p.patches = 60;
    /* corrupt the entry: it must be recomputed (hit 0), and the result still equal */
    char entry[400];
    snprintf(entry, sizeof entry, "%s/%016llx.prep", dir, (unsigned long long)k1);
    FILE *f = fopen(entry, "r+b");
    CHECK(f != NULL);
    if (f) {
        fseek(f, 100, SEEK_SET);
        fputc(0x5a, f);
        fclose(f);
    }
    CHECK_OK(ps_prepare_cached(mesh, &p, dir, &c, &hit, NULL, &e), &e);
    CHECK(hit == 0);
    CHECK(memcmp(a.tri_feat, c.tri_feat, nt * nd * sizeof *a.tri_feat) == 0);
    CHECK(memcmp(a.tri_feat, b.tri_feat, nt * nd * sizeof *a.tri_feat) == 0); /* written on a miss, weighted */
    CHECK(memcmp(a.pg.feat, b.pg.feat, a.pg.np * nd * sizeof *a.pg.feat) == 0);
    ps_prepared_free(&a), ps_prepared_free(&b), ps_prepared_free(&c);
    /* one entry serves every weighting and representative (the workstation's keys 1-5): the same key, a hit,
     * and bit for bit what preparing with them gives; the unweighted features reweight to any other */
    ps_seg_params q = p;
    q.weight[0] = 1, q.weight[2] = 1, q.weight[3] = 0.01, q.weight[4] = 0.3;
    q.rep = p.rep == PS_REP_AREA_MEAN ? PS_REP_CLOSEST_TO_MEAN : PS_REP_AREA_MEAN;
    CHECK(ps_prep_key(mesh, &q, &e) == k1);
    double *unw = NULL;
    CHECK_OK(ps_prepare(mesh, &q, &a, &e), &e);
    CHECK_OK(ps_prepare_cached_unweighted(mesh, &q, dir, k1, &c, &hit, &unw, &e), &e);
    CHECK(hit == 1 && unw != NULL);
    CHECK(memcmp(a.tri_feat, c.tri_feat, nt * nd * sizeof *a.tri_feat) == 0);
    CHECK(a.pg.np == c.pg.np && memcmp(a.pg.feat, c.pg.feat, a.pg.np * nd * sizeof *a.pg.feat) == 0);
    CHECK_OK(ps_prepare(mesh, &p, &b, &e), &e);
    CHECK_OK(ps_prepared_reweight(&c, unw, p.weight, p.rep, &e), &e);
    CHECK(memcmp(b.tri_feat, c.tri_feat, nt * nd * sizeof *b.tri_feat) == 0);
    CHECK(memcmp(b.pg.feat, c.pg.feat, b.pg.np * nd * sizeof *b.pg.feat) == 0);
    CHECK(memcmp(b.pg.smooth, c.pg.smooth, b.pg.ne * sizeof *b.pg.smooth) == 0);
    free(unw);
    ps_prepared_free(&a), ps_prepared_free(&b), ps_prepared_free(&c);
    unlink(entry), unlink(mesh);
    rmdir(dir);
}

static void soft_rows_equal_full(void)
{
    enum { N = 300, D = 3 };
    double x[N * D];
    uint64_t s = 11;
    for (int i = 0; i < N * D; i++) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        x[i] = (double)(s >> 11) * 0x1.0p-53 + (i / D < N / 2 ? 0 : 3);
    }
    ps_dpc_params dp;
    ps_dpc_params_default(&dp);
    ps_dpc d;
    ps_error e;
    CHECK_OK(ps_dpc_compute(x, N, D, &dp, &d, &e), &e);
    uint32_t c[8], lab[N];
    size_t k = ps_dpc_centers_auto(&d, 8, c, 8);
    CHECK(k >= 2);
    CHECK_OK(ps_dpc_assign(&d, c, k, lab, &e), &e);
    double *full = malloc(N * k * sizeof *full), *part = malloc(100 * k * sizeof *part);
    CHECK_OK(ps_dpc_soft(&d, x, lab, k, full, &e), &e);
    CHECK_OK(ps_dpc_soft_rows(&d, x, lab, k, 120, 220, part, &e), &e);
    CHECK(memcmp(full + 120 * k, part, 100 * k * sizeof *part) == 0);
    CHECK(ps_dpc_soft_rows(&d, x, lab, k, 220, 120, part, &e) == PS_EUSAGE);
    CHECK(ps_dpc_soft_rows(&d, x, lab, k, 0, N + 1, part, &e) == PS_EUSAGE);
    free(full), free(part);
    ps_dpc_free(&d);
}

static void wrap_cases(void)
{
    /* a key table's line hangs its continuation under the description, after the widest gap */
    const char *t = "  [  ]   pick the previous cluster\nshort\n\nno gap here at all";
    wrap_row r[16];
    size_t n = wrap_rows(t, 20, -1, r, 16);
    CHECK(n == 6);
    CHECK(r[0].start == 0 && r[0].len == 17 && r[0].indent == 0); /* "  [  ]   pick the" */
    CHECK(r[1].indent == 9 && strncmp(t + r[1].start, "previous", 8) == 0 && r[1].len == 8);
    CHECK(r[2].indent == 9 && strncmp(t + r[2].start, "cluster", 7) == 0 && r[2].len == 7);
    CHECK(r[3].len == 5 && r[3].indent == 0);                                 /* "short" */
    CHECK(r[4].len == 0);                                                     /* the empty line */
    CHECK(r[5].len == 18 && r[5].indent == 0);                                /* fits whole */
    CHECK(wrap_rows(t, 20, -1, r, 2) == 6);                                         /* counts beyond cap */
    /* a word longer than the row is cut; a hang wider than half the row is dropped */
    n = wrap_rows("abcdefghij", 4, -1, r, 16);
    CHECK(n == 3 && r[0].len == 4 && r[1].len == 4 && r[2].len == 2 && r[1].start == 4);
    n = wrap_rows("key            text text", 10, -1, r, 16);
    CHECK(n == 2 && r[0].len == 3 && r[1].indent == 0 && r[1].len == 9);
    /* UTF-8: columns are code points, and a row never splits one */
    CHECK(wrap_columns("\xc3\xa9t\xc3\xa9", 5) == 3);
    n = wrap_rows("\xc3\xa9\xc3\xa9\xc3\xa9", 2, -1, r, 16);
    CHECK(n == 2 && r[0].len == 4 && r[1].start == 4 && r[1].len == 2);
}

static void wrap_random(void)
{
    static const char *const word[] = {"a", "box", "corner", "\xc3\xa9t\xc3\xa9", "segmentation", "j", "k",
                                       "\xe2\xa3\xbf\xe2\xa3\xbf", "(joint", "graph)", "/", "PgDn"};
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (int it = 0; it < 3000; it++) {
        char text[600];
        size_t n = 0;
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        int width = 25 + (int)(x % 50), words = 1 + (int)((x >> 8) % 30); /* rows hold any word: none cut */
        const char *w[64];
        int nw = 0;
        for (int q = 0; q < words; q++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            int gap = q == 0 ? (int)(x % 3) : 1 + (int)((x >> 20) % 4 == 0 ? 3 : 0);
            memset(text + n, ' ', (size_t)gap), n += (size_t)gap;
            w[nw] = word[(x >> 32) % (sizeof word / sizeof word[0])];
            memcpy(text + n, w[nw], strlen(w[nw])), n += strlen(w[nw]);
            nw++;
        }
        text[n] = 0;
        wrap_row r[200];
        size_t rows = wrap_rows(text, width, -1, r, 200);
        CHECK(rows >= 1 && rows <= 200);
        int k = 0, hang = r[rows > 1 ? 1 : 0].indent;
        for (size_t i = 0; i < rows && i < 200; i++) {
            CHECK(r[i].indent + wrap_columns(text + r[i].start, (size_t)r[i].len) <= width);
            CHECK(i == 0 ? r[i].indent == 0 : r[i].indent == hang && hang <= width / 2);
            CHECK(r[i].start + (size_t)r[i].len <= n);
            CHECK(r[i].len == 0 || ((unsigned char)text[r[i].start] & 0xC0) != 0x80);
            CHECK(r[i].len == 0 || text[r[i].start + (size_t)r[i].len - 1] != ' ');
            /* the row's words, in the text's order */
            const char *p = text + r[i].start, *e = p + r[i].len;
            while (p < e) {
                while (p < e && *p == ' ')
                    p++;
                if (p == e)
                    break;
                size_t m = strlen(w[k]);
                CHECK(k < nw && (size_t)(e - p) >= m && strncmp(p, w[k], m) == 0);
                p += m, k++;
            }
            /* greedy: the next row's first word, with the spaces before it, would not have fit on this one */
            if (i + 1 < rows && k < nw) {
                int used = r[i].indent + wrap_columns(text + r[i].start, (size_t)r[i].len);
                int gap = (int)(r[i + 1].start - r[i].start - (size_t)r[i].len);
                CHECK(used + gap + wrap_columns(w[k], strlen(w[k])) > width);
            }
        }
        CHECK(k == nw);
    }
    printf("  3000 random lines wrapped: every row fits, words in order, greedy\n");
    /* any width from 1, any hang, runs of spaces, UTF-8: it ends, every row fits, no byte but spaces is lost */
    static const char *const bit[] = {" ", "    ", "x", "ab", "\xc3\xa9", "\xe2\xa3\xbf", "\n", "--key"};
    for (int it = 0; it < 20000; it++) {
        char text[300];
        size_t n = 0;
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        int width = 1 + (int)(x % 30), hang = (int)((x >> 8) % 40) - 5, parts = (int)((x >> 16) % 40);
        for (int q = 0; q < parts; q++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            const char *b = bit[(x >> 24) % (sizeof bit / sizeof bit[0])];
            memcpy(text + n, b, strlen(b)), n += strlen(b);
        }
        text[n] = 0;
        wrap_row r[400];
        size_t rows = wrap_rows(text, width, hang, r, 400), kept = 0, want = 0;
        CHECK(rows <= 400);
        for (size_t i = 0; i < rows && i < 400; i++) {
            CHECK(r[i].indent + wrap_columns(text + r[i].start, (size_t)r[i].len) <= width);
            for (int b = 0; b < r[i].len; b++)
                kept += text[r[i].start + (size_t)b] != ' ' && text[r[i].start + (size_t)b] != '\n';
        }
        for (size_t b = 0; b < n; b++)
            want += text[b] != ' ' && text[b] != '\n';
        CHECK(kept == want);
    }
}

static char *reflow(const char *text, int width)
{
    char *out = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&out, &len);
    CHECK(m != NULL);
    CHECK(wrap_print(m, text, width) == 0);
    fclose(m);
    return out;
}

static void wrap_help(void)
{
    /* a synopsis, an author-wrapped paragraph, a table whose first entry's text is carried on, a key table */
    const char *text = "usage: tool run FILE [--out DIR] [--zoom Z]\n"
                       "       --again\n"
                       "\n"
                       "Does the thing to FILE and writes it to DIR, at\n"
                       "once and for good.\n"
                       "\n"
                       "  --out DIR   where the results go, made if\n"
                       "              needed\n"
                       "  --zoom Z    1 fits\n"
                       "Last line.\n";
    char *o = reflow(text, 100); /* every line fits: verbatim */
    CHECK(strcmp(o, text) == 0);
    free(o);
    o = reflow(text, 0);
    CHECK(strcmp(o, text) == 0);
    free(o);
    o = reflow(text, 30);
    const char *want = "usage: tool run FILE\n"
                       "       [--out DIR] [--zoom Z]\n" /* brackets stay whole, under the command */
                       "       --again\n"
                       "\n"
                       "Does the thing to FILE and\n" /* the paragraph joined and wrapped again */
                       "writes it to DIR, at once and\n"
                       "for good.\n"
                       "\n"
                       "  --out DIR   where the\n" /* the carried text joined, under its column */
                       "              results go, made\n"
                       "              if needed\n"
                       "  --zoom Z    1 fits\n" /* a table's line starts an entry of its own */
                       "Last line.\n";
    CHECK(strcmp(o, want) == 0);
    if (strcmp(o, want) != 0)
        printf("%s", o);
    free(o);
    /* a full line of prose, then a table: the table's first line is not taken for the prose's tail */
    o = reflow("A paragraph whose line is long enough to be full.\n  --key  the text\n", 30);
    CHECK(strcmp(o, "A paragraph whose line is long\nenough to be full.\n  --key  the text\n") == 0);
    free(o);
}

int main(void)
{
    RUN(braille_layout);
    RUN(braille_clipping);
    RUN(braille_colour);
    RUN(keys_parse);
    RUN(keys_errors);
    RUN(keys_random);
    RUN(prep_cache_equals_fresh);
    RUN(soft_rows_equal_full);
    RUN(wrap_cases);
    RUN(wrap_random);
    RUN(wrap_help);
    TEST_END();
}
