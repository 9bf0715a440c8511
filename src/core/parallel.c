/* Splitting index ranges over threads (see parallel.h).
 *
 * Why a pool: a pipeline run makes dozens of short parallel passes, and
 * creating a thread or waking a sleeping one costs far more than handing a
 * job to a worker that is still spinning.  So the workers persist, spin for
 * SPIN_NS after each job, then sleep.
 *
 * Why blocks: rows differ in cost (vertex rows first) and a virtual
 * processor's speed varies, so one fixed chunk per thread leaves a thread
 * idle; threads take BLOCKS_PER_THREAD blocks each on average, from a
 * shared counter.
 *
 * The pool serves one caller at a time: a caller that finds it busy (another
 * application thread, or a nested call from inside a block) creates threads
 * of its own for that call.  The workers stay blocked on a condition
 * variable when there is no work; after fork() the child starts a pool of
 * its own; a destructor stops and joins them (dlclose, exit). */
#include "parallel.h"

#include <pthread.h>
#include <stdatomic.h>
#include <time.h>
#include <unistd.h>

#define SS_MAX_THREADS 64
/* A worker keeps polling for its next job this long before it sleeps:
 * long enough to span the serial gaps between one pipeline's passes.  Only
 * while a call asks for no more threads than there are processors: else a
 * spinning thread takes a processor from one with work. */
#define SPIN_NS 2000000L
#define BLOCKS_PER_THREAD 8

/* One call's work: blocks [b block, (b + 1) block) for b < nblocks, taken
 * in increasing order by whichever thread is free. */
typedef struct job {
    ss_range_fn fn;
    void *ctx;
    uint32_t n, block, nblocks;
    atomic_uint next; /* the next block to take */
} job;

typedef struct worker {
    _Alignas(64) atomic_uint go; /* bumped by the caller for each job handed over */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int sleeping;
    pthread_t tid;
} worker;

static struct {
    pthread_mutex_t busy; /* held by the caller using the pool */
    pthread_mutex_t done_mu;
    pthread_cond_t done_cv;
    job job;               /* the pool's current job */
    atomic_uint remaining; /* workers handed the job and not finished with it */
    int main_waiting;      /* under done_mu */
    uint32_t started;      /* workers running (index 1..started) */
    long cpus;             /* online processors */
    atomic_long spin_ns;   /* SPIN_NS, or 0 while a call has more threads than processors */
    pid_t pid;             /* the process the workers belong to */
    atomic_int quit;       /* set by pool_stop: workers leave */
    worker w[SS_MAX_THREADS];
} pool = { .busy = PTHREAD_MUTEX_INITIALIZER, .done_mu = PTHREAD_MUTEX_INITIALIZER, .done_cv = PTHREAD_COND_INITIALIZER };

static long elapsed_ns(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (t.tv_sec - t0->tv_sec) * 1000000000L + (t.tv_nsec - t0->tv_nsec);
}

static void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

/* Wait until *flag differs from seen: spin for up to SPIN_NS, then sleep on
 * cv (the waker changes flag and signals under mu when *sleeping). */
static unsigned wait_change(atomic_uint *flag, unsigned seen, pthread_mutex_t *mu, pthread_cond_t *cv, int *sleeping)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (unsigned i = 1;; i++) {
        unsigned g = atomic_load_explicit(flag, memory_order_acquire);
        if (g != seen) return g;
        if (i % 64 == 0 && elapsed_ns(&t0) > atomic_load_explicit(&pool.spin_ns, memory_order_relaxed)) break;
        cpu_relax();
    }
    pthread_mutex_lock(mu);
    unsigned g;
    while ((g = atomic_load_explicit(flag, memory_order_acquire)) == seen) {
        *sleeping = 1;
        pthread_cond_wait(cv, mu);
    }
    *sleeping = 0;
    pthread_mutex_unlock(mu);
    return g;
}

/* Bump w's go (release: what was written before it is visible to w) and
 * wake w if it sleeps. */
static void wake(worker *w)
{
    pthread_mutex_lock(&w->mu);
    atomic_fetch_add_explicit(&w->go, 1, memory_order_release);
    if (w->sleeping) pthread_cond_signal(&w->cv);
    pthread_mutex_unlock(&w->mu);
}

static void run_blocks(job *j)
{
    for (;;) {
        uint32_t b = atomic_fetch_add_explicit(&j->next, 1, memory_order_relaxed);
        if (b >= j->nblocks) return;
        uint32_t begin = b * j->block, end = j->n - begin > j->block ? begin + j->block : j->n;
        j->fn(j->ctx, begin, end);
    }
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    unsigned seen = 0; /* go starts at 0 and only the caller bumps it */
    for (;;) {
        seen = wait_change(&w->go, seen, &w->mu, &w->cv, &w->sleeping);
        if (atomic_load_explicit(&pool.quit, memory_order_acquire)) return 0;
        run_blocks(&pool.job);
        if (atomic_fetch_sub_explicit(&pool.remaining, 1, memory_order_acq_rel) == 1) {
            pthread_mutex_lock(&pool.done_mu);
            if (pool.main_waiting) pthread_cond_signal(&pool.done_cv);
            pthread_mutex_unlock(&pool.done_mu);
        }
    }
    return 0;
}

