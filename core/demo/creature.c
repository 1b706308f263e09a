/* creature.c — proportions and poses come from a splitmix64 stream seeded by (seed, index); the grid
 * spacing is chosen by a trial polygonisation so the face count lands near the target. Faces take the
 * segment of their nearest primitive; stray islands of a segment (possible where blends meet) are given
 * to their neighbours so every segment is one connected piece, as PSB's human segmentations are. */
#include "creature.h"
#include "../topology.h"
#include "implicit.h"
#include "marching_tets.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const ps_part_names[PS_PART_COUNT] = {"body", "head", "leg", "tail", "ear"};

typedef struct rng {
    uint64_t s;
} rng;

static uint64_t next_u64(rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double uni(rng *r, double lo, double hi) { return lo + (hi - lo) * ((double)(next_u64(r) >> 11) * 0x1.0p-53); }

#define MAXPRIM 32

typedef struct plan {
    ps_prim prim[MAXPRIM];
    int part_of_seg[16];
    size_t n;
    int nseg, nlegs;
} plan;

static int add_seg(plan *p, int part)
{
    p->part_of_seg[p->nseg] = part;
    return p->nseg++;
}

static void ellipsoid(plan *p, int seg, double cx, double cy, double cz, double rx, double ry, double rz)
{
    ps_prim *q = &p->prim[p->n++];
    memset(q, 0, sizeof *q);
    q->kind = PS_PRIM_ELLIPSOID;
    q->a[0] = cx, q->a[1] = cy, q->a[2] = cz;
    q->b[0] = rx, q->b[1] = ry, q->b[2] = rz;
    q->segment = seg;
}

static void capsule(plan *p, int seg, const double a[3], const double b[3], double r0, double r1)
{
    ps_prim *q = &p->prim[p->n++];
    memset(q, 0, sizeof *q);
    q->kind = PS_PRIM_CAPSULE;
    memcpy(q->a, a, sizeof q->a);
    memcpy(q->b, b, sizeof q->b);
    q->r0 = r0, q->r1 = r1;
    q->segment = seg;
}

static void make_plan(uint64_t seed, int index, plan *p)
{
    rng r = {seed * 0x100000001B3ull ^ (uint64_t)(index + 1) * 0xD6E8FEB86659FD93ull};
    for (int i = 0; i < 4; i++)
        next_u64(&r);
    memset(p, 0, sizeof *p);
    double bx = uni(&r, 0.75, 1.2), by = uni(&r, 0.32, 0.45), bz = uni(&r, 0.3, 0.42);
    int body = add_seg(p, PS_PART_BODY);
    ellipsoid(p, body, 0, 0, 0, bx, by, bz);
    /* head, on a short neck that belongs to the head */
    int head = add_seg(p, PS_PART_HEAD);
    double hr = uni(&r, 0.24, 0.34), lift = uni(&r, 0.15, 0.5);
    double hc[3] = {bx + hr * uni(&r, 0.5, 0.9), 0, bz * 0.5 + lift};
    ellipsoid(p, head, hc[0], hc[1], hc[2], hr * uni(&r, 1.0, 1.35), hr, hr * uni(&r, 0.85, 1.05));
    double neck0[3] = {bx * 0.75, 0, bz * 0.3}, nr = hr * uni(&r, 0.45, 0.6);
    capsule(p, head, neck0, hc, nr, nr * 0.9);
    /* legs: 2, 3 or 4 pairs along the body, splayed and bent at the knee */
    int pairs = 2 + (int)(next_u64(&r) % 3);
    p->nlegs = 2 * pairs;
    double legr = uni(&r, 0.075, 0.11), legl = uni(&r, 0.55, 0.85);
    for (int k = 0; k < pairs; k++) {
        double x = pairs == 1 ? 0 : -0.7 * bx + 1.4 * bx * k / (pairs - 1);
        for (int side = -1; side <= 1; side += 2) {
            int seg = add_seg(p, PS_PART_LEG);
            double splay = uni(&r, 0.25, 0.6), swing = uni(&r, -0.35, 0.35), bend = uni(&r, 0.1, 0.5);
            double hip[3] = {x, side * by * 0.55, -bz * 0.35};
            double knee[3] = {hip[0] + sin(swing) * legl * 0.5, hip[1] + side * sin(splay) * legl * 0.5,
                              hip[2] - cos(splay) * legl * 0.5 - bz * 0.2};
            double foot[3] = {knee[0] + sin(swing + bend) * legl * 0.5, knee[1] + side * sin(splay * 0.3) * legl * 0.5,
                              knee[2] - cos(splay * 0.3) * legl * 0.5};
            capsule(p, seg, hip, knee, legr * 1.15, legr);
            capsule(p, seg, knee, foot, legr, legr * 0.85);
        }
    }
    if (uni(&r, 0, 1) < 0.85) {
        int tail = add_seg(p, PS_PART_TAIL);
        double tl = uni(&r, 0.45, 0.9), up = uni(&r, -0.2, 0.9);
        double t0[3] = {-bx * 0.85, 0, bz * 0.1}, t1[3] = {-bx - tl * cos(up), 0, bz * 0.1 + tl * sin(up)};
        capsule(p, tail, t0, t1, uni(&r, 0.08, 0.11), 0.065);
    }
    if (uni(&r, 0, 1) < 0.75) {
        double er = hr * uni(&r, 0.3, 0.45), tilt = uni(&r, 0.2, 0.6);
        for (int side = -1; side <= 1; side += 2) {
            int ear = add_seg(p, PS_PART_EAR);
            ellipsoid(p, ear, hc[0] - hr * 0.2, side * hr * (0.5 + 0.3 * tilt), hc[2] + hr * 0.85, er * 0.6, er * 0.45,
                      er * 1.5);
        }
    }
}

typedef struct field_ctx {
    ps_implicit f;
} field_ctx;

static double field(const void *ctx, const double p[3]) { return ps_implicit_eval(&((const field_ctx *)ctx)->f, p); }

void ps_creature_free(ps_creature *c)
{
    if (!c)
        return;
    ps_mesh_free(&c->mesh);
    free(c->segment);
    free(c->part);
    memset(c, 0, sizeof *c);
}

/* Keeps the component with the most triangles and drops unused vertices. */
static int keep_largest(ps_mesh *m, ps_error *err)
{
    ps_topology t;
    int rc = ps_topology_build(m, &t, err);
    if (rc)
        return rc;
    size_t *cnt = calloc(t.ncomp + 1, sizeof *cnt);
    uint32_t *remap = malloc((m->nv + 1) * sizeof *remap);
    if (!cnt || !remap) {
        free(cnt), free(remap), ps_topology_free(&t);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t i = 0; i < m->nt; i++)
        cnt[t.comp[i]]++;
    size_t best = 0;
    for (size_t c = 1; c < t.ncomp; c++)
        if (cnt[c] > cnt[best])
            best = c;
    for (size_t i = 0; i < m->nv; i++)
        remap[i] = UINT32_MAX;
    size_t nt = 0, nv = 0;
    for (size_t i = 0; i < m->nt; i++) {
        if (t.comp[i] != best)
            continue;
        for (int k = 0; k < 3; k++) {
            uint32_t v = m->tri[3 * i + k];
            if (remap[v] == UINT32_MAX)
                remap[v] = (uint32_t)nv++;
            m->tri[3 * nt + k] = remap[v];
        }
        nt++;
    }
    double *nvv = malloc((3 * nv + 1) * sizeof *nvv);
    if (!nvv) {
        free(cnt), free(remap), ps_topology_free(&t);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t i = 0; i < m->nv; i++)
        if (remap[i] != UINT32_MAX)
            memcpy(nvv + 3 * (size_t)remap[i], m->v + 3 * i, 3 * sizeof *nvv);
    free(m->v);
    m->v = nvv, m->nv = nv, m->nt = nt, m->nf = nt;
    for (size_t i = 0; i < nt; i++)
        m->tri_face[i] = (uint32_t)i;
    free(cnt), free(remap), ps_topology_free(&t);
    return PS_OK;
}

/* Makes every segment one connected piece: all but the largest island of each segment are refilled,
 * round by round, with the most common segment among their already-settled neighbours. */
static int connect_segments(const ps_mesh *m, uint32_t *seg, size_t nseg, ps_error *err)
{
    ps_topology t;
    int rc = ps_topology_build(m, &t, err);
    if (rc)
        return rc;
    size_t nt = m->nt;
    uint32_t *isl = malloc((nt + 1) * sizeof *isl), *stack = malloc((nt + 1) * sizeof *stack);
    size_t *isz = malloc((nt + 1) * sizeof *isz), *best = malloc((nseg + 1) * sizeof *best);
    uint32_t *bestisl = malloc((nseg + 1) * sizeof *bestisl);
    unsigned char *ok = malloc(nt + 1);
    if (!isl || !stack || !isz || !best || !bestisl || !ok) {
        rc = ps_fail(err, PS_EFAIL, "out of memory");
        goto done;
    }
    size_t nis = 0;
    for (size_t i = 0; i < nt; i++)
        isl[i] = UINT32_MAX;
    for (size_t i = 0; i < nt; i++) {
        if (isl[i] != UINT32_MAX)
            continue;
        size_t sp = 0, n = 0;
        stack[sp++] = (uint32_t)i;
        isl[i] = (uint32_t)nis;
        while (sp) {
            uint32_t u = stack[--sp];
            n++;
            for (uint32_t j = t.adj_start[u]; j < t.adj_start[u + 1]; j++) {
                uint32_t v = t.adj_tri[j];
                if (isl[v] == UINT32_MAX && seg[v] == seg[u]) {
                    isl[v] = (uint32_t)nis;
                    stack[sp++] = v;
                }
            }
        }
        isz[nis++] = n;
    }
    for (size_t s = 0; s < nseg; s++)
        best[s] = 0, bestisl[s] = UINT32_MAX;
    for (size_t i = 0; i < nt; i++) {
        size_t s = seg[i], k = isl[i];
        if (isz[k] > best[s] || (isz[k] == best[s] && k < bestisl[s]))
            best[s] = isz[k], bestisl[s] = (uint32_t)k;
    }
    size_t pending = 0;
    for (size_t i = 0; i < nt; i++) {
        ok[i] = isl[i] == bestisl[seg[i]];
        pending += !ok[i];
    }
    uint32_t votes[64];
    while (pending) {
        size_t filled = 0;
        for (size_t i = 0; i < nt; i++) {
            if (ok[i])
                continue;
            memset(votes, 0, sizeof votes);
            int any = 0;
            for (uint32_t j = t.adj_start[i]; j < t.adj_start[i + 1]; j++)
                if (ok[t.adj_tri[j]] == 1 && seg[t.adj_tri[j]] < 64)
                    votes[seg[t.adj_tri[j]]]++, any = 1;
            if (!any)
                continue;
            uint32_t b = 0;
            for (uint32_t s = 1; s < 64; s++)
                if (votes[s] > votes[b])
                    b = s;
            seg[i] = b;
            ok[i] = 2;
            filled++;
        }
        for (size_t i = 0; i < nt; i++)
            if (ok[i] == 2)
                ok[i] = 1, pending--;
        if (!filled)
            break;
    }
    rc = PS_OK;
done:
    free(isl), free(stack), free(isz), free(best), free(bestisl), free(ok);
    ps_topology_free(&t);
    return rc;
}

int ps_creature_make(uint64_t seed, int index, int target_faces, int threads, ps_creature *out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    if (target_faces < 5000)
        target_faces = 5000;
    if (target_faces > 30000)
        target_faces = 30000;
    plan p;
    make_plan(seed, index, &p);
    field_ctx fc = {{p.prim, p.n, 0.12}};
    double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
    for (size_t i = 0; i < p.n; i++) {
        const ps_prim *q = &p.prim[i];
        for (int k = 0; k < 3; k++) {
            double a, b;
            if (q->kind == PS_PRIM_ELLIPSOID)
                a = q->a[k] - q->b[k], b = q->a[k] + q->b[k];
            else {
                double r = fmax(q->r0, q->r1);
                a = fmin(q->a[k], q->b[k]) - r, b = fmax(q->a[k], q->b[k]) + r;
            }
            lo[k] = fmin(lo[k], a - 0.05);
            hi[k] = fmax(hi[k], b + 0.05);
        }
    }
    /* trial at a coarse spacing; triangle count scales as 1/h^2 */
    double h = 0.08;
    ps_mesh m;
    int rc = ps_marching_tets(field, &fc, lo, hi, h, threads, &m, err);
    if (rc)
        return rc;
    h *= sqrt((double)m.nt / target_faces);
    ps_mesh_free(&m);
    rc = ps_marching_tets(field, &fc, lo, hi, h, threads, &m, err);
    if (!rc)
        rc = keep_largest(&m, err);
    if (rc) {
        ps_mesh_free(&m);
        return rc;
    }
    out->mesh = m;
    out->nseg = (size_t)p.nseg;
    out->nlegs = p.nlegs;
    out->segment = malloc((m.nt + 1) * sizeof *out->segment);
    out->part = malloc((m.nt + 1) * sizeof *out->part);
    if (!out->segment || !out->part) {
        ps_creature_free(out);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    for (size_t t = 0; t < m.nt; t++) {
        double c[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++)
                c[d] += m.v[3 * (size_t)m.tri[3 * t + k] + d] / 3.0;
        out->segment[t] = (uint32_t)p.prim[ps_implicit_nearest(&fc.f, c)].segment;
    }
    rc = connect_segments(&out->mesh, out->segment, out->nseg, err);
    if (rc) {
        ps_creature_free(out);
        return rc;
    }
    /* a part swallowed by its neighbours leaves no faces: renumber the present segments 0..S-1 */
    uint32_t remap[16];
    for (int s = 0; s < 16; s++)
        remap[s] = UINT32_MAX;
    size_t ns = 0;
    for (size_t t = 0; t < m.nt; t++)
        if (remap[out->segment[t]] == UINT32_MAX)
            remap[out->segment[t]] = (uint32_t)ns++;
    for (size_t t = 0; t < m.nt; t++) {
        out->part[t] = (uint32_t)p.part_of_seg[out->segment[t]];
        out->segment[t] = remap[out->segment[t]];
    }
    out->nseg = ns;
    return PS_OK;
}
