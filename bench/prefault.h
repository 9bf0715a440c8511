/* bench/prefault.h - make a warm process really warm (shared by the bench
 * programs; C and C++).
 *
 * bench/run.sh runs warm processes with MALLOC_MMAP_MAX_=0 and a huge
 * MALLOC_TRIM_THRESHOLD_, so glibc serves every block from one heap and
 * never gives memory back.  That alone is not enough: the
 * blocks of both peers leave gaps, the heap keeps growing into fresh pages
 * and the repeats still pay first-touch faults.  Touching a block as
 * large as the run's peak once, before the first run, and freeing it leaves
 * that much resident memory at the top of the heap for every later block. */
#ifndef BENCH_PREFAULT_H
#define BENCH_PREFAULT_H

#include <stdlib.h>
#include <sys/mman.h>

static void bench_prefault(size_t mb)
{
    size_t bytes = mb << 20, huge = (size_t)2 << 20;
    if (mb == 0) return;
    char *p = (char *)malloc(bytes);
    if (!p) return; /* a colder warm run, nothing worse */
#ifdef MADV_HUGEPAGE
    {
        /* fault the interior in 2 MiB pages: fewer faults for this setup step */
        size_t lo = ((size_t)p + huge - 1) & ~(huge - 1), hi = ((size_t)p + bytes) & ~(huge - 1);
        if (hi > lo) madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
    }
#endif
    for (size_t i = 0; i < bytes; i += 4096) ((volatile char *)p)[i] = 1;
    free(p);
}

#endif
