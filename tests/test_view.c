/* `subshade view` in a real browser: headless Chromium with software WebGL
 * (SwiftShader) opens the page with the state in the URL fragment and takes
 * screenshots, which are compared with `subshade render` of the same state
 * (the two renderers agree), with each other (p changes the picture only
 * where b > 0; A4 at p -> 0 is n_S there and n_L where b = 0), and checked
 * for coverage and console errors.  SKIP when Chromium is absent or the
 * build had no node/npm (the page could not be bundled). */
#include "check.h"
#include "cli_run.h"

#include <subshade.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define SIZE 480
#define FF_SIZE 500 /* Firefox keeps its windows at least 500 px wide */

static const char *dir;
static const char *page = "view"; /* dir/PAGE.html is what the browser opens */
static char chromium[256];
static char skip_why[200];
static int run_count;
static int shot_size = SIZE; /* the Chromium window's side */

static int have_cmd(const char *name)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", name);
    return system(cmd) == 0;
}

static int sh(const char *cmd)
{
    int s = system(cmd);
    return s != -1 && WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

/* Run Chromium headless on the page with a fragment; out is a PNG to write
 * (screenshot) or, with dom, a file receiving the DOM.  A fresh profile per
 * run; no network services; software GL. */
static int browse(const char *fragment, const char *out, int dom)
{
    char cmd[4400], action[700];
    int k = run_count++;
    if (dom) snprintf(action, sizeof action, "--dump-dom 'file://%s/%s.html#%s' >'%s'", dir, page, fragment, out);
    else snprintf(action, sizeof action, "--screenshot='%s' 'file://%s/%s.html#%s'", out, dir, page, fragment);
    snprintf(cmd, sizeof cmd,
             "timeout 120 %s --headless --no-sandbox --disable-gpu --use-angle=swiftshader "
             "--enable-unsafe-swiftshader --disable-background-networking --disable-component-update "
             "--disable-sync --no-first-run --disable-extensions --user-data-dir='%s/profile%d' "
             "--window-size=%d,%d --hide-scrollbars --force-device-scale-factor=1 "
             "--virtual-time-budget=20000 --enable-logging=stderr --v=0 %s 2>'%s/chromium%d.log'",
             chromium, dir, k, shot_size, shot_size, action, dir, k);
    return sh(cmd);
}

static int shot(const char *fragment, ss_image *img)
{
    char png[600];
    snprintf(png, sizeof png, "%s/shot%d.png", dir, run_count);
    ss_error err = { 0 };
    if (browse(fragment, png, 0) != 0) return -1;
    return ss_png_read(img, png, &err) == SS_OK && img->width == (uint32_t)shot_size &&
           img->height == (uint32_t)shot_size ? 0 : -1;
}

static int render(const char *args, ss_image *img)
{
    char a[1200], png[600];
    snprintf(png, sizeof png, "%s/render%d.png", dir, run_count++);
    snprintf(a, sizeof a, "render '%s/default.obj' -o '%s' --size %dx%d %s", dir, png, SIZE, SIZE, args);
    cli_result r;
    if (cli_run(&r, a) != 0) { fprintf(stderr, "  render %s: %s\n", args, r.err); return -1; }
    ss_error err = { 0 };
    return ss_png_read(img, png, &err) == SS_OK ? 0 : -1;
}

static int is_bg(const uint8_t *p) { return p[0] >= 250 && p[1] >= 250 && p[2] >= 250; }

static int pdiff(const uint8_t *a, const uint8_t *b)
{
    int m = 0;
    for (int i = 0; i < 3; i++) {
        int d = abs((int)a[i] - (int)b[i]);
        if (d > m) m = d;
    }
    return m;
}

/* Colour difference (largest channel, 0..255) over the pixels in mask (or,
 * with mask NULL, where either image shows the surface): mean, 99th
 * percentile, maximum; returns the pixel count. */
typedef struct stats { double mean; int p99, max; long n; } stats;
static stats compare(const ss_image *a, const ss_image *b, const unsigned char *mask)
{
    stats s = { 0, 0, 0, 0 };
    long hist[256] = { 0 };
    double sum = 0;
    for (size_t i = 0; i < (size_t)a->width * a->height; i++) {
        const uint8_t *pa = a->rgb + 3 * i, *pb = b->rgb + 3 * i;
        if (mask ? !mask[i] : (is_bg(pa) && is_bg(pb))) continue;
        int d = pdiff(pa, pb);
        hist[d]++;
        sum += d;
        s.n++;
        if (d > s.max) s.max = d;
    }
    if (!s.n) return s;
    s.mean = sum / s.n;
    long acc = 0;
    for (int d = 0; d < 256; d++) {
        acc += hist[d];
        if (acc >= 0.99 * s.n) { s.p99 = d; break; }
    }
    return s;
}

static double coverage(const ss_image *a)
{
    long n = 0;
    for (size_t i = 0; i < (size_t)a->width * a->height; i++) n += !is_bg(a->rgb + 3 * i);
    return (double)n / ((double)a->width * a->height);
}

/* A cube with k x k quads per side pushed onto the unit sphere: eight
 * valence-3 vertices and regular quads between them, so that A4's b is 0
 * in the middle of every side. */
static int write_box(const char *path, int k)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    static int id[17][17][17];
    int n = 0;
    for (int x = 0; x <= k; x++)
        for (int y = 0; y <= k; y++)
            for (int z = 0; z <= k; z++) {
                id[x][y][z] = 0;
                if (x && y && z && x < k && y < k && z < k) continue;
                double c[3] = { x - k / 2.0, y - k / 2.0, z - k / 2.0 }, l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
                fprintf(f, "v %.9f %.9f %.9f\n", c[0] / l, c[1] / l, c[2] / l);
                id[x][y][z] = ++n;
            }
    for (int a = 0; a < 3; a++)
        for (int side = 0; side <= k; side += k)
            for (int i = 0; i < k; i++)
                for (int j = 0; j < k; j++) {
                    int q[4][2] = { { i, j }, { i + 1, j }, { i + 1, j + 1 }, { i, j + 1 } }, v[4];
                    for (int c = 0; c < 4; c++) {
                        int p[3];
                        p[a] = side;
                        p[(a + 1) % 3] = q[c][0];
                        p[(a + 2) % 3] = q[c][1];
                        v[c] = id[p[0]][p[1]][p[2]];
                    }
                    if (side) fprintf(f, "f %d %d %d %d\n", v[0], v[1], v[2], v[3]);
                    else fprintf(f, "f %d %d %d %d\n", v[3], v[2], v[1], v[0]);
                }
    return fclose(f) == 0 ? 0 : -1;
}

