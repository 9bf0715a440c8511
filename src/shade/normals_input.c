/* Authored normals as n_S's start (see normals_input.h). */
#include "normals_input.h"
#include "shade_internal.h"

#include <stdlib.h>
#include <string.h>

ss_result ss_shade_check_normals_from(const ss_mesh *m, const ss_shade_options *o, ss_error *err)
{
    if ((unsigned)o->normals_from > SS_NORMALS_FROM_INPUT)
        return ss_error_set(err, SS_ERR_ARG, "shade: unknown normals source %d", (int)o->normals_from);
    if (o->normals_from != SS_NORMALS_FROM_INPUT) return SS_OK;
    if (!m->corner_normals || !m->normals)
        return ss_error_set(err, SS_ERR_ARG, "shade: normals from the input asked for, but %s has none",
                            m->source_name ? m->source_name : "the mesh");
    if (o->normals_level != 0)
        return ss_error_set(err, SS_ERR_ARG, "shade: normals from the input start at level 0: the normals level "
                                             "must be 0 (got %d)", o->normals_level);
    return SS_OK;
}

int ss_shade_input_normals(const ss_mesh *m, const ss_shade_options *o, double *an)
{
    if (o->normals_from != SS_NORMALS_FROM_INPUT) return 0;
    uint32_t nv = m->num_vertices, nc = m->face_start[m->num_faces];
    double *sum = calloc(3 * (size_t)nv + 1, sizeof *sum);
    if (!sum) return -1;
    for (uint32_t c = 0; c < nc; c++) {
        double u[3], *s = sum + 3 * (size_t)m->face_verts[c];
        memcpy(u, m->normals + 3 * (size_t)m->corner_normals[c], sizeof u);
        if (ss_shade_normalize3(u)) s[0] += u[0], s[1] += u[1], s[2] += u[2];
    }
    for (uint32_t v = 0; v < nv; v++)
        if (ss_shade_normalize3(sum + 3 * (size_t)v)) memcpy(an + 3 * (size_t)v, sum + 3 * (size_t)v, 3 * sizeof *sum);
    free(sum);
    return 0;
}
