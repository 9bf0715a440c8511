/* src/refine/stencils_internal.h - the layout of a stencil table, for the
 * refine and limit code that builds and reads tables (subshade/refine.h's
 * ss_stencils is opaque).
 *
 * Row r's entries are index[row_start[r] .. row_start[r + 1]) with weights
 * weights[row_weights[r] + j - row_start[r]]; rows with bit-identical
 * weight runs share one run (weights are interned), so a regular mesh
 * stores a handful of distinct runs. */
#ifndef SS_STENCILS_INTERNAL_H
#define SS_STENCILS_INTERNAL_H
#include "subshade/refine.h"

typedef struct ss_stencil_gen ss_stencil_gen; /* rows generated on demand (stencil_gen.h) */

struct ss_stencils {
    uint32_t  num_rows;
    uint32_t  num_src;
    uint32_t *row_start;    /* num_rows + 1; NULL when rows are generated */
    uint32_t *index;        /* row_start[num_rows] source indices; NULL when rows are generated */
    uint32_t *row_weights;  /* num_rows: offset of the row's run in weights; NULL when generated */
    double   *weights;      /* num_weights interned weights */
    uint32_t  num_weights;
    int       shares_rows;  /* 1: row_start and index belong to another table (not freed) */
    ss_stencil_gen *gen;    /* non-NULL for the step into a faces-only last level: what the
                               limit needs of the parent level, and unless
                               keep_last_stencils (index NULL) each row's indices, length
                               and weight run are generated from it when read */
};

/* Free s's arrays (not s itself) and zero it. */
void ss_stencils_free(ss_stencils *s);
#endif
