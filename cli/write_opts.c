/* Output options of the commands that write meshes (see write_opts.h). */
#include "write_opts.h"

#include <stdlib.h>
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

int ss_cli_has_tables(const ss_mesh *m)
{
    return m->face_material || m->face_group || m->face_object || m->material_library;
}

int ss_cli_write_tables(const char *cmd, ss_write_mesh *w, const ss_mesh *m, const uint32_t *parent, uint32_t **owned)
{
    *owned = NULL;
    if (!ss_cli_has_tables(m)) return 0;
    const uint32_t *src[3] = { m->face_material, m->face_group, m->face_object };
    uint32_t *a = malloc(3 * ((size_t)w->num_faces + 1) * sizeof *a);
    if (!a) {
        ss_cli_fail(cmd, "out of memory for the materials of %u faces", w->num_faces);
        return -1;
    }
    const uint32_t *dst[3] = { NULL, NULL, NULL };
    for (int k = 0; k < 3; k++) {
        if (!src[k]) continue;
        uint32_t *d = a + (size_t)k * ((size_t)w->num_faces + 1);
        for (uint32_t f = 0; f < w->num_faces; f++) d[f] = src[k][parent ? parent[f] : f];
        dst[k] = d;
    }
    w->material_library = m->material_library;
    w->num_materials = m->num_materials, w->material_names = (const char *const *)m->material_names;
    w->face_material = dst[0];
    w->num_groups = m->num_groups, w->group_names = (const char *const *)m->group_names;
    w->face_group = dst[1];
    w->num_objects = m->num_objects, w->object_names = (const char *const *)m->object_names;
    w->face_object = dst[2];
    *owned = a;
    return 0;
}
