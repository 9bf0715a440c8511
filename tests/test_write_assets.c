/* The writers' face-varying data, materials and options, through ss_write_obj / ss_write_ply
 * and read back:
 *   - OBJ per-corner normals ("vn" per entry, "f v/vt/vn"), uvs ("vt"), mtllib, and o, g and
 *     usemtl exactly where the face sequence changes;
 *   - PLY one vertex per distinct (vertex, normal, uv) of the corners, with vertex_index
 *     naming the unsplit vertex and per-normal properties beside it;
 *   - triangles: a quad cut along its shorter diagonal, polygons as fans, the same area;
 *   - precision: N significant digits; bad descriptions are refused before writing;
 *   - the readers: OBJ vn and f v//vn, v/vt/vn (relative too), usemtl, g, o, mtllib; PLY nx ny
 *     nz; bad normal indices name the file and line; ss_mesh_triangulate keeps all of it;
 *   - a PLY split by normals, read and welded, is the original mesh with its corner normals. */
#include "check.h"
#include "subshade/io.h"
#include "support/cli_run.h"

#include <stdint.h>
#include <unistd.h>

static const char *dir;

static const char *path_of(const char *name)
{
    static char p[400];
    if (!dir) dir = cli_tmpdir();
    snprintf(p, sizeof p, "%s/%s", dir ? dir : "/tmp", name);
    return p;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
    if (s) s[n] = 0;
    fclose(f);
    if (len) *len = (size_t)n;
    return s;
}

/* Two unit squares folded along x = 1 (faces 0 and 1), and a triangle (face 2) */
static const double pos[] = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 1, 1, 1, 1, 2, 0, 0 };
static const uint32_t fs[] = { 0, 4, 8, 11 };
static const uint32_t fv[] = { 0, 1, 2, 3, 1, 4, 5, 2, 1, 6, 4 };
/* a normal per face: the two squares' corners at vertices 1 and 2 differ */
static const double nrm[] = { 0, 0, 1, 1, 0, 0, 0, -1, 0 };
static const uint32_t cn[] = { 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2 };
/* uvs: a seam along x = 1 (the second square has its own uvs there) */
static const double uv[] = { 0, 0, 0.5, 0, 0.5, 1, 0, 1, 0.5, 0, 1, 0, 1, 1, 0.5, 1, 0.25, 0.5 };
static const uint32_t cuv[] = { 0, 1, 2, 3, 4, 5, 6, 7, 1, 8, 5 };
static const char *const mats[] = { "red", "blue" };
static const uint32_t fmat[] = { 0, 1, 1 };
static const char *const groups[] = { "left", "right" };
static const uint32_t fgrp[] = { SS_NONE, 0, 1 };
static const char *const objs[] = { "thing" };
static const uint32_t fobj[] = { 0, 0, 0 };

static ss_write_mesh test_mesh(void)
{
    ss_write_mesh m = { 0 };
    m.num_vertices = 7;
    m.positions = pos;
    m.num_faces = 3;
    m.face_start = fs;
    m.face_verts = fv;
    m.normals = nrm;
    m.num_normals = 3;
    m.corner_normals = cn;
    m.num_uvs = 9;
    m.uvs = uv;
    m.corner_uvs = cuv;
    m.material_library = "scene.mtl";
    m.num_materials = 2, m.material_names = mats, m.face_material = fmat;
    m.num_groups = 2, m.group_names = groups, m.face_group = fgrp;
    m.num_objects = 1, m.object_names = objs, m.face_object = fobj;
    return m;
}

