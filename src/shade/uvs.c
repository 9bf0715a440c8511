/* Texture coordinates through ss_shade: the control mesh's UVs refined to
 * level L by OpenSubdiv's face-varying rules (refine.h), face-varying in
 * ss_shade_result as in ss_mesh. */
#include "shade_internal.h"

#include <stdlib.h>
#include <string.h>

ss_result ss_shade_uvs(const ss_refiner *r, const ss_mesh *mesh, ss_fvar_linear linear, ss_shade_result *out,
                       ss_error *err)
{
    if (!mesh->corner_uvs || !mesh->uvs) return SS_OK;
    ss_fvar fv = { 0 };
    ss_result res = ss_fvar_build(&fv, r, mesh->num_uvs, mesh->corner_uvs, linear, err);
    if (res == SS_OK) res = ss_fvar_refine_data(&fv, 0, r->levels, mesh->uvs, 2, &out->uvs, err);
    if (res == SS_OK) { /* the last level's corner values move into the result */
        out->num_uvs = fv.level[r->levels].num_values;
        out->corner_uvs = fv.level[r->levels].corner_values;
        fv.level[r->levels].corner_values = NULL;
    }
    ss_fvar_free(&fv);
    return res;
}
