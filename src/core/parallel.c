/* Splitting index ranges over pthreads (see parallel.h). */
#include "parallel.h"

#include <pthread.h>

#define SS_MAX_THREADS 64

typedef struct chunk {
    ss_range_fn fn;
    void *ctx;
    uint32_t begin, end;
} chunk;

static void *run_chunk(void *arg)
{
    chunk *c = arg;
    c->fn(c->ctx, c->begin, c->end);
    return 0;
}

void ss_parallel_for(uint32_t n, int threads, uint32_t min_chunk, ss_range_fn fn, void *ctx)
{
    uint32_t t = threads > 1 ? (uint32_t)threads : 1u;
    if (t > SS_MAX_THREADS) t = SS_MAX_THREADS;
    if (min_chunk && t > n / min_chunk) t = n / min_chunk;
    if (t <= 1) {
        if (n) fn(ctx, 0, n);
        return;
    }
    chunk c[SS_MAX_THREADS];
    pthread_t tid[SS_MAX_THREADS];
    int started[SS_MAX_THREADS];
    for (uint32_t i = 0; i < t; i++) {
        c[i].fn = fn;
        c[i].ctx = ctx;
        c[i].begin = (uint32_t)((uint64_t)n * i / t);
        c[i].end = (uint32_t)((uint64_t)n * (i + 1) / t);
        started[i] = i > 0 && pthread_create(&tid[i], 0, run_chunk, &c[i]) == 0;
    }
    run_chunk(&c[0]);
    for (uint32_t i = 1; i < t; i++) {
        if (started[i]) pthread_join(tid[i], 0);
        else run_chunk(&c[i]);
    }
}
