/* A minimal task runner on pthreads.  Workers take task indices from an
 * atomic counter; since every task writes its own memory, the order tasks run
 * in cannot change the result. */
#include "render_internal.h"

#include <pthread.h>
#include <stdatomic.h>

typedef struct pool {
    rs_task_fn fn;
    void *ctx;
    uint32_t ntasks;
    atomic_uint next;
} pool;

static void *worker(void *arg)
{
    pool *p = arg;
    for (;;) {
        unsigned t = atomic_fetch_add(&p->next, 1u);
        if (t >= p->ntasks) break;
        p->fn(p->ctx, t);
    }
    return NULL;
}

void rs_parallel(uint32_t threads, uint32_t ntasks, rs_task_fn fn, void *ctx)
{
    pool p = { fn, ctx, ntasks, 0 };
    if (threads > SS_RENDER_MAX_THREADS) threads = SS_RENDER_MAX_THREADS;
    if (threads > ntasks) threads = ntasks;
    pthread_t tid[SS_RENDER_MAX_THREADS];
    uint32_t started = 0;
    /* The calling thread is worker 0; if a thread cannot be created the
     * remaining workers simply do more tasks. */
    for (uint32_t i = 1; i < threads; i++) {
        if (pthread_create(&tid[started], NULL, worker, &p) != 0) break;
        started++;
    }
    worker(&p);
    for (uint32_t i = 0; i < started; i++) pthread_join(tid[i], NULL);
}
