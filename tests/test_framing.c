/* tests/test_framing.c - cameras and picture options of issue 26: up axes,
 * named views, targets and --focus-vertex, shininess and the automatic
 * isophote count, through ss_camera_fit / ss_render and the commands. */
#include "check.h"
#include "cli_run.h"

#include <subshade.h>

#include <stdint.h>
#include <unistd.h>

#define PI 3.14159265358979323846

static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Unit sphere as a latitude-longitude quad mesh with exact normals. */
typedef struct sphere {
    uint32_t nv, nf;
    double *pos;
    uint32_t *fs, *fv;
} sphere;

static int make_sphere(sphere *s, int nlat, int nlon)
{
    s->nv = (uint32_t)((nlat + 1) * nlon);
    s->nf = (uint32_t)(nlat * nlon);
    s->pos = malloc(sizeof *s->pos * 3 * s->nv);
    s->fs = malloc(sizeof *s->fs * (s->nf + 1));
    s->fv = malloc(sizeof *s->fv * 4 * s->nf);
    if (!s->pos || !s->fs || !s->fv) return -1;
    for (int i = 0; i <= nlat; i++)
        for (int j = 0; j < nlon; j++) {
            double t = PI * i / nlat, p = 2 * PI * j / nlon;
            double *q = s->pos + 3 * (size_t)(i * nlon + j);
            q[0] = sin(t) * sin(p);
            q[1] = cos(t);
            q[2] = sin(t) * cos(p);
        }
    uint32_t c = 0;
    for (int i = 0; i < nlat; i++)
        for (int j = 0; j < nlon; j++) {
            int j1 = (j + 1) % nlon;
            s->fs[i * nlon + j] = c;
            s->fv[c++] = (uint32_t)(i * nlon + j);
            s->fv[c++] = (uint32_t)((i + 1) * nlon + j);
            s->fv[c++] = (uint32_t)((i + 1) * nlon + j1);
            s->fv[c++] = (uint32_t)(i * nlon + j1);
        }
    s->fs[s->nf] = c;
    return 0;
}

static ss_scene scene_of(const sphere *s)
{
    ss_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.num_vertices = s->nv;
    sc.positions = s->pos;
    sc.num_faces = s->nf;
    sc.face_start = s->fs;
    sc.face_verts = s->fv;
    sc.normals = s->pos; /* unit sphere: the normal is the position */
    return sc;
}

static void sphere_free(sphere *s)
{
    free(s->pos);
    free(s->fs);
    free(s->fv);
}

/* Every up axis: the camera basis is orthonormal and right-handed; for the
 * side views (front, back, left, right) the up axis is the screen's up;
 * top looks down the up axis, bottom up it; Z-up's front view is Blender's
 * (looking along +Y, X to the right). */
