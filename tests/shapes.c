/* shapes.c — test meshes. Built directly as ps_mesh (one file face per triangle). */
#include "shapes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct mb {
    double *v;
    size_t nv, vcap;
    uint32_t *t;
    size_t nt, tcap;
} mb;

static uint32_t addv(mb *b, double x, double y, double z)
{
    if (b->nv == b->vcap) {
        b->vcap = b->vcap ? 2 * b->vcap : 64;
        b->v = realloc(b->v, 3 * b->vcap * sizeof *b->v);
    }
    b->v[3 * b->nv] = x, b->v[3 * b->nv + 1] = y, b->v[3 * b->nv + 2] = z;
    return (uint32_t)b->nv++;
}

static void addt(mb *b, uint32_t a, uint32_t c, uint32_t d)
{
    if (b->nt == b->tcap) {
        b->tcap = b->tcap ? 2 * b->tcap : 64;
        b->t = realloc(b->t, 3 * b->tcap * sizeof *b->t);
    }
    b->t[3 * b->nt] = a, b->t[3 * b->nt + 1] = c, b->t[3 * b->nt + 2] = d;
    b->nt++;
}

static void finish(mb *b, ps_mesh *m)
{
    m->v = b->v, m->nv = b->nv, m->tri = b->t, m->nt = b->nt, m->nf = b->nt;
    m->tri_face = malloc((b->nt + 1) * sizeof *m->tri_face);
    for (size_t i = 0; i < b->nt; i++)
        m->tri_face[i] = (uint32_t)i;
}

void shape_tetrahedron(ps_mesh *m)
{
    mb b = {0};
    addv(&b, 1, 1, 1), addv(&b, 1, -1, -1), addv(&b, -1, 1, -1), addv(&b, -1, -1, 1);
    addt(&b, 0, 1, 2), addt(&b, 0, 3, 1), addt(&b, 0, 2, 3), addt(&b, 1, 3, 2);
    finish(&b, m);
}

static void cube_into(mb *b, double ox, double oy, double oz, int top)
{
    uint32_t v0 = (uint32_t)b->nv;
    for (int i = 0; i < 8; i++)
        addv(b, ox + (i & 1), oy + (i >> 1 & 1), oz + (i >> 2 & 1));
    /* outward quads (corners by bits x, y, z) */
    static const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int f = 0; f < 6; f++) {
        if (!top && f == 1)
            continue;
        addt(b, v0 + q[f][0], v0 + q[f][1], v0 + q[f][2]);
        addt(b, v0 + q[f][0], v0 + q[f][2], v0 + q[f][3]);
    }
}

void shape_cube(ps_mesh *m, double ox, double oy, double oz)
{
    mb b = {0};
    cube_into(&b, ox, oy, oz, 1);
    finish(&b, m);
}

void shape_open_box(ps_mesh *m)
{
    mb b = {0};
    cube_into(&b, 0, 0, 0, 0);
    finish(&b, m);
}

void shape_two_cubes(ps_mesh *m)
{
    mb b = {0};
    cube_into(&b, 0, 0, 0, 1);
    cube_into(&b, 3, 0, 0, 1);
    finish(&b, m);
}

