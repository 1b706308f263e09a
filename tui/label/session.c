/* session.c — see session.h. Blob file: "PEAKSEGL", u32 version, u64 np, k, nf, u32 accepted, then np u32
 * patch labels and np*k f64 probabilities (accepted only), nf u32 face labels, u64 FNV-1a of all before. */
#include "session.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../../core/atomic_file.h"
#include "../../core/hash.h"
#include "../../core/io/read_file.h"
#include "../../core/model_io.h"
#include "../../core/seg_io.h"
#include "../../core/tune_folds.h"
#include "../fsutil.h"
#include "../mesh_list.h"

#define BLOB_VERSION 3u /* 2: the mesh fingerprint after the header; 3: each face's label after the faces'
                         * segment ids; 1 and 2 are still read */
#define SESSION_MAGIC "peakseg-session 1"

/* --- files ------------------------------------------------------------------------------------------ */

static void sub(const lb_session *s, char *out, size_t cap, const char *fmt, unsigned long long n)
{
    char name[64];
    snprintf(name, sizeof name, fmt, n);
    snprintf(out, cap, "%.4000s/%s", s->dir, name);
}

static int blob_write(const lb_session *s, lb_blob *b, ps_error *err)
{
    char path[4200];
    sub(s, path, sizeof path, "blobs/%llu.lab", (unsigned long long)b->serial);
    ps_afile a;
    if (ps_afile_open(&a, path, err))
        return err->code;
    uint32_t ver = BLOB_VERSION, acc = b->patch != NULL;
    uint64_t v[3] = {b->np, b->k, b->nf};
    uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, "PEAKSEGL", 8);
    h = ps_fnv1a64(h, &ver, 4), h = ps_fnv1a64(h, v, sizeof v), h = ps_fnv1a64(h, &acc, 4);
    h = ps_fnv1a64(h, &b->mesh, 8);
    int ok = fwrite("PEAKSEGL", 8, 1, a.f) == 1 && fwrite(&ver, 4, 1, a.f) == 1 && fwrite(v, sizeof v, 1, a.f) == 1 &&
             fwrite(&acc, 4, 1, a.f) == 1 && fwrite(&b->mesh, 8, 1, a.f) == 1;
    if (acc) {
        h = ps_fnv1a64(h, b->patch, b->np * 4), h = ps_fnv1a64(h, b->P, b->np * b->k * 8);
        ok = ok && fwrite(b->patch, 4, b->np, a.f) == b->np && fwrite(b->P, 8, b->np * b->k, a.f) == b->np * b->k;
    }
    h = ps_fnv1a64(h, b->face, b->nf * 4), h = ps_fnv1a64(h, b->label, b->nf * 4);
    ok = ok && fwrite(b->face, 4, b->nf, a.f) == b->nf && fwrite(b->label, 4, b->nf, a.f) == b->nf &&
         fwrite(&h, 8, 1, a.f) == 1;
    if (!ok) {
        ps_afile_abort(&a);
        return ps_fail(err, PS_EFAIL, "%s: write failed", path);
    }
    if (ps_afile_commit(&a, err))
        return err->code;
    b->saved = 1;
    return PS_OK;
}

