/* metrics.c — everything but the cut discrepancy comes from the sparse contingency table of the two
 * segmentations (face pairs sorted by (a, b)), so scoring is O(n) in faces whatever the segment counts. */
#include "metrics.h"
#include "dual_dijkstra.h"
#include "hungarian.h"
#include "radix_sort.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Compresses arbitrary ids to 0..k-1 (in order of value); returns k, or 0 when out of memory. */
static size_t compress(size_t n, const uint32_t *in, uint32_t *out)
{
    ps_keyval *kv = malloc((n + 1) * sizeof *kv), *tmp = malloc((n + 1) * sizeof *tmp);
    if (!kv || !tmp) {
        free(kv), free(tmp);
        return 0;
    }
    for (size_t i = 0; i < n; i++)
        kv[i].key = in[i], kv[i].val = (uint32_t)i;
    ps_radix_sort(kv, tmp, n, 32);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (i > 0 && kv[i].key != kv[i - 1].key)
            k++;
        out[kv[i].val] = (uint32_t)k;
    }
    free(kv), free(tmp);
    return n ? k + 1 : 0;
}

typedef struct table {
    size_t na, nb, ncell;
    uint32_t *ca, *cb;      /* cell (a, b) */
    double *cn, *carea;     /* faces and area in the cell */
    double *an, *bn, *aa, *ba; /* per segment: faces and area */
} table;

static void table_free(table *t)
{
    free(t->ca), free(t->cb), free(t->cn), free(t->carea), free(t->an), free(t->bn), free(t->aa), free(t->ba);
}

/* Small ids (every real segmentation): count into a dense (max a + 1) x (max b + 1) grid, no sorting. */
static int table_dense(size_t n, const uint32_t *a0, const uint32_t *b0, const double *area, uint32_t ma, uint32_t mb,
                       table *t)
{
    size_t W = (size_t)mb + 1, cells = ((size_t)ma + 1) * W;
    double *cnt = calloc(cells, sizeof *cnt), *car = calloc(cells, sizeof *car);
    uint32_t *ra = malloc(((size_t)ma + 1) * sizeof *ra), *rb = malloc(W * sizeof *rb);
    int ok = cnt && car && ra && rb;
    if (ok) {
        for (size_t i = 0; i < n; i++) {
            size_t c = (size_t)a0[i] * W + b0[i];
            cnt[c] += 1, car[c] += area ? area[i] : 1.0;
        }
        /* ids present, renumbered in value order */
        memset(ra, 0xFF, ((size_t)ma + 1) * sizeof *ra);
        memset(rb, 0xFF, W * sizeof *rb);
        for (size_t c = 0; c < cells; c++)
            if (cnt[c] > 0)
                ra[c / W] = 0, rb[c % W] = 0, t->ncell++;
        for (size_t i = 0; i <= ma; i++)
            if (ra[i] == 0)
                ra[i] = (uint32_t)t->na++;
        for (size_t j = 0; j < W; j++)
            if (rb[j] == 0)
                rb[j] = (uint32_t)t->nb++;
        t->ca = malloc(t->ncell * sizeof *t->ca), t->cb = malloc(t->ncell * sizeof *t->cb);
        t->cn = malloc(t->ncell * sizeof *t->cn), t->carea = malloc(t->ncell * sizeof *t->carea);
        t->an = calloc(t->na, sizeof *t->an), t->aa = calloc(t->na, sizeof *t->aa);
        t->bn = calloc(t->nb, sizeof *t->bn), t->ba = calloc(t->nb, sizeof *t->ba);
        ok = t->ca && t->cb && t->cn && t->carea && t->an && t->aa && t->bn && t->ba;
    }
    if (ok) {
        size_t k = 0;
        for (size_t c = 0; c < cells; c++) {
            if (cnt[c] == 0)
                continue;
            uint32_t a = ra[c / W], b = rb[c % W];
            t->ca[k] = a, t->cb[k] = b, t->cn[k] = cnt[c], t->carea[k] = car[c];
            t->an[a] += cnt[c], t->aa[a] += car[c], t->bn[b] += cnt[c], t->ba[b] += car[c];
            k++;
        }
    }
    free(cnt), free(car), free(ra), free(rb);
    if (!ok)
        table_free(t);
    return ok ? 0 : -1;
}

