/* prep_cache.c — see prep_cache.h. Layout (native endianness, the cache is per machine): "PEAKSEGP", u32
 * version, u64 key, u64 nt, u64 dim, u64 np, nt*dim f64 triangle features, nt u32 patch ids, u64 FNV-1a
 * of everything before it. */
#include "prep_cache.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "hash.h"
#include "io/read_file.h"
#include "io/mesh_load.h"

#define CACHE_VERSION 4u /* 3: meshes METIS left over half empty are partitioned again by triangle count;
                          * 4: the features unweighted, the key without the weights and representative */

uint64_t ps_prep_key(const char *path, const ps_seg_params *p, ps_error *err)
{
    char *buf;
    size_t len;
    if (ps_read_file(path, &buf, &len, err))
        return 0;
    uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, buf, len);
    free(buf);
    /* every parameter that changes the unweighted features or the patches (threads never do): the weights
     * and the patch representative are applied on loading, so the workstation can change them and reuse
     * the entry */
    uint64_t u[5] = {CACHE_VERSION, p->patches, (uint64_t)p->feat.sdf_rays, (uint64_t)p->feat.agd_sources,
                     (uint64_t)ps_n_descriptors};
    h = ps_fnv1a64(h, u, sizeof u);
    h = ps_fnv1a64(h, &p->feat.sdf_cone_deg, sizeof p->feat.sdf_cone_deg);
    h = ps_fnv1a64(h, &p->feat.sdf_clip, sizeof p->feat.sdf_clip);
    if (p->feat.gc_scale > 0) /* keys of shapes prepared without it stay as they were */
        h = ps_fnv1a64(h, &p->feat.gc_scale, sizeof p->feat.gc_scale);
    return h ? h : 1;
}

static int read_entry(const char *file, uint64_t key, size_t nt, size_t dim, double **tf, uint32_t **patch,
                      size_t *np)
{
    char *buf;
    size_t len;
    ps_error e;
    if (ps_read_file(file, &buf, &len, &e))
        return -1;
    size_t head = 8 + 4 + 4 * 8, body = nt * dim * 8 + nt * 4;
    uint64_t v[4], sum;
    uint32_t ver;
    int ok = len == head + body + 8 && memcmp(buf, "PEAKSEGP", 8) == 0;
    if (ok) {
        memcpy(&ver, buf + 8, 4);
        memcpy(v, buf + 12, sizeof v);
        memcpy(&sum, buf + head + body, 8);
        ok = ver == CACHE_VERSION && v[0] == key && v[1] == nt && v[2] == dim && v[3] >= 1 && v[3] <= nt &&
             sum == ps_fnv1a64(PS_FNV1A_INIT, buf, head + body);
    }
    if (ok) {
        *tf = malloc(nt * dim * 8 + 8);
        *patch = malloc(nt * 4 + 4);
        ok = *tf && *patch;
        if (ok) {
            memcpy(*tf, buf + head, nt * dim * 8);
            memcpy(*patch, buf + head + nt * dim * 8, nt * 4);
            *np = (size_t)v[3];
        } else {
            free(*tf), free(*patch);
        }
    }
    free(buf);
    return ok ? 0 : -1;
}

static void write_entry(const char *file, uint64_t key, const ps_prepared *s, size_t dim)
{
    ps_afile a;
    ps_error e;
    if (ps_afile_open(&a, file, &e))
        return;
    size_t nt = s->shape.mesh.nt;
    uint32_t ver = CACHE_VERSION;
    uint64_t v[4] = {key, nt, dim, s->pg.np};
    uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, "PEAKSEGP", 8);
    h = ps_fnv1a64(h, &ver, 4);
    h = ps_fnv1a64(h, v, sizeof v);
    h = ps_fnv1a64(h, s->tri_feat, nt * dim * 8);
    h = ps_fnv1a64(h, s->pg.patch, nt * 4);
    int ok = fwrite("PEAKSEGP", 8, 1, a.f) == 1 && fwrite(&ver, 4, 1, a.f) == 1 && fwrite(v, sizeof v, 1, a.f) == 1 &&
             fwrite(s->tri_feat, 8, nt * dim, a.f) == nt * dim && fwrite(s->pg.patch, 4, nt, a.f) == nt &&
             fwrite(&h, 8, 1, a.f) == 1;
    if (ok)
        ps_afile_commit(&a, &e);
    else
        ps_afile_abort(&a);
}

