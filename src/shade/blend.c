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

typedef struct direct_ctx {
    const double *lim;
    size_t width;
    int slot_w, slot_p;
    double p, p_lo, p_hi;
    const uint8_t *need;
    double *nB, *bp;
    uint32_t zero, first_zero, cancelled, first_cancel;
    pthread_mutex_t lock;
} direct_ctx;

static void direct_range(void *vctx, uint32_t begin, uint32_t end)
{
    direct_ctx *c = vctx;
    uint32_t zero = 0, first_zero = SS_NONE, cancelled = 0, first_cancel = SS_NONE;
    for (uint32_t v = begin; v < end; v++) {
        if (!(c->need[v] & SS_SHADE_NEED_LIMIT)) { /* b = 0 exactly: n_B is n_L, already there */
            c->bp[v] = 0.0;
            continue;
        }
        const double *a = c->lim + c->width * (size_t)v;
        double s[3] = { a[0], a[1], a[2] }, p = c->p;
        ss_shade_normalize_linear(s);
        if (s[0] == 0.0 && s[1] == 0.0 && s[2] == 0.0 && !zero++) first_zero = v;
        if (c->slot_p >= 0) p = a[c->slot_p] < c->p_lo ? c->p_lo : a[c->slot_p] > c->p_hi ? c->p_hi : a[c->slot_p];
        double *o = c->nB + 3 * (size_t)v;
        int cancel;
        c->bp[v] = ss_shade_blend_one(a[c->slot_w], p, o, s, o, &cancel);
        if (cancel && !cancelled++) first_cancel = v;
    }
    if (!zero && !cancelled) return;
    pthread_mutex_lock(&c->lock); /* once per chunk; the smallest index wins */
    c->zero += zero;
    c->cancelled += cancelled;
    if (first_zero < c->first_zero) c->first_zero = first_zero;
    if (first_cancel < c->first_cancel) c->first_cancel = first_cancel;
    pthread_mutex_unlock(&c->lock);
}

void ss_shade_finish_direct(uint32_t n, const double *lim, size_t width, int slot_w, int slot_p, double p,
                            double p_lo, double p_hi, const uint8_t *need, double *nB, double *bp,
                            uint32_t *zero, uint32_t *first_zero, uint32_t *cancelled, uint32_t *first_cancel,
                            int threads)
{
    direct_ctx c = { lim, width, slot_w, slot_p, p, p_lo, p_hi, need, nB, bp,
                     0, SS_NONE, 0, SS_NONE, PTHREAD_MUTEX_INITIALIZER };
    ss_parallel_for(n, threads, 4096, direct_range, &c);
    pthread_mutex_destroy(&c.lock);
    *zero = c.zero, *cancelled = c.cancelled;
    if (c.zero) *first_zero = c.first_zero;
    if (c.cancelled) *first_cancel = c.first_cancel;
}
