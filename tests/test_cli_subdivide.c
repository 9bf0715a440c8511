/* `subshade subdivide`: output sizes, exact round-trip of the written numbers,
 * limit normals, and the errors for bad input (exit status 2, message, no
 * output file left behind). */
#include "check.h"
#include "cli_run.h"
#include "shapes.h"
#include "subshade.h"

#include <stdlib.h>
#include <unistd.h>

static const char *cube_obj =
    "# unit cube\n"
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

static int count_prefix(const char *path, const char *prefix)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[512];
    int n = 0;
    size_t k = strlen(prefix);
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, prefix, k)) n++;
    fclose(f);
    return n;
}

SS_TEST(catmark_levels_give_expected_counts)
{
    const char *dir = cli_tmpdir();
    char in[512], out[600], args[1400];
    snprintf(in, sizeof in, "%s", cli_write_file(dir, "cube.obj", cube_obj));
    snprintf(out, sizeof out, "%s/cube2.obj", dir);
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --levels 2", in, out);
    cli_result r;
    CHECK(cli_run(&r, args) == 0, "status %d: %s", r.status, r.err);
    /* cube: V 8 F 6 E 12 -> level 1: V 26 F 24 E 48 -> level 2: V 98 F 96 */
    CHECK(count_prefix(out, "v ") == 98, "vertices %d", count_prefix(out, "v "));
    CHECK(count_prefix(out, "f ") == 96, "faces %d", count_prefix(out, "f "));
    CHECK(count_prefix(out, "vn ") == 0, "no normals without --limit");
}

SS_TEST(obj_numbers_round_trip_the_computed_doubles)
{
    const char *dir = cli_tmpdir();
    char in[512], out[600], args[1400];
    snprintf(in, sizeof in, "%s", cli_write_file(dir, "cube.obj", cube_obj));
    snprintf(out, sizeof out, "%s/lim.obj", dir);
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --levels 2 --limit", in, out);
    cli_result r;
    CHECK(cli_run(&r, args) == 0, "status %d: %s", r.status, r.err);
    /* the same computation through the library */
    ss_mesh m = { 0 };
    ss_error e = { 0 };
    CHECK(ss_mesh_alloc(&m, 8, 6, 24, &e) == SS_OK, "%s", e.message);
    static const double p[24] = { -1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1,
                                  -1, -1, 1,  1, -1, 1,  1, 1, 1,  -1, 1, 1 };
    static const uint32_t fv[24] = { 0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7 };
    memcpy(m.positions, p, sizeof p);
    memcpy(m.face_verts, fv, sizeof fv);
    for (uint32_t f = 0; f <= 6; f++) m.face_start[f] = 4 * f;
    ss_refine_options o = { 0 };
    o.levels = 2;
    ss_refiner ref;
    CHECK(ss_refiner_build(&ref, &m, &o, &e) == SS_OK, "%s", e.message);
    double *pos = NULL;
    ss_refine_data(&ref, 0, 2, m.positions, 3, &pos, &e);
    ss_limit_stencils ls;
    CHECK(ss_limit_stencils_build(&ls, &ref.level[2], SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 1, &e) == SS_OK, "%s",
          e.message);
    uint32_t nv = ref.level[2].num_vertices;
    double *lp = malloc(nv * 3 * sizeof *lp), *ln = malloc(nv * 3 * sizeof *ln);
    ss_limit_desc ld = { .points = pos, .position = lp, .normal = ln, .stencils = &ls };
    CHECK(ss_limit_eval(NULL, &ld, &e) == SS_OK, "%s", e.message);
    FILE *f = fopen(out, "r");
    CHECK(f != NULL, "output missing");
    char line[512];
    uint32_t iv = 0, in_ = 0;
    int exact = 1, unit = 1;
    while (f && fgets(line, sizeof line, f)) {
        double a, b, c;
        if (sscanf(line, "v %lf %lf %lf", &a, &b, &c) == 3 && iv < nv) {
            exact &= a == lp[3 * iv] && b == lp[3 * iv + 1] && c == lp[3 * iv + 2];
            iv++;
        } else if (sscanf(line, "vn %lf %lf %lf", &a, &b, &c) == 3 && in_ < nv) {
            exact &= a == ln[3 * in_] && b == ln[3 * in_ + 1] && c == ln[3 * in_ + 2];
            unit &= fabs(a * a + b * b + c * c - 1.0) < 1e-12;
            /* outward on a convex shape centred at the origin */
            unit &= a * lp[3 * in_] + b * lp[3 * in_ + 1] + c * lp[3 * in_ + 2] > 0;
            in_++;
        }
    }
    if (f) fclose(f);
    CHECK(iv == nv && in_ == nv, "read %u positions and %u normals of %u", iv, in_, nv);
    CHECK(exact, "written numbers differ from the computed doubles");
    CHECK(unit, "normals not unit length or not outward");
    free(pos), free(lp), free(ln);
    ss_limit_stencils_free(&ls);
    ss_refiner_free(&ref);
    ss_mesh_free(&m);
}