static lb_blob *blob_read(const lb_session *s, uint64_t serial, ps_error *err)
{
    char path[4200];
    sub(s, path, sizeof path, "blobs/%llu.lab", (unsigned long long)serial);
    char *buf;
    size_t len;
    if (ps_read_file(path, &buf, &len, err))
        return NULL;
    lb_blob *b = NULL;
    uint32_t ver = 0, acc;
    uint64_t v[3], mesh = 0;
    size_t head = 8 + 4 + 24 + 4;
    if (len < head + 8 || memcmp(buf, "PEAKSEGL", 8) != 0) {
        ps_fail(err, PS_EINPUT, "%s: not a peakseg labelling", path);
        goto done;
    }
    memcpy(&ver, buf + 8, 4), memcpy(v, buf + 12, 24), memcpy(&acc, buf + 36, 4);
    if (ver >= 2 && len >= head + 16) /* version 1 has no fingerprint: its mesh is taken as the file's */
        memcpy(&mesh, buf + head, 8), head += 8;
    if (ver < 1 || ver > 3 || acc > 1 || v[0] > (1u << 30) || v[1] > 256 || v[2] > (1u << 30)) {
        ps_fail(err, PS_EINPUT, "%s: unknown version or impossible sizes", path);
        goto done;
    }
    size_t body = (acc ? v[0] * 4 + v[0] * v[1] * 8 : 0) + v[2] * 4 * (ver >= 3 ? 2 : 1);
    uint64_t sum;
    if (len != head + body + 8 || (memcpy(&sum, buf + head + body, 8), sum != ps_fnv1a64(PS_FNV1A_INIT, buf, head + body))) {
        ps_fail(err, PS_EINPUT, "%s: truncated or corrupt (checksum mismatch)", path);
        goto done;
    }
    if (!(b = lb_blob_new(v[0], v[1], v[2], (int)acc, serial))) {
        ps_fail(err, PS_EFAIL, "out of memory");
        goto done;
    }
    const char *p = buf + head;
    if (acc) {
        memcpy(b->patch, p, v[0] * 4), p += v[0] * 4;
        memcpy(b->P, p, v[0] * v[1] * 8), p += v[0] * v[1] * 8;
    }
    memcpy(b->face, p, v[2] * 4);
    /* versions 1 and 2 kept only the segments' ids: a crease-split piece shows as a label of its own, as
     * it did then, until the shape is accepted again */
    memcpy(b->label, p + (ver >= 3 ? v[2] * 4 : 0), v[2] * 4);
    b->mesh = mesh, b->saved = 1;
    /* the checksum catches accidents only: every id indexes an array somewhere (training's per-label sums,
     * the legend, the segments' colours), so one out of range is refused, not followed */
    const char *bad = NULL;
    for (size_t q = 0; acc && q < b->np && !bad; q++) {
        if (b->patch[q] >= b->k)
            bad = "a patch's label";
        for (size_t l = 0; l < b->k && !bad; l++)
            if (!(b->P[q * b->k + l] >= 0 && b->P[q * b->k + l] <= 1 + 1e-9))
                bad = "a patch's probability";
    }
    for (size_t f = 0; f < b->nf && !bad; f++) /* versions 1 and 2: the labels are the segments' ids */
        if (b->face[f] >= b->nf || (ver >= 3 && b->label[f] >= PS_MAX_LABELS))
            bad = b->face[f] >= b->nf ? "a face's segment" : "a face's label";
    if (bad) {
        ps_fail(err, PS_EINPUT, "%s: corrupt labelling (%s out of range)", path, bad);
        lb_blob_unref(b);
        b = NULL;
    }
done:
    free(buf);
    return b;
}

static int mkdir_sub(const lb_session *s, const char *name, ps_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", s->dir, name);
    if (mkdir(path, 0777) && errno != EEXIST)
        return ps_fail(err, PS_EFAIL, "%s: cannot create folder: %s", path, strerror(errno));
    return PS_OK;
}

/* --- session.txt ------------------------------------------------------------------------------------ */

typedef struct pdesc {
    const char *name;
    int type; /* 0 size_t, 1 int, 2 double, 3 uint64 */
    size_t off;
} pdesc;

#define P_(n, t, f) {n, t, offsetof(ps_seg_params, f)}
static const pdesc params[] = {
    P_("patches", 0, patches), P_("lambda", 2, lambda), P_("gamma", 2, gamma), P_("face-gamma", 2, face_gamma),
    P_("iters", 1, iters), P_("rep", 1, rep), P_("weight-agd", 2, weight[0]), P_("weight-sdf", 2, weight[1]),
    P_("weight-gc", 2, weight[2]), P_("weight-aniso", 2, weight[3]), P_("weight-tube", 2, weight[4]),
    P_("min-segment", 2, min_segment), P_("merge-flat", 2, merge_flat),
    P_("split-crease", 2, split_crease), P_("segment-price", 2, seg_price), P_("prior-weight", 2, prior_weight),
    P_("context", 1, context),
    P_("nets", 1, nets), P_("tune-folds", 1, tune_folds),
    P_("self-prior", 1, self_prior), P_("sdf-cone", 2, feat.sdf_cone_deg), P_("sdf-rays", 1, feat.sdf_rays),
    P_("agd-sources", 1, feat.agd_sources), P_("sdf-clip", 2, feat.sdf_clip), P_("gc-scale", 2, feat.gc_scale),
    P_("epochs", 1, mlp.epochs),
    P_("batch", 1, mlp.batch), P_("lr", 2, mlp.lr), P_("l2", 2, mlp.l2), P_("seed", 3, mlp.seed),
};

static void put_param(FILE *f, const ps_seg_params *p, const pdesc *d)
{
    const char *b = (const char *)p + d->off;
    switch (d->type) {
    case 0: fprintf(f, "param %s %zu\n", d->name, *(const size_t *)b); break;
    case 1: fprintf(f, "param %s %d\n", d->name, *(const int *)b); break;
    case 2: fprintf(f, "param %s %.17g\n", d->name, *(const double *)b); break;
    default: fprintf(f, "param %s %llu\n", d->name, (unsigned long long)*(const uint64_t *)b);
    }
}

