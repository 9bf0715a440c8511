/* tests/test_render.c - properties of the software renderer (no golden
 * images): coverage of a closed convex mesh, mirror symmetry, isophote band
 * counts, straight reflection lines on a cylinder, thread-count independence,
 * PNG round trips, sheets and text, and clear errors for bad options. */
#include "check.h"

#include <subshade.h>

#include <png.h>

#include "cli_run.h"

#include <errno.h>
#include <stdint.h>
#include <unistd.h>

#define PI 3.14159265358979323846

/* ---- meshes built in code ---------------------------------------------- */

typedef struct tmesh {
    uint32_t nv, nf;
    double *pos, *nrm, *scal;
    uint32_t *fs, *fv;
} tmesh;

static void tm_free(tmesh *m)
{
    free(m->pos); free(m->nrm); free(m->scal); free(m->fs); free(m->fv);
    memset(m, 0, sizeof *m);
}

static void *xcalloc(size_t n, size_t s)
{
    void *p = calloc(n ? n : 1, s);
    if (!p) { fprintf(stderr, "out of memory\n"); exit(1); }
    return p;
}

/* Radial function of the "bumpy sphere": mirror symmetric in x (depends on
 * x only through x^2) but not rotationally symmetric. */
static double bump(double x, double y, double z) { return 1 + 0.12 * y * z + 0.15 * x * x * y; }

/* Latitude-longitude sphere: nlat rings of quads between poles, triangles at
 * the caps; vertex (i, j) at polar angle pi i / nlat and azimuth 2 pi j / nlon,
 * x = sin(t) sin(p), y = cos(t), z = sin(t) cos(p), so the mirror x -> -x maps
 * azimuth j to nlon - j and the vertex set onto itself.  With bumpy set the
 * radius is bump(); normals are then the normalised gradient of
 * |p| - bump(p/|p|) computed by finite differences; otherwise exact. */
static void make_sphere(tmesh *m, int nlat, int nlon, int bumpy)
{
    m->nv = (uint32_t)(2 + (nlat - 1) * nlon);
    m->nf = (uint32_t)(nlat * nlon);
    m->pos = xcalloc(3 * m->nv, sizeof(double));
    m->nrm = xcalloc(3 * m->nv, sizeof(double));
    m->scal = xcalloc(m->nv, sizeof(double));
    m->fs = xcalloc(m->nf + 1, sizeof(uint32_t));
    m->fv = xcalloc(4 * m->nf, sizeof(uint32_t));
    uint32_t v = 0;
    for (int i = 0; i <= nlat; i++) {
        int nj = (i == 0 || i == nlat) ? 1 : nlon;
        for (int j = 0; j < nj; j++, v++) {
            double t = PI * i / nlat, p = 2 * PI * j / nlon;
            double d[3] = { sin(t) * sin(p), cos(t), sin(t) * cos(p) };
            if (i == 0 || i == nlat) d[0] = d[2] = 0;
            double r = bumpy ? bump(d[0], d[1], d[2]) : 1;
            for (int k = 0; k < 3; k++) m->pos[3 * v + k] = r * d[k];
            double g[3];
            if (bumpy) {
                /* gradient of F(q) = |q| - bump(q/|q|) at q = r d */
                const double h = 1e-6;
                for (int k = 0; k < 3; k++) {
                    double q[3], F[2];
                    for (int s = 0; s < 2; s++) {
                        for (int a = 0; a < 3; a++) q[a] = r * d[a];
                        q[k] += s ? h : -h;
                        double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
                        F[s] = l - bump(q[0] / l, q[1] / l, q[2] / l);
                    }
                    g[k] = (F[1] - F[0]) / (2 * h);
                }
            } else {
                memcpy(g, d, sizeof g);
            }
            double l = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            for (int k = 0; k < 3; k++) m->nrm[3 * v + k] = g[k] / l;
            m->scal[v] = 0.5 + 0.5 * d[1];
        }
    }
    /* index of ring vertex (i, j), 1 <= i <= nlat-1 */
#define RV(i, j) (1u + (uint32_t)((i) - 1) * (uint32_t)nlon + (uint32_t)(((j) % nlon + nlon) % nlon))
    uint32_t c = 0, f = 0, south = m->nv - 1;
    for (int i = 0; i < nlat; i++)
        for (int j = 0; j < nlon; j++, f++) {
            m->fs[f] = c;
            /* counter-clockwise seen from outside: north to south is +t,
             * increasing j is +p; the outward normal is d/dp x d/dt ... so
             * list (i, j), (i+1, j), (i+1, j+1), (i, j+1). */
            if (i == 0) {
                m->fv[c++] = 0; m->fv[c++] = RV(1, j); m->fv[c++] = RV(1, j + 1);
            } else if (i == nlat - 1) {
                m->fv[c++] = RV(i, j); m->fv[c++] = south; m->fv[c++] = RV(i, j + 1);
            } else {
                m->fv[c++] = RV(i, j); m->fv[c++] = RV(i + 1, j);
                m->fv[c++] = RV(i + 1, j + 1); m->fv[c++] = RV(i, j + 1);
            }
        }
    m->fs[f] = c;
#undef RV
}

/* Open cylinder of radius 1 about the y axis, y in [-h, h]: nseg quads
 * around, nrow along, exact normals (x, 0, z). */
static void make_cylinder(tmesh *m, int nseg, int nrow, double h)
{
    m->nv = (uint32_t)(nseg * (nrow + 1));
    m->nf = (uint32_t)(nseg * nrow);
    m->pos = xcalloc(3 * m->nv, sizeof(double));
    m->nrm = xcalloc(3 * m->nv, sizeof(double));
    m->fs = xcalloc(m->nf + 1, sizeof(uint32_t));
    m->fv = xcalloc(4 * m->nf, sizeof(uint32_t));
    for (int i = 0; i <= nrow; i++)
        for (int j = 0; j < nseg; j++) {
            uint32_t v = (uint32_t)(i * nseg + j);
            double p = 2 * PI * j / nseg;
            m->pos[3 * v] = sin(p);
            m->pos[3 * v + 1] = -h + 2 * h * i / nrow;
            m->pos[3 * v + 2] = cos(p);
            m->nrm[3 * v] = sin(p);
            m->nrm[3 * v + 2] = cos(p);
        }
    uint32_t c = 0;
    for (int i = 0; i < nrow; i++)
        for (int j = 0; j < nseg; j++) {
            uint32_t f = (uint32_t)(i * nseg + j), j1 = (uint32_t)((j + 1) % nseg);
            m->fs[f] = c;
            m->fv[c++] = (uint32_t)(i * nseg + j);
            m->fv[c++] = (uint32_t)(i * nseg) + j1;
            m->fv[c++] = (uint32_t)((i + 1) * nseg) + j1;
            m->fv[c++] = (uint32_t)((i + 1) * nseg + j);
        }
    m->fs[m->nf] = c;
}

static ss_scene scene_of(const tmesh *m)
{
    ss_scene s;
    memset(&s, 0, sizeof s);
    s.num_vertices = m->nv;
    s.positions = m->pos;
    s.num_faces = m->nf;
    s.face_start = m->fs;
    s.face_verts = m->fv;
    s.normals = m->nrm;
    s.scalars = m->scal;
    return s;
}

static const uint8_t *px(const ss_image *im, uint32_t x, uint32_t y)
{
    return im->rgb + 3 * ((size_t)y * im->width + x);
}

static double lum(const ss_image *im, uint32_t x, uint32_t y)
{
    const uint8_t *p = px(im, x, y);
    return (p[0] + p[1] + p[2]) / (3 * 255.0);
}