SS_TEST(ply_output_is_binary_float_with_normals)
{
    const char *dir = cli_tmpdir();
    char in[512], out[600], args[1400];
    snprintf(in, sizeof in, "%s", cli_write_file(dir, "cube.obj", cube_obj));
    snprintf(out, sizeof out, "%s/lim.ply", dir);
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --levels 1 --limit", in, out);
    cli_result r;
    CHECK(cli_run(&r, args) == 0, "status %d: %s", r.status, r.err);
    CHECK(count_prefix(out, "format binary_little_endian") == 1, "not binary little endian");
    CHECK(count_prefix(out, "property float nx") == 1, "no float normals");
    CHECK(count_prefix(out, "element vertex 26") == 1, "wrong vertex count");
}

static void expect_failure(const char *args_fmt, const char *needle, const char *out_name)
{
    const char *dir = cli_tmpdir();
    char in[512], out[600], args[1600];
    snprintf(in, sizeof in, "%s", cli_write_file(dir, "cube.obj", cube_obj));
    snprintf(out, sizeof out, "%s/%s", dir, out_name);
    snprintf(args, sizeof args, args_fmt, in, out);
    cli_result r;
    cli_run(&r, args);
    CHECK(r.status == 2, "'%s': status %d, stderr: %s", args, r.status, r.err);
    CHECK(strstr(r.err, needle) != NULL, "'%s': stderr lacks '%s': %s", args, needle, r.err);
    CHECK(access(out, F_OK) != 0, "'%s': output file was left behind", args);
}

SS_TEST(bad_input_fails_with_status_2_and_no_output)
{
    expect_failure("subdivide '%s' -o '%s' --scheme loop", "Loop subdivision needs triangles", "a.obj");
    expect_failure("subdivide '%s' -o '%s' --scheme loop", "cube.obj:10", "a.obj");
    expect_failure("subdivide '%s' -o '%s' --levels 13", "--levels must be", "a.obj");
    expect_failure("subdivide '%s' -o '%s' --levels two", "--levels must be", "a.obj");
    expect_failure("subdivide '%s' -o '%s' --levels 3 --max-memory 1K", "memory budget", "a.obj");
    expect_failure("subdivide '%s' -o '%s' --boundary soft", "--boundary must be", "a.obj");
    expect_failure("subdivide '%s' -o '%s' --frobnicate", "unknown option", "a.obj");
    expect_failure("subdivide '%s' -o '%s'", "must end in .obj, .ply, .glb or .gltf", "a.stl");
    expect_failure("subdivide '%s.missing' -o '%s'", "missing", "a.obj");
}

/* A 60000-gon at level 1 needs about 15 MiB: the estimate stays within a
 * quarter above that (it once said tens of gigabytes and refused it). */
