/* model_io.c — explicit little-endian fields through a growable byte buffer, so the file is the same on
 * every host and every field is checked against the bytes left when reading. */
#include "model_io.h"
#include "hash.h"
#include "atomic_file.h"
#include "io/read_file.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct buf {
    unsigned char *p;
    size_t n, cap, at; /* at: read cursor */
    int bad;
} buf;

static void put(buf *b, const void *v, size_t n)
{
    if (b->bad)
        return;
    if (b->n + n > b->cap) {
        size_t c = b->cap ? 2 * b->cap : 4096;
        while (c < b->n + n)
            c *= 2;
        unsigned char *q = realloc(b->p, c);
        if (!q) {
            b->bad = 1;
            return;
        }
        b->p = q, b->cap = c;
    }
    memcpy(b->p + b->n, v, n); /* x86-64 and aarch64 hosts are little-endian, as the format */
    b->n += n;
}
static void put_u32(buf *b, uint32_t x) { put(b, &x, 4); }
static void put_u64(buf *b, uint64_t x) { put(b, &x, 8); }
static void put_f64(buf *b, double x) { put(b, &x, 8); }

static int get(buf *b, void *v, size_t n)
{
    if (b->bad || b->n - b->at < n) {
        b->bad = 1;
        return 0;
    }
    memcpy(v, b->p + b->at, n);
    b->at += n;
    return 1;
}
static uint32_t get_u32(buf *b) { uint32_t x = 0; get(b, &x, 4); return x; }
static uint64_t get_u64(buf *b) { uint64_t x = 0; get(b, &x, 8); return x; }
static double get_f64(buf *b) { double x = 0; get(b, &x, 8); return x; }

static uint64_t fnv1a(const unsigned char *p, size_t n) { return ps_fnv1a64(PS_FNV1A_INIT, p, n); }

int ps_model_write(const ps_model *m, const char *path, ps_error *err)
{
    buf b = {0};
    const ps_seg_params *p = &m->params;
    put_u32(&b, m->k);
    for (uint32_t l = 0; l < m->k; l++) { /* label names: "label<l>" for a label nobody named */
        char buf[PS_LABEL_NAME_MAX];
        const char *name = ps_model_label_name(m, l, buf);
        size_t len = strlen(name);
        put_u32(&b, (uint32_t)len);
        put(&b, name, len);
    }
    put_f64(&b, m->feat_sigma);
    put_u64(&b, p->patches), put_f64(&b, p->lambda), put_f64(&b, p->gamma), put_f64(&b, p->face_gamma);
    put_u32(&b, (uint32_t)p->iters), put_u32(&b, (uint32_t)p->rep);
    for (int d = 0; d < PS_N_DESCRIPTORS; d++)
        put_f64(&b, p->weight[d]);
    put_f64(&b, p->min_segment);
    put_f64(&b, p->merge_flat), put_f64(&b, p->prior_weight), put_f64(&b, p->split_crease);
    put_u32(&b, (uint32_t)p->context), put_u32(&b, (uint32_t)p->self_prior);
    put_f64(&b, p->feat.sdf_cone_deg), put_u32(&b, (uint32_t)p->feat.sdf_rays), put_u32(&b, (uint32_t)p->feat.agd_sources);
    put_f64(&b, p->feat.sdf_clip), put_f64(&b, p->feat.gc_scale);
    put_u32(&b, (uint32_t)p->mlp.epochs), put_u32(&b, (uint32_t)p->mlp.batch), put_f64(&b, p->mlp.lr);
    put_f64(&b, p->mlp.l2), put_u64(&b, p->mlp.seed), put_u32(&b, (uint32_t)p->nets);
    for (int i = 0; i < p->nets; i++) {
        const ps_mlp *n = &m->mlp[i];
        put_u32(&b, (uint32_t)n->in), put_u32(&b, (uint32_t)n->hidden), put_u32(&b, (uint32_t)n->out);
        put(&b, n->mu, (size_t)n->in * sizeof(double));
        put(&b, n->sd, (size_t)n->in * sizeof(double));
        put(&b, n->w, n->nw * sizeof(double));
    }
    for (uint32_t l = 0; l < m->k; l++) /* the clean-up's label joins: each label's output label */
        put_u32(&b, m->join ? m->join[l] : l);
    put_f64(&b, p->seg_price);
    if (b.bad) {
        free(b.p);
        return ps_fail(err, PS_EFAIL, "out of memory writing the model");
    }
    ps_afile a;
    int rc = ps_afile_open(&a, path, err);
    if (!rc) {
        uint32_t ver = PS_MODEL_VERSION;
        uint64_t len = b.n, sum = fnv1a(b.p, b.n);
        fwrite("PEAKSEGM", 1, 8, a.f);
        fwrite(&ver, 4, 1, a.f);
        fwrite(&len, 8, 1, a.f);
        fwrite(b.p, 1, b.n, a.f);
        fwrite(&sum, 8, 1, a.f);
        rc = ps_afile_commit(&a, err);
    }
    free(b.p);
    return rc;
}

