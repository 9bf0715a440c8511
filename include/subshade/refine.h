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
 *
 * Sharpness: the mesh's edge and vertex sharpness and creasing method
 * (mesh.h) apply as OpenSubdiv 3.5's Sdc rules them (src/rules/crease.c):
 * crease and corner vertex points, blended with the child's rule where a
 * semi-sharp value decays to 0, edge points of sharp edges, decay by 1 per
 * level (uniform or Chaikin).  Each level's ss_topology carries what is
 * left (edge_sharpness / vertex_sharpness, NULL once it has decayed); the
 * stencils carry any data across creases like positions.  Non-manifold
 * meshes are refused by ss_topology_build: ss_mesh_validate with
 * split_nonmanifold makes them manifold as OpenSubdiv sharpens them.
 */
#ifndef SUBSHADE_REFINE_H
#define SUBSHADE_REFINE_H

#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A stencil table (opaque): row r (a destination vertex) is the affine
 * combination dst[r] = sum_j w_j * src[index_j] over its entries.  Rows are
 * read through ss_stencils_row whether the table stores them or generates
 * them from the parent level when read (the step into a faces-only last
 * level): as OpenSubdiv's Far::StencilTable, every table offers the same
 * rows whatever built it.  Tables are owned by the refiner or the limit
 * stencils that made them, or made by ss_stencils_create. */
typedef struct ss_stencils ss_stencils;

uint32_t ss_stencils_num_rows(const ss_stencils *s); /* destination vertices */
uint32_t ss_stencils_num_src(const ss_stencils *s);  /* source vertices rows refer to */

/* Row r (< num_rows): returns its source indices, *n their number and *w
 * (may be NULL) the row's weights; the pointers stay valid until the next
 * call with the same scratch.  scratch must hold SS_STENCILS_ROW_SCRATCH
 * entries (a generated row is written there; stored rows ignore it). */
#define SS_STENCILS_ROW_SCRATCH 72
const uint32_t *ss_stencils_row(const ss_stencils *s, uint32_t r, uint32_t *scratch, uint32_t *n,
                                const double **w);

/* A table from caller arrays (copied): num_rows rows, row r's entries
 * index[row_start[r] .. row_start[r + 1]) with weights at the same
 * positions of weights, every index below num_src.  *out gets the table
 * (free it with ss_stencils_destroy).  SS_ERR_ARG for a bad index or
 * offsets, SS_ERR_NOMEM. */
ss_result ss_stencils_create(ss_stencils **out, uint32_t num_rows, uint32_t num_src, const uint32_t *row_start,
                             const uint32_t *index, const double *weights, ss_error *err);
void      ss_stencils_destroy(ss_stencils *s);

/* Apply s to width doubles per vertex.  src points at the first component
 * of source vertex 0, with src_stride doubles between vertices (>= width);
 * dst likewise for ss_stencils_num_rows(s) destination vertices.  src and dst must not
 * overlap.  Uses up to `threads` threads (0 or 1 = calling thread only);
 * the result is bit-identical for any thread count. */
void ss_stencils_apply(const ss_stencils *s, const double *src, size_t src_stride,
                       double *dst, size_t dst_stride, size_t width, int threads);
/* The same at the rows r with where[r] & mask only (mask 0: any non-zero
 * where[r]); the other rows of dst are left untouched.  For data needed at
 * a few scattered rows. */
void ss_stencils_apply_where(const ss_stencils *s, const double *src, size_t src_stride, double *dst,
                             size_t dst_stride, size_t width, const uint8_t *where, uint8_t mask, int threads);

/* One array of per-vertex data for ss_stencils_apply_each, laid out as
 * ss_stencils_apply's arguments: src_stride doubles between source
 * vertices (>= width), dst_stride between ss_stencils_num_rows(s)
 * destination vertices; src and dst must not overlap. */
typedef struct ss_stencils_data {
    const double *src;
    size_t src_stride;
    double *dst;
    size_t dst_stride;
    size_t width;
} ss_stencils_data;
/* Apply s to data[0 .. count - 1] in one pass: each row is read (or
 * generated) once for all of them, and every array gets the same bits as
 * its own ss_stencils_apply, for any `threads` (as there).  For data of
 * different widths or layouts that go through the same step, such as
 * positions and normals. */
void ss_stencils_apply_each(const ss_stencils *s, const ss_stencils_data *data, int count, int threads);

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

/* All levels: level[0] is the control mesh's topology; the stencils of
 * level l (ss_refiner_stencils) map level l vertices to level l+1 vertices
 * (l < levels). */
typedef struct ss_refiner {
    ss_refine_options opts;
    int          levels;
    ss_topology *level;    /* levels + 1 */
    ss_stencils *stencils; /* levels tables (read them with ss_refiner_stencils) */
} ss_refiner;

/* The table from level l to level l + 1 (0 <= l < r->levels), owned by r. */
const ss_stencils *ss_refiner_stencils(const ss_refiner *r, int l);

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

/* Per face of level `level` (0..r->levels): the level-0 face it lies in (materials and groups
 * follow it).  *out gets r->level[level].num_faces entries, malloc'd (free them).  SS_ERR_ARG
 * for a bad level, SS_ERR_NOMEM. */