SS_TEST(obj_writes_corner_normals_uvs_and_materials_exactly)
{
    ss_write_mesh m = test_mesh();
    ss_error err = { 0 };
    const char *p = path_of("a.obj");
    CHECK(ss_write_obj(p, &m, NULL, &err) == SS_OK, "%s", err.message);
    char *s = slurp(p, NULL);
    const char *want = "# written by subshade: 7 vertices, 3 faces\n"
                       "mtllib scene.mtl\n"
                       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 1\nv 1 1 1\nv 2 0 0\n"
                       "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 0.5 0\nvt 1 0\nvt 1 1\nvt 0.5 1\nvt 0.25 0.5\n"
                       "vn 0 0 1\nvn 1 0 0\nvn 0 -1 0\n"
                       "s 1\n"
                       "o thing\nusemtl red\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
                       "g left\nusemtl blue\nf 2/5/2 5/6/2 6/7/2 3/8/2\n"
                       "g right\nf 2/2/3 7/9/3 5/6/3\n";
    CHECK(s && !strcmp(s, want), "got\n%s", s ? s : "(nothing)");
    free(s);

    /* uvs alone: v/vt; normals alone per corner: v//vn */
    m.corner_normals = NULL, m.normals = NULL, m.face_material = NULL, m.face_group = NULL, m.face_object = NULL;
    m.material_library = NULL;
    CHECK(ss_write_obj(p, &m, NULL, &err) == SS_OK, "%s", err.message);
    s = slurp(p, NULL);
    CHECK(s && strstr(s, "s 1\nf 1/1 2/2 3/3 4/4\nf 2/5 5/6 6/7 3/8\n") && !strstr(s, "vn") && !strstr(s, "usemtl"),
          "%s", s ? s : "");
    free(s);
    m = test_mesh();
    m.corner_uvs = NULL;
    CHECK(ss_write_obj(p, &m, NULL, &err) == SS_OK, "%s", err.message);
    s = slurp(p, NULL);
    CHECK(s && strstr(s, "\nf 2//3 7//3 5//3\n") && !strstr(s, "vt"), "%s", s ? s : "");
    free(s);
    unlink(p);
}

/* The fields of one ascii PLY vertex line. */
typedef struct ply_vertex { double x[3], n[3], st[2], quality, w; unsigned vi; } ply_vertex;

