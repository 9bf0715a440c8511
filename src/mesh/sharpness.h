/* src/mesh/sharpness.h - a level's sharpness as the rules read it: the
 * storage side of src/rules/crease.h (see ss_topology's sharpness fields). */
#ifndef SS_MESH_SHARPNESS_H
#define SS_MESH_SHARPNESS_H
#include "subshade/mesh.h"
#include "rules/crease.h"

/* Level 0's sharpness from the mesh (called by ss_topology_build): arrays
 * only where some interior edge or some vertex is tagged. */
ss_result ss_topology_take_sharpness(ss_topology *t, const ss_mesh *m, ss_error *err);

/* t carries sharpness the rules must read (else the smooth rules apply). */
static inline int ss_level_is_sharp(const ss_topology *t)
{
    return t->edge_sharpness || t->vertex_sharpness;
}
/* Whether interior edge e's edge point starts its ring in the higher-numbered
 * of its faces f0 (side 0) and f1, as OpenSubdiv's does: only where e is
 * sharp, since the side a crease's limit tangent takes follows the ring
 * order; elsewhere the ring starts in f0, the order smooth results'
 * rounding has always followed. */
static inline int ss_edge_point_ring_flipped(const ss_topology *t, uint32_t e, uint32_t f0, uint32_t f1)
{
    return t->edge_sharpness && t->edge_sharpness[e] > 0.0f && f0 < f1;
}
/* Sharpness of edge e as the rules see it: infinite on the boundary. */
float ss_level_edge(const ss_topology *t, uint32_t e);
/* Sharpness of vertex v: infinite at a corner kept sharp by the boundary mode. */
float ss_level_vertex(const ss_topology *t, uint32_t v, ss_boundary boundary);
/* Vertex v's neighbourhood for ss_crease_vertex_mask; buf: room for 2 * valence. */
void ss_level_crease_hood(const ss_topology *t, uint32_t v, ss_boundary boundary, float *buf, ss_crease_hood *c);
/* The rule of edge e's child vertex (from its two child halves); scratch:
 * room for the larger valence of e's ends. */
ss_vertex_rule ss_level_edge_child_rule(const ss_topology *t, uint32_t e, float *scratch);

/* The child level's sharpness (child built from t; nothing for a faces-only
 * child, whose limit reads it off t); edge_row0 is the child index of parent
 * edge 0's edge point. */
ss_result ss_level_child_sharpness(const ss_topology *t, uint32_t edge_row0, ss_topology *child,
                                   ss_error *err);

/* Whether vertex v's limit needs the crease or corner masks that sharpness
 * brings (darts and what the boundary gives need none); then *rule and, for
 * a crease, its sharp ring edges *a < *b.  buf: room for the valence. */
int ss_level_sharp_limit(const ss_topology *t, uint32_t v, ss_boundary boundary, float *buf, ss_vertex_rule *rule,
                         int *a, int *b);

/* The same for vertex cv of the child level of t (cc: Catmull-Clark) read
 * off t, for a child level without edges (faces_only_last_level); flags:
 * the child's vertex flags; buf: room for twice t's largest valence. */
int ss_level_child_sharp_limit(const ss_topology *t, int cc, ss_boundary boundary, uint32_t cv, const uint8_t *flags,
                               float *buf, ss_vertex_rule *rule, int *a, int *b);
#endif
