/* src/core/parallel.h - split an index range over threads.  The blocks
 * depend only on n and the thread count, and each index is computed by the
 * same code whichever thread runs it, so results are bit-identical for any
 * thread count. */
#ifndef SS_PARALLEL_H
#define SS_PARALLEL_H
#include <stdint.h>

typedef void (*ss_range_fn)(void *ctx, uint32_t begin, uint32_t end);

/* Run fn over [0, n) on up to `threads` threads (threads <= 1: one call
 * fn(ctx, 0, n) on the calling thread).  Ranges smaller than min_chunk per
 * thread use fewer threads.  With t > 1 threads fn is called on about 8 t
 * disjoint contiguous blocks of equal size (the last may be shorter) that
 * cover [0, n), none empty (n = 0 calls nothing); the threads take them in
 * increasing order as they become free, so which thread runs a block, and
 * in what order blocks finish, vary from run to run: fn's result for an
 * index must not depend on its block (the library's callers merge per-block
 * results by min or by integer sums).  If threads cannot be started the
 * calling thread runs their blocks.  The threads come from a pool that
 * outlives the call (parallel.c); fn may call ss_parallel_for itself, and
 * several threads may call it at once. */
void ss_parallel_for(uint32_t n, int threads, uint32_t min_chunk, ss_range_fn fn, void *ctx);
#endif
