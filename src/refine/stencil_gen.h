/* src/refine/stencil_gen.h - stencil rows generated on demand from the
 * parent level instead of stored (the step into a faces-only last level;
 * see ss_stencils.gen in stencils_internal.h). */
#ifndef SS_STENCIL_GEN_H
#define SS_STENCIL_GEN_H
#include "refine/stencils_internal.h"

/* Largest valence for which rows are generated: rows stay within
 * SS_STENCILS_ROW_SCRATCH entries (1 + 2 k for a vertex point). */
#define SS_STENCIL_GEN_MAX_VALENCE 32
/* Source indices of row r: written to scratch (SS_STENCILS_ROW_SCRATCH
 * entries), or pointing into the parent's faces; *n gets the row's length
 * and *weight_offset its run in the table's weights (a generated table
 * stores neither per row: each row kind's are known). */
const uint32_t *ss_stencil_gen_row(const ss_stencil_gen *g, uint32_t r, uint32_t *scratch, uint32_t *n,
                                   uint32_t *weight_offset);
void ss_stencil_gen_free(ss_stencil_gen *g);
/* The parent's edge corners (ss_edge_corners) the generator keeps: the
 * limit of a faces-only level reads the same array instead of rebuilding it. */
const uint32_t *ss_stencil_gen_edge_corners(const ss_stencil_gen *g);
#endif