SS_TEST(up_axes_and_named_views_give_the_documented_basis)
{
    static const double pts[6] = { -1, -2, -3, 1, 2, 3 };
    ss_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.num_vertices = 2;
    sc.positions = pts;
    static const char *const views[] = { "front", "back", "left", "right", "top", "bottom" };
    for (int a = 0; a < SS_UP_AXIS_COUNT; a++) {
        double m[3][3];
        ss_up_frame((ss_up_axis)a, m);
        ss_up_axis parsed;
        CHECK(ss_up_axis_parse(ss_up_axis_name((ss_up_axis)a), &parsed, NULL) == SS_OK && (int)parsed == a,
              "axis %d does not parse back from its name", a);
        for (int v = 0; v < 6; v++) {
            ss_render_options o = { 0 };
            o.up_axis = (ss_up_axis)a;
            o.view_given = 1;
            ss_error err = { 0 };
            CHECK(ss_view_named(views[v], &o.view_az_deg, &o.view_el_deg, &err) == SS_OK, "%s", err.message);
            ss_camera cam;
            CHECK(ss_camera_fit(&sc, &o, &cam, &err) == SS_OK, "%s", err.message);
            double x[3] = { cam.right[1] * cam.up[2] - cam.right[2] * cam.up[1],
                            cam.right[2] * cam.up[0] - cam.right[0] * cam.up[2],
                            cam.right[0] * cam.up[1] - cam.right[1] * cam.up[0] };
            CHECK(fabs(dot(cam.right, cam.right) - 1) < 1e-12 && fabs(dot(cam.up, cam.up) - 1) < 1e-12 &&
                  fabs(dot(cam.right, cam.up)) < 1e-12 && fabs(dot(x, cam.back) - 1) < 1e-12,
                  "up %s, view %s: the basis is not orthonormal and right-handed", ss_up_axis_name((ss_up_axis)a),
                  views[v]);
            double u = dot(cam.up, m[1]), b = dot(cam.back, m[1]);
            if (v < 4)
                CHECK(fabs(u - 1) < 1e-12, "up %s, view %s: the up axis is not the screen's up (%g)",
                      ss_up_axis_name((ss_up_axis)a), views[v], u);
            else
                CHECK(fabs(b - (v == 4 ? 1 : -1)) < 1e-12, "up %s, view %s: back . up axis = %g",
                      ss_up_axis_name((ss_up_axis)a), views[v], b);
            if (v == 0) CHECK(fabs(dot(cam.back, m[2]) - 1) < 1e-12, "front does not look along -front");
        }
    }
    ss_render_options o = { 0 };
    o.up_axis = SS_UP_Z;
    o.view_given = 1;
    ss_camera cam;
    CHECK(ss_camera_fit(&sc, &o, &cam, NULL) == SS_OK, "fit");
    CHECK(fabs(cam.back[1] + 1) < 1e-12 && fabs(cam.right[0] - 1) < 1e-12 && fabs(cam.up[2] - 1) < 1e-12,
          "Z up, front: back %g,%g,%g right %g,%g,%g", cam.back[0], cam.back[1], cam.back[2], cam.right[0],
          cam.right[1], cam.right[2]);
    ss_up_axis ax;
    ss_error err = { 0 };
    CHECK(ss_up_axis_parse("+z", &ax, NULL) == SS_OK && ax == SS_UP_Z, "+z");
    CHECK(ss_up_axis_parse("w", &ax, &err) == SS_ERR_ARG && strstr(err.message, "'w'"), "w: %s", err.message);
    double az, el;
    CHECK(ss_view_named("sideways", &az, &el, &err) == SS_ERR_ARG && strstr(err.message, "sideways"),
          "sideways: %s", err.message);
}

/* A target puts its point at the image centre, and its sphere fills 92% of
 * the smaller side at zoom 1 (orthographic: the point target + R right maps
 * to s = 0.92; perspective: the eye is R / sin(fov / 2) away), and an
 * orthographic eye stays behind the whole scene. */
SS_TEST(target_frames_its_sphere)
{
    sphere s = { 0 };
    CHECK(make_sphere(&s, 16, 32) == 0, "out of memory");
    ss_scene sc = scene_of(&s);
    for (int ortho = 0; ortho <= 1; ortho++) {
        ss_render_options o = { 0 };
        o.ortho = ortho;
        o.target_given = 1;
        o.target[0] = 0.8; o.target[1] = 0.1; o.target[2] = 0.5;
        o.target_radius = 0.05;
        o.zoom = 1;
        ss_camera cam;
        ss_error err = { 0 };
        CHECK(ss_camera_fit(&sc, &o, &cam, &err) == SS_OK, "%s", err.message);
        double d[3], e[3];
        for (int i = 0; i < 3; i++) d[i] = o.target[i] - cam.eye[i];
        CHECK(fabs(dot(d, cam.right)) < 1e-12 && fabs(dot(d, cam.up)) < 1e-12, "target off centre");
        if (ortho) {
            for (int i = 0; i < 3; i++) e[i] = o.target[i] + 0.05 * cam.right[i];
            for (int i = 0; i < 3; i++) e[i] -= cam.eye[i];
            CHECK(fabs(cam.scale * dot(e, cam.right) - 0.92) < 1e-9, "ortho edge at %g", cam.scale * dot(e, cam.right));
            for (uint32_t v = 0; v < s.nv; v++) {
                double q[3];
                for (int i = 0; i < 3; i++) q[i] = s.pos[3 * v + i] - cam.eye[i];
                CHECK(-dot(q, cam.back) > 0, "vertex %u behind the orthographic eye", v);
                if (-dot(q, cam.back) <= 0) break;
            }
        } else {
            double dist = sqrt(dot(d, d));
            CHECK(fabs(dist - 0.05 / sin(15 * PI / 180)) < 1e-12, "eye %g from the target", dist);
            CHECK(fabs(cam.scale - 0.92 / tan(15 * PI / 180)) < 1e-12, "scale %g", cam.scale);
        }
    }
    ss_render_options o = { 0 };
    o.target_given = 1;
    o.target_radius = -1;
    ss_camera cam;
    ss_error err = { 0 };
    CHECK(ss_camera_fit(&sc, &o, &cam, &err) == SS_ERR_ARG && strstr(err.message, "radius"), "%s", err.message);
    sphere_free(&s);
}