SS_TEST(ply_splits_vertices_by_normal_and_uv_with_vertex_index)
{
    ss_write_mesh m = test_mesh();
    double per_normal[3] = { 0.25, 0.5, 0.75 }, per_vertex[7] = { 10, 11, 12, 13, 14, 15, 16 };
    ss_vertex_property np = { "side_weight", per_normal, NULL, 1 }, vp = { "quality", per_vertex, NULL, 1 };
    m.num_normal_properties = 1, m.normal_properties = &np;
    m.num_properties = 1, m.properties = &vp;
    ss_write_options o = { .ascii = 1, .double_precision = 1 };
    ss_error err = { 0 };
    const char *p = path_of("a.ply");
    CHECK(ss_write_ply(p, &m, &o, &err) == SS_OK, "%s", err.message);
    char *s = slurp(p, NULL);
    CHECK(s && strstr(s, "property double nx\nproperty double ny\nproperty double nz\nproperty double s\n"
                         "property double t\nproperty double quality\nproperty double side_weight\n"
                         "property uint vertex_index\n"), "header: %s", s ? s : "");
    /* distinct (vertex, normal, uv): vertex 1 has (0,1) (1,4) (2,1): 3; vertex 2: 2; vertex 4:
       (1,5) (2,5): 2; the rest 1 each */
    unsigned nv = 0;
    const char *e = s ? strstr(s, "element vertex ") : NULL;
    if (e) sscanf(e, "element vertex %u", &nv);
    CHECK(nv == 11, "%u split vertices, want 11", nv);
    const char *body = s ? strstr(s, "end_header\n") : NULL;
    ply_vertex v[16];
    int ok = body && nv <= 16;
    if (ok) body += 11;
    for (unsigned i = 0; ok && i < nv; i++) {
        int used = 0;
        ok = sscanf(body, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %u%n", &v[i].x[0], &v[i].x[1], &v[i].x[2],
                    &v[i].n[0], &v[i].n[1], &v[i].n[2], &v[i].st[0], &v[i].st[1], &v[i].quality, &v[i].w, &v[i].vi,
                    &used) == 11;
        body += used + 1;
    }
    CHECK(ok, "vertex lines");
    /* every face corner: the split vertex has that corner's position, normal and uv */
    for (uint32_t f = 0; ok && f < 3; f++) {
        unsigned k, idx[4];
        int used = 0;
        ok = sscanf(body, "%u%n", &k, &used) == 1 && k == fs[f + 1] - fs[f];
        body += used;
        for (unsigned c = 0; ok && c < k; c++) {
            ok = sscanf(body, "%u%n", &idx[c], &used) == 1 && idx[c] < nv;
            body += used;
            if (!ok) break;
            uint32_t cc = fs[f] + c;
            const ply_vertex *q = &v[idx[c]];
            CHECK(q->vi == fv[cc], "face %u corner %u: vertex_index %u want %u", f, c, q->vi, fv[cc]);
            for (int d = 0; d < 3; d++) CHECK(q->x[d] == pos[3 * fv[cc] + d] && q->n[d] == nrm[3 * cn[cc] + d], "corner %u", cc);
            CHECK(q->st[0] == uv[2 * cuv[cc]] && q->st[1] == uv[2 * cuv[cc] + 1], "corner %u uv", cc);
            CHECK(q->w == per_normal[cn[cc]], "corner %u: side_weight %g", cc, q->w);
            CHECK(q->quality == per_vertex[fv[cc]], "corner %u: quality %g", cc, q->quality);
        }
    }
    CHECK(ok, "face lines");
    free(s);

    /* binary reads back with the same corner positions */
    ss_write_options bin = { 0 };
    CHECK(ss_write_ply(p, &m, &bin, &err) == SS_OK, "%s", err.message);
    ss_mesh back = { 0 };
    CHECK(ss_read_mesh(p, &back, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(back.num_vertices == 11 && back.num_faces == 3, "%u vertices %u faces", back.num_vertices, back.num_faces);
    for (uint32_t c = 0; c < 11 && back.num_faces == 3; c++)
        for (int d = 0; d < 3; d++)
            CHECK(back.positions[3 * back.face_verts[c] + d] == pos[3 * fv[c] + d], "corner %u", c);
    ss_mesh_free(&back);
    unlink(p);
}

static double tri_area(const double *p, const uint32_t *fv3)
{
    const double *a = p + 3 * fv3[0], *b = p + 3 * fv3[1], *c = p + 3 * fv3[2];
    double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] }, v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

SS_TEST(triangles_cut_quads_along_the_shorter_diagonal)
{
    /* a kite quad whose diagonal 1-3 is shorter than 0-2, and a planar pentagon */
    static const double p[] = { 0, 0, 0, 2, -0.5, 0, 4, 0, 0, 2, 0.5, 0, 5, 0, 0, 6, 0, 0, 6.5, 1, 0, 5.5, 2, 0, 4.5, 1, 0 };
    static const uint32_t s[] = { 0, 4, 9 }, v[] = { 0, 1, 2, 3, 4, 5, 6, 7, 8 };
    ss_write_mesh m = { 0 };
    m.num_vertices = 9, m.positions = p, m.num_faces = 2, m.face_start = s, m.face_verts = v;
    ss_write_options o = { .ascii = 1, .triangles = 1 };
    ss_error err = { 0 };
    const char *paths[2] = { path_of("t.obj"), NULL };
    char ply[400];
    snprintf(ply, sizeof ply, "%s", path_of("t.ply"));
    paths[1] = ply;
    for (int k = 0; k < 2; k++) {
        CHECK(ss_write_mesh_file(paths[k], &m, &o, &err) == SS_OK, "%s", err.message);
        ss_mesh back = { 0 };
        CHECK(ss_read_mesh(paths[k], &back, NULL, &err) == SS_OK, "%s", err.message);
        CHECK(back.num_faces == 5, "%s: %u faces, want 2 + 3", paths[k], back.num_faces);
        double area = 0;
        for (uint32_t f = 0; f < back.num_faces; f++) {
            CHECK(back.face_start[f + 1] - back.face_start[f] == 3, "face %u not a triangle", f);
            area += tri_area(back.positions, back.face_verts + back.face_start[f]);
        }
        double want = 0.5 * 4 * 1 + 2.5; /* the kite by its diagonals, the pentagon by the shoelace formula */
        CHECK(back.num_faces == 5 && fabs(area - want) < 1e-12, "%s: area %.17g want %.17g", paths[k], area, want);
        /* the quad's triangles share the diagonal 1-3 */
        if (back.num_faces == 5) {
            const uint32_t *t = back.face_verts;
            CHECK(t[0] == 1 && t[1] == 2 && t[2] == 3 && t[3] == 1 && t[4] == 3 && t[5] == 0, "quad cut %u %u %u / %u %u %u",
                  t[0], t[1], t[2], t[3], t[4], t[5]);
        }
        ss_mesh_free(&back);
        unlink(paths[k]);
    }
}

SS_TEST(precision_gives_that_many_digits)
{
    static const double p[] = { 0.123456789012345, 2.0 / 3, -1e-7, 1, 0, 0, 0, 1, 0 };
    static const uint32_t s[] = { 0, 3 }, v[] = { 0, 1, 2 };
    ss_write_mesh m = { 0 };
    m.num_vertices = 3, m.positions = p, m.num_faces = 1, m.face_start = s, m.face_verts = v;
    ss_write_options o = { .ascii = 1, .precision = 6 };
    ss_error err = { 0 };
    const char *q = path_of("p.obj");
    CHECK(ss_write_obj(q, &m, &o, &err) == SS_OK, "%s", err.message);
    char *t = slurp(q, NULL);
    CHECK(t && strstr(t, "\nv 0.123457 0.666667 -1e-07\n"), "%s", t ? t : "");
    free(t);
    q = path_of("p.ply");
    CHECK(ss_write_ply(q, &m, &o, &err) == SS_OK, "%s", err.message);
    t = slurp(q, NULL);
    CHECK(t && strstr(t, "end_header\n0.123457 0.666667 -1e-07\n"), "%s", t ? t : "");
    free(t);
    unlink(q);
    unlink(path_of("p.obj"));
}

SS_TEST(bad_descriptions_are_refused_before_writing)
{
    ss_error err = { 0 };
    const char *p = path_of("bad.obj");
    ss_write_mesh m = test_mesh();
    uint32_t bad_cn[11];
    memcpy(bad_cn, cn, sizeof bad_cn);
    bad_cn[5] = 3;
    m.corner_normals = bad_cn;
    CHECK(ss_write_obj(p, &m, NULL, &err) == SS_ERR_ARG && strstr(err.message, "corner 5"), "%s", err.message);
    m = test_mesh();
    m.normals = NULL;
    CHECK(ss_write_obj(p, &m, NULL, &err) == SS_ERR_ARG, "normal indices without values");
    m = test_mesh();
    const char *badnames[] = { "red", "bl\nue" };
    m.material_names = badnames;
    CHECK(ss_write_obj(p, &m, NULL, &err) == SS_ERR_ARG && strstr(err.message, "material 1"), "%s", err.message);
    m = test_mesh();
    uint32_t badmat[3] = { 0, 2, SS_NONE };
    m.face_material = badmat;
    CHECK(ss_write_obj(p, &m, NULL, &err) == SS_ERR_ARG && strstr(err.message, "face 1"), "%s", err.message);
    m = test_mesh();
    double w[3] = { 0 };
    ss_vertex_property np = { "w", w, NULL, 1 };
    m.num_normal_properties = 1, m.normal_properties = &np, m.corner_normals = NULL;
    CHECK(ss_write_ply(p, &m, NULL, &err) == SS_ERR_ARG, "normal properties without corner normals");
    CHECK(access(p, F_OK) != 0, "nothing written");
}

static const char obj_text[] =
    "mtllib my materials.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
    "vt 0 0\n"
    "vn 0 0 1\nvn 0 0 2\n"
    "f 1 2 3\n"                       /* face 0: before any statement */
    "o body\ng left side\nusemtl red # comment\n"
    "vn 1 0 0\n"
    "f 1//1 2//2 3//-1 4//3\n"         /* face 1 */
    "usemtl blue\ng\n"
    "f 2/1/3 5/1/3 3/1/-3\n"           /* face 2 */
    "usemtl red\n"
    "f 1 3 4\n";                      /* face 3 */

SS_TEST(obj_reads_normals_materials_groups_and_objects)
{
    ss_mesh m = { 0 };
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_obj_memory(obj_text, sizeof obj_text - 1, "t.obj", &m, &w, &err) == SS_OK, "%s", err.message);
    CHECK(m.material_library && !strcmp(m.material_library, "my materials.mtl"), "mtllib");
    CHECK(m.num_materials == 2 && !strcmp(m.material_names[0], "red") && !strcmp(m.material_names[1], "blue"), "materials");
    CHECK(m.face_material && m.face_material[0] == SS_NONE && m.face_material[1] == 0 && m.face_material[2] == 1 &&
          m.face_material[3] == 0, "face materials");
    CHECK(m.num_groups == 1 && !strcmp(m.group_names[0], "left side"), "groups");
    CHECK(m.face_group && m.face_group[0] == SS_NONE && m.face_group[1] == 0 && m.face_group[2] == SS_NONE, "face groups");
    CHECK(m.num_objects == 1 && m.face_object && m.face_object[0] == SS_NONE && m.face_object[3] == 0, "objects");
    /* faces 0 and 3 name no normal: the normals are dropped with a warning; faces 0, 1 and 3 name
       no vt while face 2 does: they get an extra (0, 0) with a second warning (io.h) */
    CHECK(!m.corner_normals && w.count == 2, "corner normals %p, %zu warnings", (void *)m.corner_normals, (size_t)w.count);
    CHECK(m.num_uvs == 2 && m.corner_uvs && m.corner_uvs[0] == 1 && m.corner_uvs[7] == 0, "uvs with the extra value");
    ss_mesh_free(&m);
    ss_warnings_free(&w);

    static const char with_normals[] = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nvt 0 0\n"
                                       "vn 0 0 1\nvn 0 0 2\nvn 1 0 0\n"
                                       "f 1/1/1 2/1/2 3/1/-1 4/1/3\nf 2/1/3 5/1/3 3/1/-3\n";
    CHECK(ss_read_obj_memory(with_normals, sizeof with_normals - 1, "n.obj", &m, NULL, &err) == SS_OK, "%s", err.message);
    static const uint32_t want[] = { 0, 1, 2, 2, 2, 2, 0 };
    CHECK(m.corner_normals && m.num_normals == 3 && m.normals[6] == 1, "normals");
    for (int c = 0; c < 7 && m.corner_normals; c++) CHECK(m.corner_normals[c] == want[c], "corner %d: %u", c, m.corner_normals[c]);
    ss_mesh t = { 0 };
    CHECK(ss_mesh_triangulate(&t, &m, &err) == SS_OK, "%s", err.message);
    static const uint32_t want_t[] = { 0, 1, 2, 0, 2, 2, 2, 2, 0 };
    CHECK(t.num_faces == 3 && t.corner_normals && t.num_normals == 3, "triangulated");
    for (int c = 0; c < 9 && t.corner_normals; c++) CHECK(t.corner_normals[c] == want_t[c], "triangle corner %d: %u", c, t.corner_normals[c]);
    ss_mesh_free(&t);
    ss_mesh_free(&m);

    static const struct { const char *text, *want; } bad[] = {
        { "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n", "b.obj:5: normal index 2 is past the 1 'vn' lines" },
        { "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//0\n", "b.obj:5: normal index 0 is invalid" },
        { "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//-2\n", "b.obj:5: relative normal index -2" },
        { "v 0 0 0\nvn 0 0\n", "b.obj:2: 'vn' needs 3 numbers" },
        { "v 0 0 0\nvn 0 0 nan\n", "b.obj:2: 'vn': number 3" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK(ss_read_obj_memory(bad[i].text, strlen(bad[i].text), "b.obj", &m, NULL, &err) == SS_ERR_PARSE &&
                  strstr(err.message, bad[i].want), "case %zu: %s", i, err.message);
        ss_mesh_free(&m);
    }
}

SS_TEST(obj_and_ply_round_trip_through_the_writers)
{
    ss_write_mesh wm = test_mesh();
    ss_error err = { 0 };
    const char *p = path_of("rt.obj");
    CHECK(ss_write_obj(p, &wm, NULL, &err) == SS_OK, "%s", err.message);
    ss_mesh m = { 0 };
    CHECK(ss_read_mesh(p, &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(m.corner_normals && m.num_normals == 3 && !memcmp(m.corner_normals, cn, sizeof cn) &&
          !memcmp(m.normals, nrm, sizeof nrm), "normals back");
    CHECK(m.face_material && !memcmp(m.face_material, fmat, sizeof fmat) && m.num_materials == 2 &&
          !strcmp(m.material_names[1], "blue"), "materials back");
    CHECK(m.face_group && !memcmp(m.face_group, fgrp, sizeof fgrp) && m.face_object && !memcmp(m.face_object, fobj, sizeof fobj),
          "groups and objects back");
    CHECK(m.material_library && !strcmp(m.material_library, "scene.mtl"), "mtllib back");
    /* and the mesh written again is the same file */
    ss_write_mesh again = ss_write_mesh_of(&m);
    if (!again.corner_uvs) again.num_uvs = wm.num_uvs, again.uvs = wm.uvs, again.corner_uvs = wm.corner_uvs;
    const char *q = path_of("rt2.obj");
    char first[400];
    snprintf(first, sizeof first, "%s", p);
    CHECK(ss_write_obj(q, &again, NULL, &err) == SS_OK, "%s", err.message);
    char *a = slurp(first, NULL), *b = slurp(q, NULL);
    CHECK(a && b && !strcmp(a, b), "rewritten file differs:\n%s\n--\n%s", a ? a : "", b ? b : "");
    free(a), free(b);
    unlink(first), unlink(q);
    ss_mesh_free(&m);

    /* PLY: per-vertex nx ny nz become corner normals indexed like the vertices */
    wm = test_mesh();
    wm.corner_uvs = NULL;
    p = path_of("rt.ply");
    CHECK(ss_write_ply(p, &wm, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_read_mesh(p, &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(m.corner_normals && m.num_normals == m.num_vertices && m.num_vertices == 11, "%u normals, %u vertices",
          m.num_normals, m.num_vertices);
    for (uint32_t c = 0; c < 11 && m.corner_normals; c++) {
        CHECK(m.corner_normals[c] == m.face_verts[c], "corner %u", c);
        for (int d = 0; d < 3; d++) CHECK(m.normals[3 * m.corner_normals[c] + d] == nrm[3 * cn[c] + d], "corner %u normal", c);
    }
    /* split by normals, then welded: the original vertices and faces again, the corners'
       normals as written */
    CHECK(ss_mesh_validate(&m, NULL, NULL, &err) == SS_OK, "%s", err.message);
    uint32_t merged = 0;
    CHECK(ss_mesh_weld(&m, 0, &merged, &err) == SS_OK && merged == 4 && m.num_vertices == 7, "%u merged", merged);
    CHECK(!memcmp(m.face_verts, fv, sizeof fv) && !memcmp(m.positions, pos, sizeof pos), "welded back");
    for (uint32_t c = 0; c < 11 && m.corner_normals; c++)
        for (int d = 0; d < 3; d++) CHECK(m.normals[3 * m.corner_normals[c] + d] == nrm[3 * cn[c] + d], "corner %u", c);
    ss_mesh_free(&m);
    unlink(p);
}

int main(void)
{
    SS_RUN(obj_writes_corner_normals_uvs_and_materials_exactly);
    SS_RUN(ply_splits_vertices_by_normal_and_uv_with_vertex_index);
    SS_RUN(triangles_cut_quads_along_the_shorter_diagonal);
    SS_RUN(precision_gives_that_many_digits);
    SS_RUN(bad_descriptions_are_refused_before_writing);
    SS_RUN(obj_reads_normals_materials_groups_and_objects);
    SS_RUN(obj_and_ply_round_trip_through_the_writers);
    if (dir) rmdir(dir);
    SS_TEST_EXIT();
}