/* subshade view MESH -o dir/NAME.html: 1 done, 0 skip (skip_why says
 * why), -1 failed. */
static int make_page(const char *mesh, const char *name, const char *opts)
{
    cli_result cr;
    char args[1400];
    snprintf(args, sizeof args, "view '%s' -o '%s/%s.html' %s", mesh, dir, name, opts);
    if (cli_run(&cr, args) == 0) return 1;
    /* node/npm absent at build time: SKIP; a failed npm ci or bundle: FAIL */
    if (strstr(cr.err, "built without the viewer: node and npm were not found")) {
        snprintf(skip_why, sizeof skip_why, "the build had no node/npm, so the viewer page was not bundled");
        return 0;
    }
    fprintf(stderr, "  subshade %s failed: %s\n", args, cr.err);
    return -1;
}

/* Set up once: the default mesh as OBJ, its page, and whether the browser
 * can run; skip_why says why not. */
static int setup(void)
{
    static int done = 0, ok = 0;
    if (done) return ok;
    done = 1;
    if (have_cmd("chromium")) snprintf(chromium, sizeof chromium, "chromium");
    else if (have_cmd("chromium-browser")) snprintf(chromium, sizeof chromium, "chromium-browser");
    else {
        snprintf(skip_why, sizeof skip_why, "chromium not found (Debian: apt-get install chromium; .ci/run installs it)");
        return 0;
    }
    dir = cli_tmpdir();
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    char path[100];
    snprintf(path, sizeof path, "%.80s/default.obj", dir);
    ss_write_mesh w;
    if (!dir || ss_default_mesh(&m, &err) != SS_OK) { fprintf(stderr, "  no temporary directory or default mesh\n"); return ok = -1; }
    w = ss_write_mesh_of(&m);
    ss_result r = ss_write_obj(path, &w, NULL, &err);
    ss_mesh_free(&m);
    if (r != SS_OK) { fprintf(stderr, "  cannot write %s\n", path); return ok = -1; }
    char box[100];
    snprintf(box, sizeof box, "%.80s/box.obj", dir);
    if (write_box(box, 8)) { fprintf(stderr, "  cannot write %s\n", box); return ok = -1; }
    if ((ok = make_page(path, "view", "")) != 1) return ok;
    if ((ok = make_page(box, "box", "")) != 1) return ok;
    ok = make_page(box, "box1", "--levels 1");
    return ok;
}

#define NEED_BROWSER()                                   \
    do {                                                 \
        int s_ = setup();                                \
        if (s_ == 0) SS_SKIP("%.200s", skip_why);        \
        CHECK(s_ == 1, "setting up the pages failed");   \
        if (s_ != 1) return;                             \
    } while (0)

/* The page loads, draws and reports no error; the console stays clean. */
SS_TEST(view_page_loads_without_errors)
{
    NEED_BROWSER();
    char domf[600], logf[600];
    snprintf(domf, sizeof domf, "%s/dom.html", dir);
    int k = run_count;
    CHECK(browse("mode=ev&wire=control&split=1", domf, 1) == 0, "chromium --dump-dom failed");
    FILE *f = fopen(domf, "rb");
    static char buf[1 << 16];
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f) fclose(f);
    buf[n] = 0;
    CHECK(strstr(buf, "data-state=\"ready\"") != NULL, "the page did not reach its ready state");
    CHECK(strstr(buf, "data-errors") == NULL, "the page reported errors: %.300s",
          strstr(buf, "ss-status") ? strstr(buf, "ss-status") : "");
    snprintf(logf, sizeof logf, "%s/chromium%d.log", dir, k);
    f = fopen(logf, "rb");
    n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f) fclose(f);
    buf[n] = 0;
    /* Console messages are logged as "CONSOLE..." lines; SwiftShader's own
     * performance notes ("GL Driver Message") come from the browser, not
     * from the page. */
    for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n"))
        CHECK(!strstr(line, "CONSOLE") || strstr(line, "GL Driver Message"), "console output: %.400s", line);
}

/* The surface is drawn and covers what the software renderer covers. */
SS_TEST(view_draws_the_mesh_where_render_does)
{
    NEED_BROWSER();
    ss_image v = { 0 }, r = { 0 };
    CHECK(shot("field=A4&mode=shaded&ui=0", &v) == 0, "screenshot failed");
    CHECK(render("--normals A4", &r) == 0, "render failed");
    if (v.rgb && r.rgb) {
        double cv = coverage(&v), cr = coverage(&r);
        CHECK(cv > 0.2, "the mesh covers only %.3f of the screenshot", cv);
        CHECK(fabs(cv - cr) < 0.01, "coverage %.4f (view) against %.4f (render)", cv, cr);
    }
    ss_image_free(&v);
    ss_image_free(&r);
}

