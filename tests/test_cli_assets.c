/* The asset paths end to end, through the command and its files, against the public API:
 *   - a cube with a UV seam: `subdivide` and `shade` write OBJ vt with f v/vt[/vn] and PLY s t
 *     on split vertices, per corner exactly the values ss_fvar_refine_data gives (--limit: its
 *     limit stencils); each --uv-linear mode shows its documented behaviour (all: bilinear in
 *     each face; corners-only keeps single-face values; plus1 the other side of a split corner;
 *     boundaries keeps values on seams);
 *   - a cube with every edge infinitely sharp: OBJ one vn per sector and PLY split vertices
 *     with vertex_index, every face's corner normals its face normal to 1e-12, the .glb valid
 *     for the Khronos glTF-Validator with every triangle corner's NORMAL its face normal;
 *   - materials, groups and UVs survive --triangles, each triangle keeping its control face's;
 *   - --weld on the cube split into 6 faces shades exactly as the cube. */
#include "check.h"
#include "subshade.h"
#include "support/cli_run.h"

#include <unistd.h>

static const char *dir;
static char args[4096];

/* The cube (OBJ order) with the cross unfolding: 14 uvs, 7 seams, darts at vertices 2 and 6. */
static const char cube_v[] = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
static const char cross_vt[] = "vt 0 0.3333333333333333\nvt 0.25 0.3333333333333333\nvt 0.5 0.3333333333333333\n"
                               "vt 0.75 0.3333333333333333\nvt 1 0.3333333333333333\n"
                               "vt 0 0.6666666666666666\nvt 0.25 0.6666666666666666\nvt 0.5 0.6666666666666666\n"
                               "vt 0.75 0.6666666666666666\nvt 1 0.6666666666666666\n"
                               "vt 0.25 1\nvt 0 1\nvt 0.25 0\nvt 0 0\n";
static const char cross_f[] = "f 1/1 4/14 3/13 2/2\nf 5/6 6/7 7/11 8/12\nf 1/1 2/2 6/7 5/6\nf 2/2 3/3 7/8 6/7\n"
                              "f 3/3 4/4 8/9 7/8\nf 4/4 1/5 5/10 8/9\n";
static const char sharp_tags[] = "t crease 24/1/0 0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7 10\n";

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    size_t got = b ? fread(b, 1, (size_t)n, f) : 0;
    if (b) b[got] = 0;
    fclose(f);
    return b;
}

static int count_lines(const char *text, const char *prefix)
{
    int n = 0;
    size_t k = strlen(prefix);
    for (const char *l = text; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : l + strlen(l))
        n += !strncmp(l, prefix, k);
    return n;
}

static const char *path_of(const char *name)
{
    static char p[4][600];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
    return p[k];
}

static cli_result last; /* the latest run's output */

static int run(const char *fmt, const char *a, const char *b, const char *extra)
{
    snprintf(args, sizeof args, fmt, a, b, extra);
    int st = cli_run(&last, args);
    CHECK(st == 0, "%s: status %d: %s", args, st, last.err);
    return st;
}

static int read_back(const char *path, ss_mesh *m)
{
    ss_error err = { 0 };
    memset(m, 0, sizeof *m);
    ss_result r = ss_read_mesh(path, m, NULL, &err);
    CHECK(r == SS_OK, "%s: %s", path, err.message);
    return r == SS_OK;
}

