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
    const ss_stencils_data *data;
    int count;
    const uint8_t *where;
    uint8_t mask;
    uint32_t row_begin, row_end;
} apply_job;

/* Rows are fetched SS_ROWS_AHEAD ahead and their sources prefetched
 * (rows_ahead.h): the next row's indices are known before its sums. */
static SS_ALWAYS_INLINE void row_ahead(const apply_job *j, int count, uint32_t r, uint32_t *slot, ss_rows_ahead *ra)
{
    uint32_t k = ss_rows_ahead_fetch(ra, j->s, r, slot);
    const uint32_t *ix = ra->ix[k], n = ra->n[k];
    for (int a = 0; a < count; a++)
        for (uint32_t i = 0; i < n; i++) SS_PREFETCH(j->data[a].src + (size_t)ix[i] * j->data[a].src_stride);
}

/* Row r's combination of one array's `width` components in index order:
 * the common widths summed in registers, the others in dst, with the same
 * operations. */
static SS_ALWAYS_INLINE void sum_row(const ss_stencils_data *a, size_t width, uint32_t r, const uint32_t *ix,
                                     const double *w, uint32_t n)
{
    const double *src = a->src;
    const size_t ss = a->src_stride;
    double *d = a->dst + (size_t)r * a->dst_stride;
    if (width == 3) { /* positions and normals */
        double x = 0, y = 0, z = 0;
        for (uint32_t i = 0; i < n; i++) {
            const double *p = src + (size_t)ix[i] * ss;
            x += w[i] * p[0];
            y += w[i] * p[1];
            z += w[i] * p[2];
        }
        d[0] = x, d[1] = y, d[2] = z;
    } else if (width == 4) { /* a normal and a weight */
        double x = 0, y = 0, z = 0, b = 0;
        for (uint32_t i = 0; i < n; i++) {
            const double *p = src + (size_t)ix[i] * ss;
            x += w[i] * p[0];
            y += w[i] * p[1];
            z += w[i] * p[2];
            b += w[i] * p[3];
        }
        d[0] = x, d[1] = y, d[2] = z, d[3] = b;
    } else if (width == 1) { /* blend weights and exponents */
        double x = 0;
        for (uint32_t i = 0; i < n; i++) x += w[i] * src[(size_t)ix[i] * ss];
        d[0] = x;
    } else {
        for (size_t c = 0; c < width; c++) d[c] = 0.0;
        for (uint32_t i = 0; i < n; i++) {
            const double *p = src + (size_t)ix[i] * ss;
            for (size_t c = 0; c < width; c++) d[c] += w[i] * p[c];
        }
    }
}

/* Rows [row_begin, row_end) of `count` arrays; width: the one array's
 * width as a constant that folds, or 0 (each array's own). */
static SS_ALWAYS_INLINE void apply_loop(const apply_job *j, int count, size_t width,
                                        uint32_t (*slots)[SS_STENCILS_ROW_SCRATCH])
{
    ss_rows_ahead ra;
    const uint32_t begin = j->row_begin, end = j->row_end;
    for (uint32_t r = begin; r < end && r - begin < SS_ROWS_AHEAD; r++)
        row_ahead(j, count, r, slots[r % SS_ROWS_SLOTS], &ra);
    for (uint32_t r = begin; r < end; r++) {
        /* fetch row r + SS_ROWS_AHEAD, then sum row r */
        uint32_t next = r + SS_ROWS_AHEAD;
        if (next < end) row_ahead(j, count, next, slots[next % SS_ROWS_SLOTS], &ra);
        const uint32_t k = r % SS_ROWS_SLOTS;
        for (int a = 0; a < count; a++)
            sum_row(&j->data[a], width ? width : j->data[a].width, r, ra.ix[k], ra.w[k], ra.n[k]);
    }
}

static void apply_rows(const apply_job *j, uint32_t (*slots)[SS_STENCILS_ROW_SCRATCH])
{
    if (j->where) { /* a few scattered rows: each looked up when met */
        for (uint32_t r = j->row_begin; r < j->row_end; r++) {
            if (!(j->where[r] & j->mask)) continue;
            uint32_t n, off;
            const uint32_t *ix = ss_stencils_row_of(j->s, r, slots[0], &n, &off);
            for (int a = 0; a < j->count; a++) sum_row(&j->data[a], j->data[a].width, r, ix, j->s->weights + off, n);
        }
        return;
    }
    /* one array of a common width: its loop specialised */
    const size_t width = j->count == 1 ? j->data[0].width : 0;
    if (width == 3) apply_loop(j, 1, 3, slots);
    else if (width == 4) apply_loop(j, 1, 4, slots);
    else if (width == 1) apply_loop(j, 1, 1, slots);
    else apply_loop(j, j->count, 0, slots);
}

static void apply_range(void *ctx, uint32_t begin, uint32_t end)
{
    apply_job j = *(const apply_job *)ctx;
    j.row_begin = begin;
    j.row_end = end;
    uint32_t slots[SS_ROWS_SLOTS][SS_STENCILS_ROW_SCRATCH]; /* rows of a generated table */
    apply_rows(&j, slots);
}

static void apply_job_run(const ss_stencils *s, const ss_stencils_data *data, int count, const uint8_t *where,
                          uint8_t mask, int threads)
{
    apply_job base = { s, data, count, where, mask ? mask : 0xffu, 0, s->num_rows };
    ss_parallel_for(s->num_rows, threads, 4096, apply_range, &base);
}

void ss_stencils_apply_each(const ss_stencils *s, const ss_stencils_data *data, int count, int threads)
{
    apply_job_run(s, data, count, NULL, 0, threads);
}

void ss_stencils_apply_where(const ss_stencils *s, const double *src, size_t src_stride, double *dst,
                             size_t dst_stride, size_t width, const uint8_t *where, uint8_t mask, int threads)
{
    const ss_stencils_data a = { src, src_stride, dst, dst_stride, width };
    apply_job_run(s, &a, 1, where, mask, threads);
}

void ss_stencils_apply(const ss_stencils *s, const double *src, size_t src_stride, double *dst,
                       size_t dst_stride, size_t width, int threads)
{
    ss_stencils_apply_where(s, src, src_stride, dst, dst_stride, width, NULL, 0, threads);
}
