/* Stencil tables: freeing and the one apply function for data of any width
 * and stride (see subshade/refine.h). */
#include "refine/stencils_internal.h"

#include "core/compiler.h"
#include "core/parallel.h"
#include "refine/rows_ahead.h"

#include <stdlib.h>
#include <string.h>

void ss_stencils_free(ss_stencils *s)
{
    if (!s) return;
    if (!s->shares_rows) {
        free(s->row_start);
        free(s->index);
    }
    free(s->row_weights);
    free(s->weights);
    ss_stencil_gen_free(s->gen);
    memset(s, 0, sizeof *s);
}

uint32_t ss_stencils_num_rows(const ss_stencils *s)
{
    return s->num_rows;
}

uint32_t ss_stencils_num_src(const ss_stencils *s)
{
    return s->num_src;
}

ss_result ss_stencils_create(ss_stencils **out, uint32_t num_rows, uint32_t num_src, const uint32_t *row_start,
                             const uint32_t *index, const double *weights, ss_error *err)
{
    *out = NULL;
    if (!row_start || row_start[0] != 0)
        return ss_error_set(err, SS_ERR_ARG, "stencils: row offsets must start at 0");
    for (uint32_t r = 0; r < num_rows; r++)
        if (row_start[r + 1] < row_start[r])
            return ss_error_set(err, SS_ERR_ARG, "stencils: row %u ends before it starts", r);
    size_t n = row_start[num_rows];
    for (size_t j = 0; j < n; j++)
        if (index[j] >= num_src)
            return ss_error_set(err, SS_ERR_ARG, "stencils: entry %zu refers to source %u of %u", j, index[j],
                                num_src);
    ss_stencils *s = calloc(1, sizeof *s);
    if (s) {
        s->row_start = malloc(((size_t)num_rows + 1) * sizeof *s->row_start);
        s->row_weights = malloc(((size_t)num_rows + 1) * sizeof *s->row_weights);
        s->index = malloc((n + 1) * sizeof *s->index);
        s->weights = malloc((n + 1) * sizeof *s->weights);
    }
    if (!s || !s->row_start || !s->row_weights || !s->index || !s->weights) {
        ss_stencils_destroy(s);
        return ss_error_set(err, SS_ERR_NOMEM, "stencils: out of memory for %u rows", num_rows);
    }
    s->num_rows = num_rows, s->num_src = num_src, s->num_weights = (uint32_t)n;
    memcpy(s->row_start, row_start, ((size_t)num_rows + 1) * sizeof *s->row_start);
    memcpy(s->row_weights, row_start, (size_t)num_rows * sizeof *s->row_weights); /* weights not interned */
    memcpy(s->index, index, n * sizeof *s->index);
    memcpy(s->weights, weights, n * sizeof *s->weights);
    *out = s;
    return SS_OK;
}

void ss_stencils_destroy(ss_stencils *s)
{
    if (!s) return;
    ss_stencils_free(s);
    free(s);
}

const uint32_t *ss_stencils_row(const ss_stencils *s, uint32_t r, uint32_t *scratch, uint32_t *n,
                                const double **w)
{
    uint32_t len, off;
    const uint32_t *ix = ss_stencils_row_of(s, r, scratch, &len, &off);
    if (n) *n = len;
    if (w) *w = s->weights + off;
    return ix;
}

typedef struct apply_job {
    const ss_stencils *s;
    const double *src;
    double *dst;
    size_t src_stride, dst_stride, width;
    const uint8_t *where;
    uint8_t mask;
    uint32_t row_begin, row_end;
} apply_job;

/* Rows are fetched SS_ROWS_AHEAD ahead and their sources prefetched
 * (rows_ahead.h): the next row's indices are known before its sums. */
static void row_ahead(const apply_job *j, uint32_t r, uint32_t *slot, ss_rows_ahead *ra)
{
    uint32_t k = ss_rows_ahead_fetch(ra, j->s, r, slot);
    const uint32_t *ix = ra->ix[k], n = ra->n[k];
    for (uint32_t i = 0; i < n; i++) SS_PREFETCH(j->src + (size_t)ix[i] * j->src_stride);
}

/* Row r's combination of `width` components in index order, summed in
 * dst: the same operations as the register loops below. */
static void sum_row(const apply_job *j, uint32_t r, const uint32_t *ix, const double *w, uint32_t n)
{
    double *d = j->dst + (size_t)r * j->dst_stride;
    for (size_t c = 0; c < j->width; c++) d[c] = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        const double *p = j->src + (size_t)ix[i] * j->src_stride;
        for (size_t c = 0; c < j->width; c++) d[c] += w[i] * p[c];
    }
}

