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
#include "core/compiler.h"
#include "refine/rows_ahead.h"

#include <assert.h>
#include <pthread.h>

/* Stop when the tangent step is below this angle (radians) ... */
#define SS_SPHERICAL_TOL 1e-15
/* ... or after this many rounds (the iteration converges linearly, at a
 * rate that is small for the narrow spread of normals in one stencil row,
 * so a handful of rounds reaches the tolerance). */
#define SS_SPHERICAL_MAX_ITER 64

typedef struct apply_ctx {
    const ss_stencils *s;
    const double *src;
    double *dst;                /* W-wide output, or NULL: split into dst_n / dst_s */
    double *dst_n;
    double *dst_s[SS_SHADE_MAX_BUNDLE - 3];
    size_t width;               /* doubles per vertex: 3 normal components, then scalars */
    ss_shade_average average;
    const double *psrc;         /* optional: positions (3 per vertex) through the same rows ... */
    double *pdst;               /* ... into pdst, as ss_stencils_apply would */
    const uint8_t *need;        /* optional: the bundle only at rows with SS_SHADE_NEED_ROW */
    size_t pstride, dstride;    /* doubles from one output row to the next: 3 and width, or
                                   both 3 + width (interleaved, dst == pdst + 3) */
} apply_ctx;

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

/* Row r of the positions carried along (apply_ctx.psrc), where the row
 * has no bundle: the same operations, in the same order, as
 * ss_stencils_apply's width 3. */
static void positions_row(const apply_ctx *c, uint32_t r, const uint32_t *ix, uint32_t n, const double *w)
{
    double x = 0, y = 0, z = 0;
    for (uint32_t i = 0; i < n; i++) {
        const double *q = c->psrc + 3 * (size_t)ix[i];
        x += w[i] * q[0];
        y += w[i] * q[1];
        z += w[i] * q[2];
    }
    double *d = c->pdst + c->pstride * r;
    d[0] = x, d[1] = y, d[2] = z;
}

/* With linear averaging into W-wide rows, each row's normal is stored
 * first and normalised in place ROW_BATCH rows later, the same operations
 * on the same values: a normalisation (a square root, then a division)
 * waits on its row's sums, and between two rows' gathers these ran one
 * after the other, while in a batch the processor overlaps them (the
 * default shade run, in one process, alternating: catmark_10k/3 3.4-4.3%
 * faster at one thread, 3.5% at two; loop_10k/3 2%). */
#define ROW_BATCH 32

static void normalize_rows(double *const *rows, int n)
{
    for (int i = 0; i < n; i++) ss_shade_normalize_linear(rows[i]);
}

/* A generated table (the step into a faces-only last level, refine.h)
 * builds each row from the parent's topology when it is read, and the
 * row's sources are known only then: built just before its sums, each
 * row's topology and source misses came one after the other.  So its rows
 * are fetched SS_ROWS_AHEAD early and their sources prefetched
 * (rows_ahead.h), as ss_stencils_apply does.  The default shade run on
 * catmark_10k/3 (every row has a bundle) with generated instead of stored
 * last-step rows: the last step 12.7 -> 30.7 ms without this, and with it
 * the whole run as fast as with stored rows (in one process, alternating:
 * 72.5 against 72.8 and 72.7 against 71.3 ms at one thread, 40.2 against
 * 40.2 and 39.8 against 40.9 at two), without their 40 bytes a vertex.
 * Stored rows are read in order: prefetching measured 0-3% slower there. */
static SS_ALWAYS_INLINE void fetch_row(const apply_ctx *c, uint32_t r, ss_rows_ahead *ra, uint32_t *scratch,
                                       size_t W, int prefetch)
{
    uint32_t k = ss_rows_ahead_fetch(ra, c->s, r, scratch);
    if (!prefetch) return;
    const uint32_t *ix = ra->ix[k], n = ra->n[k];
    int with_bundle = !c->need || (c->need[r] & SS_SHADE_NEED_ROW);
    for (uint32_t i = 0; i < n; i++) {
        if (c->psrc) SS_PREFETCH(c->psrc + 3 * (size_t)ix[i]);
        if (with_bundle) SS_PREFETCH(c->src + W * ix[i]);
    }
}

