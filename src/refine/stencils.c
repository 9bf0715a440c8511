/* Stencil tables: freeing and the one apply function for data of any width
 * and stride (see subshade/refine.h). */
#include "subshade/refine.h"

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
    uint32_t row_begin, row_end;
} apply_job;

/* Rows are fetched SS_ROWS_AHEAD ahead and their sources prefetched
 * (rows_ahead.h), as the limit pass does (limit_refined.c).  Measured in
 * one process, alternating with the loop without it, one thread,
 * ss_refine_data of xyz from level 0: catmark_10k/3 19.3 -> 14.2 ms,
 * loop_10k/3 8.6 -> 6.2, catmark_10k/2 4.7 -> 3.2, loop_100k/2 21.2 ->
 * 14.5, catmark_100k/1 10.4 -> 7.2 (bit-identical). */
static void row_ahead(const apply_job *j, uint32_t r, uint32_t *slot, ss_rows_ahead *ra)
{
    uint32_t k = ss_rows_ahead_fetch(ra, j->s, r, slot);
    const uint32_t *ix = ra->ix[k], n = ra->n[k];
    for (uint32_t i = 0; i < n; i++) SS_PREFETCH(j->src + (size_t)ix[i] * j->src_stride);
}

static void apply_rows(const apply_job *j, uint32_t (*slots)[SS_STENCILS_ROW_SCRATCH])
{
    size_t width = j->width, ss = j->src_stride, ds = j->dst_stride;
    ss_rows_ahead ra;
    const uint32_t begin = j->row_begin, end = j->row_end;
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
            d[0] = x;
            d[1] = y;
            d[2] = z;
        }
        return;
    }
    if (width == 1) { /* blend weights and exponents */
        for (uint32_t r = begin; r < end; r++) {
            NEXT_ROW(r);
            double x = 0;
            for (uint32_t i = 0; i < n; i++) x += w[i] * j->src[(size_t)ix[i] * ss];
            j->dst[(size_t)r * ds] = x;
        }
        return;
    }
    for (uint32_t r = begin; r < end; r++) {
        NEXT_ROW(r);
        double *d = j->dst + (size_t)r * ds;
        for (size_t c = 0; c < width; c++) d[c] = 0.0;
        for (uint32_t i = 0; i < n; i++) {
            const double *p = j->src + (size_t)ix[i] * ss;
            for (size_t c = 0; c < width; c++) d[c] += w[i] * p[c];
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

void ss_stencils_apply(const ss_stencils *s, const double *src, size_t src_stride, double *dst,
                       size_t dst_stride, size_t width, int threads)
{
    apply_job base = { s, src, dst, src_stride, dst_stride, width, 0, s->num_rows };
    ss_parallel_for(s->num_rows, threads, 4096, apply_range, &base);
}
