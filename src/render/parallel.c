/* A small thread pool for one ss_render call.
 *
 * Workers sleep on a condition variable; rs_parallel publishes a phase (a
 * function and a task count), takes tasks itself too, and returns when every
 * task has completed - not when every worker has woken up, so a worker the
 * scheduler is slow to run costs nothing (joining fresh threads per phase
 * would wait a scheduler tick for each such thread).  Tasks are handed out
 * under the mutex in increasing order, but since every task writes its own
 * memory, which thread runs which task cannot change the result.
 *
 * The workers are detached and the pool is reference counted: whoever drops
 * the last reference (rs_pool_free or the last worker to leave) frees it. */
#include "render_internal.h"

#include <pthread.h>
#include <stdlib.h>

struct rs_pool {
    pthread_mutex_t mu;
    pthread_cond_t work, done_cv;
    rs_task_fn fn;
    void *ctx;
    uint32_t ntasks, next, done;
    int quit;
    uint32_t refs;
};

static void unref_locked_and_unlock(rs_pool *p)
{
    int last = --p->refs == 0;
    pthread_mutex_unlock(&p->mu);
    if (last) {
        pthread_mutex_destroy(&p->mu);
        pthread_cond_destroy(&p->work);
        pthread_cond_destroy(&p->done_cv);
        free(p);
    }
}

static void *worker(void *arg)
{
    rs_pool *p = arg;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->quit && p->next >= p->ntasks) pthread_cond_wait(&p->work, &p->mu);
        if (p->quit) break;
        uint32_t t = p->next++;
        rs_task_fn fn = p->fn;
        void *ctx = p->ctx;
        pthread_mutex_unlock(&p->mu);
        fn(ctx, t);
        pthread_mutex_lock(&p->mu);
        if (++p->done == p->ntasks) pthread_cond_signal(&p->done_cv);
    }
    unref_locked_and_unlock(p);
    return NULL;
}

rs_pool *rs_pool_new(uint32_t threads)
{
    if (threads <= 1) return NULL;
    rs_pool *p = calloc(1, sizeof *p);
    if (!p) return NULL; /* run serially */
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->work, NULL);
    pthread_cond_init(&p->done_cv, NULL);
    p->refs = 1;
    if (threads > SS_RENDER_MAX_THREADS) threads = SS_RENDER_MAX_THREADS;
    for (uint32_t i = 1; i < threads; i++) {
        pthread_t tid;
        pthread_mutex_lock(&p->mu);
        p->refs++;
        pthread_mutex_unlock(&p->mu);
        if (pthread_create(&tid, NULL, worker, p) != 0) {
            pthread_mutex_lock(&p->mu);
            p->refs--;
            pthread_mutex_unlock(&p->mu);
            break; /* fewer workers: the caller's thread does more tasks */
        }
        pthread_detach(tid);
    }
    return p;
}

void rs_pool_free(rs_pool *p)
{
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    p->quit = 1;
    pthread_cond_broadcast(&p->work);
    unref_locked_and_unlock(p);
}

void rs_parallel(rs_pool *p, uint32_t ntasks, rs_task_fn fn, void *ctx)
{
    if (!p) {
        for (uint32_t t = 0; t < ntasks; t++) fn(ctx, t);
        return;
    }
    pthread_mutex_lock(&p->mu);
    p->fn = fn;
    p->ctx = ctx;
    p->ntasks = ntasks;
    p->next = 0;
    p->done = 0;
    pthread_cond_broadcast(&p->work);
    while (p->next < p->ntasks) {
        uint32_t t = p->next++;
        pthread_mutex_unlock(&p->mu);
        fn(ctx, t);
        pthread_mutex_lock(&p->mu);
        p->done++;
    }
    while (p->done < p->ntasks) pthread_cond_wait(&p->done_cv, &p->mu);
    p->ntasks = 0; /* nothing left for late workers */
    p->next = 0;
    pthread_mutex_unlock(&p->mu);
}
