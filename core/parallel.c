/* parallel.c — workers pull chunk indices from an atomic counter; the chunk boundaries are fixed. */
#include "parallel.h"

#include <pthread.h>
#include <stdatomic.h>
#include <unistd.h>

typedef struct job {
    ps_range_fn fn;
    void *ctx;
    size_t n, grain, nchunks;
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
        j->fn(j->ctx, b, e, w->id);
    }
    return NULL;
}

int ps_parallel_for(int threads, size_t n, size_t grain, ps_range_fn fn, void *ctx)
{
    if (n == 0)
        return 1;
    if (grain == 0)
        grain = 1;
    job j = {fn, ctx, n, grain, (n + grain - 1) / grain, 0};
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

int ps_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}