int ps_model_read(const char *path, ps_model *m, ps_error *err)
{
    memset(m, 0, sizeof *m);
    char *raw;
    size_t len;
    int rc = ps_read_file(path, &raw, &len, err);
    if (rc)
        return rc;
    uint32_t ver;
    uint64_t plen, sum;
    if (len < 8 || memcmp(raw, "PEAKSEGM", 8) != 0) {
        free(raw);
        return ps_fail(err, PS_EINPUT, "%s: not a peakseg model (no PEAKSEGM magic)", path);
    }
    if (len < 28) {
        free(raw);
        return ps_fail(err, PS_EINPUT, "%s: truncated model (%zu bytes)", path, len);
    }
    memcpy(&ver, raw + 8, 4);
    memcpy(&plen, raw + 12, 8);
    if (ver >= 5 && ver < PS_MODEL_VERSION) { /* their networks read three (5-8) or four (9, 10) descriptors */
        free(raw);
        return ps_fail(err, PS_EINPUT,
                       "%s: model format version %u, trained on %s descriptors; this peakseg reads version %u "
                       "(five, with the tube): train it again",
                       path, ver, ver < 9 ? "three" : "four", PS_MODEL_VERSION);
    }
    if (ver != PS_MODEL_VERSION) {
        free(raw);
        return ps_fail(err, PS_EINPUT, "%s: model format version %u; this peakseg reads version %u", path, ver,
                       PS_MODEL_VERSION);
    }
    if (plen > len - 28) {
        free(raw);
        return ps_fail(err, PS_EINPUT, "%s: truncated model (payload of %llu bytes, %zu in the file)", path,
                       (unsigned long long)plen, len - 28);
    }
    memcpy(&sum, raw + 20 + plen, 8);
    if (fnv1a((unsigned char *)raw + 20, plen) != sum || len != 28 + plen) {
        free(raw);
        return ps_fail(err, PS_EINPUT, "%s: corrupt model (checksum mismatch)", path);
    }
    buf b = {(unsigned char *)raw + 20, (size_t)plen, (size_t)plen, 0, 0};
    ps_seg_params_default(&m->params);
    ps_seg_params *p = &m->params;
    m->k = get_u32(&b);
    if (m->k < 2 || m->k > PS_MAX_LABELS) /* before any name is kept: k sizes them */
        b.bad = 1;
    int bad_name = 0;
    for (uint32_t l = 0; l < m->k && !b.bad && !bad_name; l++) {
        uint32_t n = get_u32(&b);
        char name[PS_LABEL_NAME_MAX], dflt[PS_LABEL_NAME_MAX];
        if (n > b.n - b.at) {
            b.bad = 1;
            break;
        }
        if (n >= PS_LABEL_NAME_MAX) {
            bad_name = 1;
            break;
        }
        get(&b, name, n);
        name[n] = 0;
        snprintf(dflt, sizeof dflt, "label%u", l);
        if (!ps_label_name_ok(name))
            bad_name = 1;
        else if (strcmp(name, dflt) != 0) { /* only names someone gave are kept */
            if (!m->names && !(m->names = calloc((size_t)m->k * PS_LABEL_NAME_MAX, 1))) {
                free(raw);
                return ps_fail(err, PS_EFAIL, "%s: out of memory", path);
            }
            memcpy(m->names + (size_t)l * PS_LABEL_NAME_MAX, name, n + 1);
        }
    }
    if (bad_name) {
        free(raw), free(m->names);
        m->names = NULL;
        return ps_fail(err, PS_EINPUT, "%s: corrupt model (a label name that is not a name)", path);
    }
    m->feat_sigma = get_f64(&b);
    p->patches = (size_t)get_u64(&b), p->lambda = get_f64(&b), p->gamma = get_f64(&b), p->face_gamma = get_f64(&b);
    p->iters = (int)get_u32(&b), p->rep = (ps_patch_rep)get_u32(&b);
    for (int d = 0; d < PS_N_DESCRIPTORS; d++)
        p->weight[d] = get_f64(&b);
    p->min_segment = get_f64(&b);
    p->merge_flat = get_f64(&b), p->prior_weight = get_f64(&b), p->split_crease = get_f64(&b);
    p->context = (int)get_u32(&b), p->self_prior = (int)get_u32(&b);
    p->feat.sdf_cone_deg = get_f64(&b), p->feat.sdf_rays = (int)get_u32(&b), p->feat.agd_sources = (int)get_u32(&b);
    p->feat.sdf_clip = get_f64(&b);
    p->feat.gc_scale = get_f64(&b);
    p->mlp.epochs = (int)get_u32(&b), p->mlp.batch = (int)get_u32(&b), p->mlp.lr = get_f64(&b);
    p->mlp.l2 = get_f64(&b), p->mlp.seed = get_u64(&b), p->nets = (int)get_u32(&b);
    ps_error pe;
    /* the writer's feature scale is a positive mean distance (train.c); 0 or NaN would make every
     * pairwise weight NaN */
    int sigma_ok = isfinite(m->feat_sigma) && m->feat_sigma > 0;
    if (b.bad || !sigma_ok || ps_seg_params_check(p, &pe) || m->k < 2 || m->k > PS_MAX_LABELS) {
        free(raw);
        ps_model_free(m);
        return ps_fail(err, PS_EINPUT, "%s: corrupt model (bad header fields)", path);
    }
    int finite = 1, joins_ok = 1;
    for (int i = 0; i < p->nets; i++) {
        uint32_t in = get_u32(&b), hid = get_u32(&b), out = get_u32(&b);
        if (b.bad || out != m->k || in != ps_net_inputs(p->context, ps_n_descriptors) || hid < 1 || hid > 4096) {
            free(raw);
            ps_model_free(m);
            return ps_fail(err, PS_EINPUT, "%s: corrupt model (bad header fields of network %d)", path, i + 1);
        }
        ps_error e2;
        ps_mlp *n = &m->mlp[i];
        if (ps_mlp_init(n, (int)in, (int)hid, (int)out, 0, &e2) != 0) {
            free(raw);
            ps_model_free(m);
            return ps_fail(err, PS_EINPUT, "%s: %s", path, e2.msg);
        }
        get(&b, n->mu, in * sizeof(double));
        get(&b, n->sd, in * sizeof(double));
        get(&b, n->w, n->nw * sizeof(double));
        for (size_t w = 0; w < n->nw && !b.bad; w++)
            finite &= isfinite(n->w[w]) != 0;
        /* inputs are standardised by (x - mu) / sd; training keeps sd above 1e-12 (mlp.c) */
        for (uint32_t d = 0; d < in && !b.bad; d++)
            finite &= isfinite(n->mu[d]) && isfinite(n->sd[d]) && n->sd[d] > 1e-12;
        ps_mlp_sync(n);
    }
    uint32_t *join = malloc(((size_t)m->k + 1) * sizeof *join);
    size_t moved = 0;
    for (uint32_t l = 0; join && l < m->k; l++) {
        join[l] = get_u32(&b);
        joins_ok &= join[l] < m->k;
        moved += join[l] != l;
    }
    for (uint32_t l = 0; join && joins_ok && l < m->k; l++)
        joins_ok &= join[join[l]] == join[l]; /* every label maps to a label that maps to itself */
    if (!join) {
        free(raw);
        ps_model_free(m);
        return ps_fail(err, PS_EFAIL, "out of memory reading %s", path);
    }
    if (moved && joins_ok)
        m->join = join;
    else
        free(join);
    p->seg_price = get_f64(&b);
    int price_ok = p->seg_price >= 0 && p->seg_price <= 1e6; /* ps_seg_params_check's range */
    if (b.bad || b.at != b.n || !finite || !joins_ok || !price_ok) {
        free(raw);
        ps_model_free(m);
        if (!b.bad && !finite)
            return ps_fail(err, PS_EINPUT, "%s: corrupt model (a network holds a weight that is not a finite number, "
                           "or an input scale that is not a positive one)", path);
        return ps_fail(err, PS_EINPUT, "%s: corrupt model (payload does not match its shape)", path);
    }
    free(raw);
    return PS_OK;
}
