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
        double b = c->raw[v];
        b = b < 0.0 ? 0.0 : b > 1.0 ? 1.0 : b;
        double p = c->p_vertex ? c->p_vertex[v] : c->p;
        /* pow(b, 1) is b (the exact result is representable and pow errs by
         * under one ulp): skip the call for the default p */
        double beta = (b == 0.0 || b == 1.0 || p == 1.0) ? b : pow(b, p);
        c->bp[v] = beta;
        const double *l = c->nL + 3 * (size_t)v, *s = c->nS + 3 * (size_t)v;
        double *o = c->nB + 3 * (size_t)v;
        if (beta == 0.0) {
            o[0] = l[0], o[1] = l[1], o[2] = l[2];
            continue;
        }
        if (beta == 1.0) {
            o[0] = s[0], o[1] = s[1], o[2] = s[2];
            continue;
        }
        double m[3] = { (1.0 - beta) * l[0] + beta * s[0], (1.0 - beta) * l[1] + beta * s[1],
                        (1.0 - beta) * l[2] + beta * s[2] };
        double len = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        if (!(len >= SS_SHADE_CANCEL_EPS) || !isfinite(len)) {
            /* n_L and n_S nearly opposite: no meaningful blend; n_S is the
             * smoother of the two (the caller warns). */
            if (!cancelled) *first = v;
            cancelled++;
            o[0] = s[0], o[1] = s[1], o[2] = s[2];
            continue;
        }
        o[0] = m[0] / len, o[1] = m[1] / len, o[2] = m[2] / len;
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
