/* src/rules/crease.h - sharpness semantics as OpenSubdiv's Sdc specifies
 * them (sdc/crease.h), kept apart from the schemes' masks and computed from
 * values alone, without knowing how the mesh is stored.
 *
 * Sharpness 0 is smooth, values >= SS_INFINITELY_SHARP (10) are infinitely
 * sharp, values in between are semi-sharp. */
#ifndef SS_RULES_CREASE_H
#define SS_RULES_CREASE_H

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

#endif
