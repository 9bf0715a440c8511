/* Carrying unit normals through a stencil table (the paper's section 2,
 * "Subdivision of normals").  Linear: the affine combination of the row,
 * normalised.  Spherical: the weighted spherical mean of the row's unit
 * vectors, the point q of S^2 where sum_i w_i log_q(n_i) = 0 (Buss &
 * Fillmore, "Spherical averages and applications to spherical splines and
 * interpolation", ACM TOG 20(2), 2001, algorithm A1), found by the fixed
 * point iteration q <- exp_q(sum_i w_i log_q(n_i)) started from the
 * normalised linear mean.
 *   log_q(x) = theta / sin(theta) * (x - cos(theta) q), theta = angle(q, x)
 *   exp_q(u) = cos|u| q + sin|u| u / |u|   (u tangent at q) */
#include "shade_internal.h"

#include <pthread.h>

/* Stop when the tangent step is below this angle (radians) ... */
#define SS_SPHERICAL_TOL 1e-15
/* ... or after this many rounds (the iteration converges linearly, at a
 * rate that is small for the narrow spread of normals in one stencil row,
 * so a handful of rounds reaches the tolerance). */
#define SS_SPHERICAL_MAX_ITER 64

/* log_q(x) for unit q and x, added to acc with weight w. */
static void add_log(const double *q, const double *x, double w, double *acc)
{
    double c = q[0] * x[0] + q[1] * x[1] + q[2] * x[2];
    double d[3] = { x[0] - c * q[0], x[1] - c * q[1], x[2] - c * q[2] };
    double s = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    /* theta/sin(theta) -> 1 as theta -> 0; atan2 keeps theta accurate for
     * small and large angles alike. */
    double f = s > 1e-300 ? atan2(s, c) / s : 1.0;
    acc[0] += w * f * d[0], acc[1] += w * f * d[1], acc[2] += w * f * d[2];
}

/* The spherical mean of row r's normals (3 doubles every `width`). */
static void spherical_row(uint32_t n, const uint32_t *ix, const double *w, const double *src, size_t width,
                          double *out)
{
    double q[3] = { 0, 0, 0 };
    for (uint32_t j = 0; j < n; j++) {
        const double *x = src + width * ix[j];
        q[0] += w[j] * x[0], q[1] += w[j] * x[1], q[2] += w[j] * x[2];
    }
    if (ss_shade_normalize3(q)) {
        for (int it = 0; it < SS_SPHERICAL_MAX_ITER; it++) {
            double u[3] = { 0, 0, 0 };
            for (uint32_t j = 0; j < n; j++) {
                const double *x = src + width * ix[j];
                if (x[0] == 0.0 && x[1] == 0.0 && x[2] == 0.0) continue; /* degenerate input */
                add_log(q, x, w[j], u);
            }
            /* Remove the rounding component along q: u lives in q's tangent plane. */
            double uq = u[0] * q[0] + u[1] * q[1] + u[2] * q[2];
            u[0] -= uq * q[0], u[1] -= uq * q[1], u[2] -= uq * q[2];
            double len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            if (!(len > 0.0)) break;
            double cl = cos(len), sl = sin(len) / len;
            q[0] = cl * q[0] + sl * u[0];
            q[1] = cl * q[1] + sl * u[1];
            q[2] = cl * q[2] + sl * u[2];
            ss_shade_normalize3(q);
            if (len < SS_SPHERICAL_TOL) break;
        }
    }
    out[0] = q[0], out[1] = q[1], out[2] = q[2];
}

typedef struct finish_ctx {
    const ss_stencils *s;
    const double *src;
    double *dst;
    size_t width;
    ss_shade_average average;
    const uint8_t *need;
} finish_ctx;

/* The normals of rows [begin, end) of a carried bundle, whose affine
 * combinations are in dst: normalised, or replaced by the spherical mean. */