/* The highlight's energy: the sum of green levels above those of image
 * base (drawn with so high an exponent that its highlight is a point). */
static double highlight(const ss_image *im, const ss_image *base)
{
    double e = 0;
    for (size_t i = 0; i < (size_t)im->width * im->height; i++) e += im->rgb[3 * i + 1] - base->rgb[3 * i + 1];
    return e;
}

/* Shininess 48 is the default; a larger exponent gives a smaller highlight. */
SS_TEST(shininess_sets_the_highlight_exponent)
{
    sphere s = { 0 };
    CHECK(make_sphere(&s, 48, 96) == 0, "out of memory");
    ss_scene sc = scene_of(&s);
    ss_image im[4] = { { 0 } };
    static const double shin[4] = { 0, 48, 400, 10000 };
    for (int k = 0; k < 4; k++) {
        ss_render_options o = { 0 };
        o.width = o.height = 200;
        o.shininess = shin[k];
        ss_error err = { 0 };
        CHECK(ss_render(&sc, &o, &im[k], &err) == SS_OK, "%s", err.message);
    }
    if (im[0].rgb && im[1].rgb && im[2].rgb && im[3].rgb) {
        CHECK(!memcmp(im[0].rgb, im[1].rgb, 3 * 200 * 200), "shininess 48 differs from the default");
        /* a Blinn-Phong lobe's integral falls as 1 / (exponent + 1) */
        double h48 = highlight(&im[1], &im[3]), h400 = highlight(&im[2], &im[3]);
        CHECK(h400 > 0 && h48 > 3 * h400, "highlight energy %g at 48, %g at 400", h48, h400);
    }
    ss_render_options o = { 0 };
    o.shininess = 0.5;
    ss_image bad = { 0 };
    ss_error err = { 0 };
    CHECK(ss_render(&sc, &o, &bad, &err) == SS_ERR_ARG && strstr(err.message, "shininess"), "%s", err.message);
    for (int k = 0; k < 4; k++) ss_image_free(&im[k]);
    sphere_free(&s);
}

/* The automatic isophote count: round(12 / range) of (n.l + 1) / 2 seen.
 * An orthographic unit sphere seen along -z with light l shows normals with
 * n.z >= 0, so n.l spans [-sin(angle(l, z)), 1]: the count is that closed
 * form within one (samples near the silhouette).  A close-up of the pole
 * facing the light sees a narrow range and gets many more bands; an explicit
 * count is kept. */
