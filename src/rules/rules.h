/* src/rules/rules.h - subdivision rules: the weights of face, edge and
 * vertex points and the limit position and tangent masks, computed from a
 * vertex's neighbourhood alone (as OpenSubdiv's Sdc layer), without knowing
 * how the mesh is stored.
 *
 * Neighbourhood conventions (see subshade/mesh.h): ring edge i leaves the
 * vertex along face i's winding; face i lies between ring edges i and i+1.
 * Mask weights are split as in OpenSubdiv's masks:
 *   vertex weight  - the vertex itself
 *   edge weight i  - the far end of ring edge i
 *   face weight i  - refinement masks: the centroid (face point) of ring face i;
 *                    limit masks: the vertex opposite the vertex in ring face i
 *                    (quads only; Loop limit masks have no face weights).
 */
#ifndef SS_RULES_H
#define SS_RULES_H

#include "subshade/core.h"

/* What a rule needs to know about a vertex. */
typedef struct ss_hood {
    int num_edges;   /* k, the valence */
    int num_faces;   /* k on the interior, k - 1 on a boundary */
    int boundary;    /* 1: crease ends are ring edges 0 and k-1 (boundary edges) */
    int sharp_corner;/* 1: infinitely sharp corner (boundary vertex with one face under
                        SS_BOUNDARY_CORNER): the corner rule applies */
} ss_hood;

/* A mask: weights for the vertex, its ring edges' far ends and its ring faces.
 * Arrays are caller-provided with room for num_edges (e) and num_faces (f). */
typedef struct ss_mask {
    double  vertex;
    double *edge;
    double *face;
    int     num_edges, num_faces; /* entries that are set (others unused) */
} ss_mask;

/* Zero the mask's vertex weight and its first ne edge and nf face weights, and set its counts. */
void ss_mask_clear(ss_mask *m, int ne, int nf);

/* ---- Catmull-Clark [CC78], as specified by OpenSubdiv's Sdc (catmarkScheme.h) ---- */

/* Vertex point.  Smooth: v' = (k-2)/k v + 1/k^2 sum e_i + 1/k^2 sum F_i (F_i face
 * centroids) [CC78; DeRose et al. 1998].  Boundary (crease): 3/4 v + 1/8 (e_0 + e_{k-1}).
 * Corner: v. */
void ss_catmark_vertex_mask(const ss_hood *h, ss_mask *m);
/* Edge point: interior 1/4 (a + b) + 1/4 (F_0 + F_1) (centroids); boundary 1/2 (a + b).
 * vertex[2] are the end weights, face[2] the centroid weights (face unused on a boundary). */
void ss_catmark_edge_mask(int boundary, double vertex[2], double face[2]);
/* Limit position and tangents; face weights apply to the vertex opposite v in
 * each (quad) ring face. */
void ss_catmark_limit_masks(const ss_hood *h, ss_mask *pos, ss_mask *tan_u, ss_mask *tan_v);

/* ---- Loop [Loo87], as specified by OpenSubdiv's Sdc (loopScheme.h) ---- */

/* Vertex point.  Smooth: (1 - k beta) v + beta sum e_i with
 * beta = (5/8 - (3/8 + 1/4 cos(2 pi / k))^2) / k [Loo87].  Boundary: 3/4 v + 1/8 (e_0 + e_{k-1}).
 * Corner: v. */
void ss_loop_vertex_mask(const ss_hood *h, ss_mask *m);
/* Edge point: interior 3/8 (a + b) + 1/8 (c + d) with c, d opposite the edge in its two
 * triangles; boundary 1/2 (a + b).  opposite[2] weights c and d. */
void ss_loop_edge_mask(int boundary, double vertex[2], double opposite[2]);
/* Limit position and tangents (edge weights only). */
void ss_loop_limit_masks(const ss_hood *h, ss_mask *pos, ss_mask *tan_u, ss_mask *tan_v);

#endif