/* Rows [begin, end) of a bundle: each row's affine combination of all
 * `W` components, the first three then normalised (linear) or replaced by
 * their spherical mean.  W is a compile-time constant in the callers below so
 * the accumulators stay in registers.  Output: rows at dst (dstride apart), or (dst
 * NULL) split into the normal (3 per row at dst_n) and the scalars
 * (dst_s[k - 3][row]). */
/* Inlined into each case of bundle_range, so that W is a constant there. */
static SS_ALWAYS_INLINE void bundle_rows(const apply_ctx *c, uint32_t begin, uint32_t end, size_t W)
{
    const ss_stencils *s = c->s;
    double acc[SS_SHADE_MAX_BUNDLE];
    ss_rows_ahead ra;
    uint32_t scratch[SS_ROWS_SLOTS][SS_STENCILS_ROW_SCRATCH]; /* rows of a generated table */
    const uint32_t ahead = s->index ? 0 : SS_ROWS_AHEAD; /* stored rows: looked up when used */
    const int batch = c->dst && c->average == SS_AVERAGE_LINEAR;
    double *held[ROW_BATCH]; /* stored rows whose normal is not normalised yet */
    int nheld = 0;
    for (uint32_t r = begin; r < end && r - begin < ahead; r++)
        fetch_row(c, r, &ra, scratch[r % SS_ROWS_SLOTS], W, 1);
    for (uint32_t r = begin; r < end; r++) {
        uint32_t nx = r + ahead;
        if (nx < end) fetch_row(c, nx, &ra, scratch[nx % SS_ROWS_SLOTS], W, ahead != 0);
        const uint32_t n = ra.n[r % SS_ROWS_SLOTS];
        const double *w = ra.w[r % SS_ROWS_SLOTS];
        const uint32_t *ix = ra.ix[r % SS_ROWS_SLOTS];
        if (c->need && !(c->need[r] & SS_SHADE_NEED_ROW)) {
            if (c->psrc) positions_row(c, r, ix, n, w);
            continue;
        }
        for (size_t k = 0; k < W; k++) acc[k] = 0.0;
        if (c->psrc) {
            /* positions and bundle in one loop over the row, each sum in
             * positions_row's order: each entry's two loads are in flight
             * together (the default shade run on catmark_10k/3, in one
             * process, alternating: 1-5% faster at one thread, 3-4% at two) */
            double x = 0, y = 0, z = 0;
            for (uint32_t i = 0; i < n; i++) {
                const double *q = c->psrc + 3 * (size_t)ix[i], *p = c->src + W * ix[i];
                x += w[i] * q[0];
                y += w[i] * q[1];
                z += w[i] * q[2];
                for (size_t k = 0; k < W; k++) acc[k] += w[i] * p[k];
            }
            double *d = c->pdst + c->pstride * r;
            d[0] = x, d[1] = y, d[2] = z;
        } else {
            for (uint32_t i = 0; i < n; i++) {
                const double *p = c->src + W * ix[i];
                for (size_t k = 0; k < W; k++) acc[k] += w[i] * p[k];
            }
        }
        if (c->average == SS_AVERAGE_SPHERICAL) {
            spherical_row(n, ix, w, c->src, W, acc);
        } else if (!batch) {
            ss_shade_normalize_linear(acc); /* the hot loop of the pipeline */
        }
        if (c->dst) {
            double *d = c->dst + c->dstride * r;
            for (size_t k = 0; k < W; k++) d[k] = acc[k];
            if (batch && (held[nheld++] = d, nheld == ROW_BATCH)) {
                normalize_rows(held, nheld);
                nheld = 0;
            }
        } else {
            double *d = c->dst_n + 3 * (size_t)r;
            d[0] = acc[0], d[1] = acc[1], d[2] = acc[2];
            for (size_t k = 3; k < W; k++) c->dst_s[k - 3][r] = acc[k];
        }
    }
    normalize_rows(held, nheld);
}

