/* `subshade info`: the reported counts, histograms, boundary loops,
 * components and genus on shapes whose answers are known in closed form, and
 * for every kind of bad input exit status 2 with a message naming the place. */
#include "check.h"
#include "cli_run.h"

#include <stdio.h>
#include <string.h>

static const char *dir;

static int contains(const char *s, const char *sub) { return strstr(s, sub) != NULL; }

/* Run info on text written to dir/name. */
static int info(cli_result *r, const char *name, const char *text, const char *opts)
{
    char path[512], args[1200];
    snprintf(path, sizeof path, "%s", cli_write_file(dir, name, text));
    snprintf(args, sizeof args, "info '%s' %s", path, opts);
    return cli_run(r, args);
}

#define CUBE_V "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
static const char *cube = CUBE_V "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

/* A torus of n x n quads, V - E + F = 0: genus 1. */
static void torus(char *buf, size_t cap, int n)
{
    size_t len = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double u = 6.283185307179586 * i / n, v = 6.283185307179586 * j / n;
            len += (size_t)snprintf(buf + len, cap - len, "v %.6f %.6f %.6f\n", (2 + cos(v)) * cos(u),
                                    (2 + cos(v)) * sin(u), sin(v));
        }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            int a = i * n + j, b = ((i + 1) % n) * n + j, c = ((i + 1) % n) * n + (j + 1) % n, d = i * n + (j + 1) % n;
            len += (size_t)snprintf(buf + len, cap - len, "f %d %d %d %d\n", a + 1, b + 1, c + 1, d + 1);
        }
}

SS_TEST(cube_counts_and_genus)
{
    cli_result r;
    CHECK(info(&r, "cube.obj", cube, "") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "vertices 8, faces 6, edges 12, corners 24"), "%s", r.out);
    CHECK(contains(r.out, "face sizes (size:count): 4:6"), "face histogram: %s", r.out);
    CHECK(contains(r.out, "valence, interior (valence:count): 3:8"), "valence histogram: %s", r.out);
    CHECK(contains(r.out, "extraordinary vertices (catmark): 8"), "catmark extraordinary: %s", r.out);
    CHECK(contains(r.out, "boundary loops: 0"), "loops: %s", r.out);
    CHECK(contains(r.out, "closed, chi 2, genus 0, faces wound outward"), "genus: %s", r.out);
    /* The same cube wound the other way round. */
    const char *inward = CUBE_V "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
    CHECK(info(&r, "inward.obj", inward, "--json") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "\"genus\": 0, \"volume\": -8}"), "volume of the 2x2x2 cube wound inward: %s", r.out);
}

SS_TEST(torus_is_genus_one_and_regular)
{
    static char buf[1 << 16];
    torus(buf, sizeof buf, 8);
    cli_result r;
    CHECK(info(&r, "torus.obj", buf, "--json") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "\"vertices\": 64, \"faces\": 64, \"edges\": 128, \"corners\": 256, \"unused_vertices\": 0"), "%s", r.out);
    CHECK(contains(r.out, "\"extraordinary_catmark\": {\"count\": 0"), "a quad torus is regular: %s", r.out);
    CHECK(contains(r.out, "\"extraordinary_loop\": {\"count\": 64"), "valence 4 is irregular for Loop: %s", r.out);
    CHECK(contains(r.out, "\"closed\": true, \"euler\": 0, \"genus\": 1"), "%s", r.out);
}

SS_TEST(open_box_and_two_components)
{
    /* The cube without its top (face 2) plus a separate triangle. */
    const char *text = CUBE_V "v 5 5 5\nv 6 5 5\nv 5 6 5\n"
                       "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 9 10 11\n";
    cli_result r;
    CHECK(info(&r, "open.obj", text, "") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "boundary loops: 2 (edges: 4 3)") || contains(r.out, "boundary loops: 2 (edges: 3 4)"), "%s", r.out);
    CHECK(contains(r.out, "components: 2"), "%s", r.out);
    CHECK(contains(r.out, "component 0: V 8 E 12 F 5, 1 boundary loops, chi 1, genus 0"), "%s", r.out);
    CHECK(contains(r.out, "component 1: V 3 E 3 F 1, 1 boundary loops, chi 1, genus 0"), "%s", r.out);
    CHECK(contains(r.out, "valence, boundary (valence:count): 2:3 3:4"), "%s", r.out);
}