ss_result ss_refiner_face_parents(const ss_refiner *r, int level, uint32_t **out, ss_error *err);

/* Refine data from level `from` to level `to` (from <= to <= r->levels).
 * src holds r->level[from].num_vertices vertices of width doubles (stride =
 * width); *out receives a malloc'd array of r->level[to].num_vertices * width
 * doubles (caller frees).  If from == to it is a copy. */
ss_result ss_refine_data(const ss_refiner *r, int from, int to, const double *src,
                         size_t width, double **out, ss_error *err);


/* ---- face-varying data (texture coordinates) --------------------------
 *
 * Data given per face corner through an index into a value array (OBJ
 * "f v/vt": corner c uses value corner_values[c]), so a vertex on a seam
 * holds several values, one per side.  Refined by OpenSubdiv's face-varying
 * rules (Far::PrimvarRefiner::InterpolateFaceVarying): a value whose
 * neighbourhood has no seam takes the vertex's own masks (creases and
 * vertex sharpness included); along a seam each side is refined on its own
 * as a boundary, its values kept as corners or smoothed as creases by the
 * linear-interpolation mode (Sdc::Options::FVarLinearInterpolation).  As
 * with vertex data, topology and data are apart: ss_fvar_build works out
 * every level's corner value indices and the ss_stencils from one level's
 * values to the next, and data of any width goes through
 * ss_stencils_apply. */
typedef enum ss_fvar_linear {
    SS_FVAR_LINEAR_ALL = 0,        /* default (OpenSubdiv's): linear everywhere, values keep
                                      to the control mesh's piecewise-linear map */
    SS_FVAR_LINEAR_NONE,           /* smooth everywhere, seams and boundaries as smooth creases */
    SS_FVAR_LINEAR_CORNERS_ONLY,   /* smooth, a value used by one face is kept (a UV corner) */
    SS_FVAR_LINEAR_CORNERS_PLUS1,  /* also: junctions (three or more uv regions at a vertex), and
                                      both sides of a vertex split in two where a side's span holds
                                      a seam or sharp edge (one side a corner is not enough) */
    SS_FVAR_LINEAR_CORNERS_PLUS2,  /* also: darts (a seam ending inside) and the other side of a
                                      corner are kept */
    SS_FVAR_LINEAR_BOUNDARIES      /* smooth inside, linear along seams and boundaries */
} ss_fvar_linear;

/* Name ("all", "none", "corners-only", "corners-plus1", "corners-plus2",
 * "boundaries") and its inverse (0, or -1 for an unknown name). */
const char *ss_fvar_linear_name(ss_fvar_linear l);
int         ss_fvar_linear_parse(const char *name, ss_fvar_linear *out);

/* One level's face-varying indices: corner c of r->level[l] uses value
 * corner_values[c] (< num_values).  Refined levels number their values
 * vertex by vertex (the child vertex order of refine.h), the values of a
 * vertex consecutively. */
typedef struct ss_fvar_level {
    uint32_t  num_values;
    uint32_t *corner_values; /* face_start[num_faces] entries */
} ss_fvar_level;

typedef struct ss_fvar_topology ss_fvar_topology; /* per-level analysis (opaque) */

/* A face-varying channel over a refiner's levels; owned arrays. */
typedef struct ss_fvar {
    ss_fvar_linear linear;
    int            levels;       /* the refiner's */
    ss_fvar_level *level;        /* levels + 1; level[0] is a copy of the input */
    ss_stencils  **stencils;     /* levels tables: values of level l -> values of level l + 1 */
    ss_fvar_topology *topology;  /* internal: seams and value tags per level */
} ss_fvar;

/* Build the channel of r (built from the mesh whose corners corner_values
 * index: r->level[0].face_start[num_faces] entries, each < num_values;
 * copied) under the linear-interpolation mode, for every level of r: the
 * refiner's faces_only_last_level is fine here (ss_fvar_limit_stencils then
 * refuses).  r is read during the call only.  fv must be zero-initialised or
 * freed; free it with ss_fvar_free.  Single-threaded.  SS_ERR_ARG names the
 * first corner whose index is out of range (or an unknown mode);
 * SS_ERR_LIMIT, SS_ERR_NOMEM. */
ss_result ss_fvar_build(ss_fvar *fv, const ss_refiner *r, uint32_t num_values, const uint32_t *corner_values,
                        ss_fvar_linear linear, ss_error *err);
void      ss_fvar_free(ss_fvar *fv);

/* The table from level l's values to level l + 1's (0 <= l < fv->levels), owned by fv. */
const ss_stencils *ss_fvar_stencils(const ss_fvar *fv, int l);

/* Refine face-varying data from level `from` to `to` (as ss_refine_data):
 * src holds fv->level[from].num_values values of width doubles; *out gets
 * a malloc'd array of fv->level[to].num_values * width doubles. */
ss_result ss_fvar_refine_data(const ss_fvar *fv, int from, int to, const double *src, size_t width, double **out,
                              ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