static void apply_rows(const apply_job *j, uint32_t (*slots)[SS_STENCILS_ROW_SCRATCH])
{
    size_t width = j->width, ss = j->src_stride, ds = j->dst_stride;
    ss_rows_ahead ra;
    const uint32_t begin = j->row_begin, end = j->row_end;
    if (j->where) { /* a few scattered rows: each looked up when met */
        for (uint32_t r = begin; r < end; r++) {
            if (!(j->where[r] & j->mask)) continue;
            uint32_t n, off;
            const uint32_t *ix = ss_stencils_row_of(j->s, r, slots[0], &n, &off);
            sum_row(j, r, ix, j->s->weights + off, n);
        }
        return;
    }
    for (uint32_t r = begin; r < end && r - begin < SS_ROWS_AHEAD; r++) row_ahead(j, r, slots[r % SS_ROWS_SLOTS], &ra);
/* fetch row r + SS_ROWS_AHEAD; then row r's indices, weights and length */
#define NEXT_ROW(r)                                                                                     \
    uint32_t nx_ = (r) + SS_ROWS_AHEAD;                                                                 \
    if (nx_ < end) row_ahead(j, nx_, slots[nx_ % SS_ROWS_SLOTS], &ra);                                  \
    const uint32_t *ix = ra.ix[(r) % SS_ROWS_SLOTS];                                                    \
    const double *w = ra.w[(r) % SS_ROWS_SLOTS];                                                        \
    const uint32_t n = ra.n[(r) % SS_ROWS_SLOTS]
    if (width == 3) { /* positions and normals: the common case, kept in registers */
        for (uint32_t r = begin; r < end; r++) {
            NEXT_ROW(r);
            double x = 0, y = 0, z = 0;
            for (uint32_t i = 0; i < n; i++) {
                const double *p = j->src + (size_t)ix[i] * ss;
                x += w[i] * p[0];
                y += w[i] * p[1];
                z += w[i] * p[2];
            }
            double *d = j->dst + (size_t)r * ds;
            d[0] = x, d[1] = y, d[2] = z;
        }
    } else if (width == 4) { /* a normal and a weight */
        for (uint32_t r = begin; r < end; r++) {
            NEXT_ROW(r);
            double x = 0, y = 0, z = 0, a = 0;
            for (uint32_t i = 0; i < n; i++) {
                const double *p = j->src + (size_t)ix[i] * ss;
                x += w[i] * p[0];
                y += w[i] * p[1];
                z += w[i] * p[2];
                a += w[i] * p[3];
            }
            double *d = j->dst + (size_t)r * ds;
            d[0] = x, d[1] = y, d[2] = z, d[3] = a;
        }
    } else if (width == 1) { /* blend weights and exponents */
        for (uint32_t r = begin; r < end; r++) {
            NEXT_ROW(r);
            double x = 0;
            for (uint32_t i = 0; i < n; i++) x += w[i] * j->src[(size_t)ix[i] * ss];
            j->dst[(size_t)r * ds] = x;
        }
    } else {
        for (uint32_t r = begin; r < end; r++) {
            NEXT_ROW(r);
            sum_row(j, r, ix, w, n);
        }
    }
#undef NEXT_ROW
}

static void apply_range(void *ctx, uint32_t begin, uint32_t end)
{
    apply_job j = *(const apply_job *)ctx;
    j.row_begin = begin;
    j.row_end = end;
    uint32_t slots[SS_ROWS_SLOTS][SS_STENCILS_ROW_SCRATCH]; /* rows of a generated table */
    apply_rows(&j, slots);
}

void ss_stencils_apply_where(const ss_stencils *s, const double *src, size_t src_stride, double *dst,
                             size_t dst_stride, size_t width, const uint8_t *where, uint8_t mask, int threads)
{
    apply_job base = { s, src, dst, src_stride, dst_stride, width, where, mask ? mask : 0xffu, 0, s->num_rows };
    ss_parallel_for(s->num_rows, threads, 4096, apply_range, &base);
}

void ss_stencils_apply(const ss_stencils *s, const double *src, size_t src_stride, double *dst,
                       size_t dst_stride, size_t width, int threads)
{
    ss_stencils_apply_where(s, src, src_stride, dst, dst_stride, width, NULL, 0, threads);
}
