/* ss_parallel_for (src/core/parallel.c): every index is run exactly once,
 * in the blocks parallel.h promises, on as many threads as asked for; the
 * pool's workers persist from call to call (also after they have gone to
 * sleep); callers that find the pool busy - nested calls, other application
 * threads - still get every index; a forked child gets workers of its own;
 * the shared library can be unloaded right after a threaded call. */
#define _DEFAULT_SOURCE /* usleep */
#include "check.h"
#include "core/parallel.h"

#include <dirent.h>
#include <dlfcn.h>
#include <pthread.h>
#include <stdatomic.h>
#include <sys/wait.h>
#include <unistd.h>

#define MAXN 100000
#define MAXBLOCKS 512 /* 8 blocks per thread, 64 threads */

/* Blocks run by this thread so far: a worker that persists keeps counting. */
static _Thread_local unsigned blocks_on_this_thread;

typedef struct record {
    atomic_uchar hits[MAXN];
    atomic_uint nblocks_run;
    uint32_t begin[MAXBLOCKS], end[MAXBLOCKS];
    pthread_t tid[MAXBLOCKS];
    unsigned seen[MAXBLOCKS]; /* blocks_on_this_thread after this block */
    int nested;               /* each block also runs a nested two-thread call */
    unsigned slow_us;         /* each block sleeps this long, so that every thread gets some */
    atomic_int nested_ok;     /* cleared by a nested call that missed an index */
} record;

static void count_range(void *ctx, uint32_t begin, uint32_t end)
{
    atomic_uint *hits = ctx;
    for (uint32_t i = begin; i < end; i++) atomic_fetch_add(&hits[i], 1);
}

static void mark(void *ctx, uint32_t begin, uint32_t end)
{
    record *r = ctx;
    for (uint32_t i = begin; i < end; i++) atomic_fetch_add(&r->hits[i], 1);
    unsigned k = atomic_fetch_add(&r->nblocks_run, 1);
    if (k < MAXBLOCKS) {
        r->begin[k] = begin, r->end[k] = end;
        r->tid[k] = pthread_self();
        r->seen[k] = ++blocks_on_this_thread;
    }
    if (r->slow_us) usleep(r->slow_us);
    if (r->nested) {
        atomic_uint *h = calloc(40000, sizeof *h);
        if (!h) {
            r->nested_ok = 0;
            return;
        }
        ss_parallel_for(40000, 2, 1000, count_range, h);
        for (uint32_t i = 0; i < 40000; i++)
            if (atomic_load(&h[i]) != 1) r->nested_ok = 0;
        free(h);
    }
}

static record rec;

/* One call; checks coverage and the blocks. */
static void run_and_check(uint32_t n, int threads, uint32_t min_chunk, unsigned slow_us)
{
    memset(&rec, 0, sizeof rec);
    rec.slow_us = slow_us;
    ss_parallel_for(n, threads, min_chunk, mark, &rec);
    uint32_t t = threads > 1 ? (uint32_t)threads : 1;
    if (t > 64) t = 64;
    if (min_chunk && t > n / min_chunk) t = n / min_chunk;
    if (t > n) t = n;
    /* parallel.h: one block [0, n) for one thread, else about 8 t equal ones */
    uint32_t want = t <= 1 ? 1 : 8 * t < n ? 8 * t : n, block = n ? (n + want - 1) / want : 0;
    uint32_t nblocks = n ? (n + block - 1) / block : 0;
    unsigned k = atomic_load(&rec.nblocks_run);
    CHECK(k == nblocks, "n %u threads %d min_chunk %u: %u blocks, expected %u", n, threads, min_chunk, k, nblocks);
    uint32_t bad = 0;
    for (uint32_t i = 0; i < n; i++) bad += atomic_load(&rec.hits[i]) != 1;
    CHECK(bad == 0, "n %u threads %d: %u indices not run exactly once", n, threads, bad);
    /* the blocks, in order, are [b block, min((b + 1) block, n)) */
    uint32_t b[MAXBLOCKS], e[MAXBLOCKS];
    for (unsigned c = 0; c < k && c < MAXBLOCKS; c++) { /* insertion sort by begin */
        unsigned j = c;
        for (; j > 0 && b[j - 1] > rec.begin[c]; j--) b[j] = b[j - 1], e[j] = e[j - 1];
        b[j] = rec.begin[c], e[j] = rec.end[c];
    }
    for (unsigned c = 0; c < k && c < MAXBLOCKS; c++) {
        uint32_t want_end = n - c * block > block ? (c + 1) * block : n;
        CHECK(b[c] == c * block && e[c] == want_end, "n %u threads %d: block %u is [%u, %u), expected [%u, %u)", n,
              threads, c, b[c], e[c], c * block, want_end);
    }
}

