/* eval_folder.c — see eval_folder.h. */
#include "eval_folder.h"
#include "bench_data.h"
#include "cli.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../core/metrics.h"
#include "../core/parallel.h"
#include "../core/seg_io.h"

typedef struct pred {
    int id;
    char *path;
    char *group; /* the folder it is in under PRED_DIR (bench --out's category), or NULL */
} pred;

typedef struct row { /* one mesh's means over its humans */
    double ri, cd, hd, gce, lce, acc;
    int humans;
} row;

typedef struct preds {
    pred *v;
    size_t n, cap;
} preds;

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* The mesh id a prediction's name gives ("17.seg"), or -1. */
static int id_of(const char *name)
{
    size_t n = strlen(name);
    if (n < 5 || strcmp(name + n - 4, ".seg") != 0 || n - 4 > 9)
        return -1;
    int id = 0;
    for (size_t i = 0; i < n - 4; i++) {
        if (name[i] < '0' || name[i] > '9')
            return -1;
        id = id * 10 + (name[i] - '0');
    }
    return id;
}

/* PRED_DIR's <id>.seg files, and its folders' (bench --out's OUT/<Category>/<id>.seg). */
static int collect(const char *dir, int depth, preds *P)
{
    const char *group = depth ? strrchr(dir, '/') + 1 : NULL;
    DIR *d = opendir(dir);
    if (!d) {
        cli_error("eval: %s: cannot read the folder", dir);
        return EXIT_INPUT;
    }
    struct dirent *e;
    int rc = EXIT_OK;
    while (rc == EXIT_OK && (e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        size_t n = strlen(dir) + strlen(e->d_name) + 2;
        char *p = malloc(n);
        if (!p) {
            cli_error("eval: out of memory");
            rc = EXIT_FAIL;
            break;
        }
        snprintf(p, n, "%s/%s", dir, e->d_name);
        size_t len = strlen(e->d_name);
        if (is_dir(p)) {
            if (depth == 0)
                rc = collect(p, 1, P);
            free(p);
        } else if (len > 4 && strcmp(e->d_name + len - 4, ".seg") == 0) {
            int id = id_of(e->d_name);
            if (id < 0) {
                cli_error("eval: %s: a prediction is named by its mesh's id (<id>.seg), as segment and bench write them", p);
                free(p);
                rc = EXIT_INPUT;
            } else {
                char *gr = group ? strdup(group) : NULL;
                if (P->n == P->cap) {
                    size_t cap = P->cap ? 2 * P->cap : 64;
                    pred *v = realloc(P->v, cap * sizeof *v);
                    if (v)
                        P->v = v, P->cap = cap;
                }
                if (P->n == P->cap || (group && !gr)) {
                    cli_error("eval: out of memory");
                    free(p), free(gr);
                    rc = EXIT_FAIL;
                } else {
                    P->v[P->n++] = (pred){id, p, gr};
                }
            }
        } else {
            free(p); /* a prediction's .labels, a legend, notes: not scored */
        }
    }
    closedir(d);
    return rc;
}

static int cmp_pred(const void *a, const void *b)
{
    const pred *x = a, *y = b;
    return x->id != y->id ? (x->id > y->id) - (x->id < y->id) : strcmp(x->path, y->path);
}

typedef struct job {
    const bench_layout *L;
    const pred *p;
    row *r;
    int *rc;
    ps_error *err;
} job;

static int score_one(const bench_layout *L, const pred *p, row *r, ps_error *err)
{
    char mp[4096];
    bench_mesh_path(L, p->id, mp, sizeof mp);
    ps_shape sh;
    int rc = ps_shape_load(mp, PS_READER_AUTO, &sh, err);
    if (rc)
        return rc;
    bench_human h = {0};
    uint32_t *a = NULL;
    size_t n;
    if (!(rc = bench_human_load(L, p->id, &sh, 0, &h, err)))
        rc = ps_seg_read(p->path, sh.mesh.nf, &a, &n, err);
    /* COSEG's gt is semantic labels: where segment --labels or bench --out wrote <id>.labels beside the .seg,
     * accuracy compares those, COSEG style, as the bench reports it */
    uint32_t *lab = NULL;
    char lp[4096];
    size_t pl = strlen(p->path);
    struct stat st;
    if (!rc && L->coseg && pl > 4 && pl < sizeof lp) {
        snprintf(lp, sizeof lp, "%.*s.labels", (int)(pl - 4), p->path);
        if (stat(lp, &st) == 0)
            rc = ps_seg_read(lp, sh.mesh.nf, &lab, &n, err);
    }
    ps_scores sum = {0}, sc;
    int ncd = 0;
    for (int k = 0; !rc && k < h.n; k++) { /* as `eval PRED GT... --mesh MESH` */
        if ((rc = ps_scores_compute(&sh, sh.mesh.nf, a, h.seg[k], &sc, err)))
            break;
        if (lab && (rc = ps_accuracy(&sh, sh.mesh.nf, lab, h.seg[k], &sc.accuracy, err)))
            break;
        sum.rand_index += sc.rand_index, sum.hamming += sc.hamming, sum.gce += sc.gce, sum.lce += sc.lce;
        sum.accuracy += sc.accuracy;
        if (isfinite(sc.cut_discrepancy))
            sum.cut_discrepancy += sc.cut_discrepancy, ncd++;
    }
    if (!rc) {
        double k = h.n;
        *r = (row){sum.rand_index / k, ncd ? sum.cut_discrepancy / ncd : NAN, sum.hamming / k, sum.gce / k,
                   sum.lce / k, sum.accuracy / k, h.n};
    }
    free(a), free(lab);
    bench_free_humans(&h);
    ps_shape_free(&sh);
    return rc;
}

static void score_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    job *J = ctx;
    for (size_t i = b; i < e; i++)
        J->rc[i] = score_one(J->L, &J->p[i], &J->r[i], &J->err[i]);
}

