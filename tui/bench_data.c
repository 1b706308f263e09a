/* bench_data.c — see bench_data.h. */
#include "bench_data.h"
#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../core/metrics.h"
#include "../core/parallel.h"
#include "../core/seg_io.h"

static const uint32_t *typical(const bench_human *h, size_t nf);

void bench_mesh_path(const bench_layout *L, int id, char *p, size_t n)
{
    snprintf(p, n, L->coseg ? "%s/shapes/%d.off" : "%s/data/off/%d.off", L->root, id);
}

int bench_human_load(const bench_layout *L, int id, const ps_shape *sh, int intent_first, bench_human *h, ps_error *err)
{
    size_t nf = sh->mesh.nf;
    h->n = 0, h->own = NULL;
    for (int k = 0; k < (L->coseg ? 1 : 64); k++) {
        char p[4096];
        if (L->coseg)
            snprintf(p, sizeof p, "%s/gt/%d.seg", L->root, id);
        else
            snprintf(p, sizeof p, "%s/data/seg/Benchmark/%d/%d_%d.seg", L->root, id, id, k);
        struct stat st;
        if (stat(p, &st) != 0)
            continue;
        size_t n;
        int rc = ps_seg_read(p, nf, &h->seg[h->n], &n, err);
        if (rc)
            return rc;
        h->n++;
    }
    if (!h->n)
        return ps_fail(err, PS_EINPUT, "%s: mesh %d has no human segmentation (%s)", L->root, id,
                       L->coseg ? "gt/<id>.seg" : "data/seg/Benchmark/<id>/<id>_<k>.seg");
    h->intent = intent_first ? h->seg[0] : typical(h, nf);
    if (L->coseg) { /* labels (two legs alike): the user intends the segments they make, as on PSB */
        if (!(h->own = malloc((nf + 1) * sizeof *h->own)) || !ps_segments_from_labels(sh, h->seg[0], h->own))
            return ps_fail(err, PS_EFAIL, "out of memory");
        h->intent = h->own;
    }
    return PS_OK;
}

typedef struct humans_job {
    const bench_layout *L;
    const int *ids;
    const ps_prepared *sh;
    int intent_first;
    bench_human *hum;
    int *rc;
    ps_error *err;
} humans_job;

static void humans_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    humans_job *J = ctx;
    for (size_t i = b; i < e; i++)
        J->rc[i] = bench_human_load(J->L, J->ids[i], &J->sh[i].shape, J->intent_first, &J->hum[i], &J->err[i]);
}

void bench_free_humans(bench_human *h)
{
    for (int k = 0; k < h->n; k++)
        free(h->seg[k]);
    free(h->own);
    h->n = 0, h->own = NULL;
}

