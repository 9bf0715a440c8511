/* src/refine/refiner_steps.h - ss_refiner_build one level at a time, for a
 * caller that chooses how the last step keeps its rows only once it has
 * refined its data to the level before (the shading pipeline: stored rows
 * where it carries normals through most of them, generated ones where it
 * carries them through few). */
#ifndef SS_REFINER_STEPS_H
#define SS_REFINER_STEPS_H
#include "subshade/refine.h"

/* ss_refiner_build's checks and level 0 only: r->levels = 0, with room for
 * opts->levels levels.  On failure r is freed. */
ss_result ss_refiner_begin(ss_refiner *r, const ss_mesh *m, const ss_refine_options *opts, ss_error *err);

/* Build level r->levels + 1 (at most r->opts.levels) and the stencils into
 * it, as ss_refiner_build does, with keep_stencils in place of
 * r->opts.keep_last_stencils.  On failure r keeps its levels so far (the
 * caller frees it). */
ss_result ss_refiner_next_level(ss_refiner *r, int keep_stencils, ss_error *err);

/* The number of vertices one refinement of t gives (refine.h's child
 * order), or SS_ERR_LIMIT, with ss_refiner_build's message, when that
 * level's vertices, faces or corners would exceed SS_MAX_INDEX. */
ss_result ss_refine_child_vertices(const ss_topology *t, ss_scheme scheme, uint32_t *num_vertices, ss_error *err);
#endif