int ps_prepare_cached(const char *path, const ps_seg_params *p, const char *dir, ps_prepared *out, int *hit,
                      uint64_t *key_out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    *hit = 0;
    uint64_t key = ps_prep_key(path, p, err);
    if (!key)
        return err->code;
    if (key_out)
        *key_out = key;
    return ps_prepare_cached_key(path, p, dir, key, out, hit, err);
}

static void entry_path(char *file, size_t cap, const char *dir, uint64_t key, const char *ext)
{
    snprintf(file, cap, "%.4000s/%016llx.%s", dir, (unsigned long long)key, ext);
}

size_t ps_prep_cache_patches(const char *dir, uint64_t key)
{
    char file[4096];
    entry_path(file, sizeof file, dir, key, "prep");
    FILE *f = fopen(file, "rb");
    if (!f)
        return 0;
    char head[44];
    size_t n = fread(head, 1, sizeof head, f);
    fclose(f);
    uint32_t ver;
    uint64_t v[4];
    if (n != sizeof head || memcmp(head, "PEAKSEGP", 8) != 0)
        return 0;
    memcpy(&ver, head + 8, 4), memcpy(v, head + 12, sizeof v);
    return ver == CACHE_VERSION && v[0] == key && v[3] >= 1 && v[3] <= v[1] ? (size_t)v[3] : 0;
}

int ps_prepare_cached_key(const char *path, const ps_seg_params *p, const char *dir, uint64_t key, ps_prepared *out,
                          int *hit, ps_error *err)
{
    return ps_prepare_cached_unweighted(path, p, dir, key, out, hit, NULL, err);
}

/* a copy of n values, or NULL without memory */
static double *copy_of(const double *x, size_t n)
{
    double *c = malloc((n + 1) * sizeof *c);
    if (c)
        memcpy(c, x, n * sizeof *c);
    return c;
}

int ps_prepare_cached_unweighted(const char *path, const ps_seg_params *p, const char *dir, uint64_t key,
                                 ps_prepared *out, int *hit, double **unweighted, ps_error *err)
{
    memset(out, 0, sizeof *out);
    *hit = 0;
    char file[4096];
    entry_path(file, sizeof file, dir, key, "prep");
    ps_mesh m;
    int rc = ps_mesh_load(path, PS_READER_AUTO, NULL, &m, err);
    if (rc)
        return rc;
    if ((rc = ps_shape_from_mesh(&m, &out->shape, err)))
        return rc;
    size_t nt = out->shape.mesh.nt, dim = ps_n_descriptors, np = 0;
    double *tf = NULL, *unw = NULL;
    uint32_t *patch = NULL;
    int unit = 1; /* the weights as ps_prepare_shape applies them (one product each): bit for bit its result */
    for (size_t d = 0; d < dim; d++)
        unit &= p->weight[d] == 1;
    if (read_entry(file, key, nt, dim, &tf, &patch, &np) == 0) {
        *hit = 1;
        out->tri_feat = tf;
        if (unweighted && !(unw = copy_of(tf, nt * dim))) {
            free(patch);
            ps_prepared_free(out);
            return ps_fail(err, PS_EFAIL, "out of memory");
        }
        for (size_t t = 0; !unit && t < nt; t++)
            for (size_t d = 0; d < dim; d++)
                tf[t * dim + d] *= p->weight[d];
        if ((rc = ps_patch_graph_from_patches(&out->shape, tf, dim, patch, np, p->rep, &out->pg, err))) {
            free(unw);
            ps_prepared_free(out);
            return rc;
        }
    } else {
        ps_seg_params one = *p; /* the entry holds the features unweighted */
        for (size_t d = 0; d < dim; d++)
            one.weight[d] = 1;
        if ((rc = ps_prepare_shape(&one, out, err))) /* the same steps as ps_prepare, on the shape loaded above */
            return rc;
        write_entry(file, key, out, dim);
        if ((unweighted || !unit) && !(unw = copy_of(out->tri_feat, nt * dim))) {
            ps_prepared_free(out);
            return ps_fail(err, PS_EFAIL, "out of memory");
        }
        if (!unit && (rc = ps_prepared_reweight(out, unw, p->weight, p->rep, err))) {
            free(unw);
            ps_prepared_free(out);
            return rc;
        }
    }
    if (unweighted)
        *unweighted = unw;
    else
        free(unw);
    return PS_OK;
}

/* Decision graph entry: "PEAKSEGD", u32 version, u64 key, u64 n, f64 dc, n f64 rho, n f64 delta, n u32 nh,
 * n u32 order, u64 FNV-1a of all before. */