static int get_param(ps_seg_params *p, const char *name, const char *val)
{
    for (size_t i = 0; i < sizeof params / sizeof params[0]; i++)
        if (strcmp(params[i].name, name) == 0) {
            char *b = (char *)p + params[i].off, *end;
            errno = 0;
            if (params[i].type == 2) {
                double x = strtod(val, &end);
                if (*end || errno || !isfinite(x))
                    return -1;
                *(double *)b = x;
            } else {
                unsigned long long x = strtoull(val, &end, 10);
                if (*end || errno || val[0] == '-')
                    return -1;
                if (params[i].type == 0)
                    *(size_t *)b = (size_t)x;
                else if (params[i].type == 1)
                    *(int *)b = (int)x;
                else
                    *(uint64_t *)b = x;
            }
            return 0;
        }
    return -1;
}

/* The session's parameters with the document's weighting, which undo restores: what is saved and trained */
static ps_seg_params doc_params(const lb_session *s, const lb_doc *d)
{
    ps_seg_params p = s->params;
    memcpy(p.weight, d->weight, sizeof p.weight);
    p.rep = d->rep;
    return p;
}

/* ... and the document takes the weighting the session's parameters give, when it is opened */
static void doc_weighting(lb_doc *d, const ps_seg_params *p)
{
    memcpy(d->weight, p->weight, sizeof d->weight);
    d->rep = p->rep;
}

static void serial_or_dash(FILE *f, const lb_blob *b)
{
    if (b)
        fprintf(f, " %llu", (unsigned long long)b->serial);
    else
        fputs(" -", f);
}

int lb_session_save(lb_session *s, const lb_doc *d, ps_error *err)
{
    for (size_t i = 0; i < d->ns; i++) {
        if (d->lab[i] && !d->lab[i]->saved && blob_write(s, d->lab[i], err))
            return err->code;
        if (d->pred[i] && !d->pred[i]->saved && blob_write(s, d->pred[i], err))
            return err->code;
    }
    char path[4200];
    if (d->model && !d->model->saved) {
        sub(s, path, sizeof path, "models/%llu.psm", (unsigned long long)d->model->serial);
        if (ps_model_write(&d->model->m, path, err))
            return err->code;
        d->model->saved = 1;
    }
    /* model.psm is the document's model: after an undo that is an older one, already in models/ */
    uint64_t serial = d->model ? d->model->serial : 0;
    if (serial != s->model_file) {
        snprintf(path, sizeof path, "%s/model.psm", s->dir);
        if (d->model ? ps_model_write(&d->model->m, path, err) : (unlink(path) && errno != ENOENT))
            return d->model ? err->code : ps_fail(err, PS_EFAIL, "cannot remove %s: %s", path, strerror(errno));
        s->model_file = serial;
    }
    snprintf(path, sizeof path, "%s/session.txt", s->dir);
    ps_afile a;
    if (ps_afile_open(&a, path, err))
        return err->code;
    FILE *f = a.f;
    fprintf(f, "%s\n", SESSION_MAGIC);
    ps_seg_params sp = doc_params(s, d);
    for (size_t i = 0; i < sizeof params / sizeof params[0]; i++)
        put_param(f, &sp, &params[i]);
    fprintf(f, "mode %s\nmatch %s\naxes %s\ncurrent %zu\nbox %.17g %.17g\nview %.17g %.17g %.17g\n",
            d->per_shape ? "per-shape" : "joint", d->match_means ? "means" : "vote", d->log_axes ? "log" : "linear",
            d->cur, d->joint.rho0,
            d->joint.delta0, d->view.azimuth, d->view.elevation, d->view.zoom);
    if (d->model)
        fprintf(f, "model %llu\n", (unsigned long long)d->model->serial);
    else
        fprintf(f, "model -\n");
    fprintf(f, "next %llu\n", (unsigned long long)s->next_serial);
    for (size_t i = 0; i < s->ns; i++) {
        fprintf(f, "shape %zu %.17g %.17g", i, d->own[i].rho0, d->own[i].delta0);
        serial_or_dash(f, d->lab[i]);
        serial_or_dash(f, d->pred[i]);
        fprintf(f, " %s %s\n", s->stem[i], s->path[i]);
    }
    for (size_t i = 0; i < s->ns; i++) {
        if (!d->rel[i])
            continue;
        fprintf(f, "relabel %zu", i);
        for (uint32_t r = 0; r < d->rel[i]->n; r++)
            fprintf(f, " %u:%u", d->rel[i]->cluster[r], d->rel[i]->label[r]);
        fprintf(f, "\n");
    }
    for (uint32_t l = 0; l < d->nnames; l++)
        if (d->names[l][0])
            fprintf(f, "name %u %s\n", l, d->names[l]);
    if (ps_afile_commit(&a, err))
        return err->code;
    /* the legend of labels/<name>.labels, gone again when no label has a name; rewritten only when the
     * names changed, not on every action */
    uint64_t key = ps_fnv1a64(PS_FNV1A_INIT, &d->nnames, sizeof d->nnames);
    key = ps_fnv1a64(key, d->names, d->nnames * sizeof *d->names) | 1;
    if (key == s->legend_key)
        return PS_OK;
    snprintf(path, sizeof path, "%s/labels/label-names.txt", s->dir);
    if (!d->nnames) {
        unlink(path);
    } else {
        if (ps_afile_open(&a, path, err))
            return err->code;
        for (uint32_t l = 0; l < d->nnames; l++)
            if (d->names[l][0])
                fprintf(a.f, "%u\t%s\n", l, d->names[l]);
        if (ps_afile_commit(&a, err))
            return err->code;
    }
    s->legend_key = key;
    return PS_OK;
}