/* ---- tests ------------------------------------------------------------- */

/* A closed convex mesh seen orthographically from an oblique direction
 * projects to a disk; with one sample per pixel any crack between triangles
 * would show the background at some pixel inside it. */
SS_TEST(convex_mesh_covers_its_silhouette)
{
    tmesh m = { 0 };
    make_sphere(&m, 96, 160, 0);
    ss_scene sc = scene_of(&m);
    const double views[3][2] = { { 17, 23 }, { -71, -8 }, { 133, 61 } };
    for (int vi = 0; vi < 3; vi++) {
        ss_render_options o = { 0 };
        o.width = 300; o.height = 300; o.samples = 1; o.ortho = 1;
        o.view_given = 1; o.view_az_deg = views[vi][0]; o.view_el_deg = views[vi][1];
        o.background[0] = 1; o.background[1] = 0.001; o.background[2] = 0.001; /* pure red */
        ss_image im = { 0 };
        ss_error err;
        ss_result r = ss_render(&sc, &o, &im, &err);
        CHECK(r == SS_OK, "render failed: %s", err.message);
        if (r != SS_OK) continue;
        /* Orthographic fit: radius 1 fills 0.92 of the half-size.  The polygon
         * inscribed in the sphere reaches at least cos(pi/96) of the radius
         * in every direction; stay one pixel further inside. */
        double R = 0.92 * 150, inner = R * cos(PI / 96) - 1.0;
        long inside = 0, holes = 0, outside_hit = 0;
        for (uint32_t y = 0; y < 300; y++)
            for (uint32_t x = 0; x < 300; x++) {
                double d = hypot(x + 0.5 - 150, y + 0.5 - 150);
                const uint8_t *p = px(&im, x, y);
                int bg = p[0] == 255 && p[1] == 0 && p[2] == 0;
                if (d < inner) { inside++; if (bg) holes++; }
                if (d > R + 1.0 && !bg) outside_hit++;
            }
        CHECK(inside > 50000, "only %ld pixels inside", inside);
        CHECK(holes == 0, "view %d: %ld background pixels inside the silhouette", vi, holes);
        CHECK(outside_hit == 0, "view %d: %ld covered pixels outside the silhouette", vi, outside_hit);
        ss_image_free(&im);
    }
    tm_free(&m);
}

/* Mirror the image about its vertical centre line and compare. */
static void check_mirror(const ss_image *im, const char *what)
{
    long bad = 0, n = 0;
    int worst = 0;
    for (uint32_t y = 0; y < im->height; y++)
        for (uint32_t x = 0; x < im->width / 2; x++) {
            const uint8_t *a = px(im, x, y), *b = px(im, im->width - 1 - x, y);
            for (int k = 0; k < 3; k++) {
                int d = abs(a[k] - b[k]);
                if (d > worst) worst = d;
                if (d > 2) bad++;
                n++;
            }
        }
    /* Rounding of snapped vertices and the (asymmetric) top-left rule may
     * move a few edge samples; the rest must agree to 2 levels. */
    CHECK(bad * 500 < n, "%s: %ld of %ld channel values differ from the mirror image by more "
          "than 2 (worst %d)", what, bad, n, worst);
}

SS_TEST(mirror_symmetric_scene_gives_mirror_symmetric_image)
{
    tmesh m = { 0 };
    make_sphere(&m, 80, 120, 1);
    ss_scene sc = scene_of(&m);
    ss_render_options o = { 0 };
    o.width = 320; o.height = 240;
    o.view_given = 1; o.view_az_deg = 0; o.view_el_deg = 25;
    o.mode = SS_RENDER_ISOPHOTES;
    o.light_dir[0] = 0; o.light_dir[1] = 0.6; o.light_dir[2] = 1; /* symmetric in x */
    ss_image im = { 0 };
    ss_error err;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    if (im.rgb) check_mirror(&im, "isophotes");
    ss_image_free(&im);
    o.mode = SS_RENDER_WEIGHTS;
    o.no_colorbar = 1;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    if (im.rgb) check_mirror(&im, "weights");
    ss_image_free(&im);

    /* The same check must fail for a scene that is not symmetric: shift the
     * light sideways. */
    o.mode = SS_RENDER_ISOPHOTES;
    o.light_dir[0] = 0.5;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    long differ = 0;
    for (uint32_t y = 0; im.rgb && y < im.height; y++)
        for (uint32_t x = 0; x < im.width / 2; x++)
            differ += abs(px(&im, x, y)[0] - px(&im, im.width - 1 - x, y)[0]) > 40;
    CHECK(differ > 1000, "an asymmetric light still gave a symmetric image (%ld)", differ);
    ss_image_free(&im);
    tm_free(&m);
}

/* Dark/light state along a pixel row with hysteresis, counting changes. */
static int count_bands(const ss_image *im, uint32_t y, uint32_t x0, uint32_t x1, double *edges, int max_edges)
{
    int state = lum(im, x0, y) > 0.5, n = 0;
    for (uint32_t x = x0 + 1; x <= x1; x++) {
        double l = lum(im, x, y);
        int s = state;
        if (state && l < 0.3) s = 0;
        if (!state && l > 0.7) s = 1;
        if (s != state) {
            /* sub-pixel edge: where luminance crosses 0.5 between x-1 and x,
             * searched back over the anti-aliased ramp */
            uint32_t a = x;
            while (a > x0 && (lum(im, a - 1, y) > 0.5) != state) a--;
            double la = a > x0 ? lum(im, a - 1, y) : 0.5, lb = lum(im, a, y);
            double t = fabs(lb - la) > 1e-9 ? (0.5 - la) / (lb - la) : 0.5;
            if (n < max_edges && edges) edges[n] = (a - 1) + 0.5 + t;
            n++;
            state = s;
        }
    }
    return n;
}

/* On an orthographic sphere of radius r px, along the centre row the normal
 * is (u, 0, sqrt(1 - u^2)), u = (x - c) / r, so s = N (n.l + 1) / 2 is known
 * exactly; the number of band edges between two pixels is the number of
 * integer crossings of s between them. */
SS_TEST(isophote_band_count_matches_stripe_setting)
{
    tmesh m = { 0 };
    make_sphere(&m, 128, 256, 0);
    ss_scene sc = scene_of(&m);
    const unsigned stripes[3] = { 8, 16, 30 };
    for (int si = 0; si < 3; si++) {
        ss_render_options o = { 0 };
        o.width = 600; o.height = 600; o.ortho = 1;
        o.view_given = 1;
        o.mode = SS_RENDER_ISOPHOTES;
        o.stripes = stripes[si];
        double l[3] = { 0.4, 0.0, 1.0 }, ll = sqrt(0.16 + 1);
        memcpy(o.light_dir, l, sizeof l);
        ss_image im = { 0 };
        ss_error err;
        CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
        if (!im.rgb) continue;
        double c = 300, r = 0.92 * 300;
        uint32_t x0 = (uint32_t)(c - 0.95 * r), x1 = (uint32_t)(c + 0.95 * r);
        int expect = 0;
        double prev = 0;
        for (uint32_t x = x0; x <= x1; x++) {
            double u = (x + 0.5 - c) / r;
            double s = o.stripes * 0.5 * ((l[0] * u + l[2] * sqrt(1 - u * u)) / ll + 1);
            if (x > x0) expect += (int)fabs(floor(s) - floor(prev));
            prev = s;
        }
        int got = count_bands(&im, 300, x0, x1, NULL, 0);
        CHECK(got == expect, "stripes %u: %d band edges along the centre row, the stripe setting "
              "implies %d", o.stripes, got, expect);
        CHECK(expect >= (int)o.stripes / 2, "test set-up: only %d edges expected", expect);
        ss_image_free(&im);
    }
    tm_free(&m);
}

