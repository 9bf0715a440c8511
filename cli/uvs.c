/* Texture coordinates to a refiner's last level (see uvs.h). */
#include "uvs.h"
#include "cli.h"

#include <stdlib.h>
#include <string.h>

int ss_cli_level_uvs(const char *cmd, const ss_mesh *m, const ss_refiner *ref, ss_fvar_linear linear, int limit,
                     ss_cli_uvs *out)
{
    memset(out, 0, sizeof *out);
    if (!m->corner_uvs || !m->uvs) return SS_EXIT_OK;
    ss_fvar fv = { 0 };
    ss_error err = { 0 };
    ss_stencils *ls = NULL;
    double *uv = NULL;
    ss_result r = ss_fvar_build(&fv, ref, m->num_uvs, m->corner_uvs, linear, &err);
    if (r == SS_OK) r = ss_fvar_refine_data(&fv, 0, ref->levels, m->uvs, 2, &uv, &err);
    if (r == SS_OK && limit) r = ss_fvar_limit_stencils(&ls, &fv, ref, &err);
    if (r == SS_OK) {
        out->num = fv.level[ref->levels].num_values;
        if (ls) { /* the values moved to the limit */
            out->uvs = ss_alloc_array(2 * (size_t)out->num + 1, sizeof *out->uvs);
            if (!out->uvs) r = ss_error_set(&err, SS_ERR_NOMEM, "out of memory for limit texture coordinates");
            else ss_stencils_apply(ls, uv, 2, out->uvs, 2, 2, 1);
            free(uv);
        } else out->uvs = uv;
        out->corner = fv.level[ref->levels].corner_values;
        fv.level[ref->levels].corner_values = NULL;
    } else free(uv);
    ss_stencils_destroy(ls);
    ss_fvar_free(&fv);
    if (r != SS_OK) {
        ss_cli_uvs_free(out);
        return ss_cli_report(cmd, r, &err);
    }
    return SS_EXIT_OK;
}

void ss_cli_uvs_free(ss_cli_uvs *u)
{
    free(u->uvs);
    free(u->corner);
    memset(u, 0, sizeof *u);
}
