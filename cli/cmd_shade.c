/* subshade shade: the shading pipeline (ss_shade) from the command line.
 * Writes limit positions with the chosen normal field; PLY also carries the
 * blend factor b^p, and --all-fields every field. */
#include "shade_opts.h"
#include "subshade/io.h"
#include "write_opts.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char usage_head[] =
    "usage: subshade shade MESH -o OUT.obj|OUT.ply|OUT.glb|OUT.gltf [options]\n"
    "Writes the limit positions of level L and one normal field (OBJ: v, vn, f i//i; PLY: x y z\n"
    "nx ny nz and a float 'weight' = b^p of the chosen approach, 0 for nL, 1 for nS; glTF:\n"
    "POSITION, NORMAL and the weight as _WEIGHT).\n"
    "  -o OUT                       output file, .obj, .ply, .glb or .gltf (written to a temporary\n"
    "                               name, then renamed)\n"
    "  --all-fields                 PLY and glTF: also every field, as properties nl_x nl_y nl_z (n_L),\n"
    "                               ns_x ns_y ns_z (n_S), and for k = 1..4 ak_x ak_y ak_z (n_B of Ak)\n"
    "                               and ak_weight (its b^p); glTF: VEC3 _NL, _NS, _AK, SCALAR\n"
    "                               _AK_WEIGHT; without --weights-level, A3 uses auto\n"
    "  --ascii                      PLY as text (default binary little endian)\n"
    "  --double                     PLY values as float64 (default float32)\n"
    "  --no-fsync                   do not wait for the data to reach the disk before renaming the\n"
    "                               finished file into place (faster; a crash may lose it)\n";

/* PLY property list for --all-fields: weight, then 3 + 3 + 4 * 4 entries. */
enum { MAX_PROPS = 1 + 3 + 3 + 4 * 4 };

static int add_props(ss_vertex_property *p, int n, const char *prefix, const double *xyz, const double *w)
{
    static char names[MAX_PROPS][16];
    static const char *const axes[3] = { "x", "y", "z" };
    for (int d = 0; d < 3 && xyz && n < MAX_PROPS; d++) {
        snprintf(names[n], sizeof names[n], "%s_%s", prefix, axes[d]);
        p[n].name = names[n];
        p[n].data = xyz + d;
        p[n].data_f32 = NULL;
        p[n].stride = 3;
        n++;
    }
    if (w && n < MAX_PROPS) {
        snprintf(names[n], sizeof names[n], "%s_weight", prefix);
        p[n].name = names[n];
        p[n].data = w;
        p[n].data_f32 = NULL;
        p[n].stride = 1;
        n++;
    }
    return n;
}

