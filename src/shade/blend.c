/* The blend of equation (1) of the paper:
 *   n_B = normalise((1 - b^p) n_L + b^p n_S),  b = clamp(weight, 0, 1).
 * Where b^p is exactly 0 or 1 the result is n_L or n_S bit for bit, so the
 * blended field equals the limit normals outside the weights' support and
 * the subdivided normals at the extraordinary points without rounding. */
#include "shade_internal.h"

#include <pthread.h>

typedef struct blend_ctx {
    const double *raw, *p_vertex, *nL, *nS;
    size_t ns_stride;
    double p, *bp, *nB;
    uint32_t cancelled, first;
    pthread_mutex_t lock;
} blend_ctx;

static uint32_t blend_range_count(blend_ctx *c, uint32_t begin, uint32_t end, uint32_t *first)
{
    uint32_t cancelled = 0;
    for (uint32_t v = begin; v < end; v++) {
        int cancel;
        c->bp[v] = ss_shade_blend_one(c->raw[v], c->p_vertex ? c->p_vertex[v] : c->p, c->nL + 3 * (size_t)v,
                                      c->nS + c->ns_stride * v, c->nB + 3 * (size_t)v, &cancel);
        if (cancel && !cancelled++) *first = v;
    }
    return cancelled;
}

static void blend_range(void *vctx, uint32_t begin, uint32_t end)
{
    blend_ctx *c = vctx;
    uint32_t first = SS_NONE;
    uint32_t cnt = blend_range_count(c, begin, end, &first);
    if (!cnt) return;
    /* Merged once per chunk; the smallest index wins, so the report does not
     * depend on the thread count. */
    pthread_mutex_lock(&c->lock);
    c->cancelled += cnt;
    if (first < c->first) c->first = first;
    pthread_mutex_unlock(&c->lock);
}

uint32_t ss_shade_blend(uint32_t n, const double *raw, const double *p_vertex, double p,
                        const double *nL, const double *nS, size_t ns_stride, double *bp, double *nB,
                        uint32_t *first_cancel, int threads)
{
    blend_ctx c = { raw, p_vertex, nL, nS, ns_stride, p, bp, nB, 0, SS_NONE, PTHREAD_MUTEX_INITIALIZER };
    ss_parallel_for(n, threads, 4096, blend_range, &c);
    pthread_mutex_destroy(&c.lock);
    if (c.cancelled) *first_cancel = c.first;
    return c.cancelled;
}