/* Reflection lines of lines parallel to a cylinder's axis are the
 * cylinder's generators: seen orthographically they are straight lines
 * parallel to the axis.  Fit a line x = a + b y to each band edge. */
SS_TEST(reflection_lines_on_cylinder_are_straight_and_parallel)
{
    tmesh m = { 0 };
    make_cylinder(&m, 240, 6, 1.2);
    ss_scene sc = scene_of(&m);
    ss_render_options o = { 0 };
    o.width = 500; o.height = 500; o.ortho = 1;
    o.view_given = 1; o.view_az_deg = 11; o.view_el_deg = 18;
    o.mode = SS_RENDER_REFLECTION;
    o.stripes = 16;
    /* The lines run along the world's y axis (the cylinder's): in camera
     * coordinates at elevation el that is (0, cos el, sin el). */
    o.stripe_dir[1] = cos(18 * PI / 180);
    o.stripe_dir[2] = sin(18 * PI / 180);
    ss_image im = { 0 };
    ss_error err;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    if (!im.rgb) { tm_free(&m); return; }
    /* Rows through the middle of the body; columns well inside the
     * silhouette (radius 1 of a bounding radius sqrt(1 + 1.2^2)). */
    double R = sqrt(1 + 1.2 * 1.2), rpx = 0.92 * 250 / R;
    uint32_t x0 = (uint32_t)(250 - 0.85 * rpx), x1 = (uint32_t)(250 + 0.85 * rpx);
    enum { ROWS = 120, MAXE = 64 };
    static double e[ROWS][MAXE];
    int n0 = -1, same = 1;
    for (int i = 0; i < ROWS; i++) {
        uint32_t y = (uint32_t)(250 - ROWS / 2 + i);
        int n = count_bands(&im, y, x0, x1, e[i], MAXE);
        if (n0 < 0) n0 = n;
        if (n != n0) same = 0;
    }
    CHECK(same, "rows have different numbers of band edges");
    CHECK(n0 >= 6 && n0 < MAXE, "%d band edges across the cylinder", n0);
    double worst_res = 0, bmin = 1e9, bmax = -1e9;
    for (int k = 0; same && k < n0 && k < MAXE; k++) {
        double sy = 0, sx = 0, syy = 0, sxy = 0;
        for (int i = 0; i < ROWS; i++) { sy += i; sx += e[i][k]; syy += (double)i * i; sxy += i * e[i][k]; }
        double b = (ROWS * sxy - sy * sx) / (ROWS * syy - sy * sy), a = (sx - b * sy) / ROWS;
        for (int i = 0; i < ROWS; i++) worst_res = fmax(worst_res, fabs(e[i][k] - (a + b * i)));
        bmin = fmin(bmin, b);
        bmax = fmax(bmax, b);
    }
    CHECK(worst_res < 0.6, "band edges deviate %.3f px from their fitted straight lines", worst_res);
    CHECK(bmax - bmin < 0.01, "fitted slopes %.4f .. %.4f are not parallel", bmin, bmax);
    CHECK(fabs(bmin) < 0.01 && fabs(bmax) < 0.01, "lines are not parallel to the axis (slopes %.4f .. %.4f)",
          bmin, bmax);
    ss_image_free(&im);
    tm_free(&m);
}

SS_TEST(same_bytes_for_any_thread_count)
{
    tmesh m = { 0 };
    make_sphere(&m, 60, 90, 1);
    ss_scene sc = scene_of(&m);
    /* a wire overlay (every face's first edge) and a few labelled marks */
    uint32_t *we = xcalloc(2 * m.nf, sizeof(uint32_t));
    for (uint32_t f = 0; f < m.nf; f++) { we[2 * f] = m.fv[m.fs[f]]; we[2 * f + 1] = m.fv[m.fs[f] + 1]; }
    sc.num_wire_edges = m.nf;
    sc.wire_edges = we;
    double mp[9] = { 0, 1, 0, 0, 0, 1.05, 1, 0, 0 };
    const char *ml[3] = { "3", "5", "6" };
    sc.num_marks = 3; sc.mark_points = mp; sc.mark_labels = ml;
    sc.normals2 = m.nrm;
    for (int mode = 0; mode < SS_RENDER_MODE_COUNT; mode++) {
        ss_render_options o = { 0 };
        o.width = 257; o.height = 199; o.mode = (ss_render_mode)mode;
        ss_image a = { 0 }, b = { 0 }, c = { 0 };
        ss_error err;
        o.threads = 1;
        CHECK(ss_render(&sc, &o, &a, &err) == SS_OK, "%s", err.message);
        o.threads = 2;
        CHECK(ss_render(&sc, &o, &b, &err) == SS_OK, "%s", err.message);
        o.threads = 5;
        CHECK(ss_render(&sc, &o, &c, &err) == SS_OK, "%s", err.message);
        if (a.rgb && b.rgb && c.rgb) {
            CHECK(!memcmp(a.rgb, b.rgb, 3 * (size_t)a.width * a.height), "mode %s: 1 and 2 threads differ",
                  ss_render_mode_name((ss_render_mode)mode));
            CHECK(!memcmp(a.rgb, c.rgb, 3 * (size_t)a.width * a.height), "mode %s: 1 and 5 threads differ",
                  ss_render_mode_name((ss_render_mode)mode));
        }
        /* Reused working memory (and its thread pool) gives the same bytes,
         * also when the thread count changes between frames. */
        ss_render_buffers *rb = ss_render_buffers_new();
        o.buffers = rb;
        for (int round = 0; round < 3 && rb && a.rgb; round++) {
            ss_image d = { 0 };
            o.threads = round == 1 ? 1 : 2;
            CHECK(ss_render(&sc, &o, &d, &err) == SS_OK, "%s", err.message);
            if (d.rgb)
                CHECK(!memcmp(a.rgb, d.rgb, 3 * (size_t)a.width * a.height), "mode %s: reused buffers, "
                      "round %d differs", ss_render_mode_name((ss_render_mode)mode), round);
            ss_image_free(&d);
        }
        ss_render_buffers_free(rb);
        ss_image_free(&a); ss_image_free(&b); ss_image_free(&c);
    }
    free(we);
    tm_free(&m);
}

static const char *tmp_path(const char *name)
{
    static char dir[256], buf[512];
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/ss-test-render-XXXXXX");
        if (!mkdtemp(dir)) { perror("mkdtemp"); exit(1); }
    }
    snprintf(buf, sizeof buf, "%s/%s", dir, name);
    return buf;
}

