/* src/rules/crease.h - sharpness semantics as OpenSubdiv's Sdc specifies
 * them (sdc/crease.h, sdc/scheme.h), kept apart from the schemes' masks and
 * computed from a neighbourhood's values alone, without knowing how the
 * mesh is stored.
 *
 * Sharpness 0 is smooth, values >= SS_INFINITELY_SHARP (10) are infinitely
 * sharp, values in between are semi-sharp.  Sharpness is float, as in
 * OpenSubdiv, so decay and blending weights round the same way. */
#ifndef SS_RULES_CREASE_H
#define SS_RULES_CREASE_H

#include "rules.h"
#include "subshade/mesh.h"

static inline int ss_crease_is_sharp(float s) { return s > 0.0f; }
static inline int ss_crease_is_infinite(float s) { return s >= SS_INFINITELY_SHARP; }

/* A boundary edge is infinitely sharp whatever it is tagged (Sdc's
 * SharpenBoundaryEdge). */
static inline float ss_crease_boundary_edge(void) { return SS_INFINITELY_SHARP; }
/* A boundary vertex with one face is an infinitely sharp corner under
 * SS_BOUNDARY_CORNER (SharpenBoundaryVertex), else keeps its tag. */
float ss_crease_corner_vertex(float tagged, ss_boundary boundary);

/* The vertex rule from the vertex's sharpness and the number of sharp
 * edges at it (Sdc's DetermineVertexVertexRule): a sharp vertex or more than
 * two sharp edges is a corner, two a crease, one a dart, none smooth. */
ss_vertex_rule ss_crease_vertex_rule(float vertex_sharpness, int sharp_edges);
/* The same from the sharpness of the k edges around the vertex. */
ss_vertex_rule ss_crease_rule_of(float vertex_sharpness, int k, const float *edges);

/* Sharpness one level down: a vertex's (and, uniform creasing, an edge's)
 * s - 1, infinite and smooth values kept (Sdc's decrementSharpness). */
float ss_crease_decrement(float s);
/* The child of edge sharpness s at its end vertex, whose k edges have the
 * sharpness `around` (s among them): uniform s - 1; Chaikin first 3/4 s +
 * 1/4 the mean of the other semi-sharp edges there, when there are any
 * (Sdc's SubdivideEdgeSharpnessAtVertex). */
float ss_crease_child_edge(ss_crease_method method, float s, int k, const float *around);

/* A vertex's neighbourhood for its vertex point: its own and its k ring
 * edges' sharpness at this level and at the child level (boundary edges and
 * sharp corners already sharpened). */
typedef struct ss_crease_hood {
    float        vertex, child_vertex;
    const float *edge, *child_edge;   /* k each, in ring order */
} ss_crease_hood;

/* The vertex point mask under the rules of the vertex and of its child
 * (Sdc's ComputeVertexVertexMask): smooth and dart take the scheme's smooth
 * mask (cc: Catmull-Clark, else Loop), crease 3/4 v + 1/8 the two sharp
 * edges' ends, corner v; where parent and child rules differ, the two masks
 * are blended by the mean sharpness of what decays to 0 (at most 1).  m and
 * the scratch mask (child_scratch, same room) need num_edges and num_faces
 * entries. */
void ss_crease_vertex_mask(int cc, const ss_hood *h, const ss_crease_hood *c, ss_mask *m, ss_mask *child_scratch);

/* The edge point mask of an edge of sharpness s whose child vertex has rule
 * child_rule (Sdc's ComputeEdgeVertexMask): smooth s = 0, the midpoint where
 * the child is a crease, else the smooth mask with s of the midpoint blended
 * in.  vertex[2] and face[2] as ss_catmark_edge_mask / ss_loop_edge_mask. */
void ss_crease_edge_mask(int cc, float s, ss_vertex_rule child_rule, double vertex[2], double face[2]);

/* The limit position and tangent masks of a vertex whose rule sharpness
 * makes a crease or a corner (Sdc's ComputeVertexLimitMask; smooth and dart
 * take the scheme's smooth masks): a corner stays, with tangents along ring
 * edges 0 and 1; a crease between its sharp ring edges a < b takes the
 * boundary crease masks of the span a .. b (edges a..b, faces a..b-1, the
 * counter-clockwise side), 0 elsewhere.  span: three scratch masks with room
 * for b - a + 1 edges and b - a faces each. */
void ss_crease_limit_masks(int cc, const ss_hood *h, ss_vertex_rule rule, int a, int b, ss_mask *pos, ss_mask *tu,
                           ss_mask *tv, ss_mask span[3]);
/* The first and last sharp edges of k in ring order (Sdc's GetSharpEdgePairOfCrease). */
void ss_crease_ends(int k, const float *edges, int *a, int *b);

#endif
