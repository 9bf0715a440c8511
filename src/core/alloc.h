/* src/core/alloc.h - allocation of large arrays.  First touch of fresh
 * memory costs more than the arithmetic done on it for most of the library's
 * passes, so arrays of 2 MiB and more are aligned to 2 MiB and marked for
 * transparent huge pages (512 times fewer page faults where the kernel
 * allows it).  The result is released with free(). */
#ifndef SS_ALLOC_H
#define SS_ALLOC_H
#include <stddef.h>

/* Declared in subshade/core.h (public: callers allocate outputs with them). */
#include "subshade/core.h"

/* For a large array that will be written only in scattered places (the
 * shading bundle on the weights' support): small pages from here on, so
 * that the parts never written are never faulted in.  Pages already touched
 * stay as they are; advice only, nothing changes where it is refused. */
void ss_alloc_prefer_small_pages(void *p, size_t bytes);
/* For a fresh array that the caller is about to write in full: fault its
 * pages in now by madvise(MADV_POPULATE_WRITE), instead of one trap per
 * 4 KiB page on first touch.  On the benchmark VM a first touch costs
 * about 11-15 us a page by trap and 6-8 us by this call; a cold level-1
 * refinement of 10k quads took 21-23 ms before, 13-14 ms with it.
 * - Blocks of 4 MiB and more are populated in pieces split over up to
 *   `threads` threads (as the threads would have faulted their parts in
 *   parallel); smaller ones by the calling thread; those under 128 KiB
 *   not at all (a system call each).
 * - Only the whole pages inside [p, p + bytes), and nothing where the last
 *   of them is resident already: a recycled heap block, whose walk would
 *   cost about 14 us per MiB for nothing.
 * - Advice only: where the kernel refuses it (before Linux 5.14) pages are
 *   faulted in on first touch as before. */
void ss_alloc_populate(void *p, size_t bytes, int threads);
#endif