static unsigned distinct_threads(void)
{
    unsigned k = atomic_load(&rec.nblocks_run), d = 0;
    for (unsigned a = 0; a < k && a < MAXBLOCKS; a++) {
        int dup = 0;
        for (unsigned b = 0; b < a; b++) dup |= pthread_equal(rec.tid[a], rec.tid[b]);
        d += !dup;
    }
    return d;
}

SS_TEST(every_index_runs_once_in_the_promised_blocks)
{
    static const uint32_t ns[] = { 0, 1, 2, 7, 1000, 4097, 99991 };
    static const int ts[] = { 0, 1, 2, 3, 5, 8, 64, 100 };
    for (size_t i = 0; i < sizeof ns / sizeof *ns; i++)
        for (size_t j = 0; j < sizeof ts / sizeof *ts; j++) {
            run_and_check(ns[i], ts[j], 0, 0);
            run_and_check(ns[i], ts[j], 1000, 0);
        }
}

SS_TEST(blocks_run_on_as_many_threads_as_asked_for)
{
    for (int t = 2; t <= 6; t++) {
        run_and_check(60000, t, 1000, 2000);
        CHECK(distinct_threads() == (unsigned)t, "threads %d: blocks ran on %u threads", t, distinct_threads());
    }
}

/* The point of the pool: no thread per call.  A worker that persists has
 * run blocks before; a fresh thread's count starts at one. */
SS_TEST(workers_persist_across_calls_and_after_sleeping)
{
    run_and_check(60000, 3, 1000, 2000); /* the pool has its workers */
    for (int round = 0; round < 3; round++) {
        if (round == 2) usleep(20000); /* longer than the workers spin: they sleep, then are woken */
        run_and_check(60000, 3, 1000, 2000);
        unsigned k = atomic_load(&rec.nblocks_run), fresh = 0;
        for (unsigned c = 0; c < k; c++)
            if (!pthread_equal(rec.tid[c], pthread_self())) fresh += rec.seen[c] == 1;
        CHECK(distinct_threads() == 3, "round %d: %u threads", round, distinct_threads());
        CHECK(fresh == 0, "round %d: %u blocks ran on a thread that had never run one", round, fresh);
    }
}

SS_TEST(nested_calls_run_every_index)
{
    memset(&rec, 0, sizeof rec);
    rec.nested = 1;
    rec.nested_ok = 1;
    ss_parallel_for(50000, 2, 1000, mark, &rec);
    uint32_t bad = 0;
    for (uint32_t i = 0; i < 50000; i++) bad += atomic_load(&rec.hits[i]) != 1;
    CHECK(bad == 0, "%u outer indices not run exactly once", bad);
    CHECK(rec.nested_ok, "a nested call missed or repeated an index");
}

/* Application threads calling at the same time: one gets the pool, the
 * others threads of their own; every call still covers its range. */
typedef struct caller {
    atomic_uint hits[30000];
    int failures;
} caller;

static void *caller_main(void *arg)
{
    caller *c = arg;
    for (int call = 0; call < 100; call++) {
        for (uint32_t i = 0; i < 30000; i++) atomic_store(&c->hits[i], 0);
        ss_parallel_for(30000, 3, 1000, count_range, c->hits);
        for (uint32_t i = 0; i < 30000; i++) c->failures += atomic_load(&c->hits[i]) != 1;
    }
    return 0;
}

