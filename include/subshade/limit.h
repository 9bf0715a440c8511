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
 * OpenSubdiv (ring order: mesh.h; the edge point of a sharp edge starts
 * its ring in the higher-numbered parent face, as OpenSubdiv's does).
 */
#ifndef SUBSHADE_LIMIT_H
#define SUBSHADE_LIMIT_H

#include "refine.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_limit_stencils {
    ss_stencils *position;  /* rows sum to 1 */
    ss_stencils *tangent_u; /* rows sum to 0; the same rows and indices as position */
    ss_stencils *tangent_v; /* rows sum to 0; the same rows and indices as position */
    double      *self_weight; /* per vertex: the vertex's own weight w_n in its position mask */
} ss_limit_stencils;

/* Build the limit stencils of topology t (a full level: rings present)
 * with up to `threads` threads (0 or 1: the calling thread; the same tables
 * for any count).  SS_ERR_SCHEME when the level does not suit the scheme
 * (non-quads for Catmull-Clark, non-triangles for Loop).  ls is
 * overwritten; free it with ss_limit_stencils_free. */
ss_result ss_limit_stencils_build(ss_limit_stencils *ls, const ss_topology *t, ss_scheme scheme,
                                  ss_boundary boundary, int threads, ss_error *err);
/* The same tables for r's last level, full or faces-only
 * (ss_refine_options.faces_only_last_level: the rows are read off the
 * parent level). */
ss_result ss_limit_stencils_build_refined(ss_limit_stencils *ls, const ss_refiner *r, int threads, ss_error *err);
void      ss_limit_stencils_free(ss_limit_stencils *ls);

/* Most doubles per vertex that ss_limit_desc.data may carry. */
#define SS_LIMIT_MAX_WIDTH 16

/* What ss_limit_eval reads and writes.  Zero-initialise it and set points
 * and the outputs wanted: every other field's zero is its default.  nv
 * below is the vertex count of the level evaluated:
 * r->level[r->levels].num_vertices, or ss_stencils_num_rows(stencils->position).
 * Every output is caller-allocated (ss_alloc_array suits large ones) and
 * may be NULL. */
typedef struct ss_limit_desc {
    const double *points;     /* in: nv * 3 doubles, the level's vertices (required) */
    double   *position;       /* out: nv * 3, limit positions */
    double   *tangent_u;      /* out: nv * 3, limit tangents (not normalised) */
    double   *tangent_v;      /* out: nv * 3 */
    double   *normal;         /* out: nv * 3, normalize(tangent_u x tangent_v), on the side the
                                 face winding gives; 0,0,0 where it has no direction (as at an
                                 unused vertex, which keeps its position) */
    uint32_t *num_degenerate; /* out: how many normals are 0,0,0 (counted only when normal
                                 is given) */
    const double *data;       /* in: other per-vertex data (normals, blend weights), nv * width
                                 doubles, carried by the limit position mask (what
                                 ss_stencils_apply of the position table gives, bit for bit);
                                 NULL: none (width, data_out, where ignored) */
    size_t    width;          /* doubles per vertex of data, 1..SS_LIMIT_MAX_WIDTH */
    double   *data_out;       /* out: nv * width doubles, required with data; must not
                                 overlap data */
    const uint8_t *where;     /* optional: nv bytes; data is evaluated only at vertices v
                                 with where[v] & where_mask, data_out is left untouched at the
                                 others (positions and normals are still written everywhere) */
    uint8_t   where_mask;     /* 0: any non-zero where[v] */
    const ss_limit_stencils *stencils; /* optional: evaluate through these tables (r may then
                                          be NULL) instead of from r's last level */
    int       threads;        /* 0 or 1: the calling thread; results are bit-identical for any
                                 count */
} ss_limit_desc;

/* Limit positions, tangents, normals and data at r's last level
 * (r->level[r->levels]), full or faces-only: then each vertex's ring is
 * read off the parent level, so the last level never needs its rings in
 * memory.  Tables are not built; every way (tables, full level,
 * faces-only level) gives the same bits.  Errors: SS_ERR_ARG (no points,
 * no r nor stencils, a bad width or a missing data_out), SS_ERR_SCHEME
 * (the level does not suit the scheme), SS_ERR_NOMEM. */
