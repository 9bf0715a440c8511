/* src/core/parallel.h - split an index range over threads.  Chunks depend
 * only on n and the thread count and each index is computed by the same
 * code, so results are bit-identical for any thread count. */
#ifndef SS_PARALLEL_H
#define SS_PARALLEL_H
#include <stdint.h>

typedef void (*ss_range_fn)(void *ctx, uint32_t begin, uint32_t end);

/* Run fn over [0, n) in up to `threads` contiguous chunks (threads <= 1:
 * the calling thread only); chunk i is [i n / t, (i + 1) n / t) for the t
 * threads used.  Ranges smaller than min_chunk per thread use fewer threads,
 * and no chunk is empty (n = 0 calls nothing).  If a thread cannot be
 * started its chunk runs on the calling thread.  The threads come from a
 * pool that outlives the call (parallel.c); fn may call ss_parallel_for
 * itself, and several threads may call it at once. */
void ss_parallel_for(uint32_t n, int threads, uint32_t min_chunk, ss_range_fn fn, void *ctx);
#endif