typedef struct split_ctx {
    const double *src;
    size_t width;
    double *normals;
    double *const *scalars;
    const uint8_t *need;
} split_ctx;

static void split_range(void *vctx, uint32_t begin, uint32_t end)
{
    const split_ctx *c = vctx;
    for (uint32_t r = begin; r < end; r++) {
        if (c->need && !(c->need[r] & SS_SHADE_NEED_LIMIT)) {
            for (size_t k = 3; k < c->width; k++) c->scalars[k - 3][r] = 0.0;
            continue;
        }
        const double *a = c->src + c->width * (size_t)r;
        double *d = c->normals + 3 * (size_t)r;
        d[0] = a[0], d[1] = a[1], d[2] = a[2];
        ss_shade_normalize_linear(d);
        for (size_t k = 3; k < c->width; k++) c->scalars[k - 3][r] = a[k];
    }
}

void ss_shade_split_bundle(const double *src, size_t width, uint32_t rows, double *normals,
                           double *const *scalars, const uint8_t *need, int threads)
{
    split_ctx c = { src, width, normals, scalars, need };
    ss_parallel_for(rows, threads, 8192, split_range, &c);
}

typedef struct zero_ctx {
    const double *normals;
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
        const double *n = c->normals + 3 * (size_t)v;
        if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0 && !count++) first = v;
    }
    if (!count) return;
    /* merged once per chunk; the smallest index wins whatever the split */
    pthread_mutex_lock(&c->lock);
    c->count += count;
    if (first < c->first) c->first = first;
    pthread_mutex_unlock(&c->lock);
}

uint32_t ss_shade_count_zero_normals(const double *normals, uint32_t rows, const uint8_t *need, uint32_t *first,
                                     int threads)
{
    zero_ctx c = { normals, need, 0, SS_NONE, PTHREAD_MUTEX_INITIALIZER };
    ss_parallel_for(rows, threads, 16384, zero_range, &c);
    pthread_mutex_destroy(&c.lock);
    *first = c.first;
    return c.count;
}

static void bundle_range(void *vctx, uint32_t begin, uint32_t end)
{
    const apply_ctx *c = vctx;
    switch (c->width) {
    case 3: bundle_rows(c, begin, end, 3); break;
    case 4: bundle_rows(c, begin, end, 4); break;
    case 5: bundle_rows(c, begin, end, 5); break;
    case 6: bundle_rows(c, begin, end, 6); break;
    default: bundle_rows(c, begin, end, c->width); break;
    }
}

void ss_shade_apply_bundle(const ss_stencils *s, const double *src, double *dst, size_t width,
                           ss_shade_average average, int threads)
{
    apply_ctx c = { s, src, dst, NULL, { NULL }, width, average, NULL, NULL, NULL, 3, width };
    ss_parallel_for(s->num_rows, threads, 4096, bundle_range, &c);
}

void ss_shade_apply_bundle_and_positions(const ss_stencils *s, const double *src, double *dst, size_t width,
                                         ss_shade_average average, const double *psrc, double *pdst,
                                         int interleaved, const uint8_t *need, int threads)
{
    assert(!interleaved || dst == pdst + 3);
    size_t ps = interleaved ? 3 + width : 3, ds = interleaved ? 3 + width : width;
    apply_ctx c = { s, src, dst, NULL, { NULL }, width, average, psrc, pdst, need, ps, ds };
    ss_parallel_for(s->num_rows, threads, 4096, bundle_range, &c);
}

void ss_shade_apply_bundle_split(const ss_stencils *s, const double *src, size_t width,
                                 double *normals, double *const *scalars,
                                 ss_shade_average average, int threads)
{
    apply_ctx c = { s, src, NULL, normals, { NULL }, width, average, NULL, NULL, NULL, 3, width };
    for (size_t k = 3; k < width; k++) c.dst_s[k - 3] = scalars[k - 3];
    ss_parallel_for(s->num_rows, threads, 4096, bundle_range, &c);
}

void ss_normals_apply(const ss_stencils *s, const double *src, double *dst,
                      ss_shade_average average, int threads)
{
    ss_shade_apply_bundle(s, src, dst, 3, average, threads);
}
