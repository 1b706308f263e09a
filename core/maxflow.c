/* maxflow.c — nodes carry their residual terminal capacity (> 0: from the source, < 0: to the sink),
 * so the terminal arcs need no storage. Trees: parent arc per node (TERMINAL at a root, ORPHAN, NONE when
 * free), plus the paper's timestamp/distance marks so that checking an orphan's candidate parent usually
 * stops after a step or two instead of walking to the root. */
#include "maxflow.h"

#include <stdint.h>
#include <stdlib.h>

#define NONE UINT32_MAX
#define TERMINAL (UINT32_MAX - 1)
#define ORPHAN (UINT32_MAX - 2)
#define INF_D UINT32_MAX

typedef struct arc {
    uint32_t head, next; /* next arc out of the same tail */
    double cap;          /* residual capacity */
} arc;                   /* arcs come in pairs: a ^ 1 is a's sister */

typedef struct node {
    uint32_t first;   /* first outgoing arc */
    uint32_t parent;  /* arc to the parent (for a source-tree node, the arc node -> parent) */
    uint32_t next_active;
    uint32_t ts, dist;
    unsigned char sink, active;
    double tr;        /* residual terminal capacity */
} node;

struct ps_maxflow {
    node *nodes;
    size_t n;
    arc *arcs;
    size_t narcs, cap;
    uint32_t qhead, qtail; /* active queue (FIFO) */
    uint32_t *orphans;
    size_t norph, orphcap;
    uint32_t time;
    double flow;
};

ps_maxflow *ps_maxflow_new(size_t n, size_t edges_hint)
{
    ps_maxflow *g = calloc(1, sizeof *g);
    if (!g)
        return NULL;
    g->nodes = calloc(n + 1, sizeof *g->nodes);
    g->cap = 2 * (edges_hint ? edges_hint : 16);
    g->arcs = malloc(g->cap * sizeof *g->arcs);
    g->orphcap = 1024;
    g->orphans = malloc(g->orphcap * sizeof *g->orphans);
    if (!g->nodes || !g->arcs || !g->orphans) {
        ps_maxflow_free(g);
        return NULL;
    }
    g->n = n;
    for (size_t i = 0; i < n; i++)
        g->nodes[i].first = NONE, g->nodes[i].parent = NONE, g->nodes[i].next_active = NONE;
    return g;
}

void ps_maxflow_free(ps_maxflow *g)
{
    if (!g)
        return;
    free(g->nodes), free(g->arcs), free(g->orphans);
    free(g);
}

void ps_maxflow_add_tweights(ps_maxflow *g, size_t i, double s, double t)
{
    /* only the difference matters; the common part is flow already */
    double d = g->nodes[i].tr;
    if (d > 0)
        s += d;
    else
        t -= d;
    g->flow += s < t ? s : t;
    g->nodes[i].tr = s - t;
}

int ps_maxflow_add_edge(ps_maxflow *g, size_t i, size_t j, double cap, double rev)
{
    if (g->narcs + 2 > g->cap) {
        size_t c = 2 * g->cap;
        arc *a = realloc(g->arcs, c * sizeof *a);
        if (!a)
            return -1;
        g->arcs = a, g->cap = c;
    }
    uint32_t a = (uint32_t)g->narcs;
    g->arcs[a] = (arc){(uint32_t)j, g->nodes[i].first, cap};
    g->arcs[a + 1] = (arc){(uint32_t)i, g->nodes[j].first, rev};
    g->nodes[i].first = a;
    g->nodes[j].first = a + 1;
    g->narcs += 2;
    return 0;
}

static void set_active(ps_maxflow *g, uint32_t i)
{
    node *v = &g->nodes[i];
    if (v->active)
        return;
    v->active = 1;
    v->next_active = NONE;
    if (g->qtail == NONE)
        g->qhead = i;
    else
        g->nodes[g->qtail].next_active = i;
    g->qtail = i;
}

