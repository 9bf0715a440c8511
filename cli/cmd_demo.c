/* subshade demo: the README's main job.  Shades the built-in default mesh
 * (extraordinary vertices of valence 3, 5 and 6 and a triangle-ringed pole),
 * writes its level-3 limit mesh with the blended normals n_B (A4, p = 1) as
 * OBJ, and draws the paper's comparison - n_L, n_S, A3, A4, shaded and with
 * reflection lines - as one sheet. */
#include "render_cli.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char usage_text[] =
    "usage: subshade demo --out DIR [--size WxH] [--threads N]\n"
    "  writes DIR/default-limit-L3.obj (limit positions, n_B normals of A4 with p = 1)\n"
    "  and DIR/demo-sheet.png (n_L, n_S, A3, A4; shaded and reflection lines)\n";

int ss_cmd_demo(int argc, char **argv)
{
    const char *cmd = "demo", *dir = NULL;
    ss_render_cli rc;
    ss_render_cli_init(&rc);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        long n;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage_text, stdout);
            return SS_EXIT_OK;
        } else if (!strcmp(a, "--out") || !strcmp(a, "-o")) {
            if (!(dir = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
        } else if (!strcmp(a, "--threads")) {
            const char *v = ss_cli_value(cmd, argc, argv, &i);
            if (!v) return SS_EXIT_USAGE;
            if (ss_cli_parse_int(v, 1, 64, &n)) return ss_cli_fail(cmd, "--threads must be 1..64 (got '%s')", v);
            rc.threads = n;
        } else {
            int k = ss_render_cli_parse(&rc, cmd, argc, argv, &i);
            if (k < 0) return SS_EXIT_USAGE;
            if (k == 0) return ss_cli_fail(cmd, "unknown argument '%s' (see 'subshade demo --help')", a);
        }
    }
    if (!dir) return ss_cli_fail(cmd, "no output directory given: use --out DIR");
    /* as mkdir -p: every missing parent too */
    char path[4096];
    if (strlen(dir) >= sizeof path) return ss_cli_fail(cmd, "output directory name is too long");
    memcpy(path, dir, strlen(dir) + 1);
    for (char *s = path + 1;; s++) {
        int last = *s == 0;
        if (*s != '/' && !last) continue;
        *s = 0;
        if (mkdir(path, 0777) != 0 && errno != EEXIST)
            return ss_cli_fail(cmd, "cannot create directory '%s': %s", path, strerror(errno));
        if (last) break;
        *s = '/';
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return ss_cli_fail(cmd, "'%s' is not a directory", dir);

    ss_mesh mesh = { 0 };
    ss_error err = { 0 };
    ss_warnings warn = { 0 };
    ss_shade_result res = { 0 };
    ss_scene_build sb;
    memset(&sb, 0, sizeof sb);
    enum { NF = 4, NM = 2 };
    static const int fields[NF] = { SS_SHADE_CLI_NL, SS_SHADE_CLI_NS, SS_APPROACH_A3, SS_APPROACH_A4 };
    static const ss_render_mode modes[NM] = { SS_RENDER_SHADED, SS_RENDER_REFLECTION };
    ss_image cells[NF * NM], sheet = { 0 };
    char labels[NF * NM][64];
    const char *lp[NF * NM];
    memset(cells, 0, sizeof cells);
    int status = SS_EXIT_OK, nc = 0;
    char obj[4096], png[4096];
    snprintf(obj, sizeof obj, "%s/default-limit-L3.obj", dir);
    snprintf(png, sizeof png, "%s/demo-sheet.png", dir);

    ss_result r = ss_default_mesh(&mesh, &err);
    if (r == SS_OK) r = ss_mesh_validate(&mesh, NULL, &warn, &err);
    ss_shade_options so = { 0 };
    so.levels = 3;
    so.fields = SS_FIELD_NL | SS_FIELD_NS | SS_FIELD_A3 | SS_FIELD_A4;
    so.a3_level_fallback = 1; /* A3 needs its EVs separated */
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    so.threads = rc.threads ? (int)rc.threads : (cpus > 0 && cpus <= 64 ? (int)cpus : 1);
    if (rc.threads) rc.ro.threads = (uint32_t)rc.threads;
    if (r == SS_OK) r = ss_shade(&mesh, &so, &res, &warn, &err);
    ss_cli_print_warnings(&warn);
    ss_warnings_free(&warn);
    if (r == SS_OK) {
        ss_write_mesh wm = { 0 };
        wm.num_vertices = res.num_vertices;
        wm.positions = res.positions;
        wm.normals = res.blended[SS_APPROACH_A4];
        wm.num_faces = res.num_faces;
        wm.face_start = res.face_start;
        wm.face_verts = res.face_verts;
        r = ss_write_obj(obj, &wm, NULL, &err);
    }
    ss_camera cam;
    if (r == SS_OK) r = ss_scene_build_make(&sb, &mesh, &res, fields[0], -100, rc.wire, 0, &err);
    if (!rc.ro.width) { rc.ro.width = 560; rc.ro.height = 560; }
    if (!rc.ro.view_given) { rc.ro.view_given = 1; rc.ro.view_az_deg = 35; rc.ro.view_el_deg = 25; }
    if (r == SS_OK) r = ss_camera_fit(&sb.scene, &rc.ro, &cam, &err);
    rc.ro.camera = &cam;
    rc.ro.buffers = ss_render_buffers_new(); /* shared by every cell (NULL: per cell) */
    for (int m = 0; m < NM && r == SS_OK; m++)
        for (int f = 0; f < NF && r == SS_OK; f++) {
            r = ss_scene_build_fields(&sb, &res, fields[f], -100, &err);
            ss_render_options o = rc.ro;
            o.mode = modes[m];
            if (r == SS_OK) r = ss_render(&sb.scene, &o, &cells[nc], &err);
            if (fields[f] >= 0)
                snprintf(labels[nc], sizeof labels[nc], "%s, p = 1 \xe2\x80\x94 %s", ss_cli_field_label(fields[f]),
                         ss_render_mode_name(modes[m]));
            else
                snprintf(labels[nc], sizeof labels[nc], "%s \xe2\x80\x94 %s", ss_cli_field_label(fields[f]),
                         ss_render_mode_name(modes[m]));
            lp[nc] = labels[nc];
            nc++;
        }
    if (r == SS_OK) {
        ss_sheet_options sho = { 0 };
        sho.columns = NF;
        sho.title = "Built-in default mesh: Catmull-Clark, 3 levels (EVs of valence 3, 5, 6 and a triangle-ringed pole)";
        r = ss_sheet_compose(cells, lp, (uint32_t)nc, &sho, &sheet, &err);
    }
    if (r == SS_OK) r = ss_png_write(&sheet, png, &err);
    if (r != SS_OK) status = ss_cli_report(cmd, r, &err);
    else printf("wrote %s (level-3 limit mesh, %u vertices, %u faces, n_B normals of A4)\n"
                "wrote %s (%ux%u comparison sheet)\n", obj, res.num_vertices, res.num_faces, png,
                sheet.width, sheet.height);
    ss_render_buffers_free(rc.ro.buffers);
    ss_image_free(&sheet);
    for (int c = 0; c < nc; c++) ss_image_free(&cells[c]);
    ss_scene_build_free(&sb);
    ss_shade_result_free(&res);
    ss_mesh_free(&mesh);
    return status;
}
