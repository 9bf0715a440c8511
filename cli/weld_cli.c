/* --weld and the split-at-seams warning (see weld_cli.h). */
#include "weld_cli.h"

#include <stdlib.h>
#include <string.h>

int ss_cli_weld_option(const char *cmd, int argc, char **argv, int *i, ss_cli_mesh_options *o)
{
    if (strcmp(argv[*i], "--weld")) return 0;
    o->weld = 1;
    o->weld_tolerance = SS_CLI_WELD_DEFAULT;
    double t;
    if (*i + 1 < argc && !ss_cli_parse_double(argv[*i + 1], -1e300, 1e300, &t)) {
        if (!(t >= 0 && t <= 1))
            return ss_cli_fail(cmd, "--weld tolerance must be from 0 to 1 (a share of the bounding box diagonal; "
                                    "got '%s')", argv[*i + 1]), -1;
        o->weld_tolerance = t;
        ++*i;
    }
    return 1;
}

ss_result ss_cli_weld(ss_mesh *m, const ss_cli_mesh_options *o, const ss_validate_options *v, ss_warnings *w,
                      ss_error *err)
{
    if (!o || !o->weld) return SS_OK;
    uint32_t merged = 0;
    ss_result r = ss_mesh_weld(m, o->weld_tolerance, &merged, err);
    if (r != SS_OK || !merged) return r;
    ss_warn(w, "--weld merged %u coincident vertices (within %g of the bounding box diagonal)", merged,
            o->weld_tolerance);
    return ss_mesh_validate(m, v, w, err);
}

void ss_cli_warn_split(ss_warnings *w, const ss_mesh *m, const ss_topology *t)
{
    uint8_t *on = malloc((size_t)m->num_vertices + 1);
    if (!on) return;
    uint32_t n = 0;
    for (uint32_t v = 0; v < m->num_vertices; v++) n += on[v] = (t->vert_flags[v] & SS_VFLAG_BOUNDARY) != 0;
    uint32_t c = n ? ss_mesh_coincident(m, SS_CLI_WELD_DEFAULT, on) : 0;
    free(on);
    if (c && c != SS_NONE)
        ss_warn(w, "%u open-boundary vertices coincide with other boundary vertices: the mesh looks split at "
                   "seams: try --weld", c);
}