static uint64_t dpc_key(uint64_t key, size_t n, size_t dim, const ps_dpc_params *dp)
{
    uint64_t u[5] = {CACHE_VERSION, key, n, dim, (uint64_t)dp->kernel};
    return ps_fnv1a64(ps_fnv1a64(PS_FNV1A_INIT, u, sizeof u), &dp->neighbour_rate, sizeof dp->neighbour_rate);
}

int ps_dpc_cache_read(size_t n, size_t dim, const ps_dpc_params *dp, uint64_t key, const char *dir, ps_dpc *out)
{
    uint64_t k = dpc_key(key, n, dim, dp);
    char file[4096];
    entry_path(file, sizeof file, dir, k, "dpc");
    char *buf;
    size_t len, head = 8 + 4 + 8 + 8 + 8, body = n * (8 + 8 + 4 + 4);
    ps_error e;
    if (ps_read_file(file, &buf, &len, &e))
        return 0;
    uint32_t ver;
    uint64_t kk, nn, sum;
    int ok = len == head + body + 8 && memcmp(buf, "PEAKSEGD", 8) == 0;
    if (ok) {
        memcpy(&ver, buf + 8, 4), memcpy(&kk, buf + 12, 8), memcpy(&nn, buf + 20, 8);
        memcpy(&sum, buf + head + body, 8);
        ok = ver == CACHE_VERSION && kk == k && nn == n && sum == ps_fnv1a64(PS_FNV1A_INIT, buf, head + body);
    }
    if (ok) {
        memset(out, 0, sizeof *out);
        out->n = n, out->dim = dim;
        memcpy(&out->dc, buf + 28, 8);
        out->rho = malloc(n * 8 + 8), out->delta = malloc(n * 8 + 8);
        out->nh = malloc(n * 4 + 4), out->order = malloc(n * 4 + 4);
        ok = out->rho && out->delta && out->nh && out->order;
        if (ok) {
            const char *p = buf + head;
            memcpy(out->rho, p, n * 8), p += n * 8;
            memcpy(out->delta, p, n * 8), p += n * 8;
            memcpy(out->nh, p, n * 4), p += n * 4;
            memcpy(out->order, p, n * 4);
        } else {
            ps_dpc_free(out);
        }
    }
    free(buf);
    return ok;
}

int ps_dpc_cached(const double *x, size_t n, size_t dim, const ps_dpc_params *dp, uint64_t key, const char *dir,
                  ps_dpc *out, int *hit, ps_error *err)
{
    *hit = 0;
    if (ps_dpc_cache_read(n, dim, dp, key, dir, out)) {
        *hit = 1;
        return PS_OK;
    }
    uint64_t k = dpc_key(key, n, dim, dp);
    char file[4096];
    entry_path(file, sizeof file, dir, k, "dpc");
    ps_error e;
    int rc = ps_dpc_compute(x, n, dim, dp, out, err);
    if (rc)
        return rc;
    ps_afile a;
    if (ps_afile_open(&a, file, &e))
        return PS_OK;
    uint32_t ver = CACHE_VERSION;
    uint64_t nn = n;
    uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, "PEAKSEGD", 8);
    h = ps_fnv1a64(h, &ver, 4), h = ps_fnv1a64(h, &k, 8), h = ps_fnv1a64(h, &nn, 8), h = ps_fnv1a64(h, &out->dc, 8);
    h = ps_fnv1a64(h, out->rho, n * 8), h = ps_fnv1a64(h, out->delta, n * 8);
    h = ps_fnv1a64(h, out->nh, n * 4), h = ps_fnv1a64(h, out->order, n * 4);
    int ok = fwrite("PEAKSEGD", 8, 1, a.f) == 1 && fwrite(&ver, 4, 1, a.f) == 1 && fwrite(&k, 8, 1, a.f) == 1 &&
             fwrite(&nn, 8, 1, a.f) == 1 && fwrite(&out->dc, 8, 1, a.f) == 1 && fwrite(out->rho, 8, n, a.f) == n &&
             fwrite(out->delta, 8, n, a.f) == n && fwrite(out->nh, 4, n, a.f) == n && fwrite(out->order, 4, n, a.f) == n &&
             fwrite(&h, 8, 1, a.f) == 1;
    if (ok)
        ps_afile_commit(&a, &e);
    else
        ps_afile_abort(&a);
    return PS_OK;
}