SS_TEST(automatic_isophotes_follow_the_visible_range_of_nl)
{
    CHECK(ss_render_auto_stripes(0, 1) == 12 && ss_render_auto_stripes(0.25, 0.75) == 24 &&
          ss_render_auto_stripes(0.5, 0.5) == SS_RENDER_MAX_STRIPES && ss_render_auto_stripes(0, 100) == 1,
          "auto stripes closed form");
    sphere s = { 0 };
    CHECK(make_sphere(&s, 64, 128) == 0, "out of memory");
    ss_scene sc = scene_of(&s);
    ss_render_options o = { 0 };
    o.width = o.height = 300;
    o.ortho = 1;
    o.view_given = 1; /* az 0, el 0: along -z */
    o.mode = SS_RENDER_ISOPHOTES;
    o.light_dir[0] = 0.4; o.light_dir[2] = 1;
    double sin_a = 0.4 / sqrt(1.16), range = (1 - (-sin_a)) / 2;
    uint32_t n = 0;
    ss_error err = { 0 };
    CHECK(ss_render_stripes(&sc, &o, &n, &err) == SS_OK, "%s", err.message);
    double want = 12 / range;
    CHECK(fabs(n - want) <= 1, "sphere: %u stripes, the visible range implies %.2f", n, want);
    /* the same count drawn explicitly gives the same picture */
    ss_image a = { 0 }, b = { 0 };
    CHECK(ss_render(&sc, &o, &a, &err) == SS_OK, "%s", err.message);
    ss_render_options e = o;
    e.stripes = n;
    CHECK(ss_render(&sc, &e, &b, &err) == SS_OK, "%s", err.message);
    if (a.rgb && b.rgb) {
        long diff = 0;
        for (size_t i = 0; i < 3 * (size_t)300 * 300; i++) diff += abs((int)a.rgb[i] - (int)b.rgb[i]) > 2;
        CHECK(diff < 300, "auto and explicit %u stripes differ in %ld channel values", n, diff);
    }
    ss_image_free(&a);
    ss_image_free(&b);
    /* close-up of the point facing the light */
    double l = sqrt(1.16);
    o.target_given = 1;
    o.target[0] = 0.4 / l; o.target[2] = 1 / l;
    o.target_radius = 0.1;
    CHECK(ss_render_stripes(&sc, &o, &n, &err) == SS_OK, "%s", err.message);
    CHECK(n > 200, "close-up of the pole: %u stripes", n);
    o.stripes = 16;
    CHECK(ss_render_stripes(&sc, &o, &n, &err) == SS_OK && n == 16, "explicit 16 gave %u", n);
    sphere_free(&s);
}

