/* Allocation of large arrays (see alloc.h).  No transparent huge pages are
 * asked for: on a stock kernel (THP "madvise", defrag "madvise") faulting
 * and clearing them costs more than the small-page faults they save. */
#define _GNU_SOURCE
#include "alloc.h"
#include "parallel.h"

#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

void *ss_alloc_bytes(size_t bytes) { return malloc(bytes ? bytes : 1); }

void *ss_alloc_array(size_t count, size_t size)
{
    if (size && count > SIZE_MAX / size) return NULL;
    return ss_alloc_bytes(count * size);
}

void ss_alloc_prefer_small_pages(void *p, size_t bytes) { (void)p, (void)bytes; }

#if defined(MADV_POPULATE_WRITE)
#define POPULATE_MIN ((size_t)128 << 10)   /* smaller blocks: a system call costs more than it saves */
#define POPULATE_SPLIT ((size_t)4 << 20)   /* smaller blocks: one call on the calling thread */
#define POPULATE_PIECE ((size_t)512 << 10) /* per job of the thread pool */

typedef struct populate_job {
    char *lo;
    size_t bytes;
} populate_job;

static void populate_pieces(void *ctx, uint32_t begin, uint32_t end)
{
    const populate_job *j = ctx;
    size_t off = (size_t)begin * POPULATE_PIECE, stop = (size_t)end * POPULATE_PIECE;
    madvise(j->lo + off, (stop < j->bytes ? stop : j->bytes) - off, MADV_POPULATE_WRITE); /* advice only */
}

void ss_alloc_populate(void *p, size_t bytes, int threads)
{
    long ps = sysconf(_SC_PAGESIZE);
    if (!p || bytes < POPULATE_MIN || ps <= 0) return;
    uintptr_t page = (uintptr_t)ps;
    uintptr_t lo = ((uintptr_t)p + page - 1) & ~(page - 1), hi = ((uintptr_t)p + bytes) & ~(page - 1);
    if (hi <= lo) return;
    /* A recycled heap block is resident already (a block that grows the
     * heap or is mapped afresh ends in fresh pages): nothing to gain. */
    unsigned char last = 0;
    if (mincore((void *)(hi - page), (size_t)page, &last) == 0 && (last & 1)) return;
    populate_job j = { (char *)lo, hi - lo };
    if (threads <= 1 || j.bytes < POPULATE_SPLIT) {
        madvise(j.lo, j.bytes, MADV_POPULATE_WRITE); /* advice only: failure changes nothing */
        return;
    }
    ss_parallel_for((uint32_t)((j.bytes + POPULATE_PIECE - 1) / POPULATE_PIECE), threads, 1, populate_pieces, &j);
}
#else
void ss_alloc_populate(void *p, size_t bytes, int threads) { (void)p, (void)bytes, (void)threads; }
#endif
