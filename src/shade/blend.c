/* The blend of equation (1) of the paper:
 *   n_B = normalise((1 - b^p) n_L + b^p n_S),  b = clamp(weight, 0, 1).
 * Where b^p is exactly 0 or 1 the result is n_L or n_S bit for bit, so the
 * blended field equals the limit normals outside the weights' support and
 * the subdivided normals at the extraordinary points without rounding. */
#include "shade_internal.h"

#include <pthread.h>

typedef struct blend_ctx {
    const double *raw, *p_vertex, *nL, *nS;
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
                                      c->nS + 3 * (size_t)v, c->nB + 3 * (size_t)v, &cancel);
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
                        const double *nL, const double *nS, double *bp, double *nB,
                        uint32_t *first_cancel, int threads)
{
    blend_ctx c = { raw, p_vertex, nL, nS, p, bp, nB, 0, SS_NONE, PTHREAD_MUTEX_INITIALIZER };
    ss_parallel_for(n, threads, 4096, blend_range, &c);
    pthread_mutex_destroy(&c.lock);
    if (c.cancelled) *first_cancel = c.first;
    return c.cancelled;
}

/* One more at vertex v: the smallest index wins, whatever the threads. */
static void count_first(uint32_t *count, uint32_t *first, uint32_t v)
{
    __atomic_fetch_add(count, 1, __ATOMIC_RELAXED);
    uint32_t cur = __atomic_load_n(first, __ATOMIC_RELAXED);
    while (v < cur && !__atomic_compare_exchange_n(first, &cur, v, 1, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
    }
}

void ss_shade_direct_sink(void *ctx, uint32_t v, const double *a)
{
    ss_shade_direct *c = ctx;
    if (!a) { /* outside the support: b = 0 exactly, n_B is n_L, already in place */
        c->bp[v] = 0.0;
        return;
    }
    double b = ss_shade_clamp01(a[c->slot_w]);
    if (b == 0.0) { /* as ss_shade_blend_one gives it (b^p = b), without normalising an unused n_S */
        c->bp[v] = b;
        return;
    }
    double s[3] = { a[0], a[1], a[2] }, p = c->p;
    ss_shade_normalize_linear(s);
    if (s[0] == 0.0 && s[1] == 0.0 && s[2] == 0.0) count_first(&c->zero, &c->first_zero, v);
    if (c->slot_p >= 0) p = a[c->slot_p] < c->p_lo ? c->p_lo : a[c->slot_p] > c->p_hi ? c->p_hi : a[c->slot_p];
    double *o = c->nB + 3 * (size_t)v;
    int cancel;
    c->bp[v] = ss_shade_blend_one(a[c->slot_w], p, o, s, o, &cancel);
    if (cancel) count_first(&c->cancelled, &c->first_cancel, v);
}
