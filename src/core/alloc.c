/* Large, huge-page friendly allocations (see alloc.h). */
#define _GNU_SOURCE
#include "alloc.h"
#include "parallel.h"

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

#define POPULATE_MIN ((size_t)128 << 10)
#define POPULATE_SPLIT ((size_t)4 << 20) /* smaller blocks: one call on the calling thread */

/* Pieces of 2 MiB in large blocks (whole huge pages where the block is
 * aligned to them), of 256 KiB in smaller ones, so that two threads still
 * share a block of a few MiB.  Blocks under POPULATE_SPLIT are not worth
 * a pass of the thread pool: where the memory is resident already (a
 * recycled heap block), each call costs a system call and nothing else. */
typedef struct populate_job {
    char *lo;
    size_t bytes, piece;
} populate_job;

static void populate(char *p, size_t bytes)
{
#ifdef MADV_POPULATE_WRITE
    madvise(p, bytes, MADV_POPULATE_WRITE); /* advice only: failure changes nothing */
#else
    (void)p, (void)bytes;
#endif
}

static void populate_pieces(void *ctx, uint32_t begin, uint32_t end)
{
    const populate_job *j = ctx;
    size_t off = (size_t)begin * j->piece, stop = (size_t)end * j->piece;
    populate(j->lo + off, (stop < j->bytes ? stop : j->bytes) - off);
}

void ss_alloc_populate(void *p, size_t bytes, int threads)
{
    if (!p || bytes < POPULATE_MIN) return;
    uintptr_t lo = ((uintptr_t)p + 4095) & ~(uintptr_t)4095, hi = ((uintptr_t)p + bytes) & ~(uintptr_t)4095;
    if (hi <= lo) return;
    /* A recycled heap block is resident already, and populating it would
     * cost a walk of its pages for nothing (about 14 us per MiB here): skip
     * it when its last page is in memory (a block that grows the heap or
     * is mapped afresh ends in fresh pages). */
    unsigned char last = 0;
    if (mincore((void *)(hi - 4096), 4096, &last) == 0 && (last & 1)) return;
    populate_job j = { (char *)lo, hi - lo, 0 };
    if (threads <= 1 || j.bytes < POPULATE_SPLIT) {
        populate(j.lo, j.bytes);
        return;
    }
    j.piece = j.bytes >= 8 * SS_HUGE_PAGE ? SS_HUGE_PAGE : (size_t)256 << 10;
    ss_parallel_for((uint32_t)((j.bytes + j.piece - 1) / j.piece), threads, 1, populate_pieces, &j);
}
