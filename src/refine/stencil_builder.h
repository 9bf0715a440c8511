/* src/refine/stencil_builder.h - appends rows to an ss_stencils table,
 * interning each row's weight run so identical runs are stored once. */
#ifndef SS_STENCIL_BUILDER_H
#define SS_STENCIL_BUILDER_H
#include "refine/stencils_internal.h"

typedef struct ss_stencil_builder {
    ss_stencils *s;
    uint32_t     rows_added;
    size_t       cap_index, cap_weights;
    uint32_t    *slots;      /* hash table of run offsets + 1 (0 = empty) */
    uint32_t    *slot_len;   /* run length per slot */
    size_t       num_slots, used_slots;
    int          weights_only; /* rows' indices are not stored (the table will share
                                  another table's rows; see ss_sb_init_weights_only) */
} ss_stencil_builder;

/* Start a table of num_rows rows over num_src sources; entries_hint sizes
 * the index array (it grows as needed). */
ss_result ss_sb_init(ss_stencil_builder *b, ss_stencils *out, uint32_t num_rows, uint32_t num_src,
                     size_t entries_hint, ss_error *err);
/* Like ss_sb_init for a table that keeps only weights: rows must be added
 * with the same lengths as the table whose row_start/index it will share. */
ss_result ss_sb_init_weights_only(ss_stencil_builder *b, ss_stencils *out, uint32_t num_rows,
                                  uint32_t num_src, ss_error *err);
/* Start a table whose rows will be generated (ss_stencils.gen): weights
 * only, interned with ss_sb_intern; no row_start, row_weights or index.
 * Then ss_sb_finish. */
ss_result ss_sb_init_generated(ss_stencil_builder *b, ss_stencils *out, uint32_t num_rows, uint32_t num_src,
                               ss_error *err);
/* Append the next row: n entries (idx[i], w[i]) (idx unused when weights_only). */
ss_result ss_sb_add_row(ss_stencil_builder *b, uint32_t n, const uint32_t *idx, const double *w,
                        ss_error *err);
/* Append the next row with weights already interned at weights[offset]
 * (an offset returned by ss_sb_last_offset for an earlier row of equal
 * weights): no hashing. */
ss_result ss_sb_add_row_at(ss_stencil_builder *b, uint32_t n, const uint32_t *idx, uint32_t offset,
                           ss_error *err);
/* Weight offset of the row added last. */
static inline uint32_t ss_sb_last_offset(const ss_stencil_builder *b)
{
    return b->s->row_weights[b->rows_added - 1];
}
/* Two-pass building (rows filled in parallel by the caller):
 *   1. ss_sb_intern each distinct weight run and ss_sb_set_row every row
 *      (its length and weight offset), in any order;
 *   2. ss_sb_layout turns lengths into offsets and allocates index exactly;
 *   3. the caller writes index[row_start[r] ..] for every row, then
 *      ss_sb_finish. */
ss_result ss_sb_intern(ss_stencil_builder *b, uint32_t n, const double *w, uint32_t *offset, ss_error *err);
static inline void ss_sb_set_row(ss_stencil_builder *b, uint32_t r, uint32_t n, uint32_t offset)
{
    b->s->row_start[r + 1] = n;
    b->s->row_weights[r] = offset;
}
ss_result ss_sb_layout(ss_stencil_builder *b, ss_error *err);
/* Finish (all rows must have been added); frees builder state. */
void ss_sb_finish(ss_stencil_builder *b);
/* Abandon: frees builder state and the partial table. */
void ss_sb_abort(ss_stencil_builder *b);
#endif