static uint32_t next_active(ps_maxflow *g)
{
    while (g->qhead != NONE) {
        uint32_t i = g->qhead;
        node *v = &g->nodes[i];
        g->qhead = v->next_active;
        if (g->qhead == NONE)
            g->qtail = NONE;
        v->active = 0;
        if (v->parent != NONE)
            return i;
    }
    return NONE;
}

static int add_orphan(ps_maxflow *g, uint32_t i)
{
    if (g->norph == g->orphcap) {
        size_t c = 2 * g->orphcap;
        uint32_t *o = realloc(g->orphans, c * sizeof *o);
        if (!o)
            return -1;
        g->orphans = o, g->orphcap = c;
    }
    g->nodes[i].parent = ORPHAN;
    g->orphans[g->norph++] = i;
    return 0;
}

/* Pushes the bottleneck flow along source-root ... i -> (arc a) -> j ... sink-root. */
static int augment(ps_maxflow *g, uint32_t a)
{
    arc *A = g->arcs;
    node *N = g->nodes;
    uint32_t i = A[a ^ 1].head, j = A[a].head;
    double b = A[a].cap;
    for (uint32_t k = i; N[k].parent != TERMINAL;) { /* source side: flow parent -> k uses the sister */
        uint32_t p = N[k].parent;
        if (A[p ^ 1].cap < b)
            b = A[p ^ 1].cap;
        k = A[p].head;
        if (N[k].parent == TERMINAL && N[k].tr < b)
            b = N[k].tr;
    }
    if (N[i].parent == TERMINAL && N[i].tr < b)
        b = N[i].tr;
    for (uint32_t k = j; N[k].parent != TERMINAL;) { /* sink side: flow k -> parent */
        uint32_t p = N[k].parent;
        if (A[p].cap < b)
            b = A[p].cap;
        k = A[p].head;
        if (N[k].parent == TERMINAL && -N[k].tr < b)
            b = -N[k].tr;
    }
    if (N[j].parent == TERMINAL && -N[j].tr < b)
        b = -N[j].tr;
    A[a].cap -= b, A[a ^ 1].cap += b;
    for (uint32_t k = i;;) {
        uint32_t p = N[k].parent;
        if (p == TERMINAL) {
            N[k].tr -= b;
            if (N[k].tr == 0 && add_orphan(g, k))
                return -1;
            break;
        }
        A[p ^ 1].cap -= b, A[p].cap += b;
        if (A[p ^ 1].cap == 0 && add_orphan(g, k))
            return -1;
        k = A[p].head;
    }
    for (uint32_t k = j;;) {
        uint32_t p = N[k].parent;
        if (p == TERMINAL) {
            N[k].tr += b;
            if (N[k].tr == 0 && add_orphan(g, k))
                return -1;
            break;
        }
        A[p].cap -= b, A[p ^ 1].cap += b;
        if (A[p].cap == 0 && add_orphan(g, k))
            return -1;
        k = A[p].head;
    }
    g->flow += b;
    return 0;
}