SS_TEST(huge_polygon_estimate_is_tight)
{
    const uint32_t k = 60000;
    ss_mesh m = { 0 };
    ss_error e;
    CHECK(ss_mesh_alloc(&m, k, 1, k, &e) == SS_OK, "%s", e.message);
    for (uint32_t i = 0; i < k; i++) {
        m.positions[3 * i] = cos(6.283185307179586 * i / k), m.positions[3 * i + 1] = sin(6.283185307179586 * i / k);
        m.positions[3 * i + 2] = 0, m.face_verts[i] = i;
    }
    m.face_start[0] = 0, m.face_start[1] = k;
    const char *dir = cli_tmpdir();
    char in[512], out[600], args[1400];
    snprintf(in, sizeof in, "%s/ngon.obj", dir);
    CHECK(sst_write_obj(&m, in) == 0, "cannot write %s", in);
    snprintf(out, sizeof out, "%s/ngon1.obj", dir);
    /* its level 1 peaks at 14.8 MiB (measured, BENCHMARKS.md): refused under 8 MiB with an
       estimate from that to a quarter above */
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --levels 1 --max-memory 8M", in, out);
    cli_result r;
    cli_run(&r, args);
    const char *about = strstr(r.err, "need about ");
    double mib = about ? atof(about + 11) : 0;
    CHECK(r.status == 2 && strstr(r.err, "memory budget") && about && strstr(about, "MiB") && mib >= 14.8 && mib <= 18.5,
          "status %d: %s", r.status, r.err);
    CHECK(access(out, F_OK) != 0, "output left behind");
    ss_mesh_free(&m);
}

SS_TEST(level0_limit_needs_quads)
{
    const char *dir = cli_tmpdir();
    const char *tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
    char in[512], out[600], args[1400];
    snprintf(in, sizeof in, "%s", cli_write_file(dir, "tet.obj", tet));
    snprintf(out, sizeof out, "%s/t.obj", dir);
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --scheme catmark --levels 0 --limit", in, out);
    cli_result r;
    cli_run(&r, args);
    CHECK(r.status == 2 && strstr(r.err, "all-quad"), "status %d: %s", r.status, r.err);
    /* Loop at level 0 on triangles is fine */
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --levels 0 --limit", in, out);
    CHECK(cli_run(&r, args) == 0, "status %d: %s", r.status, r.err);
    CHECK(count_prefix(out, "vn ") == 4, "normals %d", count_prefix(out, "vn "));
}

SS_TEST(triangulate_lets_loop_refine_polygons)
{
    const char *dir = cli_tmpdir();
    char in[512], out[600], args[1400];
    snprintf(in, sizeof in, "%s", cli_write_file(dir, "cube.obj", cube_obj));
    snprintf(out, sizeof out, "%s/tri.obj", dir);
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --levels 2 --triangulate", in, out);
    cli_result r;
    CHECK(cli_run(&r, args) == 0, "status %d: %s", r.status, r.err);
    CHECK(strstr(r.out, "loop") != NULL, "auto did not pick Loop for the triangulated cube: %s", r.out);
    /* 12 triangles, V 8 E 18 -> level 1: V 26 F 48 E 72 -> level 2: V 98 F 192 */
    CHECK(count_prefix(out, "v ") == 98 && count_prefix(out, "f ") == 192, "v %d f %d", count_prefix(out, "v "),
          count_prefix(out, "f "));
}

/* Run two commands and compare their output files: 1 equal, 0 different,
 * -1 when a command failed (said why).  The provenance line naming the
 * command (which differs between the two) is left out of the comparison. */
static int same_outputs(const char *args_a, const char *out_a, const char *args_b, const char *out_b)
{
    cli_result r;
    if (cli_run(&r, args_a) != 0 || cli_run(&r, args_b) != 0) {
        printf("  command failed (status %d): %s\n", r.status, r.err);
        return -1;
    }
    char cmp[4000];
    const char *strip = "LC_ALL=C sed -e '/^# command: /d' -e '/^comment command: /d'";
    snprintf(cmp, sizeof cmp, "%s '%s' >'%s.cmp' && %s '%s' >'%s.cmp' && cmp -s '%s.cmp' '%s.cmp'", strip, out_a,
             out_a, strip, out_b, out_b, out_a, out_b);
    int same = system(cmp) == 0;
    snprintf(cmp, sizeof cmp, "%s.cmp", out_a);
    remove(cmp);
    snprintf(cmp, sizeof cmp, "%s.cmp", out_b);
    remove(cmp);
    return same;
}

/* A mesh written plain and with extra lines (tags), and two output names. */
typedef struct mesh_pair {
    char in[512], plain[512], out[600], ref[600];
} mesh_pair;