static int table_build(size_t n, const uint32_t *a0, const uint32_t *b0, const double *area, table *t)
{
    memset(t, 0, sizeof *t);
    uint32_t ma = 0, mb = 0;
    for (size_t i = 0; i < n; i++) {
        ma = a0[i] > ma ? a0[i] : ma;
        mb = b0[i] > mb ? b0[i] : mb;
    }
    if (((double)ma + 1) * ((double)mb + 1) <= 1 << 20)
        return table_dense(n, a0, b0, area, ma, mb, t);
    uint32_t *a = malloc((n + 1) * sizeof *a), *b = malloc((n + 1) * sizeof *b);
    ps_keyval *kv = malloc((n + 1) * sizeof *kv), *tmp = malloc((n + 1) * sizeof *tmp);
    int ok = a && b && kv && tmp;
    if (ok) {
        t->na = compress(n, a0, a);
        t->nb = compress(n, b0, b);
        ok = t->na && t->nb;
    }
    if (ok) {
        for (size_t i = 0; i < n; i++)
            kv[i].key = (uint64_t)a[i] << 32 | b[i], kv[i].val = (uint32_t)i;
        ps_radix_sort(kv, tmp, n, 64);
        t->ca = malloc(n * sizeof *t->ca), t->cb = malloc(n * sizeof *t->cb);
        t->cn = calloc(n, sizeof *t->cn), t->carea = calloc(n, sizeof *t->carea);
        t->an = calloc(t->na, sizeof *t->an), t->aa = calloc(t->na, sizeof *t->aa);
        t->bn = calloc(t->nb, sizeof *t->bn), t->ba = calloc(t->nb, sizeof *t->ba);
        ok = t->ca && t->cb && t->cn && t->carea && t->an && t->aa && t->bn && t->ba;
    }
    if (ok) {
        size_t c = (size_t)-1;
        for (size_t i = 0; i < n; i++) {
            if (i == 0 || kv[i].key != kv[i - 1].key) {
                c++;
                t->ca[c] = (uint32_t)(kv[i].key >> 32), t->cb[c] = (uint32_t)kv[i].key;
            }
            double w = area ? area[kv[i].val] : 1.0;
            t->cn[c] += 1, t->carea[c] += w;
            t->an[t->ca[c]] += 1, t->aa[t->ca[c]] += w;
            t->bn[t->cb[c]] += 1, t->ba[t->cb[c]] += w;
        }
        t->ncell = c + 1;
    }
    free(a), free(b), free(kv), free(tmp);
    if (!ok)
        table_free(t);
    return ok ? 0 : -1;
}

static double pairs(double x) { return x * (x - 1) / 2; }

double ps_rand_index(size_t n, const uint32_t *a, const uint32_t *b)
{
    table t;
    if (n < 2 || table_build(n, a, b, NULL, &t) != 0)
        return NAN;
    double sa = 0, sb = 0, sab = 0;
    for (size_t i = 0; i < t.na; i++)
        sa += pairs(t.an[i]);
    for (size_t j = 0; j < t.nb; j++)
        sb += pairs(t.bn[j]);
    for (size_t c = 0; c < t.ncell; c++)
        sab += pairs(t.cn[c]);
    table_free(&t);
    return (sa + sb - 2 * sab) / pairs((double)n);
}

size_t ps_segments_from_labels(const ps_shape *s, const uint32_t *labels, uint32_t *out)
{
    const ps_mesh *m = &s->mesh;
    uint32_t *seg = malloc((m->nt + 1) * sizeof *seg), *stack = malloc((m->nt + 1) * sizeof *stack);
    if (!seg || !stack) {
        free(seg), free(stack);
        return 0;
    }
    for (size_t t = 0; t < m->nt; t++)
        seg[t] = UINT32_MAX;
    size_t ns = 0;
    for (size_t t0 = 0; t0 < m->nt; t0++) {
        if (seg[t0] != UINT32_MAX)
            continue;
        size_t sp = 0;
        stack[sp++] = (uint32_t)t0;
        seg[t0] = (uint32_t)ns;
        uint32_t lab = labels[m->tri_face[t0]];
        while (sp) {
            uint32_t u = stack[--sp];
            for (uint32_t j = s->topo.adj_start[u]; j < s->topo.adj_start[u + 1]; j++) {
                uint32_t v = s->topo.adj_tri[j];
                if (seg[v] == UINT32_MAX && labels[m->tri_face[v]] == lab)
                    seg[v] = (uint32_t)ns, stack[sp++] = v;
            }
        }
        ns++;
    }
    for (size_t t = 0; t < m->nt; t++)
        out[m->tri_face[t]] = seg[t]; /* a file face's triangles share one segment unless non-manifold */
    free(seg), free(stack);
    return ns;
}

