/* src/core/parallel.h - split an index range over threads.  Chunks depend
 * only on n and the thread count and each index is computed by the same
 * code, so results are bit-identical for any thread count. */
#ifndef SS_PARALLEL_H
#define SS_PARALLEL_H
#include <stdint.h>

typedef void (*ss_range_fn)(void *ctx, uint32_t begin, uint32_t end);

/* Run fn over [0, n) in up to `threads` contiguous chunks (threads <= 1:
 * the calling thread only).  Ranges smaller than min_chunk per thread use
 * fewer threads.  If a thread cannot be started its chunk runs on the
 * calling thread. */
void ss_parallel_for(uint32_t n, int threads, uint32_t min_chunk, ss_range_fn fn, void *ctx);
#endif