/* Same state, same picture: shaded, isophotes and reflection lines of n_L,
 * A3 and A4 (and the weight and angle maps) against `subshade render`, with the blend at the vertices as the
 * renderer does it (and per fragment, looser).  Tolerances (largest channel
 * difference, 0..255, over the pixels either picture covers): shaded mean
 * <= 1 and p99 <= 4, i.e. 8-bit rounding of float32 against double
 * arithmetic, with the silhouette's anti-aliasing (GPU multisampling
 * against 4 supersamples) in the last percent; colour maps p99 <= 6, as their
 * steep channels (up to 6.6 levels per percent of the mapped value) turn
 * float32 rounding of b or of the angle into a level or two more; band modes mean <= 1.5 and
 * p99 <= 40, because a pixel on a band edge is grey in proportion to the
 * band's coverage and the two filters measure the derivative differently
 * (the GPU's 2x2 pixel quads, the renderer's one-sided sample differences):
 * a few percent of the pixels sit on edges and may differ by up to a sixth
 * of the bands' contrast (0.015 .. 0.92 linear, about 240 levels). */
SS_TEST(view_matches_render_shaded_isophotes_reflection)
{
    NEED_BROWSER();
    static const struct { const char *frag, *args; double mean; int p99; } cases[] = {
        { "field=nL&mode=shaded&view=30,20", "--normals nL --mode shaded", 1.0, 4 },
        { "field=A4&p=1&mode=shaded&view=30,20", "--normals A4 --mode shaded", 1.0, 4 },
        { "field=A3&p=0.5&mode=shaded&view=-60,35&zoom=1.3", "--normals A3 --p 0.5 --view -60,35 --zoom 1.3", 1.0, 4 },
        { "field=A4&p=1&mode=isophotes&stripes=16", "--normals A4 --mode isophotes --stripes 16", 1.5, 40 },
        { "field=nL&mode=isophotes&stripes=12", "--normals nL --mode isophotes --stripes 12", 1.5, 40 },
        { "field=A4&p=1&mode=reflection&stripes=16", "--normals A4 --mode reflection --stripes 16", 1.5, 40 },
        { "field=A3&p=2&mode=reflection&stripes=10&dir=1,0,0", "--normals A3 --p 2 --mode reflection --stripes 10 --stripe-dir 1,0,0", 1.5, 40 },
        { "field=A3&p=1&mode=weights&bar=0", "--normals A3 --mode weights --no-colorbar", 1.0, 6 },
        { "field=A4&p=0.5&mode=angle&against=nL&range=10&bar=0", "--normals A4 --p 0.5 --mode angle --against nL --range 0,10 --no-colorbar", 1.0, 6 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_image v = { 0 }, r = { 0 };
        char frag[300];
        snprintf(frag, sizeof frag, "%s&blend=vertex&ui=0", cases[i].frag);
        CHECK(shot(frag, &v) == 0, "screenshot %s failed", frag);
        CHECK(render(cases[i].args, &r) == 0, "render %s failed", cases[i].args);
        if (!v.rgb || !r.rgb) continue;
        stats s = compare(&v, &r, NULL);
        printf("  %-60s mean %.3f p99 %d max %d over %ld px\n", cases[i].frag, s.mean, s.p99, s.max, s.n);
        CHECK(s.mean <= cases[i].mean && s.p99 <= cases[i].p99, "%s: mean %.3f (<= %.1f), p99 %d (<= %d)",
              cases[i].frag, s.mean, cases[i].mean, s.p99, cases[i].p99);
        /* per fragment against the renderer's per-vertex blend: close too */
        ss_image f = { 0 };
        snprintf(frag, sizeof frag, "%s&blend=fragment&ui=0", cases[i].frag);
        if (shot(frag, &f) == 0) {
            stats t = compare(&f, &r, NULL);
            printf("  %-60s (per fragment) mean %.3f p99 %d\n", "", t.mean, t.p99);
            CHECK(t.mean <= 2 * cases[i].mean, "per fragment %s: mean %.3f", cases[i].frag, t.mean);
        }
        ss_image_free(&f);
        ss_image_free(&v);
        ss_image_free(&r);
    }
}

/* Mask of b > 0 (support) and b = 0 from the weights map at a tiny p
 * (b^p ~ 1 wherever b > 0: yellow; 0 elsewhere: violet), eroded by two
 * pixels so the classes' edges are left out. */
static void masks(const ss_image *w, unsigned char *support, unsigned char *zero)
{
    static unsigned char cls[SIZE * SIZE];
    for (size_t i = 0; i < (size_t)SIZE * SIZE; i++) {
        const uint8_t *p = w->rgb + 3 * i;
        cls[i] = is_bg(p) ? 0 : p[1] > p[2] ? 1 : 2;
    }
    for (int y = 0; y < SIZE; y++)
        for (int x = 0; x < SIZE; x++) {
            int c = cls[y * SIZE + x], same = c != 0;
            for (int dy = -2; dy <= 2 && same; dy++)
                for (int dx = -2; dx <= 2 && same; dx++) {
                    int X = x + dx, Y = y + dy;
                    same = X >= 0 && Y >= 0 && X < SIZE && Y < SIZE && cls[Y * SIZE + X] == c;
                }
            support[y * SIZE + x] = same && c == 1;
            zero[y * SIZE + x] = same && c == 2;
        }
}

static long count(const unsigned char *m)
{
    long n = 0;
    for (size_t i = 0; i < (size_t)SIZE * SIZE; i++) n += m[i];
    return n;
}

/* The b > 0 and b = 0 masks of a field, seen with the reflection-line
 * camera (no colour bar, so the framing is the same). */
static int field_masks(const char *field, const char *view, unsigned char *sup, unsigned char *zero)
{
    ss_image w = { 0 };
    char f[300];
    snprintf(f, sizeof f, "field=%s&p=0.000001&mode=weights&bar=0%s", field, view);
    if (shot(f, &w) != 0) return -1;
    masks(&w, sup, zero);
    ss_image_free(&w);
    printf("  %s: b > 0 on %ld px, b = 0 on %ld px\n", field, count(sup), count(zero));
    return 0;
}

static const char *const VIEW = "&stripes=20&view=30,20&ui=0";

/* p changes the picture near the extraordinary points and nowhere b = 0
 * (A3: b falls smoothly from 1 at each extraordinary point to 0 on the
 * 2-ring, so every p gives another picture there). */
SS_TEST(view_p_changes_pixels_only_where_b_is_positive)
{
    NEED_BROWSER();
    static unsigned char sup[SIZE * SIZE], zero[SIZE * SIZE];
    ss_image lo = { 0 }, hi = { 0 };
    char f[300];
    CHECK(field_masks("A3", VIEW, sup, zero) == 0, "weights screenshot failed");
    snprintf(f, sizeof f, "field=A3&p=0.5&mode=reflection%s", VIEW);
    CHECK(shot(f, &lo) == 0, "p = 0.5 screenshot");
    snprintf(f, sizeof f, "field=A3&p=3&mode=reflection%s", VIEW);
    CHECK(shot(f, &hi) == 0, "p = 3 screenshot");
    if (lo.rgb && hi.rgb) {
        long nsup = count(sup), nzero = count(zero), changed = 0;
        CHECK(nsup > 2000 && nzero > 2000, "A3 shows b > 0 on %ld px and b = 0 on %ld px", nsup, nzero);
        for (size_t i = 0; i < (size_t)SIZE * SIZE; i++) changed += sup[i] && pdiff(lo.rgb + 3 * i, hi.rgb + 3 * i) > 16;
        stats out0 = compare(&lo, &hi, zero);
        printf("  p 0.5 vs 3: %ld of %ld px where b > 0 changed by > 16; where b = 0 max %d\n", changed, nsup, out0.max);
        CHECK(changed > nsup / 20, "p = 0.5 and p = 3 differ in only %ld of %ld pixels where b > 0", changed, nsup);
        CHECK(out0.max == 0, "p changed pixels where b = 0 (max difference %d)", out0.max);
    }
    ss_image_free(&lo);
    ss_image_free(&hi);
}

/* A4 at p -> 0 is n_S wherever b > 0 (b^p -> 1) and n_L where b = 0. */
SS_TEST(view_a4_at_p_to_zero_is_ns_and_at_b_zero_is_nl)
{
    NEED_BROWSER();
    static unsigned char sup[SIZE * SIZE], zero[SIZE * SIZE];
    ss_image tiny = { 0 }, ns = { 0 }, nl = { 0 };
    char f[300];
    const char *view = "&stripes=20&view=30,20&ui=0";
    page = "box";
    CHECK(field_masks("A4", view, sup, zero) == 0, "weights screenshot failed");
    snprintf(f, sizeof f, "field=A4&p=0.000001&mode=reflection%s", view);
    CHECK(shot(f, &tiny) == 0, "p -> 0 screenshot");
    snprintf(f, sizeof f, "field=nS&mode=reflection%s", view);
    CHECK(shot(f, &ns) == 0, "nS screenshot");
    snprintf(f, sizeof f, "field=nL&mode=reflection%s", view);
    CHECK(shot(f, &nl) == 0, "nL screenshot");
    if (tiny.rgb && ns.rgb && nl.rgb) {
        CHECK(count(sup) > 2000 && count(zero) > 2000, "A4 shows b > 0 on %ld px and b = 0 on %ld px",
              count(sup), count(zero));
        stats a = compare(&tiny, &ns, sup), b = compare(&tiny, &nl, zero), c = compare(&ns, &nl, sup);
        /* the comparison can tell the fields apart where b > 0 */
        CHECK(c.p99 > 16, "n_S and n_L look alike where b > 0 (p99 %d): the test would not see a wrong blend", c.p99);
        printf("  A4 p->0 vs nS where b > 0: mean %.3f p99 %d; vs nL where b = 0: max %d\n", a.mean, a.p99, b.max);
        CHECK(a.mean <= 0.5 && a.p99 <= 2, "A4 at p -> 0 against n_S where b > 0: mean %.3f p99 %d", a.mean, a.p99);
        CHECK(b.max == 0, "A4 against n_L where b = 0: max difference %d", b.max);
    }
    ss_image_free(&tiny);
    ss_image_free(&ns);
    ss_image_free(&nl);
    page = "view";
}

/* Bad use is refused with status 2 before any work, naming the problem,
 * and leaves no file behind (needs no browser). */
SS_TEST(view_refuses_bad_use)
{
    const char *tmp = cli_tmpdir();
    CHECK(tmp != NULL, "no temporary directory");
    if (!tmp) return;
    char mesh[200], args[700], out[220];
    snprintf(mesh, sizeof mesh, "%s", cli_write_file(tmp, "cube.obj",
             "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    snprintf(out, sizeof out, "%s/out.html", tmp);
    static const struct { const char *opts, *says; } bad[] = {
        { "-o OUT --size 100x100", "--size does not apply" },
        { "-o OUT --samples 4", "--samples does not apply" },
        { "-o OUT --p-file PFILE", "--p-file is not supported" },
        { "-o OUT --mode zebra", "unknown render mode 'zebra'" },
        { "-o OUT --against A7", "--against must be" },
        { "-o OUT --p -1", "--p" },
        { "", "no output file given" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char opts[400];
        snprintf(opts, sizeof opts, "%s", bad[i].opts);
        char *o = strstr(opts, "OUT");
        if (o) {
            char rest[400];
            snprintf(rest, sizeof rest, "%s", o + 3);
            snprintf(o, sizeof opts - (size_t)(o - opts), "'%s'%s", out, rest);
        }
        o = strstr(opts, "PFILE");
        if (o) snprintf(o, sizeof opts - (size_t)(o - opts), "'%s'", cli_write_file(tmp, "p.txt", "0 2\n"));
        cli_result r;
        snprintf(args, sizeof args, "view '%s' %s", mesh, opts);
        CHECK(cli_run(&r, args) == 2, "%s: status %d", bad[i].opts, r.status);
        CHECK(strstr(r.err, bad[i].says) != NULL, "%s: message '%s'", bad[i].opts, r.err);
        CHECK(access(out, F_OK) != 0, "%s left %s behind", bad[i].opts, out);
    }
    cli_result r;
    snprintf(args, sizeof args, "view '%s' -o '%s/out.png'", mesh, tmp);
    CHECK(cli_run(&r, args) == 2 && strstr(r.err, "must end in .html"), "a .png output: %d %s", r.status, r.err);
    snprintf(args, sizeof args, "view '%s/missing.obj' -o '%s'", tmp, out);
    /* (a build without the viewer refuses before reading the mesh) */
    CHECK(cli_run(&r, args) == 2 && (strstr(r.err, "missing.obj") || strstr(r.err, "built without the viewer")),
          "a missing mesh: %d %s", r.status, r.err);
    CHECK(access(out, F_OK) != 0, "a failed run left %s behind", out);
    snprintf(args, sizeof args, "rm -rf '%s'", tmp);
    CHECK(system(args) == 0, "could not remove %s", tmp);
}

/* The blend is per fragment: on the coarse level-1 box, where a face spans
 * much of b's ramp, raising the interpolated b to the power p differs from
 * interpolating the vertices' b^p inside the support, and nowhere b = 0. */
SS_TEST(view_blends_per_fragment_not_per_vertex)
{
    NEED_BROWSER();
    static unsigned char sup[SIZE * SIZE], zero[SIZE * SIZE];
    ss_image fr = { 0 }, vx = { 0 };
    const char *view = "&stripes=24&view=30,20&ui=0";
    page = "box1";
    CHECK(field_masks("A4", view, sup, zero) == 0, "weights screenshot failed");
    CHECK(shot("field=A4&p=0.3&mode=reflection&blend=fragment&stripes=24&view=30,20&ui=0", &fr) == 0, "screenshot");
    CHECK(shot("field=A4&p=0.3&mode=reflection&blend=vertex&stripes=24&view=30,20&ui=0", &vx) == 0, "screenshot");
    if (fr.rgb && vx.rgb) {
        long changed = 0, nsup = count(sup);
        for (size_t i = 0; i < (size_t)SIZE * SIZE; i++) changed += sup[i] && pdiff(fr.rgb + 3 * i, vx.rgb + 3 * i) > 16;
        stats out0 = compare(&fr, &vx, zero);
        printf("  per fragment vs per vertex: %ld of %ld px where b > 0 differ by > 16; where b = 0 max %d\n",
               changed, nsup, out0.max);
        CHECK(changed >= 100, "per fragment and per vertex differ in only %ld of %ld pixels", changed, nsup);
        /* where b = 0 both are normalize(n_L), up to float rounding */
        CHECK(out0.max <= 1 && out0.n > 2000, "where b = 0 (%ld px) they differ by up to %d", out0.n, out0.max);
    }
    ss_image_free(&fr);
    ss_image_free(&vx);
    page = "view";
}

/* Pixels in the sharp-edge colour (infinitely sharp: orange, sRGB 255, 107, 0,
 * anti-aliased against the grey surface); the shaded grey and white never qualify. */
static long orange_pixels(const ss_image *a)
{
    long n = 0;
    for (size_t i = 0; i < (size_t)SIZE * SIZE; i++) {
        const uint8_t *p = a->rgb + 3 * i;
        n += p[0] >= 200 && p[1] >= 50 && p[1] <= 200 && p[2] <= 120 && p[0] - p[2] >= 100;
    }
    return n;
}

#define CUBE_OBJ "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n" \
                 "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"

/* The control net's sharp edges are drawn in their own colour: a cube with
 * all 12 edges tagged infinitely sharp shows them (on by default, and with
 * sharp=1), sharp=0 hides them; an untagged cube and the tagged one read
 * with --ignore-sharpness show none; --sharpen-angle marks the untagged one's. */
SS_TEST(view_marks_sharp_edges)
{
    NEED_BROWSER();
    char sharp[300], plain[300];
    snprintf(sharp, sizeof sharp, "%s", cli_write_file(dir, "sharpcube.obj", CUBE_OBJ
             "t crease 24/1/0 0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7 10\n"));
    snprintf(plain, sizeof plain, "%s", cli_write_file(dir, "plaincube.obj", CUBE_OBJ));
    static const struct { const char *mesh, *name, *opts, *frag; int expect; } cases[] = {
        { "sharpcube", "sharpcube", "", "", 1 },
        { "sharpcube", "sharpcube", "", "sharp=1&", 1 },
        { "sharpcube", "sharpcube", "", "sharp=0&", 0 },
        { "sharpcube", "sharpcube", "", "sharp=1&wire=control&", 1 },
        { "sharpcube", "ignored", "--ignore-sharpness", "sharp=1&", 0 },
        { "plaincube", "plaincube", "", "sharp=1&", 0 },
        { "plaincube", "angled", "--sharpen-angle 60", "", 1 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (i == 0 || strcmp(cases[i].name, cases[i - 1].name)) {
            int ok = make_page(strcmp(cases[i].mesh, "sharpcube") ? plain : sharp, cases[i].name, cases[i].opts);
            CHECK(ok == 1, "subshade view of %s %s", cases[i].mesh, cases[i].opts);
            if (ok != 1) return;
        }
        page = cases[i].name;
        char frag[300];
        snprintf(frag, sizeof frag, "%smode=shaded&view=30,20&ui=0", cases[i].frag);
        ss_image img = { 0 };
        CHECK(shot(frag, &img) == 0, "screenshot %s#%s failed", cases[i].name, frag);
        if (img.rgb) {
            long n = orange_pixels(&img);
            double cv = coverage(&img);
            printf("  %-10s %-20s #%-36s %ld sharp-coloured px, coverage %.3f\n", cases[i].name, cases[i].opts,
                   frag, n, cv);
            CHECK(cv > 0.2, "%s#%s: the cube covers only %.3f", cases[i].name, frag, cv);
            if (cases[i].expect) CHECK(n > 300, "%s#%s: only %ld pixels in the sharp colour", cases[i].name, frag, n);
            else CHECK(n == 0, "%s#%s: %ld pixels in the sharp colour", cases[i].name, frag, n);
        }
        ss_image_free(&img);
    }
    page = "view";
}

/* Pixels in a sharp colour (orange for infinitely sharp, lighter for
 * semi-sharp; anti-aliased against the surface, whose grey has red - blue
 * below 10) within `band` pixels of column x0, and in all. */
static void orange_near_column(const ss_image *a, int x0, int band, long *near, long *all)
{
    *near = *all = 0;
    for (uint32_t y = 0; y < a->height; y++)
        for (uint32_t x = 0; x < a->width; x++) {
            const uint8_t *p = a->rgb + 3 * ((size_t)y * a->width + x);
            int o = p[0] >= p[1] && p[0] - p[2] >= 40;
            *all += o;
            *near += o && abs((int)x - x0) <= band;
        }
}

/* The 8 x 8 box (as write_box) with its ring x = 0 (the vertices of grid
 * column 4 on the four sides around the x axis) tagged with sharpness s:
 * a closed crease in the plane x = 0, which the camera at azimuth 0 sees
 * edge-on as the picture's middle column. */
static int write_creased_box(const char *path, const char *plain, float s)
{
    FILE *in = fopen(plain, "rb"), *out = fopen(path, "w");
    if (!in || !out) { if (in) fclose(in); if (out) fclose(out); return -1; }
    char line[200];
    const int k = 8;
    while (fgets(line, sizeof line, in)) fputs(line, out);
    fclose(in);
    /* 0-based vertex numbers (as "t" tags count) in write_box's order (x, y, z loops, inner points
     * skipped) of the vertices with x = k/2, by their (y, z) */
    int id[9][9], n = 0;
    for (int x = 0; x <= k; x++)
        for (int y = 0; y <= k; y++)
            for (int z = 0; z <= k; z++) {
                if (x && y && z && x < k && y < k && z < k) continue;
                if (x == k / 2) id[y][z] = n;
                n++;
            }
    /* around the x axis: (y, z) runs the square's boundary */
    int yz[32][2], m = 0;
    for (int t = 0; t < k; t++) { yz[m][0] = t; yz[m++][1] = 0; }
    for (int t = 0; t < k; t++) { yz[m][0] = k; yz[m++][1] = t; }
    for (int t = k; t > 0; t--) { yz[m][0] = t; yz[m++][1] = k; }
    for (int t = k; t > 0; t--) { yz[m][0] = 0; yz[m++][1] = t; }
    fprintf(out, "t crease %d/1/0", 2 * m);
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m;
        fprintf(out, " %d %d", id[yz[i][0]][yz[i][1]], id[yz[j][0]][yz[j][1]]);
    }
    fprintf(out, " %g\n", s);
    return fclose(out) == 0 ? 0 : -1;
}

/* Sharp edges on the level-L surface: the box creased along its ring x = 0
 * shows the sharp colour in the picture's middle column and nowhere else
 * (sharp=level); a semi-sharp crease of 1 has decayed by level 3 (none on
 * the surface, while the control net still shows it); one of 5 still has
 * sharpness 2 at level 3 and is marked; the smooth box shows none. */
SS_TEST(view_marks_sharp_edges_on_the_surface)
{
    NEED_BROWSER();
    char plain[200], inf[200], semi1[200], semi5[200];
    snprintf(plain, sizeof plain, "%.80s/box.obj", dir);
    snprintf(inf, sizeof inf, "%.80s/crease10.obj", dir);
    snprintf(semi1, sizeof semi1, "%.80s/crease1.obj", dir);
    snprintf(semi5, sizeof semi5, "%.80s/crease5.obj", dir);
    CHECK(write_creased_box(inf, plain, 10) == 0 && write_creased_box(semi1, plain, 1) == 0 &&
          write_creased_box(semi5, plain, 5) == 0, "cannot write the creased boxes");
    static const struct { const char *mesh, *frag; int expect; } cases[] = {
        { "crease10", "", 1 },            /* the default shows them on the surface */
        { "crease10", "sharp=level&", 1 },
        { "crease10", "sharp=none&", 0 },
        { "crease1", "sharp=level&", 0 }, /* decayed to 0 before level 3 */
        { "crease1", "sharp=control&", 1 },
        { "crease5", "sharp=level&", 1 },
        { "box", "sharp=level&", 0 },
    };
    const char *last = "";
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (strcmp(last, cases[i].mesh) && strcmp(cases[i].mesh, "box")) {
            char mesh[200];
            snprintf(mesh, sizeof mesh, "%.80s/%s.obj", dir, cases[i].mesh);
            int ok = make_page(mesh, cases[i].mesh, "--levels 3");
            CHECK(ok == 1, "subshade view of %s", cases[i].mesh);
            if (ok != 1) return;
        }
        last = cases[i].mesh;
        page = cases[i].mesh;
        char frag[300];
        snprintf(frag, sizeof frag, "%smode=shaded&view=0,0&ui=0", cases[i].frag);
        ss_image img = { 0 };
        CHECK(shot(frag, &img) == 0, "screenshot %s#%s failed", page, frag);
        if (img.rgb) {
            long near, all;
            orange_near_column(&img, SIZE / 2, 3, &near, &all);
            printf("  %-9s #%-40s %ld sharp-coloured px, %ld within 3 px of the middle column\n", page, frag,
                   all, near);
            if (cases[i].expect) {
                /* the ring seen edge-on spans most of the picture's height */
                CHECK(near > SIZE / 2, "%s#%s: only %ld sharp-coloured pixels on the crease", page, frag, near);
                CHECK(all - near <= all / 50, "%s#%s: %ld of %ld sharp-coloured pixels off the crease", page,
                      frag, all - near, all);
            } else {
                CHECK(all == 0, "%s#%s: %ld pixels in the sharp colour", page, frag, all);
            }
        }
        ss_image_free(&img);
    }
    page = "view";
}

/* The page's vertex entries (sectors when ss_shade split vertices) and the
 * level-L vertex count, read from its index. */
static int page_counts(const char *name, unsigned long *entries, unsigned long *vertices)
{
    char path[300];
    snprintf(path, sizeof path, "%s/%s.html", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    static char buf[1 << 21];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    const char *m = strstr(buf, "id=\"ss-meta\">"), *v = m ? strstr(m, "\"numVertices\": ") : NULL,
               *p = m ? strstr(m, "\"position\": [0, ") : NULL;
    if (!v || !p) return -1;
    *vertices = strtoul(v + strlen("\"numVertices\": "), NULL, 10);
    *entries = strtoul(p + strlen("\"position\": [0, "), NULL, 10) / 3;
    return 0;
}

/* Split normals: on the cube with all 12 edges infinitely sharp, each flat
 * face shows one colour right up to the crease when the page's vertices are
 * ss_shade's sectors (one n_L per face at the edge vertices), not a ramp
 * over the faces next to it, as one normal per vertex gives.  Seen from
 * azimuth 45 orthographically the front edge is the middle column.  Until
 * ss_shade fills corner_sector the page has no sectors and this is skipped. */
SS_TEST(view_sector_normals_keep_creases_crisp)
{
    NEED_BROWSER();
    char mesh[300];
    snprintf(mesh, sizeof mesh, "%s", cli_write_file(dir, "crispcube.obj", CUBE_OBJ
             "t crease 24/1/0 0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7 10\n"));
    int ok = make_page(mesh, "crispcube", "--levels 2");
    CHECK(ok == 1, "subshade view of the creased cube");
    if (ok != 1) return;
    page = "crispcube";
    ss_image img = { 0 };
    CHECK(shot("field=nL&mode=shaded&view=45,0&ortho=1&sharp=none&ui=0", &img) == 0, "screenshot failed");
    unsigned long entries = 0, vertices = 0;
    CHECK(page_counts("crispcube", &entries, &vertices) == 0, "cannot read the page's index");
    int worst = 0;
    for (int y = SIZE / 2 - 40; img.rgb && y <= SIZE / 2 + 40; y++)
        for (int side = -1; side <= 1; side += 2) {
            const uint8_t *far = img.rgb + 3 * ((size_t)y * SIZE + (size_t)(SIZE / 2 + side * 45));
            for (int d = 2; d <= 40; d++) {
                int px = pdiff(img.rgb + 3 * ((size_t)y * SIZE + (size_t)(SIZE / 2 + side * d)), far);
                if (px > worst) worst = px;
            }
        }
    printf("  %lu page vertices for %lu level-L vertices; colour off each face's within 40 px of the "
           "crease: up to %d levels\n", entries, vertices, worst);
    ss_image_free(&img);
    page = "view";
    if (entries == vertices) SS_SKIP("ss_shade split no vertex into sectors (corner_sector is NULL), so the page "
                                     "has one normal per vertex");
    CHECK(entries > vertices, "the page has fewer vertices (%lu) than level L (%lu)", entries, vertices);
    CHECK(worst <= 2, "the faces beside the crease are not flat-shaded: %d levels off", worst);
}

/* Firefox: the same pages from file://, driven through Marionette
 * (tests/support/firefox_shot.py).  Headless Firefox on Linux creates no
 * WebGL context without a GPU, so it runs on a virtual X display (Xvfb)
 * with Mesa's software rasteriser when xvfb-run is there.  The pictures
 * must show the mesh and match Chromium's (SwiftShader): the same shaders
 * on two software rasterisers, so shaded pictures differ by float rounding
 * and the silhouette's multisampling (mean <= 0.5, p99 <= 3 levels) and
 * band pictures also on band edges, where the 2x2-quad derivatives round
 * differently (mean <= 1, p99 <= 16: a fifteenth of the bands' contrast). */
SS_TEST(view_opens_in_firefox)
{
    NEED_BROWSER();
    const char *ff = have_cmd("firefox-esr") ? "firefox-esr" : have_cmd("firefox") ? "firefox" : NULL;
    const char *script = "tests/support/firefox_shot.py";
    if (!ff) SS_SKIP("firefox not found (Debian: apt-get install firefox-esr; .ci/run installs it)");
    if (!have_cmd("python3")) SS_SKIP("python3 not found (it drives Firefox through Marionette)");
    if (access(script, R_OK) != 0) SS_SKIP("%s not found: run the test from the source tree", script);
    static const struct { const char *frag; double mean; int p99; } cases[] = {
        { "ui=0", 0.5, 3 },
        { "field=A4&p=0.5&mode=shaded&view=-60,35&ui=0", 0.5, 3 },
        { "field=A4&p=1&mode=reflection&stripes=16&ui=0", 1.0, 16 },
        { "field=nL&mode=isophotes&stripes=12&ui=0", 1.0, 16 },
    };
    enum { N = sizeof cases / sizeof cases[0] };
    char cmd[4000], pngs[N][600];
    int xvfb = have_cmd("xvfb-run");
    int o = snprintf(cmd, sizeof cmd, "%s SS_FIREFOX=%s LIBGL_ALWAYS_SOFTWARE=1 timeout 300 python3 %s%s %d %d",
                     xvfb ? "xvfb-run -a -s '-screen 0 1280x1024x24' env" : "env", ff, script,
                     xvfb ? "" : " --headless", FF_SIZE, FF_SIZE);
    for (int i = 0; i < N; i++) {
        snprintf(pngs[i], sizeof pngs[i], "%s/firefox%d.png", dir, i);
        o += snprintf(cmd + o, sizeof cmd - (size_t)o, " 'file://%s/view.html#%s' '%s'", dir, cases[i].frag, pngs[i]);
    }
    snprintf(cmd + o, sizeof cmd - (size_t)o, " 2>'%s/firefox.log'", dir);
    int st = sh(cmd);
    if (st == 3) {
        if (xvfb) CHECK(0, "Firefox on Xvfb has no WebGL (see %s/firefox.log)", dir);
        else SS_SKIP("headless Firefox has no WebGL without a GPU (no xvfb-run to give it a virtual "
                     "display: apt-get install xvfb; .ci/run installs it)");
    }
    CHECK(st == 0, "firefox_shot.py failed with status %d (see %s/firefox.log)", st, dir);
    if (st != 0) return;
    shot_size = FF_SIZE;
    for (int i = 0; i < N; i++) {
        ss_image f = { 0 }, c = { 0 };
        ss_error err = { 0 };
        CHECK(ss_png_read(&f, pngs[i], &err) == SS_OK && f.width == FF_SIZE && f.height == FF_SIZE,
              "%s: not a %dx%d PNG", pngs[i], FF_SIZE, FF_SIZE);
        CHECK(shot(cases[i].frag, &c) == 0, "Chromium screenshot %s failed", cases[i].frag);
        if (f.rgb && c.rgb && f.width == FF_SIZE && f.height == FF_SIZE) {
            double cf = coverage(&f), cc = coverage(&c);
            stats s = compare(&f, &c, NULL);
            printf("  firefox #%-46s coverage %.4f (chromium %.4f), mean %.3f p99 %d max %d\n", cases[i].frag,
                   cf, cc, s.mean, s.p99, s.max);
            CHECK(cf > 0.2, "#%s: the mesh covers only %.3f of Firefox's picture", cases[i].frag, cf);
            CHECK(fabs(cf - cc) < 0.01, "#%s: coverage %.4f (Firefox) against %.4f (Chromium)", cases[i].frag, cf, cc);
            CHECK(s.mean <= cases[i].mean && s.p99 <= cases[i].p99, "#%s: Firefox against Chromium: mean %.3f "
                  "(<= %.1f), p99 %d (<= %d)", cases[i].frag, s.mean, cases[i].mean, s.p99, cases[i].p99);
        }
        ss_image_free(&f);
        ss_image_free(&c);
    }
    shot_size = SIZE;
}

/* The camera conventions of `render` (issue 27): a page made with --view
 * NAME, --up, --focus-vertex / --target, --zoom and --shininess opens framed
 * as `subshade render` draws with the same options; the fragment's up=,
 * view=NAME and target= do the same on the default page. */
SS_TEST(view_frames_like_render_with_up_target_and_named_views)
{
    NEED_BROWSER();
    static const struct { const char *opts, *frag; } cases[] = {
        { "--view front --up z --focus-vertex 0 --zoom 0.8 --shininess 200", NULL },
        { "--view top --up x --target 0.2,0.1,0.3,0.9", NULL },
        { "--view left --up -y --ortho", NULL },
        { "--view right --up z --target 0.5,0,0", "view=right&up=z&target=0.5,0,0" },
    };
    char src[300];
    snprintf(src, sizeof src, "%s/default.obj", dir);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char name[32], frag[300];
        snprintf(name, sizeof name, "framed%zu", i);
        if (!cases[i].frag) {
            int k = make_page(src, name, cases[i].opts);
            CHECK(k == 1, "view %s failed", cases[i].opts);
            if (k != 1) continue;
            page = name;
        }
        snprintf(frag, sizeof frag, "%s%sblend=vertex&ui=0", cases[i].frag ? cases[i].frag : "",
                 cases[i].frag ? "&" : "");
        ss_image v = { 0 }, r = { 0 };
        CHECK(shot(frag, &v) == 0, "screenshot %s failed", cases[i].opts);
        CHECK(render(cases[i].opts, &r) == 0, "render %s failed", cases[i].opts);
        page = "view";
        if (!v.rgb || !r.rgb) continue;
        stats st = compare(&v, &r, NULL);
        double cv = coverage(&v), cr = coverage(&r);
        printf("  %-60s mean %.3f p99 %d, coverage %.3f / %.3f\n", cases[i].opts, st.mean, st.p99, cv, cr);
        CHECK(cr > 0.05 && fabs(cv - cr) < 0.01, "%s: coverage %.4f (view) against %.4f (render)",
              cases[i].opts, cv, cr);
        CHECK(st.mean <= 1.0 && st.p99 <= 4, "%s: mean %.3f (<= 1), p99 %d (<= 4)", cases[i].opts, st.mean, st.p99);
        ss_image_free(&v);
        ss_image_free(&r);
    }
}

int main(void)
{
    SS_RUN(view_refuses_bad_use);
    SS_RUN(view_page_loads_without_errors);
    SS_RUN(view_draws_the_mesh_where_render_does);
    SS_RUN(view_matches_render_shaded_isophotes_reflection);
    SS_RUN(view_p_changes_pixels_only_where_b_is_positive);
    SS_RUN(view_a4_at_p_to_zero_is_ns_and_at_b_zero_is_nl);
    SS_RUN(view_blends_per_fragment_not_per_vertex);
    SS_RUN(view_marks_sharp_edges);
    SS_RUN(view_marks_sharp_edges_on_the_surface);
    SS_RUN(view_sector_normals_keep_creases_crisp);
    SS_RUN(view_opens_in_firefox);
    SS_RUN(view_frames_like_render_with_up_target_and_named_views);
    if (dir) {
        char cmd[700];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
    }
    SS_TEST_EXIT();
}
