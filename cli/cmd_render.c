/* subshade render: shade a mesh (cli/shade_opts.h) and draw one picture of
 * the chosen normal field. */
#include "render_cli.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

static void usage(FILE *f)
{
    fprintf(f, "usage: subshade render MESH -o OUT.png [options]\n"
               "  --mode shaded|isophotes|reflection|weights|angle|ev   (default shaded)\n"
               "  --against nL|nS|A1|A2|A3|A4  angle mode: the field compared with --normals\n"
               "                               (default nL)\n"
               "shading options:\n%s"
               "picture options:\n%s",
            ss_render_cli_shade_help(), ss_render_cli_help);
}

int ss_cmd_render(int argc, char **argv)
{
    const char *cmd = "render", *in = NULL, *out = NULL;
    ss_render_cli rc;
    ss_shade_cli sc;
    ss_render_cli_init(&rc);
    ss_shade_cli_init(&sc);
    int against = SS_SHADE_CLI_NL, status = SS_EXIT_OK;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        int k = ss_render_cli_parse(&rc, cmd, argc, argv, &i);
        if (k < 0) { status = SS_EXIT_USAGE; goto done; }
        if (k > 0) continue;
        k = ss_shade_cli_parse(&sc, cmd, argc, argv, &i);
        if (k < 0) { status = SS_EXIT_USAGE; goto done; }
        if (k > 0) continue;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            goto done;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!(out = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
        } else if (!strcmp(a, "--mode")) {
            ss_error err = { 0 };
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
            if (ss_render_mode_parse(v, &rc.ro.mode, &err) != SS_OK) {
                status = ss_cli_fail(cmd, "--mode: %s", err.message);
                goto done;
            }
        } else if (!strcmp(a, "--against")) {
            if ((status = ss_cli_against_option(cmd, argc, argv, &i, &against))) goto done;
        } else if (a[0] == '-' && a[1]) {
            status = ss_cli_fail(cmd, "unknown option '%s' (see 'subshade render --help')", a);
            goto done;
        } else if (!in) {
            in = a;
        } else {
            status = ss_cli_fail(cmd, "more than one input mesh ('%s' and '%s')", in, a);
            goto done;
        }
    }
    if (!in) { status = ss_cli_fail(cmd, "no input mesh given (see 'subshade render --help')"); goto done; }
    if (!out) { status = ss_cli_fail(cmd, "no output file given: use -o OUT.png"); goto done; }
    static const char *const exts[] = { ".png", NULL };
    if ((status = ss_cli_check_output(cmd, out, exts))) goto done;

    ss_mesh mesh = { 0 };
    ss_warnings warn = { 0 };
    ss_error err = { 0 };
    ss_shade_result res = { 0 };
    ss_scene_build sb;
    ss_image img = { 0 };
    memset(&sb, 0, sizeof sb);
    ss_result r;
    if ((status = ss_cli_load_mesh(cmd, in, &sc.mesh, &mesh)) != SS_EXIT_OK) goto free_all;
    ss_render_cli_apply(&rc, &sc);
    if ((status = ss_shade_cli_finish(&sc, cmd, &mesh)) != SS_EXIT_OK) goto free_all;
    ss_cli_estimate est = { .job = SS_JOB_SHADE, .samples = (int)rc.ro.samples,
                            .image_pixels = (rc.ro.width ? rc.ro.width : 1024u) *
                                            (uint64_t)(rc.ro.height ? rc.ro.height : 1024u) };
    if ((status = ss_shade_cli_check_memory(&sc, cmd, &mesh, &est)) != SS_EXIT_OK) goto free_all;
    int field = sc.normals;
    int field2 = rc.ro.mode == SS_RENDER_ANGLE ? against : -100;
    if (field2 >= -2) sc.opts.fields |= ss_cli_field_bit(field2);
    r = ss_shade(&mesh, &sc.opts, &res, &warn, &err);
    ss_cli_print_warnings(&warn);
    ss_warnings_free(&warn);
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    if ((status = ss_render_cli_frame(&rc, cmd, &mesh, &res)) != SS_EXIT_OK) goto free_all;
    r = ss_scene_build_make(&sb, &mesh, &res, field, field2, rc.wire, rc.ro.mode == SS_RENDER_EV, &err);
    if (r == SS_OK) r = ss_render(&sb.scene, &rc.ro, &img, &err);
    if (r == SS_OK) r = ss_png_write(&img, out, &err);
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    printf("%s: %ux%u, %s of %s (%s, %d level%s)\n", out, img.width, img.height,
           ss_render_mode_name(rc.ro.mode), ss_shade_cli_normals_name(field), ss_scheme_name(res.scheme),
           res.levels, res.levels == 1 ? "" : "s");
free_all:
    ss_image_free(&img);
    ss_scene_build_free(&sb);
    ss_shade_result_free(&res);
    ss_mesh_free(&mesh);
done:
    ss_shade_cli_free(&sc);
    return status;
}
