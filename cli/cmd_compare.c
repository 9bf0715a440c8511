/* subshade compare: one sheet with a labelled cell per normal field (and p of
 * a sweep) and per picture mode, all drawn from one camera - the paper's
 * Figures 1, 4, 6 and 7 as one command. */
#include "render_cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAX_FIELDS 6
#define MAX_MODES  SS_RENDER_MODE_COUNT
#define MAX_SWEEP  16

static void usage(FILE *f)
{
    fprintf(f, "usage: subshade compare MESH -o SHEET.png [options]\n"
               "  --fields LIST        normal fields, from nL,nS,A1,A2,A3,A4 (default nL,nS,A3,A4)\n"
               "  --modes LIST         picture modes, from shaded,isophotes,reflection,weights,angle,ev\n"
               "                       (default shaded,reflection); one row per mode; ev is drawn\n"
               "                       once, for the first field (its marks do not depend on it)\n"
               "  --sweep p=P1,P2,...  one cell per p for each of A1..A4 (default: --p only)\n"
               "  --against FIELD      angle mode: the field compared with (default nL)\n"
               "  --columns N          cells per row (default: one row per mode)\n"
               "  --title TEXT         sheet title (default: the mesh name, scheme and levels); markup:\n"
               "                       _x or _{xy} subscript, ^x superscript, \\_ \\^ \\\\ the characters\n"
               "Cells are 512x512 unless --size is given.\n"
               "shading options (--normals is ignored; see --fields):\n%s"
               "picture options:\n%s",
            ss_render_cli_shade_help(), ss_render_cli_help);
}

/* Split a comma list into at most max words (in place); returns the count or -1. */
static int split(char *s, char **words, int max)
{
    int n = 0;
    for (char *p = s; ; ) {
        char *c = strchr(p, ',');
        if (c) *c = 0;
        if (!*p || n == max) return -1;
        words[n++] = p;
        if (!c) break;
        p = c + 1;
    }
    return n;
}

typedef struct variant { int field; int sweep; } variant; /* sweep: index into p list, -1 none */

