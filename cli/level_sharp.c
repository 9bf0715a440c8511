/* Level-L sharp edges of a shading result (see level_sharp.h). */
#include "level_sharp.h"
#include "subshade/refine.h"

#include <stdlib.h>
#include <string.h>

static int interior_sharp(const ss_topology *t, uint32_t e)
{
    return t->edge_sharpness && t->edge_sharpness[e] > 0 && t->edge_faces[2 * e] != SS_NONE &&
           t->edge_faces[2 * e + 1] != SS_NONE;
}

ss_result ss_cli_level_sharp_edges(ss_cli_level_sharp *ls, const ss_mesh *m, const ss_shade_result *r,
                                   int threads, ss_error *err)
{
    memset(ls, 0, sizeof *ls);
    if (!m->edge_sharpness && !m->vertex_sharpness) return SS_OK;
    ss_refiner rf = { 0 };
    ss_refine_options ro = { .scheme = r->scheme, .boundary = r->boundary, .levels = r->levels,
                             .threads = threads };
    ss_result res = ss_refiner_build(&rf, m, &ro, err);
    if (res != SS_OK) return res;
    const ss_topology *t = &rf.level[rf.levels];
    uint32_t nc = r->face_start[r->num_faces];
    if (t->num_faces != r->num_faces || t->num_vertices != r->num_vertices ||
        memcmp(t->face_verts, r->face_verts, (size_t)nc * sizeof *t->face_verts)) {
        ss_refiner_free(&rf);
        return ss_error_set(err, SS_ERR_ARG, "the refined sharp edges do not match the shaded level %d",
                            r->levels);
    }
    uint32_t n = 0;
    for (uint32_t e = 0; e < t->num_edges; e++) n += interior_sharp(t, e);
    ls->pairs = malloc(2 * (size_t)n * sizeof *ls->pairs + 1);
    ls->value = malloc((size_t)n * sizeof *ls->value + 1);
    if (!ls->pairs || !ls->value) {
        ss_refiner_free(&rf);
        ss_cli_level_sharp_free(ls);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for %u sharp edges of level %d", n, r->levels);
    }
    for (uint32_t e = 0; n && e < t->num_edges; e++)
        if (interior_sharp(t, e)) {
            ls->pairs[2 * ls->n] = t->edge_verts[2 * e];
            ls->pairs[2 * ls->n + 1] = t->edge_verts[2 * e + 1];
            ls->value[ls->n++] = t->edge_sharpness[e];
        }
    ss_refiner_free(&rf);
    return SS_OK;
}

void ss_cli_level_sharp_free(ss_cli_level_sharp *ls)
{
    free(ls->pairs);
    free(ls->value);
    memset(ls, 0, sizeof *ls);
}
