/* src/refine/rows_ahead.h - stencil rows looked up a few rows before they
 * are applied, for the one apply loop (stencils.c).
 *
 * Each row gathers its sources from an array larger than the caches, and
 * the next row's indices are only known after its own (generated rows read
 * the parent's topology): the misses of one row would be all the processor
 * has in flight.  So a loop fetches row r + SS_ROWS_AHEAD while it sums row
 * r, and prefetches that row's sources. */
#ifndef SS_ROWS_AHEAD_H
#define SS_ROWS_AHEAD_H
#include "refine/stencil_gen.h"
#include "refine/stencils_internal.h"

#define SS_ROWS_AHEAD 4
#define SS_ROWS_SLOTS 8 /* rows in flight: a power of two */
_Static_assert(SS_ROWS_SLOTS > SS_ROWS_AHEAD, "the slot of row r + SS_ROWS_AHEAD must not be r's");

/* Row r of s: its indices, *n entries, weights at s->weights + *off
 * (scratch: room for SS_STENCILS_ROW_SCRATCH indices of a generated row;
 * inline, as the loops call it for every row). */
static inline const uint32_t *ss_stencils_row_of(const ss_stencils *s, uint32_t r, uint32_t *scratch, uint32_t *n,
                                                 uint32_t *off)
{
    if (!s->index) return ss_stencil_gen_row(s->gen, r, scratch, n, off);
    uint32_t a = s->row_start[r];
    *n = s->row_start[r + 1] - a, *off = s->row_weights[r];
    return s->index + a;
}

/* The rows in flight: indices, weights and length of each, in separate
 * arrays written and read one scalar at a time (a struct copied whole is
 * moved with 16-byte loads of two 8-byte stores, which cannot be
 * forwarded). */
typedef struct ss_rows_ahead {
    const uint32_t *ix[SS_ROWS_SLOTS];
    const double *w[SS_ROWS_SLOTS];
    uint32_t n[SS_ROWS_SLOTS];
} ss_rows_ahead;

/* Fetch row r of s into its slot, r % SS_ROWS_SLOTS, which is returned
 * (scratch: that slot's room for a generated row).  The caller prefetches
 * the sources it will read. */
static inline uint32_t ss_rows_ahead_fetch(ss_rows_ahead *ra, const ss_stencils *s, uint32_t r, uint32_t *scratch)
{
    uint32_t k = r % SS_ROWS_SLOTS, n, off;
    const uint32_t *ix = ss_stencils_row_of(s, r, scratch, &n, &off);
    ra->ix[k] = ix;
    ra->w[k] = s->weights + off;
    ra->n[k] = n;
    return k;
}
#endif
