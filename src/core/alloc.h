/* src/core/alloc.h - allocation of large arrays (ss_alloc_array and
 * ss_alloc_bytes are public, in subshade/core.h: plain malloc memory). */
#ifndef SS_ALLOC_H
#define SS_ALLOC_H
#include <stddef.h>

#include "subshade/core.h"

/* For a large array that will be written only in scattered places.  The
 * library asks for no huge pages, so there is nothing to undo: no effect.
 * Kept until its callers drop it. */
void ss_alloc_prefer_small_pages(void *p, size_t bytes);
/* For a fresh array that the caller is about to write in full: fault its
 * pages in with one system call (MADV_POPULATE_WRITE, Linux 5.14 and
 * later) instead of one trap per page on first touch, split over up to
 * `threads` threads for large blocks.  Skipped for small blocks and for a
 * recycled heap block whose last page is resident already.  Advice only:
 * where the kernel or the system lacks it, pages fault in on first touch. */
void ss_alloc_populate(void *p, size_t bytes, int threads);
#endif