/* Cut discrepancy over the vertex graph (mesh edges, their lengths). */
static double cut_discrepancy(const ps_shape *s, const uint32_t *a, const uint32_t *b)
{
    const ps_mesh *m = &s->mesh;
    const ps_topology *t = &s->topo;
    size_t nv = m->nv, ne = t->ne;
    unsigned char *cut[2] = {calloc(nv + 1, 1), calloc(nv + 1, 1)};
    uint32_t *vstart = calloc(nv + 2, sizeof *vstart), *vadj = malloc((2 * ne + 1) * sizeof *vadj);
    double *vw = malloc((2 * ne + 1) * sizeof *vw), *dist = malloc((nv + 1) * sizeof *dist);
    ps_heap h;
    double result = NAN;
    if (!cut[0] || !cut[1] || !vstart || !vadj || !vw || !dist || !ps_heap_init(&h, 2 * ne + nv + 1))
        goto done;
    size_t ncut[2] = {0, 0};
    for (size_t e = 0; e < ne; e++) {
        uint32_t v0 = t->edge_v[2 * e], v1 = t->edge_v[2 * e + 1];
        vstart[v0 + 1]++, vstart[v1 + 1]++;
        for (int k = 0; k < 2; k++) {
            const uint32_t *l = k ? b : a;
            for (uint32_t j = t->edge_tstart[e] + 1; j < t->edge_tstart[e + 1]; j++)
                if (l[m->tri_face[t->edge_t[j]]] != l[m->tri_face[t->edge_t[t->edge_tstart[e]]]]) {
                    ncut[k] += !cut[k][v0] + !cut[k][v1];
                    cut[k][v0] = cut[k][v1] = 1;
                }
        }
    }
    if (ncut[0] == 0 && ncut[1] == 0) {
        result = 0;
        goto done;
    }
    if (ncut[0] == 0 || ncut[1] == 0)
        goto done;
    for (size_t v = 0; v < nv; v++)
        vstart[v + 1] += vstart[v];
    uint32_t *fill = malloc((nv + 1) * sizeof *fill);
    if (!fill)
        goto done;
    memcpy(fill, vstart, nv * sizeof *fill);
    for (size_t e = 0; e < ne; e++) {
        uint32_t v0 = t->edge_v[2 * e], v1 = t->edge_v[2 * e + 1];
        double len = v3_dist(m->v + 3 * (size_t)v0, m->v + 3 * (size_t)v1);
        vadj[fill[v0]] = v1, vw[fill[v0]++] = len;
        vadj[fill[v1]] = v0, vw[fill[v1]++] = len;
    }
    free(fill);
    double sum = 0;
    for (int k = 0; k < 2; k++) { /* distances from the cuts of one to the cut vertices of the other */
        h.size = 0;
        for (size_t v = 0; v < nv; v++) {
            dist[v] = INFINITY;
            if (cut[k][v]) {
                dist[v] = 0;
                ps_heap_push(&h, (uint32_t)v, 0);
            }
        }
        while (h.size) {
            uint32_t u;
            double d;
            ps_heap_pop(&h, &u, &d);
            if (d > dist[u])
                continue;
            for (uint32_t j = vstart[u]; j < vstart[u + 1]; j++)
                if (d + vw[j] < dist[vadj[j]]) {
                    dist[vadj[j]] = d + vw[j];
                    ps_heap_push(&h, vadj[j], dist[vadj[j]]);
                }
        }
        for (size_t v = 0; v < nv; v++)
            if (cut[1 - k][v] && isfinite(dist[v]))
                sum += dist[v];
    }
    /* the mesh's average radius: area-weighted distance of centroids to the area-weighted centroid */
    double c[3] = {0, 0, 0}, A = s->geom.total_area, r = 0;
    for (size_t f = 0; f < m->nt; f++)
        for (int k = 0; k < 3; k++)
            c[k] += s->geom.area[f] * s->geom.centroid[3 * f + k] / A;
    for (size_t f = 0; f < m->nt; f++)
        r += s->geom.area[f] * v3_dist(s->geom.centroid + 3 * f, c) / A;
    result = sum / (double)(ncut[0] + ncut[1]) / r;
done:
    free(cut[0]), free(cut[1]), free(vstart), free(vadj), free(vw), free(dist);
    ps_heap_free(&h);
    return result;
}