SS_TEST(warnings_are_reported)
{
    const char *text = CUBE_V "v 9 9 9\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nfoo bar\n";
    cli_result r;
    CHECK(info(&r, "warn.obj", text, "") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "warnings: 2"), "%s", r.out);
    CHECK(contains(r.out, "vertex 8 is unused"), "%s", r.out);
    CHECK(contains(r.out, "corners 24 (1 vertices unused)"), "%s", r.out);
    CHECK(contains(r.out, "euler characteristic: 2\n"), "the unused vertex is not part of the surface: %s", r.out);
    CHECK(contains(r.out, "warn.obj:16: unknown statement 'foo' ignored"), "%s", r.out);
}

SS_TEST(orientation_error_and_repair)
{
    const char *text = CUBE_V "f 1 4 3 2\nf 5 6 7 8\nf 1 5 6 2\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    cli_result r;
    CHECK(info(&r, "flip.obj", text, "") == 2, "status %d", r.status);
    CHECK(contains(r.err, "edge (0,1)") && contains(r.err, "face 2 (") && contains(r.err, "flip.obj:11)") &&
          contains(r.err, "inconsistent orientation"), "%s", r.err);
    CHECK(info(&r, "flip.obj", text, "--fix-orientation") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "orientation repaired: 1 face flipped"), "%s", r.out);
    CHECK(contains(r.out, "closed, chi 2, genus 0"), "%s", r.out);
}

/* Bad inputs: status 2 and the place in the message. */
SS_TEST(bad_inputs_exit_2_naming_the_place)
{
    struct { const char *name, *text, *what; } cases[] = {
        { "zero.obj", CUBE_V "f 1 2 0\n", "zero.obj:9: vertex index 0 is invalid" },
        { "range.obj", CUBE_V "f 1 4 3 2\nf 1 2 99\n", "face 1 (" },
        { "few.obj", CUBE_V "f 1 2\n", "has 2 corners" },
        { "rep.obj", CUBE_V "f 1 2 2 3\n", "vertex 1 appears twice" },
        { "nan.obj", "v 0 0 nan\n", "nan.obj:1:" },
        { "huge.obj", "v 0 0 1e300\n", "huge.obj:1:" },
        { "empty.obj", "# nothing\n", "empty mesh" },
        { "trunc.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nend_header\n\1\2\3", "trunc.ply:3: element of 3 items cannot fit" },
        { "trunc2.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n1 0 0\n0 1   ", "trunc2.ply:10: file ends in vertex 2" },
        { "count.off", "OFF\n2000000000 1 0\n0 0 0\n", "count.off:2: header announces" },
        { "sharp.obj", CUBE_V "f 1 4 3 2\nfs 1 1 1\nfs 1 1 1\n", "sharp.obj:11: sharpness given for face 1 but the mesh has only 1" },
        { "crease.obj", CUBE_V "f 1 4 3 2\nt crease 2/1/0 0 6 1\n", "crease.obj:10: crease edge (0,6)" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cli_result r;
        int s = info(&r, cases[i].name, cases[i].text, "");
        CHECK(s == 2, "%s: status %d (%s)", cases[i].name, s, r.err);
        CHECK(contains(r.err, cases[i].what), "%s: '%s' lacks '%s'", cases[i].name, r.err, cases[i].what);
    }
    cli_result r;
    CHECK(cli_run(&r, "info /nonexistent/mesh.obj") == 2 && contains(r.err, "/nonexistent/mesh.obj: cannot open"),
          "missing file: %d %s", r.status, r.err);
    CHECK(cli_run(&r, "info") == 2 && contains(r.err, "no mesh"), "no argument: %d %s", r.status, r.err);
    CHECK(cli_run(&r, "info x.obj --bogus") == 2 && contains(r.err, "--bogus"), "bad option: %d %s", r.status, r.err);
}

/* The sharpness report: tagged edges and corners with their histogram, and
 * OpenSubdiv's rule at the vertices they touch; --sharpen-angle and
 * --ignore-sharpness change the report as they say. */
/* Non-manifold input is taken as OpenSubdiv takes it: split into fans, sharpened, reported. */
SS_TEST(non_manifold_input_is_split_and_reported)
{
    cli_result r;
    const char *book = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
    CHECK(info(&r, "book.obj", book, "") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "vertices 9,") && contains(r.out, "non-manifold: 1 edges with more than two faces") &&
              contains(r.out, "corner 6 (0 1 5 6 7 8)"),
          "%s", r.out);
    const char *bow = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n";
    CHECK(info(&r, "bow.obj", bow, "--ignore-sharpness") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "vertices 6,") && contains(r.out, "1 vertices split into one per fan (1 new)") &&
              contains(r.out, "corner 2 (0 5)"),
          "the split's sharpening survives --ignore-sharpness: %s", r.out);
    /* every command runs on it: subdivide, shade with every field, render */
    char path[512], args[1400];
    snprintf(path, sizeof path, "%s", cli_write_file(dir, "fin.obj",
             "v 0 0 0\nv 0 1 0\nv 0 2 0\nv 1 0 0\nv 1 1 0\nv 1 2 0\nv -0.5 0 0.8\nv -0.5 1 0.8\n"
             "v -0.5 2 0.8\nv -0.5 0 -0.8\nv -0.5 1 -0.8\nv -0.5 2 -0.8\nf 1 4 5 2\nf 2 5 6 3\nf 1 7 8 2\n"
             "f 2 8 9 3\nf 1 10 11 2\nf 2 11 12 3\n"));
    const char *cmds[] = { "subdivide '%s' -o '%s/fin2.obj' --levels 3 --limit",
                           "shade '%s' -o '%s/fin2.ply' --levels 3 --all-fields",
                           "render '%s' -o '%s/fin2.png' --levels 2 --size 64x64" };
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        snprintf(args, sizeof args, cmds[i], path, dir);
        CHECK(cli_run(&r, args) == 0 && contains(r.err, "non-manifold"), "%s: status %d: %s", args, r.status, r.err);
    }
}

