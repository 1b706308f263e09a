/* prepare.c — a shape prepared for the method: its features, then its over-segmentation into patches and
 * their graph. METIS runs on its own thread beside the descriptors, and ps_prepare_all spreads shapes over
 * workers, one shape per worker, so any thread count gives the same shapes. */
#include "segmenter.h"
#include "overseg.h"
#include "parallel.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void ps_prepared_free(ps_prepared *s)
{
    if (!s)
        return;
    ps_shape_free(&s->shape);
    free(s->tri_feat);
    ps_patch_graph_free(&s->pg);
    memset(s, 0, sizeof *s);
}

int ps_patch_graph_reweighted(const ps_shape *sh, const ps_patch_graph *pg, const double *unweighted, const double *w,
                              ps_patch_rep rep, double *tri_feat, ps_patch_graph *out, ps_error *err)
{
    size_t nt = sh->mesh.nt, nd = ps_n_descriptors;
    for (size_t t = 0; t < nt; t++)
        for (size_t d = 0; d < nd; d++)
            tri_feat[t * nd + d] = unweighted[t * nd + d] * w[d];
    uint32_t *patch = malloc((nt + 1) * sizeof *patch);
    if (!patch)
        return ps_fail(err, PS_EFAIL, "out of memory");
    memcpy(patch, pg->patch, nt * sizeof *patch);
    return ps_patch_graph_from_patches(sh, tri_feat, nd, patch, pg->np, rep, out, err); /* owns patch */
}

int ps_prepared_reweight(ps_prepared *s, const double *unweighted, const double *w, ps_patch_rep rep, ps_error *err)
{
    ps_patch_graph g;
    int rc = ps_patch_graph_reweighted(&s->shape, &s->pg, unweighted, w, rep, s->tri_feat, &g, err);
    if (rc == PS_OK)
        ps_patch_graph_free(&s->pg), s->pg = g;
    return rc;
}

int ps_prepare_mesh(ps_mesh *m, const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    int rc = ps_shape_from_mesh(m, &out->shape, err);
    return rc ? rc : ps_prepare_shape(p, out, err);
}

typedef struct overseg_job {
    const ps_shape *s;
    size_t n;
    uint32_t *patch;
    size_t np;
    int rc;
    ps_error err;
} overseg_job;

static void *overseg_thread(void *arg)
{
    overseg_job *o = arg;
    o->rc = ps_overseg(o->s, o->n, o->patch, &o->np, &o->err);
    return NULL;
}

int ps_prepare_shape(const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    int rc;
    size_t nt = out->shape.mesh.nt, nd = ps_n_descriptors;
    out->tri_feat = malloc((nt * nd + 1) * sizeof *out->tri_feat);
    if (!out->tri_feat) {
        ps_prepared_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    ps_feature_params fp = p->feat;
    fp.threads = p->threads;
    fp.raw = 0;
    /* the over-segmentation needs only the mesh: given threads, it runs on one more beside the descriptors
     * (METIS is serial; alone after them it was a third of segmenting one mesh) */
    overseg_job oj = {&out->shape, p->patches, malloc((nt + 1) * sizeof(uint32_t)), 0, PS_OK, {0, {0}}};
    if (!oj.patch) {
        ps_prepared_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    pthread_t th;
    int beside = p->threads > 1 && pthread_create(&th, NULL, overseg_thread, &oj) == 0;
    rc = ps_features_compute(&out->shape, &fp, out->tri_feat, err);
    if (beside)
        pthread_join(th, NULL);
    else if (!rc)
        overseg_thread(&oj);
    if (!rc && oj.rc)
        rc = oj.rc, *err = oj.err;
    for (size_t t = 0; !rc && t < nt; t++)
        for (size_t d = 0; d < nd; d++)
            out->tri_feat[t * nd + d] *= p->weight[d];
    if (rc)
        free(oj.patch);
    else /* the graph owns the patches from here, also when it fails */
        rc = ps_patch_graph_from_patches(&out->shape, out->tri_feat, nd, oj.patch, oj.np, p->rep, &out->pg, err);
    if (rc)
        ps_prepared_free(out);
    return rc;
}

int ps_prepare(const char *path, const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    ps_mesh m;
    memset(out, 0, sizeof *out);
    int rc = ps_mesh_load(path, PS_READER_AUTO, NULL, &m, err);
    return rc ? rc : ps_prepare_mesh(&m, p, out, err);
}

typedef struct prep_job {
    const char *const *paths;
    const ps_seg_params *p;
    ps_prepared *out;
    int *rc;
    ps_error *err;
} prep_job;

static void prep_range(void *ctx, size_t b, size_t e, int w)
{
    (void)w;
    prep_job *J = ctx;
    ps_seg_params one = *J->p;
    one.threads = 1; /* descriptors do not depend on the thread count */
    for (size_t i = b; i < e; i++)
        J->rc[i] = ps_prepare(J->paths[i], &one, &J->out[i], &J->err[i]);
}

int ps_largest_files_first(const char *const *paths, size_t n, size_t *order)
{
    double *bytes = malloc((n + 1) * sizeof *bytes);
    for (size_t i = 0; bytes && i < n; i++) {
        struct stat st;
        bytes[i] = stat(paths[i], &st) == 0 ? (double)st.st_size : 0;
    }
    int rc = bytes ? ps_heaviest_first(bytes, n, order) : -1;
    free(bytes);
    return rc;
}

int ps_prepare_all(const char *const *paths, size_t n, const ps_seg_params *p, ps_prepared *out, ps_error *err)
{
    memset(out, 0, n * sizeof *out);
    int *rcs = calloc(n + 1, sizeof *rcs);
    ps_error *errs = calloc(n + 1, sizeof *errs);
    if (!rcs || !errs) {
        free(rcs), free(errs);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    prep_job J = {paths, p, out, rcs, errs};
    size_t *order = malloc((n + 1) * sizeof *order);
    if (order && ps_largest_files_first(paths, n, order) == 0)
        ps_parallel_for_order(p->threads, n, order, prep_range, &J);
    else
        ps_parallel_for(p->threads, n, 1, prep_range, &J);
    free(order);
    int rc = ps_first_error(rcs, errs, n, err);
    if (rc)
        for (size_t i = 0; i < n; i++)
            ps_prepared_free(&out[i]);
    free(rcs), free(errs);
    return rc;
}
