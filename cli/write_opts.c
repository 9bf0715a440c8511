/* Output options of the commands that write meshes (see write_opts.h). */
#include "write_opts.h"

#include <string.h>

const char ss_cli_write_help[] =
    "  --precision N               significant digits of OBJ and ascii PLY numbers, 1..17 (default\n"
    "                              17 for OBJ, which reads back exactly; 9 float / 17 double for PLY)\n"
    "  --triangles                 write triangles: a quad cut along its shorter diagonal, larger\n"
    "                              polygons as fans from their first corner\n";
const char ss_cli_write_shade_help[] =
    "  --precision N                significant digits of OBJ and ascii PLY numbers, 1..17 (default\n"
    "                               17 for OBJ, which reads back exactly; 9 float / 17 double for PLY)\n"
    "  --triangles                  write triangles: a quad cut along its shorter diagonal, larger\n"
    "                               polygons as fans from their first corner\n"
    "  --weight-name NAME           PLY name of the b^p property (default weight; 'quality' is the\n"
    "                               per-vertex scalar MeshLab reads)\n";

int ss_cli_write_option(ss_cli_write *w, const char *cmd, int argc, char **argv, int *i)
{
    const char *a = argv[*i], *v;
    if (!strcmp(a, "--precision")) {
        long n;
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (ss_cli_parse_int(v, 1, 17, &n)) {
            ss_cli_fail(cmd, "--precision must be a whole number from 1 to 17 (got '%s')", v);
            return -1;
        }
        w->opts->precision = (int)n;
        return 1;
    }
    if (!strcmp(a, "--triangles")) {
        w->opts->triangles = 1;
        return 1;
    }
    if (w->weight_name && !strcmp(a, "--weight-name")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        int ok = *v && strlen(v) <= 64;
        for (const char *c = v; *c && ok; c++)
            ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_';
        if (!ok) {
            ss_cli_fail(cmd, "--weight-name must be letters, digits and '_' (got '%s')", v);
            return -1;
        }
        w->weight_name = v;
        return 1;
    }
    return 0;
}
