/* tools/failalloc.c - an LD_PRELOAD shim for allocation-failure tests: the
 * N-th call (counted from 1) of malloc, calloc, realloc, posix_memalign,
 * aligned_alloc or memalign fails as if memory were exhausted.
 *
 *   SS_FAIL_ALLOC=N     fail the N-th allocation (0 or unset: fail none)
 *   SS_COUNT_ALLOC=F    at exit, write the number of allocations to file F
 *   SS_FAIL_TRAP=1      raise SIGTRAP at the failing call (for a debugger)
 *
 * Built by the Makefile as $(BUILD)/tools/failalloc.so (never with the
 * sanitizers: they replace malloc themselves). */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* glibc's own allocator entry points: no dlsym, so no allocation while resolving. */
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);

static atomic_ulong calls;
static int started; /* set by start(): the libraries' own start-up is not counted */
static unsigned long fail_at; /* 0: never */
static int configured, trap;

static unsigned long env_number(const char *name)
{
    const char *s = getenv(name);
    unsigned long v = 0;
    for (; s && *s >= '0' && *s <= '9'; s++) v = v * 10 + (unsigned long)(*s - '0');
    return v;
}

/* 1 when this call is the one to fail. */
static int should_fail(void)
{
    if (!configured) { /* getenv allocates nothing */
        fail_at = env_number("SS_FAIL_ALLOC");
        trap = env_number("SS_FAIL_TRAP") != 0;
        configured = 1;
    }
    if (!started) return 0;
    unsigned long n = atomic_fetch_add(&calls, 1) + 1;
    if (!fail_at || n != fail_at) return 0;
    if (trap) raise(SIGTRAP);
    return 1;
}

void *malloc(size_t n)
{
    if (should_fail()) { errno = ENOMEM; return NULL; }
    return __libc_malloc(n);
}

void *calloc(size_t k, size_t n)
{
    if (should_fail()) { errno = ENOMEM; return NULL; }
    return __libc_calloc(k, n);
}

void *realloc(void *p, size_t n)
{
    if (should_fail()) { errno = ENOMEM; return NULL; }
    return __libc_realloc(p, n);
}

void *memalign(size_t a, size_t n)
{
    if (should_fail()) { errno = ENOMEM; return NULL; }
    return __libc_memalign(a, n);
}

void *aligned_alloc(size_t a, size_t n)
{
    return memalign(a, n);
}

int posix_memalign(void **out, size_t a, size_t n)
{
    if (a < sizeof(void *) || (a & (a - 1))) return EINVAL;
    void *p = memalign(a, n);
    if (!p) return ENOMEM;
    *out = p;
    return 0;
}

__attribute__((constructor)) static void start(void)
{
    started = 1;
}

__attribute__((destructor)) static void report(void)
{
    const char *path = getenv("SS_COUNT_ALLOC");
    if (!path || !*path) return;
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) return;
    char buf[32];
    int len = snprintf(buf, sizeof buf, "%lu\n", (unsigned long)atomic_load(&calls));
    if (len > 0) (void)!write(fd, buf, (size_t)len);
    close(fd);
}