SS_TEST(png_written_and_read_back_with_libpng)
{
    tmesh m = { 0 };
    make_sphere(&m, 30, 40, 1);
    ss_scene sc = scene_of(&m);
    ss_render_options o = { 0 };
    o.width = 123; o.height = 77;
    ss_image im = { 0 }, back = { 0 };
    ss_error err;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    const char *p = tmp_path("a.png");
    char path[512];
    snprintf(path, sizeof path, "%s", p);
    CHECK(ss_png_write(&im, path, &err) == SS_OK, "%s", err.message);
    CHECK(ss_png_read(&back, path, &err) == SS_OK, "%s", err.message);
    CHECK(back.width == 123 && back.height == 77, "read back %ux%u", back.width, back.height);
    if (back.rgb && im.rgb && back.width == im.width && back.height == im.height)
        CHECK(!memcmp(back.rgb, im.rgb, 3 * (size_t)im.width * im.height), "pixels changed in the round trip");
    /* Header and colour space through libpng directly. */
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL, "cannot reopen %s", path);
    if (f) {
        png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
        png_infop info = png_create_info_struct(png);
        if (!setjmp(png_jmpbuf(png))) {
            png_init_io(png, f);
            png_read_info(png, info);
            int intent = -1;
            CHECK(png_get_bit_depth(png, info) == 8, "bit depth %d", png_get_bit_depth(png, info));
            CHECK(png_get_color_type(png, info) == PNG_COLOR_TYPE_RGB, "colour type %d", png_get_color_type(png, info));
            CHECK(png_get_sRGB(png, info, &intent) != 0, "no sRGB chunk");
        } else {
            CHECK(0, "libpng failed to read %s", path);
        }
        png_destroy_read_struct(&png, &info, NULL);
        fclose(f);
    }
    /* Not a PNG: a clear parse error. */
    FILE *g = fopen(tmp_path("not.png"), "w");
    if (g) { fputs("hello", g); fclose(g); }
    ss_image bad = { 0 };
    CHECK(ss_png_read(&bad, tmp_path("not.png"), &err) == SS_ERR_PARSE && strstr(err.message, "not a PNG"),
          "reading a text file: %s", err.message);
    ss_image_free(&im);
    ss_image_free(&back);
    tm_free(&m);
}

SS_TEST(bad_options_give_clear_errors)
{
    tmesh m = { 0 };
    make_sphere(&m, 10, 12, 0);
    ss_scene sc = scene_of(&m);
    ss_image im = { 0 };
    ss_error err;
    ss_render_options o = { 0 };
    o.width = SS_IMAGE_MAX_SIZE + 1;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_ERR_ARG && strstr(err.message, "size"), "%s", err.message);
    CHECK(ss_image_alloc(&im, 0, 10, NULL, &err) == SS_ERR_ARG && strstr(err.message, "0x10"),
          "size 0: %s", err.message);
    memset(&o, 0, sizeof o);
    o.samples = 3;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_ERR_ARG && strstr(err.message, "square"), "%s", err.message);
    memset(&o, 0, sizeof o);
    o.mode = (ss_render_mode)42;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_ERR_ARG && strstr(err.message, "mode"), "%s", err.message);
    ss_render_mode md;
    CHECK(ss_render_mode_parse("zebra", &md, &err) == SS_ERR_ARG && strstr(err.message, "'zebra'") &&
          strstr(err.message, "reflection"), "%s", err.message);
    CHECK(ss_render_mode_parse("angle", &md, &err) == SS_OK && md == SS_RENDER_ANGLE, "parse angle");
    memset(&o, 0, sizeof o);
    o.stripe_dir[0] = NAN;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_ERR_ARG && strstr(err.message, "stripe"), "%s", err.message);
    memset(&o, 0, sizeof o);
    o.mode = SS_RENDER_ANGLE;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_ERR_ARG && strstr(err.message, "second normal"), "%s", err.message);
    memset(&o, 0, sizeof o);
    o.width = 64; o.height = 64;
    uint32_t saved = m.fv[7];
    m.fv[7] = m.nv + 3;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_ERR_ARG && strstr(err.message, "face 2 "), "%s", err.message);
    m.fv[7] = saved;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    CHECK(im.rgb == NULL || im.width == 64, "size");
    /* Unwritable path: the error names it, and nothing is left behind. */
    CHECK(ss_png_write(&im, "/nonexistent-dir/x.png", &err) == SS_ERR_IO &&
          strstr(err.message, "/nonexistent-dir/x.png"), "%s", err.message);
    if (getuid() != 0) {
        CHECK(ss_png_write(&im, "/proc/x.png", &err) == SS_ERR_IO && strstr(err.message, "/proc/x.png"),
              "%s", err.message);
    }
    /* A missing font names the file. */
    CHECK(ss_text_draw(&im, 2, 20, "n_L", 12, (const uint8_t[3]){ 0, 0, 0 }, "/nonexistent/font.ttf", &err) ==
          SS_ERR_IO && strstr(err.message, "/nonexistent/font.ttf"), "%s", err.message);
    ss_image_free(&im);
    tm_free(&m);
}

/* Angle mode: with normals2 the normals turned by a constant 10 degrees and
 * the map over [0, 20], every surface pixel is the map's middle colour times
 * a grey light factor, so its channel ratios are viridis(0.5)'s. */
SS_TEST(angle_mode_maps_the_angle_between_fields)
{
    tmesh m = { 0 };
    make_sphere(&m, 40, 60, 0);
    ss_scene sc = scene_of(&m);
    double *n2 = xcalloc(3 * m.nv, sizeof(double));
    double a = 10 * PI / 180;
    for (uint32_t v = 0; v < m.nv; v++) {
        const double *n = m.nrm + 3 * v;
        /* rotate n by 10 degrees about an axis perpendicular to it */
        double ax[3] = { -n[2], 0, n[0] }, l = hypot(n[0], n[2]);
        if (l < 1e-9) { ax[0] = 1; ax[2] = 0; l = 1; }
        for (int k = 0; k < 3; k++) ax[k] /= l;
        double c[3] = { ax[1] * n[2] - ax[2] * n[1], ax[2] * n[0] - ax[0] * n[2], ax[0] * n[1] - ax[1] * n[0] };
        for (int k = 0; k < 3; k++) n2[3 * v + k] = cos(a) * n[k] + sin(a) * c[k];
    }
    sc.normals2 = n2;
    ss_render_options o = { 0 };
    o.width = 200; o.height = 200; o.mode = SS_RENDER_ANGLE; o.scalar_min = 0; o.scalar_max = 20;
    o.no_colorbar = 1;
    ss_image im = { 0 };
    ss_error err;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    double ref[3];
    ss_colormap_viridis(0.5, ref);
    if (im.rgb) {
        const uint8_t *p = px(&im, 100, 100);
        /* compare in linear light, where the light factor is a common scale */
        double lin[3], rl[3];
        for (int k = 0; k < 3; k++) {
            double v = p[k] / 255.0, r = ref[k];
            lin[k] = v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
            rl[k] = r <= 0.04045 ? r / 12.92 : pow((r + 0.055) / 1.055, 2.4);
        }
        for (int k = 0; k < 2; k++)
            CHECK(fabs(lin[k] / lin[2] - rl[k] / rl[2]) < 0.04, "channel ratio %d: %.3f vs viridis(0.5) %.3f",
                  k, lin[k] / lin[2], rl[k] / rl[2]);
    }
    ss_image_free(&im);
    /* With its colour bar: the strip right of the viewport holds the map's
     * two ends, viridis(0) (dark violet) low and viridis(1) (yellow) high. */
    o.no_colorbar = 0;
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    int lo_found = 0, hi_found = 0;
    double c0[3], c1[3];
    ss_colormap_viridis(0, c0);
    ss_colormap_viridis(1, c1);
    for (uint32_t y = 0; im.rgb && y < im.height; y++)
        for (uint32_t x = (uint32_t)(0.84 * im.width) + 1; x < im.width; x++) {
            const uint8_t *p = px(&im, x, y);
            int d0 = 0, d1 = 0;
            for (int k = 0; k < 3; k++) {
                d0 += abs(p[k] - (int)lround(c0[k] * 255));
                d1 += abs(p[k] - (int)lround(c1[k] * 255));
            }
            if (d0 <= 12 && y > im.height / 2) lo_found = 1;
            if (d1 <= 12 && y < im.height / 2) hi_found = 1;
        }
    CHECK(lo_found && hi_found, "colour bar ends not found (low %d, high %d)", lo_found, hi_found);
    ss_image_free(&im);
    free(n2);
    tm_free(&m);
}