static void control(const char *text, ss_mesh *m)
{
    ss_error err = { 0 };
    memset(m, 0, sizeof *m);
    CHECK(ss_read_obj_memory(text, strlen(text), "in.obj", m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_mesh_validate(m, NULL, NULL, &err) == SS_OK, "%s", err.message);
}

/* Level-`levels` UVs by the API: refined, or their limit. */
static double *api_uvs(const ss_mesh *m, int levels, ss_fvar_linear mode, int limit, uint32_t **corner)
{
    ss_error err = { 0 };
    ss_refiner r = { 0 };
    ss_fvar fv = { 0 };
    ss_refine_options ro = { .levels = levels };
    double *uv = NULL;
    CHECK(ss_refiner_build(&r, m, &ro, &err) == SS_OK, "%s", err.message);
    CHECK(ss_fvar_build(&fv, &r, m->num_uvs, m->corner_uvs, mode, &err) == SS_OK, "%s", err.message);
    CHECK(ss_fvar_refine_data(&fv, 0, levels, m->uvs, 2, &uv, &err) == SS_OK, "%s", err.message);
    if (limit && uv) {
        ss_stencils *ls = NULL;
        CHECK(ss_fvar_limit_stencils(&ls, &fv, &r, &err) == SS_OK, "%s", err.message);
        double *lim = malloc(2 * sizeof(double) * fv.level[levels].num_values);
        if (ls && lim) ss_stencils_apply(ls, uv, 2, lim, 2, 2, 1);
        ss_stencils_destroy(ls);
        free(uv);
        uv = lim;
    }
    uint32_t nc = r.level[levels].face_start[r.level[levels].num_faces];
    *corner = malloc(nc * sizeof **corner);
    memcpy(*corner, fv.level[levels].corner_values, nc * sizeof **corner);
    ss_fvar_free(&fv);
    ss_refiner_free(&r);
    return uv;
}

/* Corner by corner, the file's uv equals want (exactly: 17 digits / float64 read back). */
static uint32_t uv_mismatches(const ss_mesh *got, const double *want, const uint32_t *want_corner, uint32_t corners)
{
    CHECK(got->uvs && got->corner_uvs && got->face_start[got->num_faces] == corners, "uvs or corners missing");
    if (!got->uvs || !got->corner_uvs || got->face_start[got->num_faces] != corners) return corners;
    uint32_t bad = 0;
    for (uint32_t c = 0; c < corners; c++) {
        const double *a = got->uvs + 2 * got->corner_uvs[c], *b = want + 2 * want_corner[c];
        bad += a[0] != b[0] || a[1] != b[1];
    }
    return bad;
}

static int single_face_value(uint32_t uv) { return uv == 4 || uv == 9 || uv == 10 || uv == 11 || uv == 12 || uv == 13; }

/* The control corner of face pf at vertex v, or SS_NONE. */
static uint32_t control_corner(const ss_mesh *m, uint32_t pf, uint32_t v)
{
    for (uint32_t c = m->face_start[pf]; c < m->face_start[pf + 1]; c++)
        if (m->face_verts[c] == v) return c;
    return SS_NONE;
}

SS_TEST(subdivide_writes_the_refined_uvs_of_every_mode)
{
    char text[2048];
    snprintf(text, sizeof text, "%s%s%s", cube_v, cross_vt, cross_f);
    const char *in = cli_write_file(dir, "uvcube.obj", text);
    ss_mesh cm;
    control(text, &cm);
    int kept[SS_FVAR_LINEAR_BOUNDARIES + 1][2] = { { 0 } }; /* per mode: [1] a1 at the dart kept */
    static double corners_only[384][2];
    uint32_t plus1_as_corners_only = 0;
    for (int mode = 0; mode <= SS_FVAR_LINEAR_BOUNDARIES; mode++) {
        const char *name = ss_fvar_linear_name((ss_fvar_linear)mode);
        char extra[64];
        snprintf(extra, sizeof extra, "--uv-linear %s", name);
        if (run("subdivide '%s' -o '%s' --levels 2 %s", in, path_of("o.obj"), extra)) continue;
        char *out = slurp(path_of("o.obj"));
        CHECK(out && strstr(out, "\nf 1/") && !strstr(out, "//"), "%s: f v/vt lines", name);
        ss_mesh got;
        uint32_t *corner = NULL;
        double *want = api_uvs(&cm, 2, (ss_fvar_linear)mode, 0, &corner);
        if (read_back(path_of("o.obj"), &got) && want) {
            CHECK(got.num_faces == 96, "%s: %u faces", name, got.num_faces);
            CHECK(count_lines(out, "vt ") == (int)got.num_uvs && got.num_uvs > 14, "%s: %u uvs", name, got.num_uvs);
            uint32_t bad = uv_mismatches(&got, want, corner, 384);
            CHECK(bad == 0, "%s: %u of 384 corners' uvs differ from ss_fvar_refine_data", name, bad);
            uint32_t off_grid = 0, outside = 0, kept_n = 0, moved_n = 0;
            for (uint32_t f = 0; f < got.num_faces && got.corner_uvs; f++) {
                uint32_t pf = f / 16; /* the control face: its 16 children are consecutive */
                double lo[2] = { 9, 9 }, hi[2] = { -9, -9 };
                for (uint32_t c = cm.face_start[pf]; c < cm.face_start[pf + 1]; c++)
                    for (int k = 0; k < 2; k++) {
                        double x = cm.uvs[2 * cm.corner_uvs[c] + (uint32_t)k];
                        lo[k] = fmin(lo[k], x), hi[k] = fmax(hi[k], x);
                    }
                for (uint32_t c = got.face_start[f]; c < got.face_start[f + 1]; c++) {
                    const double *u = got.uvs + 2 * got.corner_uvs[c];
                    if (mode == SS_FVAR_LINEAR_CORNERS_ONLY && c < 384) memcpy(corners_only[c], u, sizeof corners_only[c]);
                    if (mode == SS_FVAR_LINEAR_CORNERS_PLUS1 && c < 384)
                        plus1_as_corners_only += u[0] == corners_only[c][0] && u[1] == corners_only[c][1];
                    off_grid += fabs(u[0] * 16 - round(u[0] * 16)) > 1e-12 || fabs(u[1] * 12 - round(u[1] * 12)) > 1e-12;
                    outside += u[0] < lo[0] - 1e-15 || u[0] > hi[0] + 1e-15 || u[1] < lo[1] - 1e-15 || u[1] > hi[1] + 1e-15;
                    uint32_t v = got.face_verts[c], cc = v < 8 ? control_corner(&cm, pf, v) : SS_NONE;
                    if (cc == SS_NONE) continue;
                    const double *u0 = cm.uvs + 2 * cm.corner_uvs[cc];
                    int same = u[0] == u0[0] && u[1] == u0[1];
                    if (single_face_value(cm.corner_uvs[cc])) kept_n += same, moved_n += !same;
                    if (pf == 2 && v == 1) kept[mode][1] = same; /* a1 at the dart */
                }
            }
            if (mode == SS_FVAR_LINEAR_ALL)
                CHECK(off_grid == 0 && outside == 0, "all: %u uvs off the bilinear grid, %u outside their face",
                      off_grid, outside);
            else if (mode != SS_FVAR_LINEAR_CORNERS_PLUS2 && mode != SS_FVAR_LINEAR_BOUNDARIES)
                /* plus2 and boundaries keep every vertex of this cube: each is a corner, its other
                   side, a dart or on a seam */
                CHECK(off_grid > 0, "%s: smooth somewhere, yet every uv is on the bilinear grid", name);
            if (mode == SS_FVAR_LINEAR_NONE) CHECK(kept_n == 0, "none: %u uv corners kept", kept_n);
            else CHECK(moved_n == 0 && kept_n == 6, "%s: %u uv corners kept, %u moved", name, kept_n, moved_n);
            ss_mesh_free(&got);
        }
        free(want);
        free(corner);
        free(out);
    }
    /* plus1 adds junctions (three or more uv regions at a vertex): none here, so it is corners-only;
       plus2 and boundaries also keep darts (a seam ending inside: a1 at vertex 2) */
    CHECK(plus1_as_corners_only == 384, "corners-plus1 differs from corners-only at %u of 384 corners",
          384 - plus1_as_corners_only);
    CHECK(!kept[SS_FVAR_LINEAR_NONE][1] && !kept[SS_FVAR_LINEAR_CORNERS_ONLY][1] &&
              !kept[SS_FVAR_LINEAR_CORNERS_PLUS1][1] && kept[SS_FVAR_LINEAR_CORNERS_PLUS2][1] &&
              kept[SS_FVAR_LINEAR_BOUNDARIES][1] && kept[SS_FVAR_LINEAR_ALL][1],
          "the dart's value is kept by plus2, boundaries and all only");
    ss_mesh_free(&cm);
}

SS_TEST(limit_and_shade_write_their_uvs)
{
    char text[2048];
    snprintf(text, sizeof text, "%s%s%s", cube_v, cross_vt, cross_f);
    const char *in = cli_write_file(dir, "uvcube.obj", text);
    ss_mesh cm, got;
    control(text, &cm);
    uint32_t *corner = NULL, *rcorner = NULL;
    /* --limit: the limit of the refined values */
    if (!run("subdivide '%s' -o '%s' --levels 2 --limit %s", in, path_of("l.obj"), "--uv-linear none")) {
        double *want = api_uvs(&cm, 2, SS_FVAR_LINEAR_NONE, 1, &corner);
        double *refined = api_uvs(&cm, 2, SS_FVAR_LINEAR_NONE, 0, &rcorner);
        if (read_back(path_of("l.obj"), &got) && want) {
            CHECK(uv_mismatches(&got, want, corner, 384) == 0, "limit uvs differ from ss_fvar_limit_stencils");
            CHECK(uv_mismatches(&got, refined, rcorner, 384) > 0, "the limit uvs are the refined ones");
            char *out = slurp(path_of("l.obj"));
            CHECK(out && strstr(out, "\nf 1/1/1 "), "--limit: f v/vt/vn");
            free(out);
            ss_mesh_free(&got);
        }
        free(want), free(refined), free(corner), free(rcorner);
    }
    /* shade: OBJ f v/vt/vn, PLY s t on the split vertices, both the API's refined uvs */
    ss_shade_options o = { .levels = 2 };
    ss_shade_result res = { 0 };
    ss_error err = { 0 };
    CHECK(ss_shade(&cm, &o, &res, NULL, &err) == SS_OK, "%s", err.message);
    if (res.uvs && !run("shade '%s' -o '%s' --levels 2%s", in, path_of("s.obj"), "") &&
        !run("shade '%s' -o '%s' --levels 2 %s", in, path_of("s.ply"), "--ascii --double")) {
        uint32_t nc = res.face_start[res.num_faces];
        char *out = slurp(path_of("s.obj"));
        CHECK(out && strstr(out, "\nf 1/1/1 "), "shade OBJ: f v/vt/vn");
        free(out);
        if (read_back(path_of("s.obj"), &got)) {
            CHECK(uv_mismatches(&got, res.uvs, res.corner_uvs, nc) == 0, "shade OBJ uvs differ from ss_shade's");
            ss_mesh_free(&got);
        }
        out = slurp(path_of("s.ply"));
        CHECK(out && strstr(out, "property double s\nproperty double t\n"), "PLY s t: %.400s", out ? out : "");
        free(out);
        if (read_back(path_of("s.ply"), &got)) {
            CHECK(got.num_vertices > res.num_vertices, "PLY not split at seams: %u vertices", got.num_vertices);
            CHECK(uv_mismatches(&got, res.uvs, res.corner_uvs, nc) == 0, "shade PLY uvs differ from ss_shade's");
            uint32_t bad = 0;
            for (uint32_t c = 0; c < nc && got.face_start[got.num_faces] == nc; c++)
                for (int k = 0; k < 3; k++)
                    bad += got.positions[3 * got.face_verts[c] + (uint32_t)k] != res.positions[3 * res.face_verts[c] + (uint32_t)k];
            CHECK(bad == 0, "PLY split vertices: %u coordinates moved", bad);
            ss_mesh_free(&got);
        }
    }
    ss_shade_result_free(&res);
    ss_mesh_free(&cm);
}

/* Newell normal of face f, normalised. */
static void face_normal(const ss_mesh *m, uint32_t f, double n[3])
{
    n[0] = n[1] = n[2] = 0;
    for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
        uint32_t d = c + 1 < m->face_start[f + 1] ? c + 1 : m->face_start[f];
        const double *a = m->positions + 3 * m->face_verts[c], *b = m->positions + 3 * m->face_verts[d];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]), n[1] += (a[2] - b[2]) * (a[0] + b[0]), n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++) n[k] /= l;
}