SS_TEST(concurrent_callers_each_run_every_index)
{
    static caller callers[4];
    pthread_t tid[4];
    int started[4];
    for (int i = 0; i < 4; i++) {
        callers[i].failures = 0;
        started[i] = pthread_create(&tid[i], 0, caller_main, &callers[i]) == 0;
        CHECK(started[i], "could not start caller %d", i);
    }
    for (int i = 0; i < 4; i++) {
        if (started[i]) pthread_join(tid[i], 0);
        CHECK(callers[i].failures == 0, "caller %d: %d indices not run exactly once", i, callers[i].failures);
    }
}

SS_TEST(a_forked_child_gets_workers_of_its_own)
{
    run_and_check(60000, 2, 1000, 0); /* the parent's pool has a worker */
    fflush(NULL);
    pid_t pid = fork();
    CHECK(pid >= 0, "fork failed");
    if (pid == 0) {
        alarm(20); /* a hang fails the test instead of blocking it */
        static atomic_uint h[60000];
        ss_parallel_for(60000, 2, 1000, count_range, h);
        int bad = 0;
        for (uint32_t i = 0; i < 60000; i++) bad += atomic_load(&h[i]) != 1;
        _exit(bad ? 1 : 0);
    }
    int status = 0;
    if (pid > 0) waitpid(pid, &status, 0);
    CHECK(pid > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0, "the child failed (status %d)", status);
}

/* Threads of this process (Linux: the entries of /proc/self/task). */
static int thread_count(void)
{
    DIR *d = opendir("/proc/self/task");
    int n = 0;
    if (!d) return -1;
    for (struct dirent *e; (e = readdir(d));) n += e->d_name[0] != '.';
    closedir(d);
    return n;
}

/* dlclose right after a threaded call: the library's destructor must stop
 * and join its workers first, or they would be left to run (or wake into)
 * unmapped code.  So no thread of the unloaded copy may remain. */
SS_TEST(the_shared_library_can_be_unloaded_after_a_threaded_call)
{
    int before = thread_count();
    const char *build = getenv("SS_BUILD");
    char path[1024];
    snprintf(path, sizeof path, "%s/libsubshade.so", build ? build : "build");
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    CHECK(h != NULL, "cannot load %s: %s", path, dlerror());
    if (!h) return;
    void (*pf)(uint32_t, int, uint32_t, ss_range_fn, void *) = NULL;
    void *sym = dlsym(h, "ss_parallel_for");
    CHECK(sym != NULL, "no ss_parallel_for in %s", path);
    if (!sym) return;
    memcpy(&pf, &sym, sizeof pf);
    static atomic_uint h60[60000];
    pf(60000, 2, 1000, count_range, h60);
    CHECK(thread_count() == before + 1, "%d threads before the call, %d after", before, thread_count());
    int bad = 0;
    for (uint32_t i = 0; i < 60000; i++) bad += atomic_load(&h60[i]) != 1;
    CHECK(bad == 0, "%d indices not run exactly once", bad);
    CHECK(dlclose(h) == 0, "dlclose: %s", dlerror());
    CHECK(dlopen(path, RTLD_NOW | RTLD_NOLOAD) == NULL, "%s is still loaded: the test proves nothing", path);
    CHECK(thread_count() == before, "%d threads before loading, %d after unloading", before, thread_count());
    usleep(20000); /* a worker left polling in unmapped code would crash the process here */
}

int main(void)
{
    SS_RUN(every_index_runs_once_in_the_promised_blocks);
    SS_RUN(blocks_run_on_as_many_threads_as_asked_for);
    SS_RUN(workers_persist_across_calls_and_after_sleeping);
    SS_RUN(nested_calls_run_every_index);
    SS_RUN(concurrent_callers_each_run_every_index);
    SS_RUN(a_forked_child_gets_workers_of_its_own);
    SS_RUN(the_shared_library_can_be_unloaded_after_a_threaded_call);
    SS_TEST_EXIT();
}
