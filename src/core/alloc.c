/* Large, huge-page friendly allocations (see alloc.h). */
#define _GNU_SOURCE
#include "alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>

#define SS_HUGE_PAGE ((size_t)2 << 20)

void *ss_alloc_bytes(size_t bytes)
{
    if (bytes < SS_HUGE_PAGE) return malloc(bytes ? bytes : 1);
    void *p = NULL;
    if (posix_memalign(&p, SS_HUGE_PAGE, bytes) != 0) return NULL;
#ifdef MADV_HUGEPAGE
    /* Only the whole huge pages inside the block: advising a partial last
     * one would make the kernel back (and count) all 2 MiB of it, up to
     * 2 MiB of resident memory wasted per array. */
    madvise(p, bytes & ~(SS_HUGE_PAGE - 1), MADV_HUGEPAGE); /* advice only: failure changes nothing */
#endif
    return p;
}

void *ss_alloc_array(size_t count, size_t size)
{
    if (size && count > SIZE_MAX / size) return NULL;
    return ss_alloc_bytes(count * size);
}

void ss_alloc_prefer_small_pages(void *p, size_t bytes)
{
#ifdef MADV_NOHUGEPAGE
    uintptr_t lo = ((uintptr_t)p + 4095) & ~(uintptr_t)4095, hi = ((uintptr_t)p + bytes) & ~(uintptr_t)4095;
    if (hi > lo) madvise((void *)lo, hi - lo, MADV_NOHUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}