/* the most typical human segmentation: lowest mean 1 - RI to the others */
static const uint32_t *typical(const bench_human *h, size_t nf)
{
    int best = 0;
    double bs = INFINITY;
    for (int i = 0; i < h->n; i++) {
        double s = 0;
        for (int j = 0; j < h->n; j++)
            s += i == j ? 0 : ps_rand_index(nf, h->seg[i], h->seg[j]);
        if (s < bs)
            bs = s, best = i;
    }
    return h->seg[best];
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* A folder category's meshes: the (at most) 20 smallest ids among the folder's <id>.off files. */
void bench_folder_ids(const bench_layout *L, int ids[20], int *nids)
{
    char p[4096];
    snprintf(p, sizeof p, L->coseg ? "%s/shapes" : "%s/data/off", L->root);
    DIR *dir = opendir(p);
    if (!dir)
        return;
    int best[21];
    size_t nb = 0;
    for (struct dirent *de; (de = readdir(dir));) {
        char *end, back[300];
        errno = 0;
        long id = strtol(de->d_name, &end, 10);
        if (end == de->d_name || errno || id < 1 || id >= 1 << 30)
            continue;
        snprintf(back, sizeof back, "%ld.off", id);
        if (strcmp(back, de->d_name) != 0) /* exactly <id>.off: mesh_path must name the same file */
            continue;
        best[nb++] = (int)id; /* keeps the 20 smallest: insert, sort, drop the largest */
        qsort(best, nb, sizeof *best, cmp_int);
        nb = nb > 20 ? 20 : nb;
    }
    closedir(dir);
    for (size_t i = 0; i < nb; i++)
        ids[(*nids)++] = best[i];
}

/* A COSEG set: DIR/shapes/<id>.off (and DIR/gt/<id>.seg), and no PSB data/off beside it. */
int bench_is_coseg(const char *dir)
{
    char p[4500];
    struct stat st;
    snprintf(p, sizeof p, "%.4400s/data/off", dir);
    if (stat(p, &st) == 0 && S_ISDIR(st.st_mode))
        return 0;
    snprintf(p, sizeof p, "%.4400s/shapes", dir);
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

void bench_free_sets(psb_category *sets, size_t n)
{
    for (size_t i = 0; sets && i < n; i++)
        free((char *)sets[i].name);
    free(sets);
}

static int cmp_name(const void *a, const void *b)
{
    return strcmp(((const psb_category *)a)->name, ((const psb_category *)b)->name);
}

/* bench coseg ROOT: each folder of ROOT that is a COSEG set, by name (ROOT itself when it is one), as a
 * category without the paper's numbers. */
int bench_coseg_sets(const char *root, psb_category **out, size_t *n, int *in_folders)
{
    *out = NULL, *n = 0, *in_folders = 1;
    size_t cap = 0;
    psb_category *v = NULL;
    if (bench_is_coseg(root)) {
        char path[4096], name[256]; /* the folder's own name: "sets/Vases/" is Vases */
        snprintf(path, sizeof path, "%s", root);
        for (size_t l = strlen(path); l > 1 && path[l - 1] == '/'; l--)
            path[l - 1] = 0;
        const char *b = strrchr(path, '/');
        snprintf(name, sizeof name, "%s", b && b[1] ? b + 1 : path);
        if (!(v = malloc(sizeof *v)) || !(v->name = strdup(name))) {
            free(v);
            cli_error("out of memory");
            return EXIT_FAIL;
        }
        v->first = 0, v->paper_train = v->paper_test = NAN;
        *out = v, *n = 1, *in_folders = 0;
        return EXIT_OK;
    }
    DIR *dir = opendir(root);
    if (!dir) {
        cli_error("%s: cannot open: %s", root, strerror(errno));
        return EXIT_INPUT;
    }
    for (struct dirent *de; (de = readdir(dir));) {
        char p[4400];
        if (de->d_name[0] == '.')
            continue;
        snprintf(p, sizeof p, "%.4000s/%s", root, de->d_name);
        if (!bench_is_coseg(p))
            continue;
        if (*n == cap) {
            psb_category *w = realloc(v, (cap = cap ? 2 * cap : 16) * sizeof *w);
            if (!w) {
                bench_free_sets(v, *n);
                closedir(dir);
                cli_error("out of memory");
                return EXIT_FAIL;
            }
            v = w;
        }
        if (!(v[*n].name = strdup(de->d_name))) {
            bench_free_sets(v, *n);
            closedir(dir);
            cli_error("out of memory");
            return EXIT_FAIL;
        }
        v[*n].first = 0, v[*n].paper_train = v[*n].paper_test = NAN;
        (*n)++;
    }
    closedir(dir);
    if (*n)
        qsort(v, *n, sizeof *v, cmp_name); /* readdir's order is the file system's */
    *out = v;
    return EXIT_OK;
}

int bench_load_humans(const bench_layout *L, const int *ids, const ps_prepared *sh, size_t n, int intent_first,
                      int threads, bench_human *hum, ps_error *err)
{
    humans_job hj = {L, ids, sh, intent_first, hum, calloc(n + 1, sizeof *hj.rc), calloc(n + 1, sizeof *hj.err)};
    int rc = PS_OK;
    if (!hj.rc || !hj.err)
        rc = ps_fail(err, PS_EFAIL, "out of memory");
    else {
        ps_parallel_for(threads, n, 1, humans_range, &hj);
        rc = ps_first_error(hj.rc, hj.err, (unsigned long)n, err); /* as one shape at a time would fail */
    }
    free(hj.rc), free(hj.err);
    return rc;
}