int ss_cmd_compare(int argc, char **argv)
{
    const char *cmd = "compare", *in = NULL, *out = NULL, *title = NULL;
    char fields_s[128] = "nL,nS,A3,A4", modes_s[128] = "shaded,reflection", sweep_s[256] = "";
    ss_render_cli rc;
    ss_shade_cli sc;
    ss_render_cli_init(&rc);
    ss_shade_cli_init(&sc);
    int against = SS_SHADE_CLI_NL, status = SS_EXIT_OK;
    long columns = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        int k = ss_render_cli_parse(&rc, cmd, argc, argv, &i);
        if (k < 0) { status = SS_EXIT_USAGE; goto done; }
        if (k > 0) continue;
        k = ss_shade_cli_parse(&sc, cmd, argc, argv, &i);
        if (k < 0) { status = SS_EXIT_USAGE; goto done; }
        if (k > 0) continue;
        char *dst = NULL;
        size_t cap = 0;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            goto done;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!(out = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
        } else if (!strcmp(a, "--title")) {
            if (!(title = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
        } else if (!strcmp(a, "--fields")) {
            dst = fields_s; cap = sizeof fields_s;
        } else if (!strcmp(a, "--modes")) {
            dst = modes_s; cap = sizeof modes_s;
        } else if (!strcmp(a, "--sweep")) {
            dst = sweep_s; cap = sizeof sweep_s;
        } else if (!strcmp(a, "--columns")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
            if (ss_cli_parse_int(v, 1, 64, &columns)) {
                status = ss_cli_fail(cmd, "--columns must be 1..64 (got '%s')", v);
                goto done;
            }
        } else if (!strcmp(a, "--against")) {
            if ((status = ss_cli_against_option(cmd, argc, argv, &i, &against))) goto done;
        } else if (a[0] == '-' && a[1]) {
            status = ss_cli_fail(cmd, "unknown option '%s' (see 'subshade compare --help')", a);
            goto done;
        } else if (!in) {
            in = a;
        } else {
            status = ss_cli_fail(cmd, "more than one input mesh ('%s' and '%s')", in, a);
            goto done;
        }
        if (dst) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
            if (strlen(v) >= cap) { status = ss_cli_fail(cmd, "%s value is too long", a); goto done; }
            memcpy(dst, v, strlen(v) + 1);
        }
    }
    if (!in) { status = ss_cli_fail(cmd, "no input mesh given (see 'subshade compare --help')"); goto done; }
    if (!out) { status = ss_cli_fail(cmd, "no output file given: use -o SHEET.png"); goto done; }
    static const char *const exts[] = { ".png", NULL };
    if ((status = ss_cli_check_output(cmd, out, exts))) goto done;

    /* Lists. */
    char *words[MAX_SWEEP + 1];
    int fields[MAX_FIELDS], nfields = split(fields_s, words, MAX_FIELDS);
    if (nfields < 0) { status = ss_cli_fail(cmd, "--fields must be a comma list of nL,nS,A1,A2,A3,A4"); goto done; }
    for (int f = 0; f < nfields; f++)
        if ((fields[f] = ss_cli_field_parse(words[f])) < -2) {
            status = ss_cli_fail(cmd, "--fields: unknown field '%s' (choose nL, nS, A1, A2, A3, A4)", words[f]);
            goto done;
        }
    ss_render_mode modes[MAX_MODES];
    int nmodes = split(modes_s, words, MAX_MODES);
    if (nmodes < 0) { status = ss_cli_fail(cmd, "--modes must be a comma list of at most %d modes", MAX_MODES); goto done; }
    for (int m = 0; m < nmodes; m++) {
        ss_error e = { 0 };
        if (ss_render_mode_parse(words[m], &modes[m], &e) != SS_OK) {
            status = ss_cli_fail(cmd, "--modes: %s", e.message);
            goto done;
        }
    }
    double sweep[MAX_SWEEP];
    int nsweep = 0;
    if (sweep_s[0]) {
        if (strncmp(sweep_s, "p=", 2) || (nsweep = split(sweep_s + 2, words, MAX_SWEEP)) < 0) {
            status = ss_cli_fail(cmd, "--sweep must be p=P1,P2,... with at most %d values", MAX_SWEEP);
            goto done;
        }
        for (int s = 0; s < nsweep; s++)
            if (ss_cli_parse_double(words[s], 1e-6, 1e6, &sweep[s])) {
                status = ss_cli_fail(cmd, "--sweep: p must be a positive number (got '%s')", words[s]);
                goto done;
            }
    }

    /* the sheet's size is known now: refuse one too large before any cell is drawn */
    if (!rc.ro.width) { rc.ro.width = 512; rc.ro.height = 512; }
    uint32_t sheet_w = 0, sheet_h = 0, sheet_cells = 0;
    {
        uint32_t nv = 0;
        for (int f = 0; f < nfields; f++) nv += fields[f] < 0 || !nsweep ? 1u : (uint32_t)nsweep;
        ss_sheet_options so = { 0 };
        so.columns = columns ? (uint32_t)columns : nv;
        so.title = "title";
        ss_error e = { 0 };
        sheet_cells = nv;
        if (ss_sheet_size(rc.ro.width, rc.ro.height, nv * (uint32_t)nmodes, &so, &sheet_w, &sheet_h, &e) != SS_OK) {
            status = ss_cli_report(cmd, SS_ERR_LIMIT, &e);
            goto done;
        }
    }

    ss_mesh mesh = { 0 };
    ss_warnings warn = { 0 };
    ss_error err = { 0 };
    ss_shade_result res[MAX_SWEEP];
    memset(res, 0, sizeof res);
    ss_scene_build sb;
    memset(&sb, 0, sizeof sb);
    ss_image cells[MAX_FIELDS * MAX_SWEEP * MAX_MODES];
    char labels[MAX_FIELDS * MAX_SWEEP * MAX_MODES][96];
    const char *label_ptr[MAX_FIELDS * MAX_SWEEP * MAX_MODES];
    int ncells = 0, nruns = nsweep ? nsweep : 1;
    memset(cells, 0, sizeof cells);
    ss_image sheet = { 0 };

    ss_result r;
    if ((status = ss_cli_load_mesh(cmd, in, &sc.mesh, &mesh)) != SS_EXIT_OK) goto free_all;
    ss_render_cli_apply(&rc, &sc);
    if ((status = ss_shade_cli_finish(&sc, cmd, &mesh)) != SS_EXIT_OK) goto free_all;
    /* every sweep result is kept (positions, the fields drawn); every cell and the sheet too */
    int result_doubles = 3 + 3;
    for (int f = 0; f < nfields; f++) result_doubles += fields[f] >= 0 ? 4 : 3;
    uint64_t cell = (uint64_t)rc.ro.width * rc.ro.height;
    int approaches = 0;
    for (int f = 0; f < nfields; f++) approaches += fields[f] >= 0;
    ss_cli_estimate est = { .job = SS_JOB_SHADE, .approaches = approaches, .extra_results = nruns - 1,
                            .result_doubles = result_doubles, .image_pixels = cell, .samples = (int)rc.ro.samples,
                            .kept_pixels = (uint64_t)sheet_w * sheet_h + cell * (uint64_t)nmodes * sheet_cells };
    if ((status = ss_shade_cli_check_memory(&sc, cmd, &mesh, &est)) != SS_EXIT_OK) goto free_all;
    unsigned need = SS_FIELD_NL | ss_cli_field_bit(against);
    for (int f = 0; f < nfields; f++) need |= ss_cli_field_bit(fields[f]);
    sc.opts.fields = need;
    /* One shading run per p (n_L and n_S do not depend on p; they come from
     * the first run). */
    for (int s = 0; s < nruns; s++) {
        if (nsweep) sc.opts.p = sweep[s];
        r = ss_shade(&mesh, &sc.opts, &res[s], &warn, &err);
        if (s == 0) ss_cli_print_warnings(&warn);
        ss_warnings_free(&warn);
        if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    }
    if ((status = ss_render_cli_frame(&rc, cmd, &mesh, &res[0])) != SS_EXIT_OK) goto free_all;

    variant vars[MAX_FIELDS * MAX_SWEEP];
    int nvars = 0;
    for (int f = 0; f < nfields; f++) {
        if (fields[f] < 0 || !nsweep) vars[nvars++] = (variant){ fields[f], nsweep ? -1 : 0 };
        else for (int s = 0; s < nsweep; s++) vars[nvars++] = (variant){ fields[f], s };
    }
    ss_camera cam;
    r = ss_scene_build_make(&sb, &mesh, &res[0], fields[0], against, rc.wire, 0, &err);
    int any_ev = 0;
    for (int m = 0; m < nmodes; m++) any_ev |= modes[m] == SS_RENDER_EV;
    if (r == SS_OK && any_ev) {
        ss_scene_build_free(&sb);
        r = ss_scene_build_make(&sb, &mesh, &res[0], fields[0], against, rc.wire, 1, &err);
    }
    if (r == SS_OK) r = ss_camera_fit(&sb.scene, &rc.ro, &cam, &err); /* one camera for every cell */
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    rc.ro.camera = &cam;
    rc.ro.buffers = ss_render_buffers_new(); /* shared by every cell (NULL: per cell) */
    /* Angle cells share one colour-map range: the largest angle of any of them. */
    int any_angle = 0;
    for (int m = 0; m < nmodes; m++) any_angle |= modes[m] == SS_RENDER_ANGLE;
    if (any_angle && rc.ro.scalar_min == 0 && rc.ro.scalar_max == 0) {
        double hi = 0;
        for (int vi = 0; vi < nvars; vi++) {
            const ss_shade_result *rr = &res[vars[vi].sweep >= 0 ? vars[vi].sweep : 0];
            double h = ss_cli_angle_range(ss_cli_field_normals(rr, vars[vi].field),
                                          ss_cli_field_normals(rr, against),
                                          rr->corner_sector ? rr->num_sectors : rr->num_vertices);
            if (h > hi) hi = h;
        }
        rc.ro.scalar_max = hi;
    }
    /* Isophote cells share one band count too: the first cell's automatic one. */
    int any_iso = 0;
    uint32_t iso_stripes = 0;
    for (int m = 0; m < nmodes; m++) any_iso |= modes[m] == SS_RENDER_ISOPHOTES;
    if (any_iso && rc.ro.stripes == 0) {
        ss_render_options o = rc.ro;
        o.mode = SS_RENDER_ISOPHOTES;
        r = ss_scene_build_fields(&sb, &res[vars[0].sweep >= 0 ? vars[0].sweep : 0], vars[0].field, against, &err);
        if (r == SS_OK) r = ss_render_stripes(&sb.scene, &o, &iso_stripes, &err);
        if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    }
    uint32_t nm_saved = sb.scene.num_marks;
    for (int m = 0; m < nmodes && r == SS_OK; m++)
        for (int vi = 0; vi < nvars && r == SS_OK; vi++) {
            const variant *va = &vars[vi];
            const ss_shade_result *rr = &res[va->sweep >= 0 ? va->sweep : 0];
            if (modes[m] == SS_RENDER_EV && vi > 0) {
                /* the marks are the same for every field: one ev cell, the
                 * rest of its row left blank */
                r = ss_image_alloc(&cells[ncells], cells[ncells - 1].width, cells[ncells - 1].height, NULL, &err);
                label_ptr[ncells++] = "";
                continue;
            }
            r = ss_scene_build_fields(&sb, rr, va->field, against, &err);
            if (r != SS_OK) break;
            sb.scene.num_marks = modes[m] == SS_RENDER_EV ? nm_saved : 0;
            ss_render_options o = rc.ro;
            o.mode = modes[m];
            if (o.mode == SS_RENDER_ISOPHOTES && iso_stripes) o.stripes = iso_stripes;
            r = ss_render(&sb.scene, &o, &cells[ncells], &err);
            char *lab = labels[ncells];
            int len;
            if (va->field >= 0)
                len = snprintf(lab, 96, "%s, p = %g", ss_cli_field_label(va->field), rr->p);
            else
                len = snprintf(lab, 96, "%s", ss_cli_field_label(va->field));
            if (nmodes > 1 && len > 0 && len < 96)
                snprintf(lab + len, 96 - (size_t)len, " \xe2\x80\x94 %s", ss_render_mode_name(modes[m]));
            label_ptr[ncells] = lab;
            ncells++;
        }
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    char tbuf[512], esc[300];
    if (!title) {
        const char *base = strrchr(in, '/');
        ss_cli_escape_markup(base ? base + 1 : in, esc, sizeof esc);
        snprintf(tbuf, sizeof tbuf, "%s: %s, %d level%s", esc,
                 res[0].scheme == SS_SCHEME_LOOP ? "Loop" : "Catmull-Clark", res[0].levels,
                 res[0].levels == 1 ? "" : "s");
        title = tbuf;
    }
    ss_sheet_options so = { 0 };
    so.columns = columns ? (uint32_t)columns : (uint32_t)nvars;
    so.title = title;
    r = ss_sheet_compose(cells, label_ptr, (uint32_t)ncells, &so, &sheet, &err);
    if (r == SS_OK) r = ss_png_write(&sheet, out, &err);
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    printf("%s: %ux%u sheet, %d cell%s (%d field%s x %d mode%s)\n", out, sheet.width, sheet.height, ncells,
           ncells == 1 ? "" : "s", nvars, nvars == 1 ? "" : "s", nmodes, nmodes == 1 ? "" : "s");
    ss_shade_cli_report(&res[0], stdout);
free_all:
    ss_render_buffers_free(rc.ro.buffers);
    ss_image_free(&sheet);
    for (int c = 0; c < ncells; c++) ss_image_free(&cells[c]);
    ss_scene_build_free(&sb);
    for (int s = 0; s < MAX_SWEEP; s++) ss_shade_result_free(&res[s]);
    ss_mesh_free(&mesh);
done:
    ss_shade_cli_free(&sc);
    return status;
}