static void mesh_pair_write(mesh_pair *p, const char *text, const char *tags, const char *ext)
{
    const char *dir = cli_tmpdir();
    char tagged[2048];
    snprintf(tagged, sizeof tagged, "%s%s", text, tags);
    snprintf(p->in, sizeof p->in, "%s", cli_write_file(dir, "tagged.obj", tagged));
    snprintf(p->plain, sizeof p->plain, "%s", cli_write_file(dir, "plain.obj", text));
    snprintf(p->out, sizeof p->out, "%s/a.%s", dir, ext);
    snprintf(p->ref, sizeof p->ref, "%s/b.%s", dir, ext);
}

/* Sharpness changes the refined surface, its limit and its shading;
 * --ignore-sharpness gives the untagged surface bit for bit; --sharpen-angle
 * marks edges. */
SS_TEST(sharpness_changes_refinement_limit_and_shading)
{
    mesh_pair m;
    char a[2000], b[2000];
    /* value 0 of face 1 (4 5 6 7) belongs to its edge (v2, v3) = (6,7) */
    mesh_pair_write(&m, cube_obj, "fs 0 0 0 0\nfs 3 0 0 0\n", "ply");
    const char *in = m.in, *plain = m.plain, *out = m.out, *ref = m.ref;
    const char *runs[3] = { "subdivide '%s' -o '%s'", "subdivide '%s' -o '%s' --limit", "shade '%s' -o '%s' --levels 2" };
    for (int i = 0; i < 3; i++) {
        snprintf(a, sizeof a, runs[i], in, out);
        snprintf(b, sizeof b, runs[i], plain, ref);
        CHECK(same_outputs(a, out, b, ref) == 0, "the crease did not change '%s'", runs[i]);
    }
    cli_result r;
    snprintf(a, sizeof a, "subdivide '%s' -o '%s' --limit --sharpen-angle 45", plain, out);
    CHECK(cli_run(&r, a) == 0 && strstr(r.err, "12 edges made infinitely sharp"), "sharpen: status %d: %s",
          r.status, r.err);
    snprintf(a, sizeof a, "subdivide '%s' -o '%s' --limit --ignore-sharpness", in, out);
    snprintf(b, sizeof b, "subdivide '%s' -o '%s' --limit", plain, ref);
    CHECK(same_outputs(a, out, b, ref) == 1, "--ignore-sharpness output differs from the untagged cube's");
}

/* "t interpolateboundary 1/0/0 2" (OpenSubdiv's edge only) is the default
 * boundary mode; --boundary overrides it. */
SS_TEST(interpolateboundary_tag_sets_the_default_boundary)
{
    const char *grid = "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0.5\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
                       "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\n";
    mesh_pair m;
    char a[2000], b[2000];
    mesh_pair_write(&m, grid, "t interpolateboundary 1/0/0 2\n", "obj");
    const char *in = m.in, *plain = m.plain, *out = m.out, *ref = m.ref;
    snprintf(a, sizeof a, "subdivide '%s' -o '%s' --limit", in, out);
    snprintf(b, sizeof b, "subdivide '%s' -o '%s' --limit --boundary edge", plain, ref);
    CHECK(same_outputs(a, out, b, ref) == 1, "the tagged grid does not follow the edge-only rule");
    snprintf(b, sizeof b, "subdivide '%s' -o '%s' --limit --boundary corner", plain, ref);
    CHECK(same_outputs(a, out, b, ref) == 0, "the tagged grid follows the corner rule");
    snprintf(a, sizeof a, "subdivide '%s' -o '%s' --limit --boundary corner", in, out);
    CHECK(same_outputs(a, out, b, ref) == 1, "--boundary corner did not override the tag");
}

int main(void)
{
    SS_RUN(catmark_levels_give_expected_counts);
    SS_RUN(obj_numbers_round_trip_the_computed_doubles);
    SS_RUN(ply_output_is_binary_float_with_normals);
    SS_RUN(bad_input_fails_with_status_2_and_no_output);
    SS_RUN(huge_polygon_estimate_is_tight);
    SS_RUN(level0_limit_needs_quads);
    SS_RUN(triangulate_lets_loop_refine_polygons);
    SS_RUN(sharpness_changes_refinement_limit_and_shading);
    SS_RUN(interpolateboundary_tag_sets_the_default_boundary);
    SS_TEST_EXIT();
}
