/* src/rules/fvar.h - face-varying rules as OpenSubdiv's Sdc and Vtr specify
 * them (Sdc::Options::FVarLinearInterpolation; the value tags of
 * vtr/fvarLevel.h): which values of a vertex split by a seam are corners
 * and which smooth creases, and the masks of those values, computed from
 * a vertex's neighbourhood alone.  Values whose face-varying topology
 * matches the vertex's take the vertex's own masks (rules.h, crease.h). */
#ifndef SS_RULES_FVAR_H
#define SS_RULES_FVAR_H

#include "subshade/refine.h"

/* Value tags (Vtr's FVarLevel::ValueTag): no bit set = the value matches
 * the vertex topology (one value, no seam there). */
enum {
    SS_FVT_MISMATCH = 1, /* a seam (or the interpolation mode) splits the vertex */
    SS_FVT_CREASE   = 2, /* smooth boundary of its span (else a corner: kept) */
    SS_FVT_SEMI     = 4, /* a corner decaying to a crease (semi-sharp vertex or span edges) */
    SS_FVT_DEP      = 8  /* semi-sharp because the other value of the vertex is */
};

/* What an interpolation mode and the boundary mode imply (as FVarLevel's
 * completeTopologyFromFaceValues reads its options). */
typedef struct ss_fvar_mode {
    int linear_all;        /* everything linear: values kept, edges midpoints, faces centroids */
    int linear_boundaries; /* every split value and boundary value is a corner */
    int dependent;         /* corners plus one / plus two: one value's sharpness sharpens the other */
    int corners_sharp;     /* a value used by one face is a corner */
    int smooth_corners_sharp; /* a geometric corner left smooth by the boundary mode is one */
    int sharpen_both;      /* corners plus two: a corner at one value makes both corners */
    int sharpen_darts;     /* a seam ending inside the surface holds its value */
} ss_fvar_mode;

void ss_fvar_mode_of(ss_fvar_linear linear, ss_boundary boundary, ss_fvar_mode *m);

/* The run of ring faces holding one value of a vertex (FVarLevel's value
 * span): start face, faces, interrupted (by a seam or an infinitely sharp
 * edge inside it: then a corner), semi-sharp edges inside it. */
typedef struct ss_fvar_span {
    int start, size, disjoint, semi;
} ss_fvar_span;

/* Tags of the n values of a vertex whose face-varying topology does not
 * match (tags[n]): vertex_inf / vertex_semi give the vertex's own
 * sharpness; spans (n entries) are read only where the mode needs them,
 * and NULL is allowed when ss_fvar_all_corners says so. */
int  ss_fvar_all_corners(const ss_fvar_mode *m, int n, int boundary, int vertex_inf);
void ss_fvar_value_tags(const ss_fvar_mode *m, int n, int vertex_semi, const ss_fvar_span *spans, uint8_t *tags);

/* The share of a semi-sharp corner that decays to a crease in one step
 * (Sdc's ComputeFractionalWeightAtVertex): the mean sharpness of what goes
 * from sharp to smooth, the vertex and n span edges, at most 1. */
double ss_fvar_fraction(float parent_vertex, float child_vertex, int n, const float *parent_edges,
                        const float *child_edges);

/* Vertex point of a crease value: vertex * v + edge * (end0 + end1); a
 * semi-sharp one blends the corner (v itself) in by `corner` (0 = crease). */
void ss_fvar_crease_mask(double corner, double *vertex, double *edge);
/* Limit of a crease value: 2/3 v + 1/6 (end0 + end1), for both schemes
 * (Far::PrimvarRefiner::LimitFaceVarying). */
void ss_fvar_crease_limit_mask(double *vertex, double *edge);

#endif