/* Sheets: the layout has the documented size, and labels put ink above
 * each cell. */
SS_TEST(sheet_has_labelled_cells)
{
    ss_image cells[3] = { { 0 }, { 0 }, { 0 } };
    ss_error err;
    const uint8_t grey[3] = { 128, 64, 200 }; /* a colour black text on white never makes */
    for (int i = 0; i < 3; i++) CHECK(ss_image_alloc(&cells[i], 100, 80, grey, &err) == SS_OK, "%s", err.message);
    const char *labels[3] = { "n_L", "A_4, p = 1", "n_S" };
    ss_sheet_options so = { 0 };
    so.columns = 2;
    so.title = "test sheet";
    ss_image sh = { 0 };
    CHECK(ss_sheet_compose(cells, labels, 3, &so, &sh, &err) == SS_OK, "%s", err.message);
    CHECK(sh.width > 200 && sh.height > 160, "sheet %ux%u too small for 2x2 cells", sh.width, sh.height);
    /* Count grey cell pixels: exactly 3 cells' worth. */
    long greys = 0, ink = 0;
    for (uint32_t y = 0; sh.rgb && y < sh.height; y++)
        for (uint32_t x = 0; x < sh.width; x++) {
            const uint8_t *p = px(&sh, x, y);
            if (p[0] == 128 && p[1] == 64 && p[2] == 200) greys++;
            else if (p[0] < 100) ink++;
        }
    CHECK(greys == 3 * 100 * 80, "%ld grey pixels, want %d", greys, 3 * 100 * 80);
    CHECK(ink > 100, "labels and title drew only %ld dark pixels", ink);
    int w1 = 0, w2 = 0;
    CHECK(ss_text_measure("A_4", 20, NULL, &w1, NULL, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_text_measure("A4", 20, NULL, &w2, NULL, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(w1 < w2, "subscript not smaller: %d vs %d", w1, w2);
    for (int i = 0; i < 3; i++) ss_image_free(&cells[i]);
    ss_image_free(&sh);
}

/* The commands: a cube with a valence-3 EV at every corner, drawn by
 * `render` and `compare`; bad options exit 2 with a message naming them,
 * and no output file is left behind. */
SS_TEST(render_and_compare_commands)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    char d[128], mesh[256], args[1024], outp[256];
    snprintf(d, sizeof d, "%s", dir);
    snprintf(mesh, sizeof mesh, "%s", cli_write_file(d, "cube.obj",
             "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    cli_result r;
    snprintf(outp, sizeof outp, "%s/a.png", d);
    snprintf(args, sizeof args, "render %s -o %s --mode ev --wire control --size 160x120 --levels 2", mesh, outp);
    CHECK(cli_run(&r, args) == 0, "render: status %d: %s", r.status, r.err);
    ss_image im = { 0 };
    ss_error err;
    CHECK(ss_png_read(&im, outp, &err) == SS_OK && im.width == 160 && im.height == 120,
          "render output: %s (%ux%u)", err.message, im.width, im.height);
    ss_image_free(&im);
    snprintf(outp, sizeof outp, "%s/s.png", d);
    snprintf(args, sizeof args, "compare %s -o %s --fields nL,A4 --modes shaded,reflection --sweep p=1,2 "
             "--size 100x100 --levels 2", mesh, outp);
    CHECK(cli_run(&r, args) == 0, "compare: status %d: %s", r.status, r.err);
    CHECK(strstr(r.out, "6 cells") != NULL, "compare: %s", r.out);
    CHECK(ss_png_read(&im, outp, &err) == SS_OK && im.width > 300 && im.height > 200, "sheet: %s", err.message);
    ss_image_free(&im);

    static const char *const bad[][2] = {
        { "--size 0x100", "--size" },
        { "--mode zebra", "zebra" },
        { "--samples 3", "square" },
        { "--stripes 0", "--stripes" },
        { "--view 10", "--view" },
        { "--wire all", "--wire" },
        { "--levels 12", "physical memory" }, /* about 35 GB of fields: refused before any work */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(outp, sizeof outp, "%s/bad%zu.png", d, i);
        snprintf(args, sizeof args, "render %s -o %s --levels 1 %s", mesh, outp, bad[i][0]);
        CHECK(cli_run(&r, args) == 2 && strstr(r.err, bad[i][1]), "'%s': status %d, '%s'", bad[i][0],
              r.status, r.err);
        CHECK(access(outp, F_OK) != 0, "'%s' left %s behind", bad[i][0], outp);
    }
    snprintf(outp, sizeof outp, "%s/huge.png", d);
    snprintf(args, sizeof args, "compare %s -o %s --levels 12", mesh, outp);
    CHECK(cli_run(&r, args) == 2 && strstr(r.err, "physical memory"), "compare --levels 12: %d '%s'", r.status,
          r.err);
    snprintf(args, sizeof args, "render %s -o /nonexistent-dir/a.png --levels 1", mesh);
    CHECK(cli_run(&r, args) == 2 && strstr(r.err, "/nonexistent-dir/a.png"), "unwritable: %d '%s'", r.status, r.err);
    /* demo: the README's main job writes its two files and names them. */
    snprintf(args, sizeof args, "demo --out %s/demo --size 96x96", d);
    CHECK(cli_run(&r, args) == 0 && strstr(r.out, "demo-sheet.png") && strstr(r.out, "default-limit-L3.obj"),
          "demo: status %d, out '%s', err '%s'", r.status, r.out, r.err);
    snprintf(outp, sizeof outp, "%s/demo/demo-sheet.png", d);
    CHECK(ss_png_read(&im, outp, &err) == SS_OK && im.width > 4 * 96, "demo sheet: %s", err.message);
    ss_image_free(&im);
    snprintf(outp, sizeof outp, "%s/demo/default-limit-L3.obj", d);
    CHECK(access(outp, R_OK) == 0, "demo wrote no %s", outp);
    snprintf(args, sizeof args, "compare %s -o %s/c.png --fields nL,B7", mesh, d);
    CHECK(cli_run(&r, args) == 2 && strstr(r.err, "B7"), "bad field: %d '%s'", r.status, r.err);
}

/* Wire lines and marks are depth-tested: on a sphere seen from +z, edges and
 * marks on the far half change no pixel inside the silhouette, while those on
 * the near half do. */
SS_TEST(overlays_are_depth_tested)
{
    tmesh m = { 0 };
    make_sphere(&m, 48, 64, 0);
    ss_scene sc = scene_of(&m);
    ss_render_options o = { 0 };
    o.width = 240; o.height = 240; o.ortho = 1; o.view_given = 1; /* eye on +z */
    ss_image plain = { 0 }, far = { 0 }, near = { 0 };
    ss_error err;
    CHECK(ss_render(&sc, &o, &plain, &err) == SS_OK, "%s", err.message);
    /* meridian edges of the far (z < -0.2) and near (z > 0.2) halves */
    uint32_t *ef = xcalloc(2 * m.nf, sizeof(uint32_t)), *en = xcalloc(2 * m.nf, sizeof(uint32_t)), nf = 0, nn = 0;
    for (uint32_t f = 0; f < m.nf; f++) {
        uint32_t a = m.fv[m.fs[f]], b = m.fv[m.fs[f] + 1];
        double z = 0.5 * (m.pos[3 * a + 2] + m.pos[3 * b + 2]);
        if (z < -0.2) { ef[2 * nf] = a; ef[2 * nf + 1] = b; nf++; }
        if (z > 0.2) { en[2 * nn] = a; en[2 * nn + 1] = b; nn++; }
    }
    double mfar[3] = { 0, 0, -1 }, mnear[3] = { 0, 0, 1 };
    const char *lab[1] = { "5" };
    sc.num_wire_edges = nf; sc.wire_edges = ef;
    sc.num_marks = 1; sc.mark_points = mfar; sc.mark_labels = lab;
    CHECK(ss_render(&sc, &o, &far, &err) == SS_OK, "%s", err.message);
    sc.num_wire_edges = nn; sc.wire_edges = en;
    sc.mark_points = mnear;
    CHECK(ss_render(&sc, &o, &near, &err) == SS_OK, "%s", err.message);
    long dfar = 0, dnear = 0;
    double R = 0.92 * 120 * cos(PI / 64) - 2;
    for (uint32_t y = 0; plain.rgb && far.rgb && near.rgb && y < 240; y++)
        for (uint32_t x = 0; x < 240; x++) {
            if (hypot(x + 0.5 - 120, y + 0.5 - 120) > R) continue;
            dfar += memcmp(px(&plain, x, y), px(&far, x, y), 3) != 0;
            dnear += memcmp(px(&plain, x, y), px(&near, x, y), 3) != 0;
        }
    CHECK(dfar == 0, "%ld pixels changed by edges and a mark behind the sphere", dfar);
    CHECK(dnear > 2000, "edges and a mark in front changed only %ld pixels", dnear);
    ss_image_free(&plain); ss_image_free(&far); ss_image_free(&near);
    free(ef); free(en);
    tm_free(&m);
}

static double srgb_to_lin(double v) { return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4); }
static double lin_to_srgb(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055; }

/* Perspective-correct interpolation: a square seen obliquely in perspective
 * (two large triangles) carries a scalar linear in x.  Casting each pixel's
 * ray onto the plane gives the exact value there; the weights image must
 * show its colour (times the documented headlight factor).  Screen-space
 * (affine) interpolation would be off by up to a tenth of the range. */
SS_TEST(scalars_are_interpolated_perspective_correctly)
{
    double pos[12] = { -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0 }, nrm[12], sca[4];
    for (int v = 0; v < 4; v++) {
        nrm[3 * v] = nrm[3 * v + 1] = 0;
        nrm[3 * v + 2] = 1;
        sca[v] = 0.5 * (pos[3 * v] + 1);
    }
    uint32_t fs[2] = { 0, 4 }, fv[4] = { 0, 1, 2, 3 };
    ss_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.num_vertices = 4; sc.positions = pos; sc.num_faces = 1; sc.face_start = fs; sc.face_verts = fv;
    sc.normals = nrm; sc.scalars = sca;
    ss_render_options o = { 0 };
    o.width = 200; o.height = 200; o.samples = 1; o.mode = SS_RENDER_WEIGHTS; o.no_colorbar = 1;
    o.view_given = 1; o.view_az_deg = 55; o.view_el_deg = 20; o.fov_deg = 60;
    ss_camera cam;
    ss_image im = { 0 };
    ss_error err;
    CHECK(ss_camera_fit(&sc, &o, &cam, &err) == SS_OK, "%s", err.message);
    CHECK(ss_render(&sc, &o, &im, &err) == SS_OK, "%s", err.message);
    long tested = 0, bad = 0;
    double worst = 0, spread_lo = 1, spread_hi = 0;
    for (uint32_t y = 0; im.rgb && y < 200; y += 2)
        for (uint32_t x = 0; x < 200; x += 2) {
            double sx = (x + 0.5 - 100) / 100, sy = -(y + 0.5 - 100) / 100;
            double dc[3] = { sx / cam.scale, sy / cam.scale, -1 }, d[3];
            for (int k = 0; k < 3; k++) d[k] = cam.right[k] * dc[0] + cam.up[k] * dc[1] + cam.back[k] * dc[2];
            double t = -cam.eye[2] / d[2], p[3];
            for (int k = 0; k < 3; k++) p[k] = cam.eye[k] + t * d[k];
            /* well inside the square, away from its edges */
            if (!(t > 0) || fabs(p[0]) > 0.95 || fabs(p[1]) > 0.95) continue;
            double s = 0.5 * (p[0] + 1), m[3];
            ss_colormap_viridis(s, m);
            double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            double nz = d[2] < 0 ? 1 : -1; /* the normal as flipped towards the eye */
            double dh = -nz * d[2] / l, lf = 0.55 + 0.45 * (dh > 0 ? dh : 0);
            const uint8_t *q = px(&im, x, y);
            for (int k = 0; k < 3; k++) {
                double want = 255 * lin_to_srgb(srgb_to_lin(m[k]) * lf), e = fabs(q[k] - want);
                if (e > worst) worst = e;
                if (e > 3) bad++;
            }
            if (s < spread_lo) spread_lo = s;
            if (s > spread_hi) spread_hi = s;
            tested++;
        }
    CHECK(tested > 1000, "only %ld pixels on the square", tested);
    CHECK(spread_hi - spread_lo > 0.8, "test set-up: scalar range %.2f .. %.2f", spread_lo, spread_hi);
    CHECK(bad == 0, "%ld channel values off by more than 3 levels (worst %.1f)", bad, worst);
    ss_image_free(&im);
}

/* ---- per-corner fields ------------------------------------------------- */

/* A box [-1,1] x [-0.8,0.8] x [-0.6,0.6]: vertex v has x = +-1 by bit 0, y by
 * bit 1, z by bit 2; faces wound outwards.  Per vertex: the averaged corner
 * directions (normals, a second field tilted from them, scalar v / 8); per
 * corner: face f's normal, the same tilted, scalar 0.15 + 0.13 f. */
typedef struct box {
    double pos[24], vn[24], vn2[24], vs[8], fn[18], fn2[18], fsc[6];
    uint32_t fs[7], fv[24], cn[24], ident[24];
} box;

static void make_box(box *b)
{
    static const double ext[3] = { 1, 0.8, 0.6 };
    static const uint32_t quads[6][4] = { { 1, 3, 7, 5 }, { 0, 4, 6, 2 }, { 2, 6, 7, 3 },
                                          { 0, 1, 5, 4 }, { 4, 5, 7, 6 }, { 0, 2, 3, 1 } };
    for (uint32_t v = 0; v < 8; v++) {
        double l = 0;
        for (int k = 0; k < 3; k++) {
            b->pos[3 * v + k] = (v >> k & 1 ? 1 : -1) * ext[k];
            b->vn[3 * v + k] = v >> k & 1 ? 1 : -1;
            l += 1;
        }
        for (int k = 0; k < 3; k++) b->vn[3 * v + k] /= sqrt(l);
        b->vn2[3 * v] = b->vn[3 * v] * 0.8; b->vn2[3 * v + 1] = b->vn[3 * v + 1];
        b->vn2[3 * v + 2] = b->vn[3 * v + 2] + 0.3;
        b->vs[v] = v / 8.0;
    }
    for (uint32_t f = 0; f < 6; f++) {
        b->fs[f] = 4 * f;
        const uint32_t *q = quads[f];
        const double *p0 = b->pos + 3 * q[0], *p1 = b->pos + 3 * q[1], *p2 = b->pos + 3 * q[2];
        double e1[3], e2[3], n[3];
        for (int k = 0; k < 3; k++) { e1[k] = p1[k] - p0[k]; e2[k] = p2[k] - p0[k]; }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), c = 0;
        for (int k = 0; k < 3; k++) { n[k] /= l; c += n[k] * p0[k]; }
        CHECK(c > 0, "test set-up: face %u wound inwards", f);
        for (int k = 0; k < 3; k++) b->fn[3 * f + k] = n[k];
        b->fn2[3 * f] = n[0] + 0.25; b->fn2[3 * f + 1] = n[1] + 0.1 * f; b->fn2[3 * f + 2] = n[2];
        b->fsc[f] = 0.15 + 0.13 * f;
        for (int i = 0; i < 4; i++) {
            b->fv[4 * f + i] = q[i];
            b->cn[4 * f + i] = f;
            b->ident[4 * f + i] = q[i];
        }
    }
    b->fs[6] = 24;
}

static ss_scene box_scene(const box *b, int per_corner)
{
    ss_scene s;
    memset(&s, 0, sizeof s);
    s.num_vertices = 8; s.positions = b->pos;
    s.num_faces = 6; s.face_start = b->fs; s.face_verts = b->fv;
    if (per_corner) {
        s.normals = b->fn; s.normals2 = b->fn2; s.scalars = b->fsc;
        s.num_normals = 6; s.corner_normals = b->cn;
    } else {
        s.normals = b->vn; s.normals2 = b->vn2; s.scalars = b->vs;
    }
    return s;
}

/* Distinct colours of the non-background pixels (up to max), and how many pixels each has. */
static int distinct_colours(const ss_image *im, uint32_t max, uint32_t *cols, long *count)
{
    uint32_t n = 0;
    for (size_t i = 0; im->rgb && i < (size_t)im->width * im->height; i++) {
        const uint8_t *q = im->rgb + 3 * i;
        uint32_t c = (uint32_t)q[0] << 16 | (uint32_t)q[1] << 8 | q[2];
        if (c == 0xffffffu) continue;
        uint32_t k = 0;
        while (k < n && cols[k] != c) k++;
        if (k == n) {
            if (n == max) return (int)max + 1;
            cols[n] = c; count[n] = 0; n++;
        }
        count[k]++;
    }
    return (int)n;
}

/* With per-corner face normals (and per-face second normals and scalars) a
 * box is flat on every face right up to its edges: in every mode, seen
 * orthographically with one sample per pixel, the image holds one colour per
 * visible face and nothing else - so the pixels either side of an edge carry
 * the two faces' flat values.  The per-vertex scene (averaged normals) shades
 * across the edges instead, and an identity corner mapping changes no byte. */
SS_TEST(corner_normals_render_sharp_edges_flat)
{
    box b;
    make_box(&b);
    ss_render_options o = { 0 };
    o.width = 160; o.height = 160; o.samples = 1; o.ortho = 1; o.no_colorbar = 1;
    o.stripes = 16;
    for (int mode = 0; mode < SS_RENDER_MODE_COUNT; mode++) {
        o.mode = (ss_render_mode)mode;
        ss_scene corner = box_scene(&b, 1), vert = box_scene(&b, 0), ident = box_scene(&b, 0);
        ident.num_normals = 8; ident.corner_normals = b.ident;
        ss_image ic = { 0 }, iv = { 0 }, ii = { 0 };
        ss_error err;
        CHECK(ss_render(&corner, &o, &ic, &err) == SS_OK, "%s: %s", ss_render_mode_name(o.mode), err.message);
        CHECK(ss_render(&vert, &o, &iv, &err) == SS_OK, "%s: %s", ss_render_mode_name(o.mode), err.message);
        CHECK(ss_render(&ident, &o, &ii, &err) == SS_OK, "%s: %s", ss_render_mode_name(o.mode), err.message);
        uint32_t cols[64], vcols[64];
        long cnt[64], vcnt[64];
        int nc = distinct_colours(&ic, 63, cols, cnt), nv = distinct_colours(&iv, 63, vcols, vcnt);
        int band = o.mode == SS_RENDER_ISOPHOTES || o.mode == SS_RENDER_REFLECTION;
        /* Band modes may put two faces in one band, and filter a band over a
         * pixel whose only foreground neighbour lies across an edge (a face a
         * pixel wide where the silhouette meets an edge): a few pixels. */
        int big = 0;
        long stray = 0;
        for (int k = 0; k < nc && k < 63; k++) {
            if (cnt[k] > 1500) big++;
            else stray += cnt[k];
        }
        CHECK(band ? big >= 2 && big <= 3 && stray <= 8 : nc == 3 && big == 3,
              "%s: %d colours (%d large, %ld stray pixels) on a box with flat faces",
              ss_render_mode_name(o.mode), nc, big, stray);
        if (!band) CHECK(nv > 20, "%s: per-vertex normals gave only %d colours", ss_render_mode_name(o.mode), nv);
        CHECK(ic.rgb && iv.rgb && memcmp(ic.rgb, iv.rgb, 3 * 160 * 160) != 0, "%s: per-corner and per-vertex "
              "fields drew the same image", ss_render_mode_name(o.mode));
        CHECK(ii.rgb && iv.rgb && memcmp(ii.rgb, iv.rgb, 3 * 160 * 160) == 0, "%s: an identity corner "
              "mapping changed the image", ss_render_mode_name(o.mode));
        /* every horizontal neighbour pair straddling an edge: both pixels hold flat face colours */
        long edges = 0;
        for (uint32_t y = 0; ic.rgb && y < 160; y++)
            for (uint32_t x = 0; x + 1 < 160; x++) {
                const uint8_t *l = px(&ic, x, y), *r = px(&ic, x + 1, y);
                int bl = l[0] == 255 && l[1] == 255 && l[2] == 255, br = r[0] == 255 && r[1] == 255 && r[2] == 255;
                if (!bl && !br && memcmp(l, r, 3)) edges++;
            }
        CHECK(band || edges > 40, "%s: only %ld pixel pairs across the box's edges", ss_render_mode_name(o.mode), edges);
        ss_image_free(&ic); ss_image_free(&iv); ss_image_free(&ii);
    }
    /* shaded per-corner face normals agree with flat shading from the geometry */
    ss_scene corner = box_scene(&b, 1), flat = box_scene(&b, 0);
    flat.normals = NULL;
    o.mode = SS_RENDER_SHADED;
    ss_image ic = { 0 }, iflat = { 0 };
    ss_error err;
    CHECK(ss_render(&corner, &o, &ic, &err) == SS_OK, "%s", err.message);
    CHECK(ss_render(&flat, &o, &iflat, &err) == SS_OK, "%s", err.message);
    int worst = 0;
    for (size_t i = 0; ic.rgb && iflat.rgb && i < 3 * 160 * 160; i++)
        if (abs(ic.rgb[i] - iflat.rgb[i]) > worst) worst = abs(ic.rgb[i] - iflat.rgb[i]);
    CHECK(worst <= 1, "per-corner face normals differ from flat shading by %d levels", worst);
    /* bad corner indices are refused, naming the face */
    uint32_t bad[24];
    memcpy(bad, b.cn, sizeof bad);
    bad[9] = 6;
    corner.corner_normals = bad;
    ss_image im = { 0 };
    CHECK(ss_render(&corner, &o, &im, &err) == SS_ERR_ARG && strstr(err.message, "face 2 corner 1"),
          "out-of-range corner normal: %s", err.message);
    ss_image_free(&ic); ss_image_free(&iflat); ss_image_free(&im);
}

/* Orange-tinted pixels (red well above blue): the default sharp wire colour
 * over a grey material, black wire and white background. */
static long count_orange(const ss_image *im)
{
    long n = 0;
    for (size_t i = 0; im->rgb && i < (size_t)im->width * im->height; i++) {
        const uint8_t *q = im->rgb + 3 * i;
        n += q[0] - q[2] > 60;
    }
    return n;
}

/* Strongly red pixels: the marks' dots and labels (the material is grey).
 * Not orange: green stays low. */
static long count_red(const ss_image *im)
{
    long n = 0;
    for (size_t i = 0; im->rgb && i < (size_t)im->width * im->height; i++) {
        const uint8_t *q = im->rgb + 3 * i;
        n += q[0] > 120 && q[1] < 60 && q[2] < 60;
    }
    return n;
}

/* A 4 x 2 quad grid with a crease across its middle row: `--wire control`
 * draws the tagged edges in the sharp colour (orange by default, none with
 * --sharp-color none; the untagged grid has no such pixel), and `ev` mode
 * marks the crease's vertices (the grid has no extraordinary vertex, so the
 * untagged grid has no mark). */
SS_TEST(wire_and_ev_marks_show_sharp_features)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    char d[128], plain[256], sharp[256], args[1024], outp[256];
    snprintf(d, sizeof d, "%s", dir);
    char grid[1024] = "";
    size_t o = 0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 5; i++)
            o += (size_t)snprintf(grid + o, sizeof grid - o, "v %d 0 %d\n", i - 2, j - 1);
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 4; i++) {
            int a = j * 5 + i + 1;
            o += (size_t)snprintf(grid + o, sizeof grid - o, "f %d %d %d %d\n", a, a + 5, a + 6, a + 1);
        }
    snprintf(plain, sizeof plain, "%s", cli_write_file(d, "grid.obj", grid));
    snprintf(grid + o, sizeof grid - o, "t crease 8/1/0 5 6 6 7 7 8 8 9 10\n");
    snprintf(sharp, sizeof sharp, "%s", cli_write_file(d, "sharp.obj", grid));
    const char *const meshes[2] = { plain, sharp };
    long orange[2], red[2], none_orange = -1;
    ss_error err;
    for (int k = 0; k < 2; k++) {
        cli_result r;
        ss_image im = { 0 };
        snprintf(outp, sizeof outp, "%s/w%d.png", d, k);
        snprintf(args, sizeof args, "render %s -o %s --wire control --size 200x200 --view 0,60 --levels 2 "
                 "--samples 1", meshes[k], outp);
        CHECK(cli_run(&r, args) == 0, "render --wire: status %d: %s", r.status, r.err);
        CHECK(ss_png_read(&im, outp, &err) == SS_OK, "%s", err.message);
        orange[k] = count_orange(&im);
        ss_image_free(&im);
        snprintf(args, sizeof args, "render %s -o %s --mode ev --size 200x200 --view 0,60 --levels 2", meshes[k], outp);
        CHECK(cli_run(&r, args) == 0, "render --mode ev: status %d: %s", r.status, r.err);
        CHECK(ss_png_read(&im, outp, &err) == SS_OK, "%s", err.message);
        red[k] = count_red(&im);
        ss_image_free(&im);
        if (k == 1) {
            snprintf(args, sizeof args, "render %s -o %s --wire control --size 200x200 --view 0,60 --levels 2 "
                     "--samples 1 --sharp-color none", meshes[k], outp);
            CHECK(cli_run(&r, args) == 0, "--sharp-color none: status %d: %s", r.status, r.err);
            CHECK(ss_png_read(&im, outp, &err) == SS_OK, "%s", err.message);
            none_orange = count_orange(&im);
            ss_image_free(&im);
        }
    }
    CHECK(orange[0] == 0 && orange[1] > 100, "sharp wire pixels: %ld untagged, %ld tagged", orange[0], orange[1]);
    CHECK(none_orange == 0, "--sharp-color none left %ld sharp-coloured pixels", none_orange);
    CHECK(red[0] == 0 && red[1] > 100, "mark pixels: %ld untagged, %ld with a crease", red[0], red[1]);
    cli_result r;
    snprintf(args, sizeof args, "render %s -o %s/x.png --sharp-color 2,0,0", sharp, d);
    CHECK(cli_run(&r, args) == 2 && strstr(r.err, "--sharp-color"), "bad colour: %d '%s'", r.status, r.err);
}