static void finish_range(void *vctx, uint32_t begin, uint32_t end)
{
    const finish_ctx *c = vctx;
    uint32_t scratch[SS_STENCILS_ROW_SCRATCH];
    for (uint32_t r = begin; r < end; r++) {
        if (c->need && !(c->need[r] & SS_SHADE_NEED_ROW)) continue;
        double *d = c->dst + c->width * (size_t)r;
        if (c->average == SS_AVERAGE_LINEAR) {
            ss_shade_normalize_linear(d);
        } else {
            uint32_t n;
            const double *w;
            const uint32_t *ix = ss_stencils_row(c->s, r, scratch, &n, &w);
            spherical_row(n, ix, w, c->src, c->width, d);
        }
    }
}

void ss_shade_finish_bundle(const ss_stencils *s, const double *src, double *dst, size_t width,
                            ss_shade_average average, const uint8_t *need, int threads)
{
    finish_ctx c = { s, src, dst, width, average, need };
    ss_parallel_for(ss_stencils_num_rows(s), threads, 4096, finish_range, &c);
}

void ss_shade_carry_bundle(const ss_stencils *s, const double *src, double *dst, size_t width,
                           ss_shade_average average, const uint8_t *need, int threads)
{
    ss_stencils_apply_where(s, src, width, dst, width, width, need, SS_SHADE_NEED_ROW, threads);
    ss_shade_finish_bundle(s, src, dst, width, average, need, threads);
}

typedef struct split_ctx {
    double *src;
    size_t width;
    double *normals;
    double *const *scalars;
    const uint8_t *need;
    int normalise;
} split_ctx;

static void split_range(void *vctx, uint32_t begin, uint32_t end)
{
    const split_ctx *c = vctx;
    for (uint32_t r = begin; r < end; r++) {
        if (c->need && !(c->need[r] & SS_SHADE_NEED_LIMIT)) {
            for (size_t k = 3; k < c->width; k++) c->scalars[k - 3][r] = 0.0;
            continue;
        }
        double *a = c->src + c->width * (size_t)r, *d = a;
        if (c->normals) {
            d = c->normals + 3 * (size_t)r;
            d[0] = a[0], d[1] = a[1], d[2] = a[2];
        }
        if (c->normalise) ss_shade_normalize_linear(d);
        for (size_t k = 3; k < c->width; k++) c->scalars[k - 3][r] = a[k];
    }
}

void ss_shade_split_bundle(double *src, size_t width, uint32_t rows, double *normals,
                           double *const *scalars, const uint8_t *need, int normalise, int threads)
{
    split_ctx c = { src, width, normals, scalars, need, normalise };
    ss_parallel_for(rows, threads, 8192, split_range, &c);
}

typedef struct zero_ctx {
    const double *normals;
    size_t stride;
    const uint8_t *need;
    uint32_t count, first;
    pthread_mutex_t lock;
} zero_ctx;

static void zero_range(void *vctx, uint32_t begin, uint32_t end)
{
    zero_ctx *c = vctx;
    uint32_t count = 0, first = SS_NONE;
    for (uint32_t v = begin; v < end; v++) {
        if (c->need && !(c->need[v] & SS_SHADE_NEED_LIMIT)) continue;
        const double *n = c->normals + c->stride * v;
        if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0 && !count++) first = v;
    }
    if (!count) return;
    /* merged once per chunk; the smallest index wins whatever the split */
    pthread_mutex_lock(&c->lock);
    c->count += count;
    if (first < c->first) c->first = first;
    pthread_mutex_unlock(&c->lock);
}

uint32_t ss_shade_count_zero_normals(const double *normals, size_t stride, uint32_t rows, const uint8_t *need,
                                     uint32_t *first, int threads)
{
    zero_ctx c = { normals, stride, need, 0, SS_NONE, PTHREAD_MUTEX_INITIALIZER };
    ss_parallel_for(rows, threads, 16384, zero_range, &c);
    pthread_mutex_destroy(&c.lock);
    *first = c.first;
    return c.count;
}

void ss_normals_apply(const ss_stencils *s, const double *src, double *dst,
                      ss_shade_average average, int threads)
{
    ss_shade_carry_bundle(s, src, dst, 3, average, NULL, threads);
}