/* A row's category: its folder under PRED_DIR (bench --out's OUT/<Category>/), or else the PSB category of
 * its id in a PSB tree, or the COSEG set. */
static const char *category(const bench_layout *L, const pred *p)
{
    int id = p->id;
    if (p->group)
        return p->group;
    if (L->coseg) {
        const char *s = strrchr(L->root, '/');
        return s && s[1] ? s + 1 : L->root;
    }
    const psb_category *c = psb_category_of_id(id);
    return c ? c->name : "other";
}

/* Means of r[0, n) into *m (CD over the meshes that have one; humans summed). */
static void mean_of(const row *r, size_t n, row *m)
{
    row s = {0};
    int ncd = 0;
    for (size_t i = 0; i < n; i++) {
        s.ri += r[i].ri, s.hd += r[i].hd, s.gce += r[i].gce, s.lce += r[i].lce, s.acc += r[i].acc;
        s.humans += r[i].humans;
        if (isfinite(r[i].cd))
            s.cd += r[i].cd, ncd++;
    }
    double k = (double)n;
    *m = (row){s.ri / k, ncd ? s.cd / ncd : NAN, s.hd / k, s.gce / k, s.lce / k, s.acc / k, s.humans};
}

static void json_row(FILE *f, const row *r)
{
    fprintf(f, "\"rand_index\": "), cli_json_num(f, r->ri);
    fprintf(f, ", \"cut_discrepancy\": "), cli_json_num(f, r->cd);
    fprintf(f, ", \"hamming\": "), cli_json_num(f, r->hd);
    fprintf(f, ", \"gce\": "), cli_json_num(f, r->gce);
    fprintf(f, ", \"lce\": "), cli_json_num(f, r->lce);
    fprintf(f, ", \"accuracy\": "), cli_json_num(f, r->acc);
}

static void table_row(FILE *f, int cw, const char *cat, const char *what, const row *r)
{
    fprintf(f, "%-*s %-12s %6d", cw, cat, what, r->humans);
    const double v[] = {r->ri, r->cd, r->hd, r->gce, r->lce, r->acc};
    for (int i = 0; i < 6; i++)
        isfinite(v[i]) ? fprintf(f, " %8.4f", v[i]) : fprintf(f, " %8s", "-");
    fputc('\n', f);
}

/* The table, or the JSON: every mesh, each category's mean (categories in the order of their first
 * mesh's id), the mean of all. Nothing is printed when memory runs out. */