int lb_session_log(lb_session *s, const char *line, ps_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/history.log", s->dir);
    int fd = open(path, O_WRONLY | O_CREAT | O_APPEND, 0666);
    if (fd < 0)
        return ps_fail(err, PS_EFAIL, "%s: %s", path, strerror(errno));
    size_t n = strlen(line);
    int ok = write(fd, line, n) == (ssize_t)n && write(fd, "\n", 1) == 1 && fsync(fd) == 0;
    close(fd);
    return ok ? PS_OK : ps_fail(err, PS_EFAIL, "%s: write failed: %s", path, strerror(errno));
}

static void make_stems(lb_session *s)
{
    for (size_t i = 0; i < s->ns; i++) {
        char st[48]; /* short, so session.txt lines stay readable and parse back */
        mesh_list_stem(s->path[i], st, sizeof st);
        for (char *c = st; *c; c++)
            if (*c == ' ' || *c == '/' || *c == '\t')
                *c = '_';
        char name[240];
        snprintf(name, sizeof name, "%s", st[0] ? st : "shape");
        for (int k = 2;; k++) {
            int clash = 0;
            for (size_t j = 0; j < i; j++)
                clash |= strcmp(s->stem[j], name) == 0;
            if (!clash)
                break;
            snprintf(name, sizeof name, "%s-%d", st, k);
        }
        s->stem[i] = strdup(name);
    }
}

static int alloc_shapes(lb_session *s, size_t n)
{
    s->ns = n;
    s->path = calloc(n + 1, sizeof *s->path);
    s->stem = calloc(n + 1, sizeof *s->stem);
    return s->path && s->stem ? 0 : -1;
}

