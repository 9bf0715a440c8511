/* Splitting per-vertex loops of the shading pipeline over pthreads.  The
 * chunks are fixed by n and the thread count only, and every index is
 * computed by the same code, so results are bit-identical for any count. */
#include "shade_internal.h"

#include <pthread.h>
#include <stdlib.h>

#define SS_SHADE_MAX_THREADS 256
/* Below this many items a thread costs more than it saves. */
#define SS_SHADE_MIN_CHUNK 4096u

typedef struct chunk {
    ss_shade_range_fn fn;
    void *ctx;
    uint32_t begin, end;
} chunk;

static void *run_chunk(void *arg)
{
    chunk *c = arg;
    c->fn(c->ctx, c->begin, c->end);
    return NULL;
}

void ss_shade_parallel(uint32_t n, int threads, ss_shade_range_fn fn, void *ctx)
{
    if (threads > SS_SHADE_MAX_THREADS) threads = SS_SHADE_MAX_THREADS;
    uint32_t t = threads > 1 ? (uint32_t)threads : 1u;
    if (t > n / SS_SHADE_MIN_CHUNK) t = n / SS_SHADE_MIN_CHUNK;
    if (t <= 1) {
        if (n) fn(ctx, 0, n);
        return;
    }
    chunk c[SS_SHADE_MAX_THREADS];
    pthread_t tid[SS_SHADE_MAX_THREADS];
    int started[SS_SHADE_MAX_THREADS];
    for (uint32_t i = 0; i < t; i++) {
        c[i].fn = fn;
        c[i].ctx = ctx;
        c[i].begin = (uint32_t)((uint64_t)n * i / t);
        c[i].end = (uint32_t)((uint64_t)n * (i + 1) / t);
    }
    /* Chunk 0 runs on the calling thread; a thread that cannot be started
     * is run inline instead, so the work is always done. */
    for (uint32_t i = 1; i < t; i++) {
        started[i] = pthread_create(&tid[i], NULL, run_chunk, &c[i]) == 0;
        if (!started[i]) run_chunk(&c[i]);
    }
    run_chunk(&c[0]);
    for (uint32_t i = 1; i < t; i++)
        if (started[i]) pthread_join(tid[i], NULL);
}

typedef struct norm_ctx { double *v; } norm_ctx;

static void normalize_range(void *ctx, uint32_t begin, uint32_t end)
{
    double *v = ((norm_ctx *)ctx)->v;
    for (uint32_t i = begin; i < end; i++) ss_shade_normalize3(v + 3 * (size_t)i);
}

void ss_shade_normalize_all(double *v, uint32_t n, int threads)
{
    norm_ctx c = { v };
    ss_shade_parallel(n, threads, normalize_range, &c);
}