/* Start workers up to index need - 1; returns how many run. */
static uint32_t pool_grow(uint32_t need)
{
    pid_t me = getpid();
    if (pool.pid != me) { /* first use, or a forked child: its own workers */
        pool.started = 0;
        pool.pid = me;
        pool.cpus = sysconf(_SC_NPROCESSORS_ONLN);
    }
    while (pool.started + 1 < need) {
        worker *w = &pool.w[pool.started + 1];
        atomic_init(&w->go, 0);
        w->sleeping = 0;
        if (pthread_mutex_init(&w->mu, 0)) break;
        if (pthread_cond_init(&w->cv, 0)) {
            pthread_mutex_destroy(&w->mu);
            break;
        }
        if (pthread_create(&w->tid, 0, worker_main, w) != 0) {
            pthread_cond_destroy(&w->cv);
            pthread_mutex_destroy(&w->mu);
            break;
        }
        pool.started++;
    }
    return pool.started;
}

/* When the library is unloaded (dlclose) or the process exits normally:
 * the workers leave and are joined, so that none runs this code after it is
 * unmapped.  Skipped while a pass is running (exit() from another thread):
 * that caller still needs them. */
__attribute__((destructor)) static void pool_stop(void)
{
    if (pool.pid != getpid() || !pool.started || pthread_mutex_trylock(&pool.busy) != 0) return;
    atomic_store_explicit(&pool.quit, 1, memory_order_release);
    for (uint32_t i = 1; i <= pool.started; i++) wake(&pool.w[i]);
    for (uint32_t i = 1; i <= pool.started; i++) pthread_join(pool.w[i].tid, 0);
    pool.started = 0;
    atomic_store_explicit(&pool.quit, 0, memory_order_relaxed);
    pthread_mutex_unlock(&pool.busy);
}

/* The blocks of n indices for t threads: BLOCKS_PER_THREAD each, so that
 * a thread with a slow block, or on a processor the host runs less, does
 * not hold the others up. */
static void job_init(job *j, uint32_t n, uint32_t t, ss_range_fn fn, void *ctx)
{
    uint32_t want = t * BLOCKS_PER_THREAD < n ? t * BLOCKS_PER_THREAD : n;
    j->fn = fn;
    j->ctx = ctx;
    j->n = n;
    j->block = n / want + (n % want != 0);
    j->nblocks = n / j->block + (n % j->block != 0);
    atomic_store_explicit(&j->next, 0, memory_order_relaxed);
}

static void run_pooled(uint32_t n, uint32_t t, ss_range_fn fn, void *ctx)
{
    uint32_t have = pool_grow(t); /* workers 1..have */
    uint32_t handed = have < t - 1 ? have : t - 1;
    atomic_store_explicit(&pool.spin_ns, pool.cpus > 0 && t <= (uint32_t)pool.cpus ? SPIN_NS : 0,
                          memory_order_relaxed);
    job_init(&pool.job, n, t, fn, ctx);
    atomic_store_explicit(&pool.remaining, handed, memory_order_relaxed);
    for (uint32_t i = 1; i <= handed; i++) wake(&pool.w[i]); /* publishes the job */
    run_blocks(&pool.job); /* with fewer workers than asked for, the caller takes their share */
    /* the workers' last blocks: spin first (they are short) */
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (unsigned i = 1; atomic_load_explicit(&pool.remaining, memory_order_acquire); i++) {
        if (i % 64 == 0 && elapsed_ns(&t0) > atomic_load_explicit(&pool.spin_ns, memory_order_relaxed)) {
            pthread_mutex_lock(&pool.done_mu);
            pool.main_waiting = 1;
            while (atomic_load_explicit(&pool.remaining, memory_order_acquire))
                pthread_cond_wait(&pool.done_cv, &pool.done_mu);
            pool.main_waiting = 0;
            pthread_mutex_unlock(&pool.done_mu);
            break;
        }
        cpu_relax();
    }
}

static void *run_spawned_thread(void *arg)
{
    run_blocks(arg);
    return 0;
}

/* The pool is busy: threads of this call's own, joined at the end. */
static void run_spawned(uint32_t n, uint32_t t, ss_range_fn fn, void *ctx)
{
    job j;
    job_init(&j, n, t, fn, ctx);
    pthread_t tid[SS_MAX_THREADS];
    int started[SS_MAX_THREADS];
    for (uint32_t i = 1; i < t; i++) started[i] = pthread_create(&tid[i], 0, run_spawned_thread, &j) == 0;
    run_blocks(&j);
    for (uint32_t i = 1; i < t; i++)
        if (started[i]) pthread_join(tid[i], 0);
}

void ss_parallel_for(uint32_t n, int threads, uint32_t min_chunk, ss_range_fn fn, void *ctx)
{
    uint32_t t = threads > 1 ? (uint32_t)threads : 1u;
    if (t > SS_MAX_THREADS) t = SS_MAX_THREADS;
    if (min_chunk && t > n / min_chunk) t = n / min_chunk;
    if (t > n) t = n; /* no empty blocks */
    if (t <= 1) {
        if (n) fn(ctx, 0, n);
        return;
    }
    if (pthread_mutex_trylock(&pool.busy) == 0) {
        run_pooled(n, t, fn, ctx);
        pthread_mutex_unlock(&pool.busy);
    } else {
        run_spawned(n, t, fn, ctx);
    }
}
