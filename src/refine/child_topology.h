/* src/refine/child_topology.h - the topology of the next level, built
 * directly from the parent level's (no edge search). */
#ifndef SS_CHILD_TOPOLOGY_H
#define SS_CHILD_TOPOLOGY_H
#include "subshade/mesh.h"

/* On an all-triangle or all-quad level face f starts at corner 3 f or 4 f:
 * neighbouring corners without a face_start load (a cache miss in the
 * per-vertex loops that rebuild rows from a level). */
static inline uint32_t ss_tri_next(uint32_t c)
{
    return c % 3 == 2 ? c - 2 : c + 1;
}
static inline uint32_t ss_tri_prev(uint32_t c)
{
    return c % 3 == 0 ? c + 2 : c - 1;
}
/* Corner i + j of the quad holding corner c (its i-th). */
static inline uint32_t ss_quad_step(uint32_t c, uint32_t j)
{
    return (c & ~3u) | ((c + j) & 3u);
}

/* The next and the previous corner of corner c in face f of t (f is not
 * read on all-quad and all-triangle levels). */
static inline uint32_t ss_corner_next(const ss_topology *t, uint32_t f, uint32_t c)
{
    if (t->all_quads) return ss_quad_step(c, 1);
    if (t->all_triangles) return ss_tri_next(c);
    return c + 1 == t->face_start[f + 1] ? t->face_start[f] : c + 1;
}
static inline uint32_t ss_corner_prev(const ss_topology *t, uint32_t f, uint32_t c)
{
    if (t->all_quads) return ss_quad_step(c, 3);
    if (t->all_triangles) return ss_tri_prev(c);
    return c == t->face_start[f] ? t->face_start[f + 1] - 1 : c - 1;
}

/* The face on side s of edge e, whose corner c (edge_corner[2e+s], not
 * SS_NONE) leads along e: no edge_faces load on those levels either. */
static inline uint32_t ss_edge_side_face(const ss_topology *t, uint32_t e, uint32_t s, uint32_t c)
{
    return t->all_quads ? c / 4 : t->all_triangles ? c / 3 : t->edge_faces[2 * e + s];
}

/* edge_corner[2e+s]: the corner whose leading edge is e in the face on side
 * s of e (side 0 runs edge_verts[2e] -> edge_verts[2e+1]), or SS_NONE.
 * edge_corner holds 2 * num_edges entries, caller-allocated; filled with up
 * to `threads` threads (the same result for any count). */
void ss_edge_corners(const ss_topology *t, uint32_t *edge_corner, int threads);

/* Edge e lies on the boundary: a side without a face in edge_corner. */
static inline int ss_edge_is_boundary(const uint32_t *edge_corner, uint32_t e)
{
    return edge_corner[2 * e] == SS_NONE || edge_corner[2 * e + 1] == SS_NONE;
}

/* Build the child level of t, using up to `threads` threads (any polygons -> quads; triangles -> triangles)
 * into ch (overwritten).  edge_corner from ss_edge_corners.  Extraordinary
 * flags are left clear (call ss_topology_mark_extraordinary). */
ss_result ss_child_topology_catmark(const ss_topology *t, const uint32_t *edge_corner, ss_topology *ch,
                                    int threads, ss_error *err);
ss_result ss_child_topology_loop(const ss_topology *t, const uint32_t *edge_corner, ss_topology *ch,
                                 int threads, ss_error *err);
/* Only the faces (face_start, face_verts) and vertex flags (boundary,
 * corner, unused, extraordinary) of the child level: what a last level needs
 * when its limit comes from the parent (ss_limit_eval).  Counts
 * and flags equal the full child's; num_edges is 0, the other arrays NULL. */
ss_result ss_child_faces_only(const ss_topology *t, const uint32_t *ec, ss_scheme scheme, ss_topology *ch,
                              int threads, ss_error *err);

/* The number of vertices one refinement of t gives (refine.h's child
 * order), or SS_ERR_LIMIT, with ss_refiner_build's message, when that
 * level's vertices, faces or corners would exceed SS_MAX_INDEX (counted in
 * 64 bits, before anything is sized from them). */
ss_result ss_refine_child_vertices(const ss_topology *t, ss_scheme scheme, uint32_t *num_vertices, ss_error *err);
#endif
