/* subshade/limit.h - exact limit evaluation at the vertices of a level.
 *
 * The limit position and two limit tangents at every vertex are affine
 * (position) and linear (tangents) combinations of the vertex's one ring,
 * given by limit masks (see src/rules/ for each mask and its source).  They
 * are built as three stencil tables over one shared index list, so the same
 * ss_stencils_apply carries any data to the limit: positions, normals,
 * blend weights.
 *
 * Requirements: Catmull-Clark needs an all-quad level (any level >= 1, or
 * level 0 of an all-quad mesh); Loop needs triangles.
 *
 * Sharpness (the level's edge_sharpness / vertex_sharpness, refine.h): a
 * vertex whose rule is a crease or corner takes OpenSubdiv's crease or
 * corner masks, as Far's PrimvarRefiner::Limit does (a dart the smooth
 * ones), also where semi-sharp edges have not decayed yet: a corner stays,
 * its tangents run along ring edges 0 and 1; a crease interpolates the
 * B-spline curve of its two sharp edges and its cross tangent lies on the
 * side counter-clockwise from the first sharp ring edge to the last, as in
 * OpenSubdiv (ring order: mesh.h; an edge point's ring starts in the
 * higher-numbered parent face).
 */
#ifndef SUBSHADE_LIMIT_H
#define SUBSHADE_LIMIT_H

#include "refine.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_limit_stencils {
    ss_stencils position;  /* rows sum to 1 */
    ss_stencils tangent_u; /* rows sum to 0; shares position's rows and indices */
    ss_stencils tangent_v; /* rows sum to 0; shares position's rows and indices */
    double     *self_weight; /* per vertex: the vertex's own weight w_n in its position mask */
} ss_limit_stencils;

/* Build limit stencils for topology t.  Returns SS_ERR_SCHEME when the
 * level does not suit the scheme (non-quads for Catmull-Clark, non-triangles
 * for Loop).  ls must be zero-initialised or freed. */
ss_result ss_limit_stencils_build(ss_limit_stencils *ls, const ss_topology *t,
                                  ss_scheme scheme, ss_boundary boundary, ss_error *err);
/* The same, filling the tables with up to `threads` threads (bit-identical
 * result for any count). */
ss_result ss_limit_stencils_build_threaded(ss_limit_stencils *ls, const ss_topology *t, ss_scheme scheme,
                                           ss_boundary boundary, int threads, ss_error *err);
void      ss_limit_stencils_free(ss_limit_stencils *ls);

/* Limit positions, tangents and unit normals of 3-d points.
 * points: t's vertex count * 3 doubles.  Each output may be NULL; non-NULL
 * outputs hold num_vertices * 3 doubles, caller-allocated.  The normal is
 * normalize(tangent_u x tangent_v): on the side the face winding gives.
 * A degenerate normal (zero tangent cross product, as at an unused vertex,
 * which keeps its position) is returned as 0,0,0 and counted in
 * *num_degenerate (may be NULL). */
void ss_limit_evaluate(const ss_limit_stencils *ls, const double *points,
                       double *position, double *tangent_u, double *tangent_v,
                       double *normal, uint32_t *num_degenerate, int threads);

/* The same evaluation straight from the topology, without building the
 * tables: for a one-off evaluation of positions this saves the tables'
 * memory and time.  Results are bit-identical to ss_limit_stencils_build +
 * ss_limit_evaluate.  Outputs as for ss_limit_evaluate (each may be NULL).
 * Outputs of 128 KiB or more whose memory is fresh (not yet resident) are
 * faulted in at once before the pass (madvise MADV_POPULATE_WRITE, where
 * the kernel has it: cheaper than a fault per page); their contents are
 * all overwritten anyway.  The same for ss_limit_evaluate_refined.
 * Errors: SS_ERR_SCHEME when t does not suit the scheme, SS_ERR_NOMEM. */
ss_result ss_limit_evaluate_direct(const ss_topology *t, ss_scheme scheme, ss_boundary boundary,
                                   const double *points, double *position, double *tangent_u,
                                   double *tangent_v, double *normal, uint32_t *num_degenerate,
                                   int threads, ss_error *err);

/* Limit stencils of r's last level, for a full or a faces-only last level
 * (ss_refine_options.faces_only_last_level: the rows are read off the parent
 * level).  The same tables as ss_limit_stencils_build_threaded on the full
 * level.  ls must be zero-initialised or freed. */
ss_result ss_limit_stencils_build_refined(ss_limit_stencils *ls, const ss_refiner *r, int threads, ss_error *err);

/* Limit evaluation at r's last level (r->levels), with points holding that
 * level's vertices (r->level[r->levels].num_vertices * 3 doubles).  Works
 * for a faces-only last level (ss_refine_options.faces_only_last_level):
 * each vertex's ring is then read off the parent level, so the last level
 * never needs its rings in memory.  Outputs as for ss_limit_evaluate (each
 * may be NULL, caller-allocated); results are bit-identical to
 * ss_limit_evaluate_direct on a full last level.  Errors as for
 * ss_limit_evaluate_direct (a level 0 that does not suit the scheme). */
ss_result ss_limit_evaluate_refined(const ss_refiner *r, const double *points, double *position,
                                    double *tangent_u, double *tangent_v, double *normal,
                                    uint32_t *num_degenerate, int threads, ss_error *err);
/* The same, and in the same pass the limit position mask applied to other
 * per-vertex data of the last level (normals, blend weights: what a limit
 * position table and ss_stencils_apply would give, bit for bit, without the
 * table).  data: num_vertices * width doubles (1 <= width <= 16), may be
 * NULL (then width and data_out are ignored); data_out: num_vertices *
 * width doubles, caller-allocated, not overlapping data.  SS_ERR_ARG for a
 * bad width or a missing data_out. */
ss_result ss_limit_evaluate_refined_data(const ss_refiner *r, const double *points, double *position,
                                         double *tangent_u, double *tangent_v, double *normal,
                                         uint32_t *num_degenerate, const double *data, size_t width,
                                         double *data_out, int threads, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