static int report(FILE *f, const bench_layout *L, const char *pred_dir, const preds *P, const row *r, int json)
{
    unsigned char *done = calloc(P->n, 1);
    row *sub = malloc(P->n * sizeof *sub);
    if (!done || !sub) {
        free(done), free(sub);
        cli_error("eval: out of memory");
        return EXIT_FAIL;
    }
    int cw = 10; /* the category column: as wide as its widest name (a folder's, a set's) */
    for (size_t i = 0; i < P->n; i++) {
        int c = (int)strlen(category(L, &P->v[i]));
        cw = c > cw ? c : cw;
    }
    if (json) {
        fprintf(f, "{\"root\": "), cli_json_str(f, L->root);
        fprintf(f, ", \"predictions\": "), cli_json_str(f, pred_dir);
        fprintf(f, ", \"meshes\": [");
        for (size_t i = 0; i < P->n; i++) {
            fprintf(f, "%s{\"id\": %d, \"category\": ", i ? ", " : "", P->v[i].id);
            cli_json_str(f, category(L, &P->v[i]));
            fprintf(f, ", \"file\": "), cli_json_str(f, P->v[i].path);
            fprintf(f, ", \"humans\": %d, ", r[i].humans), json_row(f, &r[i]), fputc('}', f);
        }
        fprintf(f, "], \"categories\": [");
    } else {
        fprintf(f, "%-*s %-12s %6s %8s %8s %8s %8s %8s %8s\n", cw, "category", "mesh", "humans", "1-RI", "CD", "HD",
                "GCE", "LCE", "accuracy");
    }
    size_t ncat = 0;
    char what[32];
    for (size_t b = 0; b < P->n; b++) {
        if (done[b])
            continue;
        const char *c = category(L, &P->v[b]);
        size_t k = 0;
        for (size_t i = b; i < P->n; i++)
            if (!done[i] && strcmp(category(L, &P->v[i]), c) == 0) {
                done[i] = 1, sub[k++] = r[i];
                if (!json) {
                    snprintf(what, sizeof what, "%d", P->v[i].id);
                    table_row(f, cw, c, what, &r[i]);
                }
            }
        row m;
        mean_of(sub, k, &m);
        if (json) {
            fprintf(f, "%s{\"name\": ", ncat ? ", " : ""), cli_json_str(f, c);
            fprintf(f, ", \"meshes\": %zu, ", k), json_row(f, &m), fputc('}', f);
        } else {
            snprintf(what, sizeof what, "mean of %zu", k);
            table_row(f, cw, c, what, &m);
        }
        ncat++;
    }
    row all;
    mean_of(r, P->n, &all);
    if (json) {
        fprintf(f, "], \"mean\": {\"meshes\": %zu, ", P->n), json_row(f, &all), fprintf(f, "}}\n");
    } else if (ncat > 1) {
        snprintf(what, sizeof what, "mean of %zu", P->n);
        table_row(f, cw, "all", what, &all);
    }
    free(done), free(sub);
    return EXIT_OK;
}

int eval_folder(const char *pred_dir, const char *root_arg, int json, const ps_globals *g)
{
    char root[4096], off[4096];
    snprintf(root, sizeof root, "%s", root_arg);
    for (size_t n = strlen(root); n > 1 && root[n - 1] == '/'; n--) /* "set/" names the set "set" */
        root[n - 1] = 0;
    snprintf(off, sizeof off, "%s/data/off", root);
    bench_layout L = {root, 0, 0};
    if (bench_is_coseg(root))
        L.coseg = 1;
    else if (!is_dir(off)) {
        cli_error("eval: %s is neither a PSB tree (data/off, data/seg/Benchmark) nor a COSEG set (shapes/, gt/)",
                  root);
        return EXIT_INPUT;
    }
    preds P = {0};
    int rc = collect(pred_dir, 0, &P);
    if (rc == EXIT_OK && P.n == 0) {
        cli_error("eval: %s holds no prediction (<id>.seg, or <folder>/<id>.seg)", pred_dir);
        rc = EXIT_INPUT;
    }
    if (rc == EXIT_OK) { /* readdir's order is the file system's */
        qsort(P.v, P.n, sizeof *P.v, cmp_pred);
        for (size_t i = 1; i < P.n && rc == EXIT_OK; i++)
            if (P.v[i].id == P.v[i - 1].id) {
                cli_error("eval: %s and %s are both predictions of mesh %d", P.v[i - 1].path, P.v[i].path, P.v[i].id);
                rc = EXIT_USAGE;
            }
    }
    row *r = rc == EXIT_OK ? calloc(P.n, sizeof *r) : NULL;
    int *rcs = r ? calloc(P.n, sizeof *rcs) : NULL;
    ps_error *errs = rcs ? calloc(P.n, sizeof *errs) : NULL;
    if (rc == EXIT_OK && !errs) {
        cli_error("eval: out of memory");
        rc = EXIT_FAIL;
    }
    if (rc == EXIT_OK) {
        job J = {&L, P.v, r, rcs, errs};
        ps_parallel_for(g->threads, P.n, 1, score_range, &J);
        ps_error e;
        ps_error_clear(&e);
        if (ps_first_error(rcs, errs, (unsigned long)P.n, &e)) /* as one mesh at a time would fail */
            rc = cli_report(&e);
    }
    if (rc == EXIT_OK)
        rc = report(g->out, &L, pred_dir, &P, r, json);
    for (size_t i = 0; i < P.n; i++)
        free(P.v[i].path), free(P.v[i].group);
    free(P.v), free(r), free(rcs), free(errs);
    return rc;
}
