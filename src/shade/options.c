/* Resolving and checking ss_shade_options (defaults as documented in
 * subshade/shade.h), approach names, and freeing results. */
#include "shade_internal.h"
#include "normals_input.h"

#include <stdlib.h>
#include <string.h>

const char *ss_approach_name(ss_approach a)
{
    static const char *const names[SS_NUM_APPROACHES] = { "A1", "A2", "A3", "A4" };
    return (unsigned)a < SS_NUM_APPROACHES ? names[a] : "?";
}

ss_result ss_shade_resolve_options(const ss_mesh *mesh, const ss_shade_options *in,
                                   ss_shade_options *o, ss_error *err)
{
    static const ss_shade_options zero;
    *o = in ? *in : zero;
    if (!mesh || mesh->num_vertices == 0 || mesh->num_faces == 0)
        return ss_error_set(err, SS_ERR_ARG, "shade: the mesh is empty");
    if ((unsigned)o->scheme > SS_SCHEME_LOOP)
        return ss_error_set(err, SS_ERR_ARG, "shade: unknown scheme %d", (int)o->scheme);
    if ((unsigned)o->boundary > SS_BOUNDARY_EDGE)
        return ss_error_set(err, SS_ERR_ARG, "shade: unknown boundary rule %d", (int)o->boundary);
    if ((unsigned)o->average > SS_AVERAGE_SPHERICAL)
        return ss_error_set(err, SS_ERR_ARG, "shade: unknown averaging mode %d", (int)o->average);
    if ((unsigned)o->sharp_weights > SS_SHARP_WEIGHTS_ZERO)
        return ss_error_set(err, SS_ERR_ARG, "shade: unknown sharp weights rule %d", (int)o->sharp_weights);
    if (o->levels == 0) o->levels = SS_SHADE_DEFAULT_LEVELS;
    else if (o->levels == SS_SHADE_NO_REFINEMENT) o->levels = 0;
    else if (o->levels < 1 || o->levels > SS_MAX_LEVEL)
        return ss_error_set(err, SS_ERR_ARG, "shade: levels %d is outside 0..%d", o->levels,
                            SS_MAX_LEVEL);
    if (o->normals_level < 0 || o->normals_level > o->levels)
        return ss_error_set(err, SS_ERR_ARG,
                            "shade: normals level %d is outside 0..%d (the number of levels)",
                            o->normals_level, o->levels);
    if (o->weights_level != SS_SHADE_LEVEL_AUTO &&
        (o->weights_level < 0 || o->weights_level > o->levels))
        return ss_error_set(err, SS_ERR_ARG,
                            "shade: weights level %d is outside 0..%d (the number of levels)",
                            o->weights_level, o->levels);
    if (o->a3_level_fallback < 0 || o->a3_level_fallback > 2)
        return ss_error_set(err, SS_ERR_ARG, "shade: a3_level_fallback %d is not 0, 1 or 2",
                            o->a3_level_fallback);
    if (o->fields & ~(unsigned)SS_FIELD_ALL)
        return ss_error_set(err, SS_ERR_ARG, "shade: unknown field bits 0x%x",
                            o->fields & ~(unsigned)SS_FIELD_ALL);
    if (o->fields == 0) o->fields = SS_FIELD_NL | SS_FIELD_NS | SS_FIELD_A4;
    if (o->p == 0.0) o->p = 1.0;
    if (!(o->p > 0.0) || !isfinite(o->p))
        return ss_error_set(err, SS_ERR_ARG, "shade: p = %g must be positive and finite", o->p);
    if (o->p_vertex)
        for (uint32_t v = 0; v < mesh->num_vertices; v++)
            if (!(o->p_vertex[v] > 0.0) || !isfinite(o->p_vertex[v]))
                return ss_error_set(err, SS_ERR_ARG,
                                    "shade: p = %g at vertex %u must be positive and finite",
                                    o->p_vertex[v], v);
    if (o->threads < 0) o->threads = 0;
    if ((unsigned)o->uv_linear > SS_FVAR_LINEAR_BOUNDARIES)
        return ss_error_set(err, SS_ERR_ARG, "shade: unknown uv_linear mode %d", (int)o->uv_linear);
    return ss_shade_check_normals_from(mesh, o, err);
}

void ss_shade_result_free(ss_shade_result *r)
{
    if (!r) return;
    free(r->face_start);
    free(r->face_verts);
    free(r->positions);
    free(r->limit_normals);
    free(r->subdiv_normals);
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        free(r->weight[a]);
        free(r->blended[a]);
    }
    free(r->sector_vertex);
    free(r->corner_sector);
    free(r->uvs);
    free(r->corner_uvs);
    free(r->face_parent);
    memset(r, 0, sizeof *r);
}