/* Corners whose normal is off their face's normal by more than tol. */
static uint32_t off_face_normals(const ss_mesh *m, double tol)
{
    CHECK(m->normals && m->corner_normals, "no per-corner normals read back");
    if (!m->normals || !m->corner_normals) return 1;
    uint32_t bad = 0;
    for (uint32_t f = 0; f < m->num_faces; f++) {
        double n[3];
        face_normal(m, f, n);
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            const double *x = m->normals + 3 * m->corner_normals[c];
            bad += fabs(x[0] - n[0]) > tol || fabs(x[1] - n[1]) > tol || fabs(x[2] - n[2]) > tol;
        }
    }
    return bad;
}

SS_TEST(sharp_cube_writes_split_normals_equal_to_face_normals)
{
    char text[2048];
    snprintf(text, sizeof text, "%s%s%s%s", cube_v, cross_vt, cross_f, sharp_tags);
    const char *in = cli_write_file(dir, "sharp.obj", text);
    ss_mesh cm, got;
    control(text, &cm);
    ss_shade_options o = { .levels = 2 };
    ss_shade_result res = { 0 };
    ss_error err = { 0 };
    CHECK(ss_shade(&cm, &o, &res, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(res.num_sectors == 150 && res.num_vertices == 98, "%u sectors of %u vertices", res.num_sectors, res.num_vertices);
    static const char *const fields[] = { "nL", "nS", "A4", "A2" };
    for (int i = 0; i < 4; i++) {
        char extra[64];
        snprintf(extra, sizeof extra, "--normals %s", fields[i]);
        if (run("shade '%s' -o '%s' --levels 2 %s", in, path_of("c.obj"), extra)) continue;
        char *out = slurp(path_of("c.obj"));
        CHECK(count_lines(out, "vn ") == 150, "%s: %d vn lines, want one per sector (150)", fields[i],
              count_lines(out, "vn "));
        free(out);
        if (read_back(path_of("c.obj"), &got)) {
            CHECK(got.num_vertices == 98 && got.num_normals == 150, "%s: %u vertices, %u normals", fields[i],
                  got.num_vertices, got.num_normals);
            uint32_t bad = off_face_normals(&got, 1e-12);
            CHECK(bad == 0, "%s: %u OBJ corners off their face normal", fields[i], bad);
            ss_mesh_free(&got);
        }
    }
    /* PLY: one vertex per sector, vertex_index naming the unsplit vertex */
    if (!run("shade '%s' -o '%s' --levels 2 %s", in, path_of("c.ply"), "--ascii --double")) {
        char *out = slurp(path_of("c.ply"));
        CHECK(out && strstr(out, "element vertex 150\n") && strstr(out, "property uint vertex_index\n"),
              "PLY header: %.500s", out ? out : "");
        /* vertex_index is the last vertex property: split copies of one vertex share a position */
        const char *body = out ? strstr(out, "end_header\n") : NULL;
        double first[98][3];
        int seen[98] = { 0 }, distinct = 0, bad = 0;
        for (int v = 0; body && v < 150; v++) {
            body = strchr(body, '\n') + 1;
            double x[3];
            const char *eol = strchr(body, '\n'), *last = eol;
            while (last > body && last[-1] != ' ') last--;
            unsigned idx = (unsigned)strtoul(last, NULL, 10);
            if (sscanf(body, "%lf %lf %lf", &x[0], &x[1], &x[2]) != 3 || idx >= 98) { bad++; continue; }
            if (!seen[idx]) memcpy(first[idx], x, sizeof x), seen[idx] = 1, distinct++;
            else bad += memcmp(first[idx], x, sizeof x) != 0;
            bad += x[0] != res.positions[3 * idx] || x[1] != res.positions[3 * idx + 1] || x[2] != res.positions[3 * idx + 2];
        }
        CHECK(distinct == 98 && bad == 0, "vertex_index: %d distinct, %d wrong", distinct, bad);
        free(out);
        if (read_back(path_of("c.ply"), &got)) {
            CHECK(got.num_vertices == 150, "PLY: %u vertices", got.num_vertices);
            uint32_t badn = off_face_normals(&got, 1e-12);
            CHECK(badn == 0, "PLY: %u corners off their face normal", badn);
            ss_mesh_free(&got);
        }
    }
    ss_shade_result_free(&res);
    ss_mesh_free(&cm);
}

SS_TEST(sharp_cube_glb_is_valid_with_face_normals)
{
    const char *build = getenv("SS_BUILD");
    char modules[512], probe[600];
    snprintf(modules, sizeof modules, "%s/gltf/npm/node_modules", build && *build ? build : "build");
    snprintf(probe, sizeof probe, "%s/gltf-validator/package.json", modules);
    if (system("node --version >/dev/null 2>&1") != 0) SS_SKIP("node is not installed (Debian: nodejs)");
    if (access(probe, R_OK) != 0) SS_SKIP("the glTF-Validator is not installed (make gltf-validator)");
    char text[2048];
    snprintf(text, sizeof text, "%s%s%s%s", cube_v, cross_vt, cross_f, sharp_tags);
    const char *in = cli_write_file(dir, "sharpuv.obj", text);
    if (run("shade '%s' -o '%s' --levels 2 %s", in, path_of("c.glb"), "--all-fields")) return;
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "node tests/gltf/validate.mjs '%s' '%s' 2>&1", modules, path_of("c.glb"));
    FILE *p = popen(cmd, "r");
    char out[8192] = "";
    size_t n = p ? fread(out, 1, sizeof out - 1, p) : 0;
    out[n] = 0;
    CHECK(p && pclose(p) == 0 && strstr(out, ": 0 errors, 0 warnings"), "glTF-Validator: %s", out);
    snprintf(cmd, sizeof cmd, "node tests/gltf/dump.mjs '%s' POSITION NORMAL TEXCOORD_0", path_of("c.glb"));
    p = popen(cmd, "r");
    CHECK(p != NULL, "cannot run %s", cmd);
    if (!p) return;
    char line[1024];
    unsigned nv = 0;
    long corners = 0, bad = 0;
    CHECK(fgets(line, sizeof line, p) && sscanf(line, "vertices %u", &nv) == 1, "no vertex count");
    double tri[3][8];
    int k = 0;
    while (fgets(line, sizeof line, p)) {
        if (strncmp(line, "c ", 2)) continue;
        double *x = tri[k];
        if (sscanf(line + 2, "%lf %lf %lf %lf %lf %lf %lf %lf", x, x + 1, x + 2, x + 3, x + 4, x + 5, x + 6, x + 7) != 8) {
            bad++;
            continue;
        }
        if (++k < 3) continue;
        k = 0;
        double e1[3], e2[3], fn[3];
        for (int d = 0; d < 3; d++) e1[d] = tri[1][d] - tri[0][d], e2[d] = tri[2][d] - tri[0][d];
        fn[0] = e1[1] * e2[2] - e1[2] * e2[1], fn[1] = e1[2] * e2[0] - e1[0] * e2[2], fn[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double l = sqrt(fn[0] * fn[0] + fn[1] * fn[1] + fn[2] * fn[2]);
        for (int i = 0; i < 3; i++, corners++)
            for (int d = 0; d < 3; d++) bad += fabs(tri[i][3 + d] - fn[d] / l) > 1e-6;
    }
    pclose(p);
    CHECK(corners == 3 * 2 * 96 && bad == 0, "%ld triangle corners, %ld normals off their face's", corners, bad);
    /* split where the sectors or the uvs differ: at least one glTF vertex per sector */
    CHECK(nv >= 150, "%u glTF vertices", nv);
}

SS_TEST(materials_groups_and_uvs_survive_triangles)
{
    char text[4096];
    snprintf(text, sizeof text,
             "mtllib cube.mtl\n%s%so cube\ng base\nusemtl red\nf 1/1 4/14 3/13 2/2\nusemtl blue\nf 5/6 6/7 7/11 8/12\n"
             "g sides\nf 1/1 2/2 6/7 5/6\nf 2/2 3/3 7/8 6/7\nusemtl red\nf 3/3 4/4 8/9 7/8\ng\nf 4/4 1/5 5/10 8/9\n",
             cube_v, cross_vt);
    const char *in = cli_write_file(dir, "mat.obj", text);
    ss_mesh cm, got;
    control(text, &cm);
    static const char *const cmds[] = { "subdivide '%s' -o '%s' --levels 2 %s", "shade '%s' -o '%s' --levels 2 %s" };
    for (int i = 0; i < 2; i++) {
        if (run(cmds[i], in, path_of("t.obj"), "--triangles")) continue;
        CHECK(strstr(last.out, " 192 triangles ("), "%s: the report does not count the triangles: %s", cmds[i], last.out);
        if (!read_back(path_of("t.obj"), &got)) continue;
        CHECK(got.num_faces == 192 && got.face_material && got.face_group && got.face_object && got.corner_uvs,
              "%s: %u faces, tables %p %p %p", cmds[i], got.num_faces, (void *)got.face_material,
              (void *)got.face_group, (void *)got.face_object);
        CHECK(got.material_library && !strcmp(got.material_library, "cube.mtl"), "mtllib");
        uint32_t *corner = NULL;
        double *want = api_uvs(&cm, 2, SS_FVAR_LINEAR_ALL, 0, &corner);
        uint32_t bad = 0, baduv = 0;
        for (uint32_t f = 0; f < got.num_faces && got.face_material && got.face_group && got.corner_uvs && want; f++) {
            uint32_t pf = f / 32; /* each level-2 quad as two triangles, in order */
            const char *gm = got.face_material[f] == SS_NONE ? "" : got.material_names[got.face_material[f]];
            const char *wm = cm.face_material[pf] == SS_NONE ? "" : cm.material_names[cm.face_material[pf]];
            const char *gg = got.face_group[f] == SS_NONE ? "" : got.group_names[got.face_group[f]];
            const char *wg = cm.face_group[pf] == SS_NONE ? "" : cm.group_names[cm.face_group[pf]];
            bad += strcmp(gm, wm) != 0 || strcmp(gg, wg) != 0 || got.face_object[f] == SS_NONE;
            /* each triangle corner carries the uv of the quad corner at its vertex */
            uint32_t q = f / 2;
            for (uint32_t c = got.face_start[f]; c < got.face_start[f + 1]; c++) {
                const double *u = got.uvs + 2 * got.corner_uvs[c];
                int found = 0;
                for (uint32_t d = 4 * q; d < 4 * q + 4; d++) {
                    const double *w = want + 2 * corner[d];
                    found |= u[0] == w[0] && u[1] == w[1];
                }
                baduv += !found;
            }
        }
        CHECK(bad == 0, "%s: %u triangles with another material, group or object than their control face", cmds[i], bad);
        CHECK(baduv == 0, "%s: %u triangle corners with a uv their quad does not have", cmds[i], baduv);
        free(want), free(corner);
        ss_mesh_free(&got);
    }
    ss_mesh_free(&cm);
}

/* Only the v, vn lines and the f lines' v//vn parts: what welding must not change. */
static char *geometry_of(const char *path)
{
    char *t = slurp(path);
    if (!t) return NULL;
    char *out = malloc(strlen(t) + 1), *q = out;
    for (char *l = t; *l;) {
        char *e = strchr(l, '\n');
        size_t n = e ? (size_t)(e - l) + 1 : strlen(l);
        if (!strncmp(l, "v ", 2) || !strncmp(l, "vn ", 3)) memcpy(q, l, n), q += n;
        else if (!strncmp(l, "f ", 2)) /* drop the vt index of v/vt/vn */
            for (size_t i = 0; i < n; i++) {
                *q++ = l[i];
                if (l[i] == '/') {
                    while (i + 1 < n && l[i + 1] != '/') i++;
                    i++;
                    *q++ = '/';
                }
            }
        l += n;
    }
    *q = 0;
    free(t);
    return out;
}

SS_TEST(weld_shades_the_split_cube_as_the_cube)
{
    /* the cube's 8 vertices first (unused until welded), then each face with its own 4 copies */
    static const double p[8][3] = { { -1, -1, -1 }, { 1, -1, -1 }, { 1, 1, -1 }, { -1, 1, -1 },
                                    { -1, -1, 1 },  { 1, -1, 1 },  { 1, 1, 1 },  { -1, 1, 1 } };
    static const int f[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 }, { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
    char split[4096], cube[2048];
    size_t n = (size_t)snprintf(split, sizeof split, "%svt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n", cube_v);
    for (int i = 0; i < 6; i++)
        for (int c = 0; c < 4; c++)
            n += (size_t)snprintf(split + n, sizeof split - n, "v %g %g %g\n", p[f[i][c]][0], p[f[i][c]][1], p[f[i][c]][2]);
    for (int i = 0; i < 6; i++)
        n += (size_t)snprintf(split + n, sizeof split - n, "f %d/1 %d/2 %d/3 %d/4\n", 9 + 4 * i, 10 + 4 * i, 11 + 4 * i,
                              12 + 4 * i);
    snprintf(cube, sizeof cube, "%svt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 4/2 3/3 2/4\nf 5/1 6/2 7/3 8/4\n"
             "f 1/1 2/2 6/3 5/4\nf 2/1 3/2 7/3 6/4\nf 3/1 4/2 8/3 7/4\nf 4/1 1/2 5/3 8/4\n", cube_v);
    const char *a = cli_write_file(dir, "split.obj", split), *b = cli_write_file(dir, "whole.obj", cube);
    char pa[600], pb[600];
    snprintf(pa, sizeof pa, "%s", a);
    snprintf(pb, sizeof pb, "%s", b);
    static const char *const extra[] = { "--normals A4", "--normals nS --sharpen-angle 60" };
    for (int i = 0; i < 2; i++) {
        char e[128];
        snprintf(e, sizeof e, "--weld %s", extra[i]);
        if (run("shade '%s' -o '%s' --levels 2 %s", pa, path_of("wa.obj"), e)) continue;
        if (run("shade '%s' -o '%s' --levels 2 %s", pb, path_of("wb.obj"), extra[i])) continue;
        char *ga = geometry_of(path_of("wa.obj")), *gb = geometry_of(path_of("wb.obj"));
        CHECK(ga && gb && strlen(ga) > 1000 && !strcmp(ga, gb), "%s: welded output differs from the cube's", extra[i]);
        free(ga), free(gb);
    }
}

int main(void)
{
    dir = cli_tmpdir();
    SS_RUN(subdivide_writes_the_refined_uvs_of_every_mode);
    SS_RUN(limit_and_shade_write_their_uvs);
    SS_RUN(sharp_cube_writes_split_normals_equal_to_face_normals);
    SS_RUN(sharp_cube_glb_is_valid_with_face_normals);
    SS_RUN(materials_groups_and_uvs_survive_triangles);
    SS_RUN(weld_shades_the_split_cube_as_the_cube);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd)) fprintf(stderr, "could not remove %s\n", dir);
    SS_TEST_EXIT();
}