static int same_file(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    while (same) {
        int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb) same = 0;
        if (ca == EOF || cb == EOF) break;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

/* --focus-vertex N is --target at vertex N's limit point with the radius of
 * its ring of faces: the two give the same bytes; bad values are refused. */
SS_TEST(focus_vertex_is_the_target_of_its_limit_point_and_ring)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    char d[200], mesh[300], args[1400], a[300], b[300];
    snprintf(d, sizeof d, "%s", dir);
    snprintf(mesh, sizeof mesh, "%s", cli_write_file(d, "cube.obj",
             "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_shade_options so = { 0 };
    so.levels = 2;
    ss_shade_result r = { 0 };
    CHECK(ss_read_mesh(mesh, &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_shade(&m, &so, &r, NULL, &err) == SS_OK, "%s", err.message);
    if (!r.positions) return;
    /* vertex 6 (1,1,1): its three faces hold every control vertex with a
     * coordinate 1; the radius reaches the farthest of their limit points */
    const double *p = r.positions + 18;
    double R = 0;
    for (uint32_t v = 0; v < 8; v++) {
        const double *q = r.positions + 3 * v;
        int shares = m.positions[3 * v] == 1 || m.positions[3 * v + 1] == 1 || m.positions[3 * v + 2] == 1;
        double d2 = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]);
        if (shares && d2 > R * R) R = sqrt(d2);
    }
    snprintf(a, sizeof a, "%s/focus.png", d);
    snprintf(b, sizeof b, "%s/target.png", d);
    cli_result cr;
    snprintf(args, sizeof args, "render '%s' -o '%s' --levels 2 --size 96x96 --focus-vertex 6 --up z --view top", mesh, a);
    CHECK(cli_run(&cr, args) == 0, "focus: %s", cr.err);
    snprintf(args, sizeof args, "render '%s' -o '%s' --levels 2 --size 96x96 --target %.17g,%.17g,%.17g,%.17g "
             "--up z --view 0,90", mesh, b, p[0], p[1], p[2], R);
    CHECK(cli_run(&cr, args) == 0, "target: %s", cr.err);
    CHECK(same_file(a, b), "--focus-vertex 6 and --target at its limit point differ");
    snprintf(args, sizeof args, "render '%s' -o '%s' --levels 2 --size 96x96", mesh, b);
    CHECK(cli_run(&cr, args) == 0 && !same_file(a, b), "the close-up equals the default view");
    /* without --view the point is seen along its normal (A4's, the one
     * field render computes here): as --view at the normal's azimuth and
     * elevation */
    ss_shade_options a4 = so;
    a4.fields = SS_FIELD_A4;
    ss_shade_result r4 = { 0 };
    CHECK(ss_shade(&m, &a4, &r4, NULL, &err) == SS_OK, "%s", err.message);
    if (r4.blended[SS_APPROACH_A4]) {
        const double *n = r4.blended[SS_APPROACH_A4] + 18;
        double len = sqrt(dot(n, n));
        double el = asin(n[1] / len) * 180 / PI, az = atan2(n[0], n[2]) * 180 / PI;
        CHECK(fabs(az - 45) < 1e-6 && fabs(el - 35.26438968) < 1e-6, "normal at vertex 6: az %g el %g", az, el);
        snprintf(args, sizeof args, "render '%s' -o '%s' --levels 2 --size 96x96 --focus-vertex 6", mesh, a);
        CHECK(cli_run(&cr, args) == 0, "focus without --view: %s", cr.err);
        snprintf(args, sizeof args, "render '%s' -o '%s' --levels 2 --size 96x96 --focus-vertex 6 --view %.17g,%.17g",
                 mesh, b, az, el);
        CHECK(cli_run(&cr, args) == 0 && same_file(a, b), "--focus-vertex without --view is not the view along "
              "the normal: %s", cr.err);
    }
    ss_shade_result_free(&r4);
    static const char *const bad[][2] = {
        { "--focus-vertex 8", "--focus-vertex 8: the control mesh has 8 vertices" },
        { "--focus-vertex -1", "--focus-vertex must be" },
        { "--target 1,2", "--target must be X,Y,Z" },
        { "--target 1,2,3,0", "--target must be X,Y,Z" },
        { "--up w", "--up must be x, y, z" },
        { "--view sideways", "front, back, left, right, top or bottom" },
        { "--shininess 0", "--shininess must be" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(args, sizeof args, "render '%s' -o '%s/bad.png' --levels 1 --size 32x32 %s", mesh, d, bad[i][0]);
        CHECK(cli_run(&cr, args) == 2 && strstr(cr.err, bad[i][1]) && strstr(cr.err, "subshade render: error: "),
              "'%s': status %d, '%s'", bad[i][0], cr.status, cr.err);
    }
    ss_shade_result_free(&r);
    ss_mesh_free(&m);
}

/* shade and compare report b > 0's share and the largest n_L / n_S angle
 * as the library's result gives them, and suggest levels when A4 covers the
 * surface (every vertex of a cube at level 2 is near one of its 8 EVs). */
SS_TEST(shade_and_compare_report_the_support_and_the_angle)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    char d[200], mesh[300], args[1400];
    snprintf(d, sizeof d, "%s", dir);
    snprintf(mesh, sizeof mesh, "%s", cli_write_file(d, "cube.obj",
             "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_shade_options so = { 0 };
    so.levels = 2;
    so.fields = SS_FIELD_ALL;
    so.a3_level_fallback = 1;
    ss_shade_result r = { 0 };
    CHECK(ss_read_mesh(mesh, &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_shade(&m, &so, &r, NULL, &err) == SS_OK, "%s", err.message);
    if (!r.positions) return;
    double share[SS_NUM_APPROACHES], angle = 0;
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        uint32_t n = 0;
        for (uint32_t v = 0; v < r.num_vertices; v++) n += r.weight[a][v] > 0;
        share[a] = 100.0 * n / r.num_vertices;
    }
    for (uint32_t v = 0; v < r.num_vertices; v++) {
        double c = dot(r.limit_normals + 3 * v, r.subdiv_normals + 3 * v);
        double g = acos(c > 1 ? 1 : c) * 180 / PI;
        if (g > angle) angle = g;
    }
    cli_result cr;
    snprintf(args, sizeof args, "shade '%s' -o '%s/all.ply' --levels 2 --all-fields", mesh, d);
    CHECK(cli_run(&cr, args) == 0, "shade: %s", cr.err);
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        char want[80];
        snprintf(want, sizeof want, "A%d: b > 0 at %.1f%% of the %u vertices", a + 1, share[a], r.num_vertices);
        CHECK(strstr(cr.out, want) != NULL, "shade: no '%s' in '%s'", want, cr.out);
    }
    char want[80];
    snprintf(want, sizeof want, "n_L and n_S differ by up to %.1f degrees", angle);
    CHECK(strstr(cr.out, want) != NULL, "shade: no '%s' in '%s'", want, cr.out);
    CHECK(share[3] > 99 && strstr(cr.out, "note: A4 blends towards n_S on 100% of the surface") &&
          strstr(cr.out, "--weights-level 1 or more"), "shade: no level advice: %s", cr.out);
    snprintf(args, sizeof args, "compare '%s' -o '%s/c.png' --levels 2 --size 48x48", mesh, d);
    CHECK(cli_run(&cr, args) == 0 && strstr(cr.out, want), "compare: %s %s", cr.out, cr.err);
    ss_shade_result_free(&r);
    ss_mesh_free(&m);
}

/* compare draws the ev cell once (its row's other slots stay white), and
 * in band modes the wire is blue, so it shows on black bands as well as on
 * white ones. */
SS_TEST(compare_draws_ev_once_and_band_wires_show_on_black)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    char d[200], mesh[300], args[1400], out[300];
    snprintf(d, sizeof d, "%s", dir);
    snprintf(mesh, sizeof mesh, "%s", cli_write_file(d, "cube.obj",
             "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    snprintf(out, sizeof out, "%s/ev.png", d);
    snprintf(args, sizeof args, "compare '%s' -o '%s' --levels 2 --size 64x64 --fields nL,A4 --modes ev", mesh, out);
    cli_result cr;
    CHECK(cli_run(&cr, args) == 0, "compare: %s", cr.err);
    ss_image im = { 0 };
    ss_error err = { 0 };
    CHECK(ss_png_read(&im, out, &err) == SS_OK, "%s", err.message);
    if (im.rgb) {
        long left = 0, right = 0;
        for (uint32_t y = im.height - 66; y < im.height; y++) /* the cells, below title and labels */
            for (uint32_t x = 0; x < im.width; x++) {
                const uint8_t *p = im.rgb + 3 * ((size_t)y * im.width + x);
                int ink = p[0] < 240 || p[1] < 240 || p[2] < 240;
                if (x < im.width / 2) left += ink;
                else right += ink;
            }
        CHECK(left > 500 && right == 0, "ev cells: %ld drawn pixels on the left, %ld on the right", left, right);
    }
    ss_image_free(&im);
    long blue[2] = { 0, 0 }, dark_blue = 0;
    for (int wire = 0; wire < 2; wire++) {
        snprintf(args, sizeof args, "render '%s' -o '%s' --levels 2 --size 200x200 --mode isophotes --stripes 8%s", mesh,
                 out, wire ? " --wire refined" : "");
        CHECK(cli_run(&cr, args) == 0 && ss_png_read(&im, out, &err) == SS_OK, "render: %s", cr.err);
        if (!im.rgb) continue;
        for (size_t i = 0; i < (size_t)200 * 200; i++) {
            const uint8_t *p = im.rgb + 3 * i;
            blue[wire] += p[2] > p[0] + 60;
            dark_blue += wire && p[2] > p[0] + 60 && p[2] < 200; /* lines over black bands */
        }
        ss_image_free(&im);
    }
    CHECK(blue[0] == 0 && blue[1] > 1000 && dark_blue > 100, "blue pixels: %ld without wire, %ld with (%ld dark)",
          blue[0], blue[1], dark_blue);
}

int main(void)
{
    SS_RUN(up_axes_and_named_views_give_the_documented_basis);
    SS_RUN(target_frames_its_sphere);
    SS_RUN(shininess_sets_the_highlight_exponent);
    SS_RUN(automatic_isophotes_follow_the_visible_range_of_nl);
    SS_RUN(focus_vertex_is_the_target_of_its_limit_point_and_ring);
    SS_RUN(shade_and_compare_report_the_support_and_the_angle);
    SS_RUN(compare_draws_ev_once_and_band_wires_show_on_black);
    SS_TEST_EXIT();
}
