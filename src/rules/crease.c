/* Sharpness semantics of OpenSubdiv's Sdc (see crease.h). */
#include "crease.h"

float ss_crease_corner_vertex(float tagged, ss_boundary boundary)
{
    return boundary == SS_BOUNDARY_CORNER ? SS_INFINITELY_SHARP : tagged;
}

ss_vertex_rule ss_crease_vertex_rule(float vertex_sharpness, int sharp_edges)
{
    if (ss_crease_is_sharp(vertex_sharpness) || sharp_edges > 2) return SS_RULE_CORNER;
    static const ss_vertex_rule by_count[3] = { SS_RULE_SMOOTH, SS_RULE_DART, SS_RULE_CREASE };
    return by_count[sharp_edges < 0 ? 0 : sharp_edges];
}
