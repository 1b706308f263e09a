/* parallel.c — workers pull chunk indices from an atomic counter; the chunk boundaries are fixed. */
#include "parallel.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

typedef struct job {
    ps_range_fn fn;
    void *ctx;
    size_t n, grain, nchunks;
    const size_t *order; /* NULL, or the order single items are handed out in */
    atomic_size_t next;
} job;

typedef struct worker_arg {
    job *j;
    int id;
} worker_arg;

static void *run(void *p)
{
    worker_arg *w = p;
    job *j = w->j;
    for (;;) {
        size_t c = atomic_fetch_add(&j->next, 1);
        if (c >= j->nchunks)
            break;
        size_t b = c * j->grain, e = b + j->grain < j->n ? b + j->grain : j->n;
        if (j->order)
            b = j->order[c], e = b + 1;
        j->fn(j->ctx, b, e, w->id);
    }
    return NULL;
}

static int parallel_run(int threads, size_t n, size_t grain, const size_t *order, ps_range_fn fn, void *ctx)
{
    if (n == 0)
        return 1;
    if (grain == 0)
        grain = 1;
    job j = {fn, ctx, n, grain, (n + grain - 1) / grain, order, 0};
    if (threads > 64)
        threads = 64;
    if ((size_t)threads > j.nchunks)
        threads = (int)j.nchunks;
    if (threads <= 1) {
        worker_arg w = {&j, 0};
        run(&w);
        return 1;
    }
    pthread_t tid[64];
    worker_arg args[64];
    int started = 0;
    for (int i = 1; i < threads; i++) {
        args[i] = (worker_arg){&j, i};
        if (pthread_create(&tid[i], NULL, run, &args[i]) != 0)
            break; /* the caller's thread still finishes every chunk */
        started = i;
    }
    args[0] = (worker_arg){&j, 0};
    run(&args[0]);
    for (int i = 1; i <= started; i++)
        pthread_join(tid[i], NULL);
    return started + 1;
}

int ps_parallel_for(int threads, size_t n, size_t grain, ps_range_fn fn, void *ctx)
{
    return parallel_run(threads, n, grain, NULL, fn, ctx);
}

int ps_parallel_for_order(int threads, size_t n, const size_t *order, ps_range_fn fn, void *ctx)
{
    return parallel_run(threads, n, 1, order, fn, ctx);
}

typedef struct weighed {
    double w;
    size_t i;
} weighed;

static int heavier(const void *a, const void *b)
{
    const weighed *x = a, *y = b;
    return x->w > y->w ? -1 : x->w < y->w ? 1 : x->i < y->i ? -1 : x->i > y->i;
}

int ps_heaviest_first(const double *weight, size_t n, size_t *order)
{
    weighed *v = malloc((n + 1) * sizeof *v);
    if (!v) {
        for (size_t i = 0; i < n; i++)
            order[i] = i;
        return -1;
    }
    for (size_t i = 0; i < n; i++)
        v[i] = (weighed){weight[i], i};
    qsort(v, n, sizeof *v, heavier);
    for (size_t i = 0; i < n; i++)
        order[i] = v[i].i;
    free(v);
    return 0;
}

int ps_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}