/* area-weighted share of faces whose label matches after the best one-to-one matching of a's labels to b's */
static int accuracy(size_t nf, const uint32_t *a, const uint32_t *b, const double *area, double *out, ps_error *err)
{
    table t;
    if (table_build(nf, a, b, area, &t) != 0)
        return ps_fail(err, PS_EFAIL, "out of memory scoring %zu faces", nf);
    int rc = PS_OK;
    if ((double)t.na * (double)t.nb <= 4e6) {
        double *w = calloc(t.na * t.nb, sizeof *w);
        long *match = malloc(t.na * sizeof *match);
        if (w && match) {
            for (size_t c = 0; c < t.ncell; c++)
                w[(size_t)t.ca[c] * t.nb + t.cb[c]] = t.carea[c];
            double tot = 0;
            for (size_t i = 0; i < t.na; i++)
                tot += t.aa[i];
            *out = ps_hungarian_max(w, t.na, t.nb, match) / tot;
        } else {
            rc = ps_fail(err, PS_EFAIL, "out of memory matching labels");
        }
        free(w), free(match);
    } else {
        *out = NAN; /* thousands of labels on both sides: not a labelling */
    }
    table_free(&t);
    return rc;
}

int ps_accuracy(const ps_shape *s, size_t nf, const uint32_t *a, const uint32_t *b, double *out, ps_error *err)
{
    double *area = NULL;
    if (s) {
        if (!(area = calloc(nf + 1, sizeof *area)))
            return ps_fail(err, PS_EFAIL, "out of memory scoring %zu faces", nf);
        for (size_t t = 0; t < s->mesh.nt; t++)
            area[s->mesh.tri_face[t]] += s->geom.area[t];
    }
    int rc = accuracy(nf, a, b, area, out, err);
    free(area);
    return rc;
}

int ps_scores_compute(const ps_shape *s, size_t nf, const uint32_t *a, const uint32_t *b, ps_scores *out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    double *area = NULL;
    uint32_t *sa = NULL, *sb = NULL;
    if (s) {
        area = calloc(nf + 1, sizeof *area);
        sa = malloc((nf + 1) * sizeof *sa), sb = malloc((nf + 1) * sizeof *sb);
        if (!area || !sa || !sb || !ps_segments_from_labels(s, a, sa) || !ps_segments_from_labels(s, b, sb)) {
            free(area), free(sa), free(sb);
            return ps_fail(err, PS_EFAIL, "out of memory scoring %zu faces", nf);
        }
        for (size_t t = 0; t < s->mesh.nt; t++)
            area[s->mesh.tri_face[t]] += s->geom.area[t];
    }
    const uint32_t *ga = s ? sa : a, *gb = s ? sb : b;
    table t;
    if (table_build(nf, ga, gb, area, &t) != 0) {
        free(area), free(sa), free(sb);
        return ps_fail(err, PS_EFAIL, "out of memory scoring %zu faces", nf);
    }
    double N = (double)nf, A = 0, s_a = 0, s_b = 0, s_ab = 0, e12 = 0, e21 = 0, lce = 0;
    for (size_t i = 0; i < t.na; i++)
        s_a += pairs(t.an[i]), A += t.aa[i];
    for (size_t j = 0; j < t.nb; j++)
        s_b += pairs(t.bn[j]);
    double *besta = calloc(t.na, sizeof *besta), *bestb = calloc(t.nb, sizeof *bestb);
    for (size_t c = 0; c < t.ncell; c++) {
        double n = t.cn[c], na = t.an[t.ca[c]], nb = t.bn[t.cb[c]];
        s_ab += pairs(n);
        double ea = (na - n) / na, eb = (nb - n) / nb;
        e12 += n * ea, e21 += n * eb, lce += n * (ea < eb ? ea : eb);
        if (besta && t.carea[c] > besta[t.ca[c]])
            besta[t.ca[c]] = t.carea[c];
        if (bestb && t.carea[c] > bestb[t.cb[c]])
            bestb[t.cb[c]] = t.carea[c];
    }
    out->rand_index = nf > 1 ? (s_a + s_b - 2 * s_ab) / pairs(N) : 0;
    out->gce = (e12 < e21 ? e12 : e21) / N;
    out->lce = lce / N;
    double rf = 0, rm = 0;
    for (size_t i = 0; i < t.na && besta; i++)
        rf += t.aa[i] - besta[i];
    for (size_t j = 0; j < t.nb && bestb; j++)
        rm += t.ba[j] - bestb[j];
    out->hamming_rm = rm / A, out->hamming_rf = rf / A;
    out->hamming = 0.5 * (out->hamming_rm + out->hamming_rf);
    free(besta), free(bestb);
    table_free(&t);
    out->cut_discrepancy = s ? cut_discrepancy(s, sa, sb) : NAN;
    /* accuracy: on the labels as given (semantic), best one-to-one matching by area */
    int rc = accuracy(nf, a, b, area, &out->accuracy, err);
    free(area), free(sa), free(sb);
    return rc;
}
