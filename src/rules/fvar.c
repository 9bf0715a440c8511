/* Face-varying rules (see fvar.h): OpenSubdiv 3's FVarLinearInterpolation
 * modes and value tags (vtr/fvarLevel.h, far/primvarRefiner.h). */
#include "fvar.h"
#include "crease.h"

void ss_fvar_mode_of(ss_fvar_linear linear, ss_boundary boundary, ss_fvar_mode *m)
{
    m->linear_all = linear == SS_FVAR_LINEAR_ALL;
    m->linear_boundaries = linear == SS_FVAR_LINEAR_ALL || linear == SS_FVAR_LINEAR_BOUNDARIES;
    m->dependent = linear == SS_FVAR_LINEAR_CORNERS_PLUS1 || linear == SS_FVAR_LINEAR_CORNERS_PLUS2;
    m->corners_sharp = linear != SS_FVAR_LINEAR_NONE;
    /* EDGE_ONLY rounds geometric corners; any mode but NONE keeps their values */
    m->smooth_corners_sharp = boundary != SS_BOUNDARY_CORNER && m->corners_sharp;
    m->sharpen_both = linear == SS_FVAR_LINEAR_CORNERS_PLUS2;
    m->sharpen_darts = m->sharpen_both || m->linear_boundaries;
}

int ss_fvar_all_corners(const ss_fvar_mode *m, int n, int boundary, int vertex_inf)
{
    return m->linear_boundaries || vertex_inf || (m->dependent && n > 2) ||
           (m->sharpen_darts && n == 1 && !boundary);
}

void ss_fvar_value_tags(const ss_fvar_mode *m, int n, int vertex_semi, const ss_fvar_span *spans, uint8_t *tags)
{
    int all = 0, dependent = 0;
    if (m->dependent && n == 2) {
        all = spans[0].disjoint || spans[1].disjoint; /* a seam or sharp edge inside a span */
        if (m->sharpen_both) all |= spans[0].size == 1 || spans[1].size == 1;
        dependent = spans[0].semi != spans[1].semi;
    }
    for (int i = 0; i < n; i++) {
        const ss_fvar_span *s = &spans[i];
        if (all || s->disjoint || (s->size == 1 && m->corners_sharp)) tags[i] = SS_FVT_MISMATCH;
        else if (s->semi > 0 || vertex_semi) tags[i] = SS_FVT_MISMATCH | SS_FVT_SEMI;
        else if (dependent) tags[i] = SS_FVT_MISMATCH | SS_FVT_SEMI | SS_FVT_DEP;
        else tags[i] = SS_FVT_MISMATCH | SS_FVT_CREASE;
    }
}

double ss_fvar_fraction(float parent_vertex, float child_vertex, int n, const float *parent_edges,
                        const float *child_edges)
{
    int count = 0;
    float sum = 0.0f;
    if (ss_crease_is_sharp(parent_vertex) && !ss_crease_is_sharp(child_vertex)) {
        count = 1;
        sum = parent_vertex;
    }
    for (int i = 0; i < n; i++)
        if (ss_crease_is_sharp(parent_edges[i]) && !ss_crease_is_sharp(child_edges[i])) {
            sum += parent_edges[i];
            count++;
        }
    if (!count) return 0.0;
    float f = sum / (float)count; /* float, as Sdc rounds it */
    return f > 1.0f ? 1.0 : (double)f;
}

void ss_fvar_crease_mask(double corner, double *vertex, double *edge)
{
    /* crease: 3/4 v + 1/8 each end; corner: v */
    double crease = 1.0 - corner;
    *vertex = corner == 0.0 ? 0.75 : crease * 0.75 + corner;
    *edge = corner == 0.0 ? 0.125 : crease * 0.125;
}

void ss_fvar_crease_limit_mask(double *vertex, double *edge)
{
    *vertex = 2.0 / 3.0;
    *edge = 1.0 / 6.0;
}
