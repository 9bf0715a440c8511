/* subshade/refine.h - uniform refinement: topology per level plus stencil
 * tables that carry any per-vertex data from one level to the next.
 *
 * Topology and data are separate (as OpenSubdiv's Far layer): ss_refiner
 * builds every level's topology and the stencils between levels once; the
 * caller then pushes positions, normals, weights - data of any width and
 * stride, each from its own starting level - through ss_stencils_apply.
 *
 * Child vertex order at level l+1 (Catmull-Clark):
 *   [0, V_l)              vertex points, child i comes from parent vertex i
 *   [V_l, V_l+F_l)        face points, in parent face order
 *   [V_l+F_l, .. +E_l)    edge points, in parent edge order
 * Loop: vertex points then edge points.  So a vertex keeps its index at
 * every finer level (an extraordinary vertex of level 0 is vertex i at
 * every level).
 *
 * Child faces: Catmull-Clark splits face f of k corners into k quads
 * (corner i -> quad (vertex i, edge i, face point, edge i-1)), written
 * consecutively in parent face order; Loop splits a triangle into its three
 * corner triangles followed by the middle one.
 */
#ifndef SUBSHADE_REFINE_H
#define SUBSHADE_REFINE_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A stencil table: row r (a destination vertex) is the affine combination
 *   dst[r] = sum_{j in [row_start[r], row_start[r+1])} weights[row_weights[r] + j - row_start[r]] * src[index[j]]
 * Rows with bit-identical weight runs share one run in weights[] (weights are
 * interned), so a regular mesh stores a handful of distinct runs. */
typedef struct ss_stencil_gen ss_stencil_gen; /* opaque: rows generated on demand */
typedef struct ss_stencils {
    uint32_t  num_rows;
    uint32_t  num_src;      /* number of source vertices rows refer to */
    uint32_t *row_start;    /* num_rows + 1; NULL when rows are generated */
    uint32_t *index;        /* row_start[num_rows] source indices; NULL when rows are generated */
    uint32_t *row_weights;  /* num_rows: offset of the row's run in weights; NULL when rows
                               are generated */
    double   *weights;      /* num_weights interned weights */
    uint32_t  num_weights;
    int       shares_rows;  /* 1: row_start and index belong to another table (not freed) */
    ss_stencil_gen *gen;    /* non-NULL for the step into a faces-only last level
                               (faces_only_last_level): what the limit needs of the
                               parent level, and unless keep_last_stencils (index
                               NULL) each row's indices are generated from it when
                               needed, with their lengths and weights (row_start and
                               row_weights NULL too: each row kind's are known); read
                               rows through ss_stencils_row */
} ss_stencils;

void ss_stencils_free(ss_stencils *s);

/* Row r of any table: returns its source indices, a pointer into s->index,
 * or for a generated table (index NULL) the row written to scratch (or a
 * pointer into the parent's faces); *n gets their number and *w points at
 * the row's weights in s->weights (n and w may be NULL).  scratch must hold
 * SS_STENCILS_ROW_SCRATCH entries; it may be NULL for a stored table.
 * Generated tables have rows of at most that many entries (they are only
 * made where every vertex has valence 32 or less). */
#define SS_STENCILS_ROW_SCRATCH 72
const uint32_t *ss_stencils_row(const ss_stencils *s, uint32_t r, uint32_t *scratch, uint32_t *n,
                                const double **w);

/* Apply s to width doubles per vertex.  src points at the first component
 * of source vertex 0, with src_stride doubles between vertices (>= width);
 * dst likewise for s->num_rows destination vertices.  src and dst must not
 * overlap.  Uses up to `threads` threads (0 or 1 = calling thread only);
 * the result is bit-identical for any thread count. */
void ss_stencils_apply(const ss_stencils *s, const double *src, size_t src_stride,
                       double *dst, size_t dst_stride, size_t width, int threads);
/* The same at the rows r with where[r] & mask only (mask 0: any non-zero
 * where[r]); the other rows of dst are left untouched.  For data needed at
 * a few scattered rows. */
void ss_stencils_apply_where(const ss_stencils *s, const double *src, size_t src_stride, double *dst,
                             size_t dst_stride, size_t width, const uint8_t *where, uint8_t mask, int threads);

/* Options; valid when zero-initialised. */
typedef struct ss_refine_options {
    ss_scheme   scheme;    /* default SS_SCHEME_CATMARK */
    ss_boundary boundary;  /* default SS_BOUNDARY_CORNER */
    int         levels;    /* default 0; 0..SS_MAX_LEVEL */
    int         threads;   /* default 0 (one thread); every level's topology (level 0 from
                              65,536 corners) and stencils are built on up to this many
                              threads, bit-identical for any count */
    int         faces_only_last_level; /* default 0: full topology at every level.  1: the last
                                          level (levels >= 1) keeps only its counts, faces
                                          (face_start, face_verts) and vertex flags, about a
                                          quarter of the memory; its edge and ring arrays
                                          are NULL and num_edges is 0.  Enough to write the
                                          mesh and, with ss_limit_eval, its limit (and
                                          ss_limit_stencils_build_refined); not for
                                          functions that walk that level's rings
                                          (ss_limit_stencils_build refuses it by name). */
    int         keep_last_stencils;    /* default 0: with faces_only_last_level the step into the
                                          last level stores no indices (rows are rebuilt from
                                          the parent when applied: less memory, a little more
                                          time per application).  1: store them, for data
                                          applied many times. */
} ss_refine_options;

/* All levels: level[0] is the control mesh's topology; stencils[l] maps level
 * l vertices to level l+1 vertices (l < levels). */
typedef struct ss_refiner {
    ss_refine_options opts;
    int          levels;
    ss_topology *level;    /* levels + 1 */
    ss_stencils *stencils; /* levels */
} ss_refiner;

/* Estimate of the bytes ss_refiner_build plus double positions would need
 * for the given mesh and options (used to refuse huge jobs up front). */
uint64_t ss_refine_estimate_bytes(const ss_mesh *m, const ss_refine_options *opts);

/* Build topology for level 0 from m (already validated) and refine
 * uniformly opts->levels times.  Loop needs an all-triangle mesh
 * (SS_ERR_SCHEME otherwise, naming the first non-triangle face).
 * r must be zero-initialised or freed; opts may be NULL (defaults). */
ss_result ss_refiner_build(ss_refiner *r, const ss_mesh *m, const ss_refine_options *opts,
                           ss_error *err);
void      ss_refiner_free(ss_refiner *r);

/* Refine data from level `from` to level `to` (from <= to <= r->levels).
 * src holds r->level[from].num_vertices vertices of width doubles (stride =
 * width); *out receives a malloc'd array of r->level[to].num_vertices * width
 * doubles (caller frees).  If from == to it is a copy. */
ss_result ss_refine_data(const ss_refiner *r, int from, int to, const double *src,
                         size_t width, double **out, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
