/* Per-vertex loops of the shading pipeline over threads: the core's
 * ss_parallel_for (chunks fixed by n and the thread count, so results are
 * bit-identical for any count). */
#include "shade_internal.h"

#include "core/parallel.h"

/* Below this many items per thread a thread costs more than it saves. */
#define SS_SHADE_MIN_CHUNK 4096u

void ss_shade_parallel(uint32_t n, int threads, ss_shade_range_fn fn, void *ctx)
{
    ss_parallel_for(n, threads, SS_SHADE_MIN_CHUNK, fn, ctx);
}