int ss_cmd_shade(int argc, char **argv)
{
    const char *cmd = "shade", *in = NULL, *out = NULL;
    int all_fields = 0;
    ss_write_options wopts = { 0 };
    ss_cli_write wcli = { &wopts, "weight" };
    ss_shade_cli sc;
    ss_shade_cli_init(&sc);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int k = ss_shade_cli_parse(&sc, cmd, argc, argv, &i);
        if (k < 0) return SS_EXIT_USAGE;
        if (k > 0) continue;
        if ((k = ss_cli_write_option(&wcli, cmd, argc, argv, &i)) != 0) {
            if (k < 0) return SS_EXIT_USAGE;
            continue;
        }
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage_head, stdout);
            fputs(ss_cli_write_shade_help, stdout);
            fputs(ss_shade_cli_help, stdout);
            return SS_EXIT_OK;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!(out = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
        } else if (!strcmp(a, "--all-fields")) {
            all_fields = 1;
        } else if (!strcmp(a, "--ascii")) {
            wopts.ascii = 1;
        } else if (!strcmp(a, "--double")) {
            wopts.double_precision = 1;
        } else if (!strcmp(a, "--no-fsync")) {
            wopts.no_fsync = 1;
        } else if (a[0] == '-' && a[1]) {
            return ss_cli_fail(cmd, "unknown option '%s' (see 'subshade shade --help')", a);
        } else if (!in) {
            in = a;
        } else {
            return ss_cli_fail(cmd, "more than one input mesh ('%s' and '%s')", in, a);
        }
    }
    if (!in) return ss_cli_fail(cmd, "no input mesh given (see 'subshade shade --help')");
    if (!out) return ss_cli_fail(cmd, "no output file given: use -o OUT.obj, OUT.ply, OUT.glb or OUT.gltf");
    static const char *const exts[] = { ".obj", ".ply", ".glb", ".gltf", NULL };
    if (ss_cli_check_output(cmd, out, exts)) return SS_EXIT_USAGE;
    int ply = strcasecmp(strrchr(out, '.'), ".obj") != 0; /* PLY or glTF: room for properties */
    if (all_fields && !ply)
        return ss_cli_fail(cmd, "--all-fields needs a .ply, .glb or .gltf output (OBJ holds one normal field)");

    ss_mesh mesh = { 0 };
    ss_warnings warn = { 0 };
    ss_error err = { 0 };
    ss_shade_result res = { 0 };
    double *constant = NULL;
    char *command_line = NULL;
    uint32_t *tables = NULL;
    int status = SS_EXIT_OK;
    ss_result r;
    if ((status = ss_cli_load_mesh(cmd, in, &sc.mesh, &mesh)) != SS_EXIT_OK) goto done;
    if ((status = ss_shade_cli_finish(&sc, cmd, &mesh)) != SS_EXIT_OK) goto done;
    ss_cli_estimate est = { .job = all_fields ? SS_JOB_SHADE_ALL : SS_JOB_SHADE, .writes_mesh = 1 };
    if ((status = ss_shade_cli_check_memory(&sc, cmd, &mesh, &est)) != SS_EXIT_OK) goto done;
    if (all_fields) {
        sc.opts.fields = SS_FIELD_ALL;
    }
    sc.opts.progress = ss_shade_cli_progress;
    sc.opts.progress_user = (void *)cmd;
    r = ss_shade(&mesh, &sc.opts, &res, &warn, &err);
    ss_shade_cli_progress_end();
    ss_cli_print_warnings(&warn);
    if (r != SS_OK) {
        status = ss_cli_report(cmd, r, &err);
        goto done;
    }

    ss_write_mesh wm = { 0 };
    wm.num_vertices = res.num_vertices;
    wm.positions = res.positions;
    wm.normals = ss_shade_cli_normals(&sc, &res);
    wm.num_faces = res.num_faces;
    wm.face_start = res.face_start;
    wm.face_verts = res.face_verts;
    wm.num_uvs = res.num_uvs; /* texture coordinates of level L (NULL without) */
    wm.uvs = res.uvs;
    wm.corner_uvs = res.corner_uvs;
    ss_vertex_property props[MAX_PROPS];
    int np = 0;
    const double *weight = ss_shade_cli_weight(&sc, &res);
    if (!weight) {
        /* nL is the blend with b^p = 0, nS with b^p = 1. */
        uint32_t n = res.corner_sector ? res.num_sectors : res.num_vertices; /* entries per field */
        constant = malloc(((size_t)n + 1) * sizeof *constant);
        if (!constant) {
            status = ss_cli_fail(cmd, "out of memory");
            goto done;
        }
        for (uint32_t v = 0; v < n; v++) constant[v] = sc.normals == SS_SHADE_CLI_NS;
        weight = constant;
    }
    props[np].name = wcli.weight_name;
    props[np].data = weight;
    props[np].data_f32 = NULL;
    props[np].stride = 1;
    np++;
    if (all_fields) {
        np = add_props(props, np, "nl", res.limit_normals, NULL);
        np = add_props(props, np, "ns", res.subdiv_normals, NULL);
        static const char *const pre[SS_NUM_APPROACHES] = { "a1", "a2", "a3", "a4" };
        for (int a = 0; a < SS_NUM_APPROACHES; a++) np = add_props(props, np, pre[a], res.blended[a], res.weight[a]);
    }
    if (res.corner_sector) { /* split normals: one per sector, and every field with them */
        wm.num_normals = res.num_sectors;
        wm.corner_normals = res.corner_sector;
    }
    if (ply && res.corner_sector) {
        wm.num_normal_properties = (size_t)np;
        wm.normal_properties = props;
    } else if (ply) {
        wm.num_properties = (size_t)np;
        wm.properties = props;
    }
    if (!(command_line = ss_cli_command_line())) {
        status = ss_cli_fail(cmd, "out of memory");
        goto done;
    }
    wopts.generator = SS_CLI_GENERATOR;
    wopts.command_line = command_line;
    if (ss_cli_write_tables(cmd, &wm, &mesh, res.face_parent, &tables)) { status = SS_EXIT_USAGE; goto done; }
    r = ss_write_mesh_file(out, &wm, &wopts, &err);
    if (r != SS_OK) {
        status = ss_cli_report(cmd, r, &err);
        goto done;
    }
    char pdesc[64];
    if (sc.p_file) snprintf(pdesc, sizeof pdesc, "p from %s", "the p-file");
    else snprintf(pdesc, sizeof pdesc, "p = %g", res.p);
    /* with --triangles the file holds triangles: say how many */
    uint32_t written = wopts.triangles ? res.face_start[res.num_faces] - 2 * res.num_faces : res.num_faces;
    printf("wrote %s: %u vertices, %u %s (%s, level %d, normals %s, %s, %u extraordinary vertices)\n", out,
           res.num_vertices, written, wopts.triangles ? "triangles" : "faces", ss_scheme_name(res.scheme), res.levels,
           ss_shade_cli_normals_name(sc.normals), pdesc, res.num_extraordinary);
    ss_shade_cli_report(&res, stdout);
done:
    free(constant);
    free(command_line);
    free(tables);
    ss_shade_result_free(&res);
    ss_shade_cli_free(&sc);
    ss_warnings_free(&warn);
    ss_mesh_free(&mesh);
    return status;
}