/* `--wire refined` draws the level-L edges still sharp there in the sharp
 * colour: the grid's crease of sharpness 10 is still sharp after 2 levels,
 * one of sharpness 1 has decayed to 0 by level 1 (so no edge of level 2 is
 * sharp, though the control edges are tagged), and the untagged grid has none. */
SS_TEST(wire_refined_marks_the_level_sharp_edges)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    char d[128], args[2048], outp[256], mesh[3][256];
    snprintf(d, sizeof d, "%s", dir);
    char grid[1024] = "";
    size_t o = 0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 5; i++)
            o += (size_t)snprintf(grid + o, sizeof grid - o, "v %d 0 %d\n", i - 2, j - 1);
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 4; i++) {
            int a = j * 5 + i + 1;
            o += (size_t)snprintf(grid + o, sizeof grid - o, "f %d %d %d %d\n", a, a + 5, a + 6, a + 1);
        }
    snprintf(mesh[0], sizeof mesh[0], "%s", cli_write_file(d, "rgrid.obj", grid));
    snprintf(grid + o, sizeof grid - o, "t crease 8/1/0 5 6 6 7 7 8 8 9 10\n");
    snprintf(mesh[1], sizeof mesh[1], "%s", cli_write_file(d, "rsharp.obj", grid));
    snprintf(grid + o, sizeof grid - o, "t crease 8/1/0 5 6 6 7 7 8 8 9 1\n");
    snprintf(mesh[2], sizeof mesh[2], "%s", cli_write_file(d, "rsemi.obj", grid));
    long orange[3];
    ss_error err;
    for (int k = 0; k < 3; k++) {
        cli_result r;
        ss_image im = { 0 };
        snprintf(outp, sizeof outp, "%s/r%d.png", d, k);
        snprintf(args, sizeof args, "render %s -o %s --wire refined --size 200x200 --view 0,60 --levels 2 "
                 "--samples 1", mesh[k], outp);
        CHECK(cli_run(&r, args) == 0, "render --wire refined: status %d: %s", r.status, r.err);
        CHECK(ss_png_read(&im, outp, &err) == SS_OK, "%s", err.message);
        orange[k] = count_orange(&im);
        ss_image_free(&im);
    }
    CHECK(orange[0] == 0 && orange[1] > 100 && orange[2] == 0,
          "level-L sharp wire pixels: %ld untagged, %ld sharpness 10, %ld sharpness 1", orange[0], orange[1],
          orange[2]);
}

int main(void)
{
    SS_RUN(convex_mesh_covers_its_silhouette);
    SS_RUN(mirror_symmetric_scene_gives_mirror_symmetric_image);
    SS_RUN(isophote_band_count_matches_stripe_setting);
    SS_RUN(reflection_lines_on_cylinder_are_straight_and_parallel);
    SS_RUN(same_bytes_for_any_thread_count);
    SS_RUN(png_written_and_read_back_with_libpng);
    SS_RUN(bad_options_give_clear_errors);
    SS_RUN(angle_mode_maps_the_angle_between_fields);
    SS_RUN(sheet_has_labelled_cells);
    SS_RUN(overlays_are_depth_tested);
    SS_RUN(scalars_are_interpolated_perspective_correctly);
    SS_RUN(corner_normals_render_sharp_edges_flat);
    SS_RUN(wire_and_ev_marks_show_sharp_features);
    SS_RUN(wire_refined_marks_the_level_sharp_edges);
    SS_RUN(render_and_compare_commands);
    SS_TEST_EXIT();
}