SS_TEST(sharp_features_are_reported)
{
    /* cube edges (0,1) and (1,2) of sharpness 2 and 10, vertex 6 a corner of 3.5:
     * 0 and 2 are darts, 1 a crease, 6 a corner */
    char text[1024];
    snprintf(text, sizeof text, "%st crease 4/2/0 0 1 1 2 2 10\nt corner 1/1/0 6 3.5\n", cube);
    cli_result r;
    CHECK(info(&r, "sharp.obj", text, "") == 0, "status %d: %s", r.status, r.err);
    CHECK(contains(r.out, "sharp edges: 2 (sharpness:count (1,2]:1 inf:1), sharp corners: 1 ((3,4]:1)"),
          "edges: %s", r.out);
    CHECK(contains(r.out, "dart 2 (0 2), crease 1 (1), corner 1 (6)"), "rules: %s", r.out);
    CHECK(info(&r, "sharp.obj", text, "--json") == 0 &&
              contains(r.out, "\"sharpness\": {\"edges\": 2, \"edge_histogram\": {\"(1,2]\": 1, \"inf\": 1}") &&
              contains(r.out, "\"dart\": {\"count\": 2, \"first\": [0, 2]}"),
          "json: %s", r.out);
    CHECK(info(&r, "sharp.obj", text, "--ignore-sharpness") == 0 &&
              contains(r.out, "sharp edges: 0 (sharpness:count -), sharp corners: 0 (-)") &&
              contains(r.out, "dart 0, crease 0, corner 0"), "ignored: %s", r.out);
    /* a cube's dihedral angles are 90 degrees: all 12 edges above 89, none above 91 */
    CHECK(info(&r, "sharp.obj", cube, "--sharpen-angle 89") == 0 && contains(r.out, "sharp edges: 12 (sharpness:count inf:12)") &&
              contains(r.out, "corner 8 (0 1 2 3 4 5 6 7)"), "sharpened 89: %s", r.out);
    CHECK(info(&r, "sharp.obj", cube, "--sharpen-angle 91") == 0 && contains(r.out, "sharp edges: 0"), "sharpened 91: %s", r.out);
    CHECK(info(&r, "sharp.obj", cube, "--sharpen-angle 200") == 2 && contains(r.err, "--sharpen-angle"), "bad angle: %s", r.err);
}

int main(void)
{
    dir = cli_tmpdir();
    if (!dir) { printf("FAIL cli_info: no temporary directory\n"); return 1; }
    SS_RUN(cube_counts_and_genus);
    SS_RUN(torus_is_genus_one_and_regular);
    SS_RUN(open_box_and_two_components);
    SS_RUN(warnings_are_reported);
    SS_RUN(orientation_error_and_repair);
    SS_RUN(bad_inputs_exit_2_naming_the_place);
    SS_RUN(sharp_features_are_reported);
    SS_RUN(non_manifold_input_is_split_and_reported);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
    SS_TEST_EXIT();
}
