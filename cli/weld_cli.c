/* --weld and the split-at-seams warning (see weld_cli.h). */
#include "weld_cli.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ss_warn, and -1 when it dropped the line for want of memory (a report must not lose it). */
static int warn_or_fail(ss_warnings *w, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int warn_or_fail(ss_warnings *w, const char *fmt, ...)
{
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    size_t dropped = w ? w->dropped : 0;
    int full = w && w->count >= SS_MAX_WARNINGS;
    ss_warn(w, "%s", line);
    return w && !full && w->dropped > dropped ? -1 : 0;
}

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
    if (warn_or_fail(w, "--weld merged %u coincident vertices (within %g of the bounding box diagonal)", merged,
                     o->weld_tolerance))
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
    return ss_mesh_validate(m, v, w, err);
}

int ss_cli_warn_split(ss_warnings *w, const ss_mesh *m, const ss_topology *t)
{
    uint8_t *on = malloc((size_t)m->num_vertices + 1);
    if (!on) return -1;
    uint32_t n = 0;
    for (uint32_t v = 0; v < m->num_vertices; v++) n += on[v] = (t->vert_flags[v] & SS_VFLAG_BOUNDARY) != 0;
    uint32_t c = n ? ss_mesh_coincident(m, SS_CLI_WELD_DEFAULT, on) : 0;
    free(on);
    if (c == SS_NONE) return -1;
    if (c && warn_or_fail(w, "%u open-boundary vertices coincide with other boundary vertices: the mesh looks "
                             "split at seams: try --weld", c))
        return -1;
    return 0;
}