ss_result ss_limit_eval(const ss_refiner *r, const ss_limit_desc *d, ss_error *err);

/* Sectors.  Where edges still sharp at a level separate a vertex's faces,
 * the limit surface has one tangent plane per sector (the faces between
 * two consecutive sharp ring edges; an open boundary's edges do not
 * separate): a crease's two sides, a corner's wedges.  These calls give
 * the one-sided limit of one sector, from its own faces only (rules in
 * src/rules/sector.h): a crease sector is treated as the neighbourhood of
 * a boundary vertex made of its own faces (OpenSubdiv's crease masks seen
 * from that side: the same position and crease tangent on every side, a
 * cross tangent of its own); a corner sector keeps the vertex, with its
 * tangents along the two sharp edges that bound it.  So at a cube's
 * infinitely sharp edges and corners each face gets its own plane. */
typedef struct ss_limit_sector {
    uint32_t vertex;    /* a vertex of a full level (rings present) */
    uint32_t first;     /* ring slot of the sector's first face (ring order: mesh.h) */
    uint32_t num_faces; /* its faces, counter-clockwise from first (>= 1); ring edges first ..
                           first + num_faces (mod the valence) bound it */
    int      corner;    /* 1: the vertex's rule is a corner, 0: a crease */
} ss_limit_sector;

/* Entries of a sector's masks: 2 n + 2 for Catmull-Clark (the vertex, the far
 * ends of its n + 1 ring edges, the vertex opposite it in each of its n
 * quads), n + 2 for Loop. */
#define SS_LIMIT_SECTOR_ROOM(n) (2 * (size_t)(n) + 2)

/* The sector's limit position and tangent masks over vertices of level t
 * (all-quad for Catmull-Clark, all-triangle for Loop): idx receives the
 * vertex indices, w_pos / w_tu / w_tv (any may be NULL) the weights, each
 * with room for SS_LIMIT_SECTOR_ROOM(s->num_faces) entries; scratch holds
 * 6 * (s->num_faces + 1) doubles.  Returns the number of entries. */
uint32_t ss_limit_sector_masks(const ss_topology *t, ss_scheme scheme, const ss_limit_sector *s, uint32_t *idx,
                               double *w_pos, double *w_tu, double *w_tv, double *scratch);

/* The sector's limit position, tangents and unit normal from points (3
 * doubles per vertex of t); any output may be NULL.  The normal is
 * normalise(tangent_u x tangent_v) (a corner wedge of n > 1 faces, which has
 * no tangent plane of its own and whose two edges may be collinear: the
 * fan sum over its ring edges t_0 x t_1 + ... + t_{n-1} x t_n, t_i = far
 * end i - vertex), flipped where it points away from the sector's own
 * faces (a corner's wedge wider than a half turn); 0,0,0 and
 * a return of 1 where it has no direction, else 0.  idx, w and scratch:
 * room as for ss_limit_sector_masks (w: 3 runs of that room). */
int ss_limit_sector_eval(const ss_topology *t, ss_scheme scheme, const ss_limit_sector *s, const double *points,
                         double position[3], double tangent_u[3], double tangent_v[3], double normal[3],
                         uint32_t *idx, double *w, double *scratch);

/* Limit face-varying values at r's last level (Far::PrimvarRefiner::
 * LimitFaceVarying): *out gets a table from fv's last-level values to
 * their limits (free with ss_stencils_destroy).  A value without a seam
 * takes the vertex's limit position mask; a crease value along a seam
 * 2/3 v + 1/6 of its two crease neighbours (exactly: OpenSubdiv 3.5 rounds
 * these weights to float); a corner, and every value under
 * SS_FVAR_LINEAR_ALL, stays.  Needs the last level's rings (not
 * faces_only_last_level: SS_ERR_ARG) and a level that suits the scheme
 * (SS_ERR_SCHEME, as ss_limit_stencils_build). */
ss_result ss_fvar_limit_stencils(ss_stencils **out, const ss_fvar *fv, const ss_refiner *r, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