static int parse_session(lb_session *s, lb_doc *d, char *text, const char *file, ps_error *err)
{
    size_t line = 0, nshape = 0, cap = 0;
    char *save = NULL;
    int model = -1;
    unsigned long long model_serial = 0;
    typedef struct row { double r, dl; long long lab, pred; } row;
    row *rows = NULL;
    typedef struct relrow { size_t shape, line; lb_relabel r; } relrow;
    relrow *rels = NULL;
    size_t nrel = 0, caprel = 0;
    char (*names)[PS_LABEL_NAME_MAX] = calloc(PS_MAX_LABELS, sizeof *names); /* name lines, each label once */
    uint32_t nnames = 0;
    if (!names)
        return ps_fail(err, PS_EFAIL, "out of memory");
    ps_seg_params_default(&s->params);
    lb_doc_defaults(d); /* for lines a hand-edited file left out */
    for (char *ln = strtok_r(text, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
        line++;
        char key[32], a[64], b[64], c[64];
        int used = 0;
        if (line == 1) {
            if (strcmp(ln, SESSION_MAGIC) != 0) {
                free(rows), free(names);
                return ps_fail(err, PS_EINPUT, "%s:1: not a peakseg session (or a newer version)", file);
            }
            continue;
        }
        if (sscanf(ln, "%31s%n", key, &used) != 1)
            continue;
        const char *rest = ln + used;
        int ok = 1;
        if (strcmp(key, "param") == 0) {
            /* checked one by one against the valid defaults, so a bad value is reported at its own line */
            ok = sscanf(rest, "%63s %63s", a, b) == 2 && get_param(&s->params, a, b) == 0 &&
                 ps_seg_params_check(&s->params, NULL) == PS_OK;
        } else if (strcmp(key, "mode") == 0) {
            ok = sscanf(rest, "%63s", a) == 1 && (strcmp(a, "joint") == 0 || strcmp(a, "per-shape") == 0);
            d->per_shape = ok && strcmp(a, "per-shape") == 0;
        } else if (strcmp(key, "match") == 0) {
            ok = sscanf(rest, "%63s", a) == 1 && (strcmp(a, "vote") == 0 || strcmp(a, "means") == 0);
            d->match_means = ok && strcmp(a, "means") == 0;
        } else if (strcmp(key, "axes") == 0) {
            ok = sscanf(rest, "%63s", a) == 1;
            d->log_axes = ok && strcmp(a, "log") == 0;
        } else if (strcmp(key, "current") == 0) {
            ok = sscanf(rest, "%zu", &d->cur) == 1;
        } else if (strcmp(key, "box") == 0) {
            ok = sscanf(rest, "%lf %lf", &d->joint.rho0, &d->joint.delta0) == 2 && isfinite(d->joint.rho0) &&
                 isfinite(d->joint.delta0);
        } else if (strcmp(key, "view") == 0) { /* within what the keys can reach, so the camera stays sane */
            ok = sscanf(rest, "%lf %lf %lf", &d->view.azimuth, &d->view.elevation, &d->view.zoom) == 3 &&
                 isfinite(d->view.azimuth) && fabs(d->view.elevation) <= 89 && d->view.zoom >= 0.25 &&
                 d->view.zoom <= 8;
        } else if (strcmp(key, "model") == 0) {
            ok = sscanf(rest, "%63s", a) == 1;
            if (ok && strcmp(a, "-") != 0)
                ok = sscanf(a, "%llu", &model_serial) == 1, model = 1;
        } else if (strcmp(key, "next") == 0) {
            unsigned long long nx;
            ok = sscanf(rest, "%llu", &nx) == 1;
            s->next_serial = nx;
        } else if (strcmp(key, "shape") == 0) {
            size_t idx;
            row r;
            int pos = 0;
            ok = sscanf(rest, " %zu %lf %lf %63s %63s %63s %n", &idx, &r.r, &r.dl, a, b, c, &pos) == 6 && pos > 0 &&
                 idx == nshape && rest[pos] && isfinite(r.r) && isfinite(r.dl);
            /* the stem names the shape's files in labels/, predicted/, png/ and reference/: one path
             * component (a '/' would write outside the session), each shape its own (make_stems) */
            ok = ok && !strchr(c, '/');
            for (size_t o = 0; ok && o < nshape; o++)
                ok = strcmp(s->stem[o], c) != 0;
            if (ok) {
                r.lab = strcmp(a, "-") ? atoll(a) : -1;
                r.pred = strcmp(b, "-") ? atoll(b) : -1;
                if (nshape == cap) {
                    cap = cap ? 2 * cap : 64;
                    row *nr = realloc(rows, cap * sizeof *nr);
                    char **np_ = realloc(s->path, cap * sizeof *np_), **ns_ = NULL;
                    if (np_)
                        s->path = np_;
                    ns_ = realloc(s->stem, cap * sizeof *ns_);
                    if (ns_)
                        s->stem = ns_;
                    if (!nr || !np_ || !ns_) {
                        free(nr ? nr : rows), free(rels), free(names);
                        return ps_fail(err, PS_EFAIL, "out of memory");
                    }
                    rows = nr;
                }
                rows[nshape] = r;
                s->stem[nshape] = strdup(c);
                s->path[nshape] = strdup(rest + pos);
                s->ns = ++nshape;
            }
        } else if (strcmp(key, "name") == 0) {
            unsigned l;
            int pos = 0;
            ok = sscanf(rest, " %u %63s %n", &l, a, &pos) == 2 && !rest[pos] && l < PS_MAX_LABELS &&
                 ps_label_name_ok(a) && !names[l][0];
            for (uint32_t o = 0; ok && o < nnames; o++) /* each label once, each name once */
                ok = strcmp(names[o], a) != 0;
            if (ok)
                memcpy(names[l], a, strlen(a) + 1), nnames = l + 1 > nnames ? l + 1 : nnames; /* checked: fits */
        } else if (strcmp(key, "relabel") == 0) {
            /* relabel SHAPE CLUSTER:LABEL...: at most LB_MAX_RELABEL pairs, each cluster once */
            relrow rr = {0, line, {0, {0}, {0}}};
            int pos = 0;
            ok = sscanf(rest, " %zu%n", &rr.shape, &pos) == 1;
            for (const char *q = rest + pos; ok;) {
                while (*q == ' ' || *q == '\t' || *q == '\r')
                    q++;
                if (!*q)
                    break;
                unsigned cl, lb;
                int u = 0;
                ok = q[0] != '-' && sscanf(q, "%u:%u%n", &cl, &lb, &u) == 2 && (!q[u] || strchr(" \t\r", q[u])) &&
                     rr.r.n < LB_MAX_RELABEL && cl < PS_MAX_LABELS && lb < PS_MAX_LABELS;
                for (uint32_t t = 0; ok && t < rr.r.n; t++)
                    ok = rr.r.cluster[t] != cl;
                if (ok)
                    rr.r.cluster[rr.r.n] = cl, rr.r.label[rr.r.n++] = lb;
                q += u;
            }
            ok = ok && rr.r.n > 0;
            if (ok && nrel == caprel) {
                caprel = caprel ? 2 * caprel : 16;
                relrow *nr = realloc(rels, caprel * sizeof *nr);
                if (!nr) {
                    free(rows), free(rels), free(names);
                    return ps_fail(err, PS_EFAIL, "out of memory");
                }
                rels = nr;
            }
            if (ok)
                rels[nrel++] = rr;
        } else {
            ok = 0;
        }
        if (!ok) {
            free(rows), free(rels), free(names);
            return ps_fail(err, PS_EINPUT, "%s:%zu: cannot read '%.60s'", file, line, ln);
        }
    }
    if (nshape < 1) {
        free(rows), free(rels), free(names);
        return ps_fail(err, PS_EINPUT, "%s: the session lists no shapes", file);
    }
    for (size_t r = 0; r < nrel; r++)
        if (rels[r].shape >= nshape) {
            size_t l = rels[r].line, sh = rels[r].shape;
            free(rows), free(rels), free(names);
            return ps_fail(err, PS_EINPUT, "%s:%zu: relabel of shape %zu, but the session lists %zu", file, l, sh,
                           nshape);
        }
    lb_box joint = d->joint;
    int per = d->per_shape, logx = d->log_axes, means = d->match_means;
    size_t cur = d->cur;
    ps_view view = d->view;
    if (lb_doc_init(d, nshape)) {
        free(rows), free(rels), free(names);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t r = 0; r < nrel; r++) /* a later line for the same shape replaces an earlier one */
        if (lb_doc_set_relabel(d, rels[r].shape, &rels[r].r)) {
            free(rows), free(rels), free(names);
            lb_doc_free(d);
            return ps_fail(err, PS_EFAIL, "out of memory");
        }
    free(rels);
    for (uint32_t l = 0; l < nnames; l++)
        if (names[l][0] && lb_doc_set_name(d, l, names[l])) {
            free(rows), free(names);
            lb_doc_free(d);
            return ps_fail(err, PS_EFAIL, "out of memory");
        }
    free(names);
    d->joint = joint, d->per_shape = per, d->match_means = means, d->log_axes = logx, d->cur = cur < nshape ? cur : 0, d->view = view;
    int rc = PS_OK;
    for (size_t i = 0; i < nshape && !rc; i++) {
        d->own[i].rho0 = rows[i].r, d->own[i].delta0 = rows[i].dl;
        if (rows[i].lab >= 0 && !(d->lab[i] = blob_read(s, (uint64_t)rows[i].lab, err)))
            rc = err->code;
        if (!rc && rows[i].pred >= 0 && !(d->pred[i] = blob_read(s, (uint64_t)rows[i].pred, err)))
            rc = err->code;
    }
    free(rows);
    if (!rc && model > 0) {
        char path[4200];
        sub(s, path, sizeof path, "models/%llu.psm", model_serial);
        lb_modelref *m = calloc(1, sizeof *m);
        if (!m)
            rc = ps_fail(err, PS_EFAIL, "out of memory");
        else if ((rc = ps_model_read(path, &m->m, err)))
            free(m);
        else
            m->refs = 1, m->serial = model_serial, m->saved = 1, d->model = m;
    }
    return rc;
}

int lb_session_check_args(const char *dir, char **paths, size_t n, ps_error *err)
{
    char file[4200];
    snprintf(file, sizeof file, "%s/session.txt", dir);
    if (!n && access(file, F_OK) != 0)
        return ps_fail(err, PS_EUSAGE, "%s holds no session yet: give the meshes to label", dir);
    for (size_t i = 0; i < n; i++) {
        /* the kept path is the absolute one, which a linked folder can give a line break the argument lacks */
        char *abs = realpath(paths[i], NULL);
        int bad = strchr(paths[i], '\n') || (abs && strchr(abs, '\n'));
        free(abs);
        if (bad)
            return ps_fail(err, PS_EUSAGE, "%s: a mesh path with a line break cannot be kept in a session", paths[i]);
    }
    return PS_OK;
}

int lb_session_open(lb_session *s, lb_doc *d, const char *dir, char **paths, size_t n, const ps_seg_params *params,
                    int *resumed, ps_error *err)
{
    memset(s, 0, sizeof *s);
    memset(d, 0, sizeof *d);
    s->model_file = UINT64_MAX; /* unknown: the first save writes (or removes) model.psm */
    *resumed = 0;
    if (strlen(dir) >= sizeof s->dir - 64)
        return ps_fail(err, PS_EUSAGE, "%s: session path too long", dir);
    snprintf(s->dir, sizeof s->dir, "%s", dir);
    int rc;
    if ((rc = lb_session_check_args(dir, paths, n, err)))
        return rc;
    if (fs_mkdirs(dir))
        return ps_fail(err, PS_EFAIL, "%s: cannot create the session folder", dir);
    if ((rc = mkdir_sub(s, "blobs", err)) || (rc = mkdir_sub(s, "models", err)) || (rc = mkdir_sub(s, "cache", err)) ||
        (rc = mkdir_sub(s, "labels", err)) || (rc = mkdir_sub(s, "predicted", err)) || (rc = mkdir_sub(s, "png", err)))
        return rc;
    char file[4200];
    snprintf(file, sizeof file, "%s/session.txt", dir);
    if (access(file, F_OK) == 0) {
        char *text;
        size_t len;
        if ((rc = ps_read_file(file, &text, &len, err)))
            return rc;
        rc = parse_session(s, d, text, file, err);
        free(text);
        if (!rc && n) {
            int same = n == s->ns;
            for (size_t i = 0; same && i < n; i++) {
                char *abs = realpath(paths[i], NULL);
                same = strcmp(abs ? abs : paths[i], s->path[i]) == 0;
                free(abs);
            }
            if (!same)
                rc = ps_fail(err, PS_EUSAGE, "%s holds a session over %zu other shape%s; open it without meshes or use "
                             "another --session folder", dir, s->ns, s->ns == 1 ? "" : "s");
        }
        if (rc) {
            lb_doc_free(d);
            lb_session_close(s);
            return rc;
        }
        doc_weighting(d, &s->params);
        *resumed = 1;
        return PS_OK;
    }
    if (alloc_shapes(s, n) || lb_doc_init(d, n)) {
        lb_session_close(s);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        /* absolute, so the session reopens from any folder */
        char *abs = realpath(paths[i], NULL);
        s->path[i] = abs ? abs : strdup(paths[i]);
        if (!s->path[i] || strchr(s->path[i], '\n')) { /* a line break can only come from a race with a rename */
            int oom = !s->path[i];
            lb_doc_free(d);
            lb_session_close(s);
            return oom ? ps_fail(err, PS_EFAIL, "out of memory")
                       : ps_fail(err, PS_EUSAGE, "%s: a mesh path with a line break cannot be kept in a session", paths[i]);
        }
    }
    make_stems(s);
    s->params = *params;
    doc_weighting(d, &s->params);
    s->next_serial = 1;
    return lb_session_save(s, d, err);
}

int lb_session_lock(const char *dir, int *fd, ps_error *err)
{
    *fd = -1;
    char file[4200];
    if (fs_mkdirs(dir))
        return ps_fail(err, PS_EFAIL, "%s: cannot create the session folder", dir);
    snprintf(file, sizeof file, "%s/lock", dir);
    int f = open(file, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (f < 0)
        return ps_fail(err, PS_EFAIL, "%s: cannot open the session's lock: %s", file, strerror(errno));
    if (flock(f, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        char who[256] = "";
        ssize_t n = e == EWOULDBLOCK ? pread(f, who, sizeof who - 1, 0) : -1;
        who[n > 0 ? n : 0] = 0;
        who[strcspn(who, "\n")] = 0;
        close(f);
        if (e != EWOULDBLOCK)
            return ps_fail(err, PS_EFAIL, "%s: cannot lock the session: %s", file, strerror(e));
        return ps_fail(err, PS_EFAIL, "%s is open in another peakseg label (%s); quit that one first: a session has one "
                                      "writer", dir, who[0] ? who : "a process that has not said which");
    }
    char host[128] = "?", line[256];
    gethostname(host, sizeof host - 1);
    host[sizeof host - 1] = 0;
    int len = snprintf(line, sizeof line, "pid %ld on %s\n", (long)getpid(), host);
    if (ftruncate(f, 0) != 0 || pwrite(f, line, (size_t)len, 0) != len) {
        /* the lock holds without its note; only a refused second workstation's message is poorer */
    }
    *fd = f;
    return PS_OK;
}

void lb_session_unlock(int fd)
{
    if (fd >= 0)
        close(fd); /* closing the descriptor drops the flock */
}

void lb_session_close(lb_session *s)
{
    for (size_t i = 0; s->path && i < s->ns; i++)
        free(s->path[i]), free(s->stem[i]);
    free(s->path), free(s->stem);
    memset(s, 0, sizeof *s);
}

/* The tuning's steps numbered after training's iterations, so one progress count covers both. */
typedef struct step_ctx {
    ps_progress_fn fn;
    void *ctx;
    int base;
} step_ctx;

static int step_progress(void *ctx, int step, size_t changed)
{
    const step_ctx *c = ctx;
    return c->fn(c->ctx, step < 0 ? step : c->base + step, changed); /* -1: a poll, passed as it is */
}

int lb_session_train(const lb_session *s, const ps_prepared *shapes, const lb_doc *d, ps_progress_fn progress,
                     void *pctx, ps_model *out, ps_error *err)
{
    size_t m = 0, K = 0, n = 0;
    for (size_t i = 0; i < d->ns; i++)
        if (d->lab[i]) {
            if (d->lab[i]->np != shapes[i].pg.np)
                return ps_fail(err, PS_EINPUT, "%s: its accepted labels are for %zu patches, it has %zu", s->path[i],
                               d->lab[i]->np, shapes[i].pg.np);
            if (!lb_blob_fits(d->lab[i], &shapes[i], ps_mesh_fingerprint(&shapes[i].shape.mesh)))
                /* the same counts, another mesh: its labels mean nothing there */
                return ps_fail(err, PS_EINPUT, "%s: the mesh changed after it was accepted; accept it again or restore "
                               "the file", s->path[i]);
            m++, n += d->lab[i]->np;
            K = d->lab[i]->k > K ? d->lab[i]->k : K;
        }
    if (m < 2)
        return ps_fail(err, PS_EUSAGE, "%zu accepted shape%s; training needs at least 2", m, m == 1 ? "" : "s");
    if (K < 2)
        return ps_fail(err, PS_EUSAGE, "the accepted shapes hold one label; training needs at least 2");
    if ((size_t)s->params.tune_folds > m) /* found before training, not after it */
        return ps_fail(err, PS_EUSAGE, "tune-folds %d: %zu accepted shapes, and each fold holds at least one out",
                       s->params.tune_folds, m);
    ps_prepared *sub_ = malloc(m * sizeof *sub_);
    uint32_t *labels = malloc((n + 1) * sizeof *labels);
    double *P = malloc((n * K + 1) * sizeof *P);
    uint32_t **ref = calloc(m, sizeof *ref); /* reference/<stem>.seg: painted segmentations the tuning agrees with */
    ps_joint j;
    memset(&j, 0, sizeof j);
    int rc = PS_OK;
    if (!sub_ || !labels || !P || !ref) {
        rc = ps_fail(err, PS_EFAIL, "out of memory");
        goto done;
    }
    for (size_t i = 0, r = 0; s->params.tune_folds && i < d->ns; i++) { /* read before training, so errors come first */
        if (!d->lab[i])
            continue;
        char path[4400];
        size_t cnt;
        snprintf(path, sizeof path, "%.4000s/reference/%s.seg", s->dir, s->stem[i]);
        if (access(path, F_OK) == 0 && (rc = ps_seg_read(path, shapes[i].shape.mesh.nf, &ref[r], &cnt, err)))
            goto done;
        r++;
    }
    size_t at = 0, t = 0;
    for (size_t i = 0; i < d->ns; i++) {
        const lb_blob *b = d->lab[i];
        if (!b)
            continue;
        sub_[t++] = shapes[i]; /* a shallow view: ps_train only reads */
        for (size_t q = 0; q < b->np; q++, at++) {
            labels[at] = b->patch[q];
            /* shapes accepted with fewer centres than the most: their missing labels get a tiny share,
             * so -log P stays finite and the row still sums to 1 */
            double sum = 0;
            for (size_t l = 0; l < K; l++)
                sum += P[at * K + l] = l < b->k ? b->P[q * b->k + l] + 1e-9 : 1e-9;
            for (size_t l = 0; l < K; l++)
                P[at * K + l] /= sum;
        }
    }
    ps_seg_params tp = doc_params(s, d); /* the weighting the shapes were prepared with */
    if (!(rc = ps_joint_rows(sub_, m, &j, err)))
        rc = ps_train(sub_, &j, labels, P, K, &tp, progress, pctx, out, err);
    if (rc == PS_OK && out->params.tune_folds) {
        /* the clean-up as new shapes need it, tuned against the painted references where there are some and
         * the labels training ended with elsewhere */
        step_ctx sc = {progress, pctx, s->params.iters > 0 ? s->params.iters : 1};
        if ((rc = ps_train_tune(out, sub_, &j, labels, (const uint32_t *const *)ref, progress ? step_progress : NULL,
                                &sc, err)))
            ps_model_free(out);
    }
    if (rc == PS_OK && (rc = ps_model_set_names(out, (const char(*)[PS_LABEL_NAME_MAX])d->names, d->nnames, err)))
        ps_model_free(out); /* the names the user gave the category's labels */
done:
    for (size_t r = 0; ref && r < m; r++)
        free(ref[r]);
    ps_joint_free(&j);
    free(sub_), free(labels), free(P), free(ref);
    return rc;
}