void shape_icosphere(ps_mesh *m, double r, int subdiv)
{
    double p = (1 + sqrt(5.0)) / 2;
    double iv[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                        {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
    static const int it[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                  {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                  {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    mb b = {0};
    for (int i = 0; i < 12; i++) {
        double n = sqrt(iv[i][0] * iv[i][0] + iv[i][1] * iv[i][1] + iv[i][2] * iv[i][2]);
        addv(&b, iv[i][0] / n, iv[i][1] / n, iv[i][2] / n);
    }
    for (int i = 0; i < 20; i++)
        addt(&b, (uint32_t)it[i][0], (uint32_t)it[i][1], (uint32_t)it[i][2]);
    for (int s = 0; s < subdiv; s++) {
        size_t nt = b.nt;
        uint32_t *old = malloc(3 * nt * sizeof *old);
        memcpy(old, b.t, 3 * nt * sizeof *old);
        b.nt = 0;
        /* midpoint cache: open addressing on the edge key */
        size_t cap = 1;
        while (cap < 8 * nt)
            cap <<= 1;
        uint64_t *key = malloc(cap * sizeof *key);
        uint32_t *val = malloc(cap * sizeof *val);
        memset(key, 0xFF, cap * sizeof *key);
        for (size_t t = 0; t < nt; t++) {
            uint32_t mid[3];
            for (int k = 0; k < 3; k++) {
                uint32_t a = old[3 * t + k], c = old[3 * t + (k + 1) % 3];
                uint64_t kk = (uint64_t)(a < c ? a : c) << 32 | (a < c ? c : a);
                size_t slot = (size_t)(kk * 0x9E3779B97F4A7C15ull >> 17) & (cap - 1);
                while (key[slot] != UINT64_MAX && key[slot] != kk)
                    slot = (slot + 1) & (cap - 1);
                if (key[slot] != kk) {
                    double x = b.v[3 * a] + b.v[3 * c], y = b.v[3 * a + 1] + b.v[3 * c + 1], z = b.v[3 * a + 2] + b.v[3 * c + 2];
                    double n = sqrt(x * x + y * y + z * z);
                    key[slot] = kk;
                    val[slot] = addv(&b, x / n, y / n, z / n);
                }
                mid[k] = val[slot];
            }
            uint32_t a = old[3 * t], c = old[3 * t + 1], d = old[3 * t + 2];
            addt(&b, a, mid[0], mid[2]), addt(&b, c, mid[1], mid[0]), addt(&b, d, mid[2], mid[1]);
            addt(&b, mid[0], mid[1], mid[2]);
        }
        free(old), free(key), free(val);
    }
    for (size_t i = 0; i < 3 * b.nv; i++)
        b.v[i] *= r;
    finish(&b, m);
}

void shape_torus(ps_mesh *m, double R, double r, int nu, int nv)
{
    mb b = {0};
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nv; j++) {
            double u = 2 * M_PI * i / nu, w = 2 * M_PI * j / nv;
            addv(&b, (R + r * cos(w)) * cos(u), (R + r * cos(w)) * sin(u), r * sin(w));
        }
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nv; j++) {
            uint32_t a = (uint32_t)(i * nv + j), c = (uint32_t)(((i + 1) % nu) * nv + j),
                     d = (uint32_t)(((i + 1) % nu) * nv + (j + 1) % nv), e = (uint32_t)(i * nv + (j + 1) % nv);
            addt(&b, a, c, d), addt(&b, a, d, e);
        }
    finish(&b, m);
}

void shape_cylinder(ps_mesh *m, double r, double len, int nu, int nl)
{
    mb b = {0};
    for (int i = 0; i <= nl; i++)
        for (int j = 0; j < nu; j++) {
            double w = 2 * M_PI * j / nu;
            addv(&b, len * i / nl, r * cos(w), r * sin(w));
        }
    uint32_t c0 = addv(&b, 0, 0, 0), c1 = addv(&b, len, 0, 0);
    for (int i = 0; i < nl; i++)
        for (int j = 0; j < nu; j++) {
            uint32_t a = (uint32_t)(i * nu + j), c = (uint32_t)((i + 1) * nu + j), d = (uint32_t)((i + 1) * nu + (j + 1) % nu),
                     e = (uint32_t)(i * nu + (j + 1) % nu);
            addt(&b, a, d, c), addt(&b, a, e, d);
        }
    for (int j = 0; j < nu; j++) {
        addt(&b, c0, (uint32_t)((j + 1) % nu), (uint32_t)j);
        addt(&b, c1, (uint32_t)(nl * nu + j), (uint32_t)(nl * nu + (j + 1) % nu));
    }
    finish(&b, m);
}

void shape_graded_disk(ps_mesh *m, int rings, int sectors, double growth)
{
    mb b = {0};
    addv(&b, 0, 0, 0);
    for (int i = 0; i < rings; i++)
        for (int k = 0; k < sectors; k++) {
            double r = pow(growth, i), w = 2 * M_PI * k / sectors;
            addv(&b, r * cos(w), r * sin(w), 0);
        }
    for (int k = 0; k < sectors; k++)
        addt(&b, 0, (uint32_t)(1 + k), (uint32_t)(1 + (k + 1) % sectors));
    for (int i = 0; i + 1 < rings; i++)
        for (int k = 0; k < sectors; k++) {
            uint32_t a = (uint32_t)(1 + i * sectors + k), e = (uint32_t)(1 + i * sectors + (k + 1) % sectors);
            addt(&b, a, a + (uint32_t)sectors, e + (uint32_t)sectors), addt(&b, a, e + (uint32_t)sectors, e);
        }
    finish(&b, m);
}

void shape_box_grid(ps_mesh *m, double lx, double ly, double lz, int per_unit)
{
    /* six grids; shared border vertices are deduplicated by exact position */
    mb b = {0};
    double L[3] = {lx, ly, lz};
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++) {
            int u = (axis + 1) % 3, w = (axis + 2) % 3;
            int nu = (int)lround(L[u] * per_unit), nw = (int)lround(L[w] * per_unit);
            uint32_t *id = malloc((size_t)(nu + 1) * (nw + 1) * sizeof *id);
            for (int i = 0; i <= nu; i++)
                for (int j = 0; j <= nw; j++) {
                    double p[3];
                    p[axis] = side ? L[axis] : 0;
                    p[u] = L[u] * i / nu;
                    p[w] = L[w] * j / nw;
                    uint32_t found = UINT32_MAX;
                    for (size_t k = 0; k < b.nv && found == UINT32_MAX; k++)
                        if (b.v[3 * k] == p[0] && b.v[3 * k + 1] == p[1] && b.v[3 * k + 2] == p[2])
                            found = (uint32_t)k;
                    id[i * (nw + 1) + j] = found != UINT32_MAX ? found : addv(&b, p[0], p[1], p[2]);
                }
            for (int i = 0; i < nu; i++)
                for (int j = 0; j < nw; j++) {
                    uint32_t a = id[i * (nw + 1) + j], c = id[(i + 1) * (nw + 1) + j], d = id[(i + 1) * (nw + 1) + j + 1],
                             e = id[i * (nw + 1) + j + 1];
                    if (side)
                        addt(&b, a, c, d), addt(&b, a, d, e);
                    else
                        addt(&b, a, d, c), addt(&b, a, e, d);
                }
            free(id);
        }
    finish(&b, m);
}

void shape_flip(ps_mesh *m, size_t t)
{
    uint32_t x = m->tri[3 * t + 1];
    m->tri[3 * t + 1] = m->tri[3 * t + 2];
    m->tri[3 * t + 2] = x;
}