/* Finds a new parent for orphan i in its own tree, or frees it (its children become orphans). */
static int adopt(ps_maxflow *g, uint32_t i)
{
    arc *A = g->arcs;
    node *N = g->nodes;
    int sink = N[i].sink;
    uint32_t best = NONE, dmin = INF_D;
    for (uint32_t a = N[i].first; a != NONE; a = A[a].next) {
        /* residual towards i from the candidate: source tree needs cap(j -> i) = cap of a's sister */
        if ((sink ? A[a].cap : A[a ^ 1].cap) <= 0)
            continue;
        uint32_t j = A[a].head;
        if (N[j].parent == NONE || N[j].sink != sink)
            continue;
        /* does j reach a terminal? walk up, using marks from this round */
        uint32_t d = 0, k = j;
        for (;;) {
            if (N[k].ts == g->time) {
                d += N[k].dist;
                break;
            }
            uint32_t p = N[k].parent;
            d++;
            if (p == TERMINAL) {
                N[k].ts = g->time, N[k].dist = 1;
                break;
            }
            if (p == ORPHAN || p == NONE) {
                d = INF_D;
                break;
            }
            k = A[p].head;
        }
        if (d == INF_D)
            continue;
        if (d < dmin)
            best = a, dmin = d;
        for (k = j; N[k].ts != g->time; k = A[N[k].parent].head) { /* mark the path */
            N[k].ts = g->time;
            N[k].dist = d--;
        }
    }
    if (best != NONE) {
        N[i].parent = best;
        N[i].ts = g->time;
        N[i].dist = dmin + 1;
        return 0;
    }
    /* no parent: i becomes free; neighbours in its tree may grow into it again */
    for (uint32_t a = N[i].first; a != NONE; a = A[a].next) {
        uint32_t j = A[a].head;
        if (N[j].parent == NONE || N[j].sink != sink)
            continue;
        if ((sink ? A[a].cap : A[a ^ 1].cap) > 0)
            set_active(g, j);
        if (N[j].parent != TERMINAL && N[j].parent != ORPHAN && A[N[j].parent].head == i && add_orphan(g, j))
            return -1;
    }
    N[i].parent = NONE;
    return 0;
}

double ps_maxflow_solve(ps_maxflow *g)
{
    node *N = g->nodes;
    arc *A;
    g->qhead = g->qtail = NONE;
    g->time = 0;
    for (size_t i = 0; i < g->n; i++) {
        N[i].active = 0, N[i].ts = 0, N[i].dist = 1;
        if (N[i].tr > 0) {
            N[i].parent = TERMINAL, N[i].sink = 0;
            set_active(g, (uint32_t)i);
        } else if (N[i].tr < 0) {
            N[i].parent = TERMINAL, N[i].sink = 1;
            set_active(g, (uint32_t)i);
        } else {
            N[i].parent = NONE;
        }
    }
    uint32_t i;
    while ((i = next_active(g)) != NONE) {
        A = g->arcs;
        uint32_t meet = NONE;
        /* growth */
        for (uint32_t a = N[i].first; a != NONE && meet == NONE; a = A[a].next) {
            uint32_t j = A[a].head;
            if (!N[i].sink) {
                if (A[a].cap <= 0)
                    continue;
                if (N[j].parent == NONE) {
                    N[j].sink = 0, N[j].parent = a ^ 1, N[j].ts = N[i].ts, N[j].dist = N[i].dist + 1;
                    set_active(g, j);
                } else if (N[j].sink) {
                    meet = a;
                } else if (N[j].ts <= N[i].ts && N[j].dist > N[i].dist && N[j].parent != TERMINAL) {
                    N[j].parent = a ^ 1, N[j].ts = N[i].ts, N[j].dist = N[i].dist + 1; /* shorter path */
                }
            } else {
                if (A[a ^ 1].cap <= 0)
                    continue;
                if (N[j].parent == NONE) {
                    N[j].sink = 1, N[j].parent = a ^ 1, N[j].ts = N[i].ts, N[j].dist = N[i].dist + 1;
                    set_active(g, j);
                } else if (!N[j].sink) {
                    meet = a ^ 1; /* the arc from the source tree (j) to the sink tree (i) */
                } else if (N[j].ts <= N[i].ts && N[j].dist > N[i].dist && N[j].parent != TERMINAL) {
                    N[j].parent = a ^ 1, N[j].ts = N[i].ts, N[j].dist = N[i].dist + 1;
                }
            }
        }
        if (meet == NONE)
            continue;
        set_active(g, i); /* it may have more to give */
        g->time++;
        if (augment(g, meet))
            return -1;
        while (g->norph) {
            uint32_t o = g->orphans[--g->norph];
            if (adopt(g, o))
                return -1;
        }
    }
    return g->flow;
}

int ps_maxflow_is_sink(const ps_maxflow *g, size_t i)
{
    const node *v = &g->nodes[i];
    return v->parent != NONE && v->sink;
}
