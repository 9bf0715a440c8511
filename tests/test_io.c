/* Readers and writers: OBJ variants that must parse identically, sharpness
 * statements, PLY in all three encodings (round trips through the writer and
 * a hand-made big-endian file), OFF variants, dispatch, and every bad-input
 * case with its result code and a message that names file:line (or byte). */
#include "check.h"
#include "subshade.h"
#include "io/text.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

/* A tetrahedron (closed, consistently oriented), the reference for the OBJ
 * variants below. */
static const double tet_pos[12] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
static const uint32_t tet_faces[12] = { 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3 };

static ss_result obj(const char *text, ss_mesh *m, ss_error *err)
{
    return ss_read_obj_memory(text, strlen(text), "t.obj", m, NULL, err);
}

static int is_tet(const ss_mesh *m)
{
    if (m->num_vertices != 4 || m->num_faces != 4) return 0;
    for (int i = 0; i < 12; i++)
        if (m->positions[i] != tet_pos[i] || m->face_verts[i] != tet_faces[i]) return 0;
    for (int f = 0; f <= 4; f++)
        if (m->face_start[f] != 3u * (uint32_t)f) return 0;
    return 1;
}

static int contains(const char *s, const char *sub) { return strstr(s, sub) != NULL; }

#define TET_V "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"

SS_TEST(obj_variants_parse_identically)
{
    const char *variants[] = {
        TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
        TET_V "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 3/3 2/2\nf 1/1 2/2 4/1\nf 1/1 4/1 3/3\nf 2/2 3/3 4/1\n",
        TET_V "vn 0 0 1\nf 1//1 3//1 2//1\nf 1//1 2//1 4//1\nf 1//1 4//1 3//1\nf 2//1 3//1 4//1\n",
        TET_V "vt 0 0\nvn 0 0 1\nf 1/1/1 3/1/1 2/1/1\nf 1/1/1 2/1/1 4/1/1\nf 1/1/1 4/1/1 3/1/1\nf 2/1/1 3/1/1 4/1/1\n",
        TET_V "f -4 -2 -3\nf -4 -3 -1\nf -4 -1 -2\nf -3 -2 -1\n",
        "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\nf 1 3 2\r\nf 1 2 4\r\nf 1 4 3\r\nf 2 3 4\r\n",
        "\xEF\xBB\xBF" TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4",
        "# comment\nmtllib a.mtl\no thing\ng group\ns off\nusemtl m\n" TET_V
        "l 1 2\nf 1 3 2 # trailing comment\nf 1 2 4\n\n   \nf 1 4 3\nf 2 3 4\n",
        TET_V "f 1 \\\n 3 2\nf 1 2 \\\r\n4\nf 1 4 3\nf 2 3 4\n",
        "v 0 0 0 1\nv 1 0 0 1.0 0.5 0.5\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    };
    for (size_t i = 0; i < sizeof variants / sizeof variants[0]; i++) {
        ss_mesh m = { 0 };
        ss_error err = { 0 };
        ss_result r = obj(variants[i], &m, &err);
        CHECK(r == SS_OK, "variant %zu: %s", i, err.message);
        CHECK(r || is_tet(&m), "variant %zu differs from the reference tetrahedron", i);
        ss_mesh_free(&m);
    }
}

SS_TEST(obj_records_face_lines_and_ngons)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    const char *text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\n\n# pentagon\nf 1 2 3 5 4\n";
    CHECK(obj(text, &m, &err) == SS_OK, "%s", err.message);
    CHECK(m.num_faces == 1 && m.face_start[1] == 5, "one pentagon expected");
    CHECK(m.face_line && m.face_line[0] == 8, "face line %u", m.face_line ? m.face_line[0] : 0);
    CHECK(m.source_name && !strcmp(m.source_name, "t.obj"), "source name");
    CHECK(!m.edge_sharpness && !m.vertex_sharpness, "no sharpness without sharpness lines");
    ss_mesh_free(&m);
}

SS_TEST(obj_unknown_statement_warns_with_line)
{
    ss_mesh m = { 0 };
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    const char *text = "bevel 0\n" TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    CHECK(ss_read_obj_memory(text, strlen(text), "x.obj", &m, &w, &err) == SS_OK, "%s", err.message);
    CHECK(w.count == 1 && contains(w.lines[0], "x.obj:1") && contains(w.lines[0], "bevel"),
          "warning: %s", w.count ? w.lines[0] : "(none)");
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

/* Each bad OBJ gives the expected code and names t.obj:LINE. */
SS_TEST(obj_bad_input_names_the_line)
{
    struct { const char *text; ss_result code; const char *place; const char *what; } cases[] = {
        { TET_V "f 1 2 0\n", SS_ERR_PARSE, "t.obj:5:", "index 0" },
        { TET_V "f 1 2 -5\n", SS_ERR_PARSE, "t.obj:5:", "relative" },
        { "v 0 0\n", SS_ERR_PARSE, "t.obj:1:", "3 coordinates" },
        { "v 0 0 zero\n", SS_ERR_PARSE, "t.obj:1:", "not a number" },
        { "v 0 0 0\nv nan 0 0\n", SS_ERR_PARSE, "t.obj:2:", "not finite" },
        { "v 0 0 inf\n", SS_ERR_PARSE, "t.obj:1:", "not finite" },
        { "v 0 0 1e16\n", SS_ERR_PARSE, "t.obj:1:", "1e15" },
        { "v 0 0 0 x\n", SS_ERR_PARSE, "t.obj:1:", "trailing" },
        { TET_V "\nf 1/2/3/4 2 3\n", SS_ERR_PARSE, "t.obj:6:", "bad face vertex" },
        { TET_V "f 1 two 3\n", SS_ERR_PARSE, "t.obj:5:", "bad face vertex" },
        { TET_V "f 1 2 99999999999\n", SS_ERR_LIMIT, "t.obj:5:", "limit" },
        { TET_V "f 1 2 3\nfs 1 -1 1\n", SS_ERR_PARSE, "t.obj:6:", "negative" },
        { TET_V "f 1 2 3\nfs 1 nan 1\n", SS_ERR_PARSE, "t.obj:6:", "not finite" },
        { TET_V "f 1 2 3\nfs 1 1e309 1\n", SS_ERR_PARSE, "t.obj:6:", "not finite" },
        { TET_V "f 1 2 3\nt creasemethod 0/0/1 smooth\n", SS_ERR_PARSE, "t.obj:6:", "unknown method 'smooth'" },
        { TET_V "f 1 2 3\nt creasemethod 1/0/0 1\n", SS_ERR_PARSE, "t.obj:6:", "expected 0/0/1" },
        { TET_V "f 1 2 3\nt interpolateboundary 1/0/0 3\n", SS_ERR_PARSE, "t.obj:6:", "0, 1 or 2" },
        { "OFF 2\n" TET_V "f 0 1 2\n", SS_ERR_PARSE, "t.obj:1:", "'OFF 0' or 'OFF 1'" },
        { "OFF 0\n" TET_V "f 0 1 -5\n", SS_ERR_PARSE, "t.obj:6:", "relative" },
        { TET_V "f 1 2 3\nfs 1 1 1\nfs 1 1 1\n", SS_ERR_PARSE, "t.obj:7:", "only 1 faces" },
        { TET_V "f 1 2 3\nas 2 1 1 1\n", SS_ERR_PARSE, "t.obj:6:", "only 1 faces" },
        { TET_V "f 1 2 3\nas 0 1 1 1\n", SS_ERR_PARSE, "t.obj:6:", "N >= 1" },
        { TET_V "f 1 2 3\nfs\n", SS_ERR_PARSE, "t.obj:6:", "without values" },
        { TET_V "f 1 2 3\nt crease 2/1/0 0 3 1.0\n", SS_ERR_PARSE, "t.obj:6:", "not an edge" },
        { TET_V "f 1 2 3\nt crease 2/1/0 0 1\n", SS_ERR_PARSE, "t.obj:6:", "missing sharpness" },
        { TET_V "f 1 2 3\nt crease 2/1/0 0 1 -2\n", SS_ERR_PARSE, "t.obj:6:", "negative" },
        { TET_V "f 1 2 3\nt crease 2/1 0 1 2\n", SS_ERR_PARSE, "t.obj:6:", "argument counts" },
        { TET_V "f 1 2 3\nt crease 1/1/0 0 2\n", SS_ERR_PARSE, "t.obj:6:", "vertex pairs" },
        { TET_V "f 1 2 3\nt crease 3/1/0 0 1 2 2\n", SS_ERR_PARSE, "t.obj:6:", "vertex pairs" },
        { TET_V "f 1 2 3\nt crease 4/3/0 0 1 1 2 2 2 2\n", SS_ERR_PARSE, "t.obj:6:", "vertex pairs" },
        { TET_V "f 1 2 3\nt crease 2/1/0 0 1 2 7\n", SS_ERR_PARSE, "t.obj:6:", "more arguments" },
        { TET_V "f 1 2 3\n\nt corner 1/1/0 4 2\n", SS_ERR_PARSE, "t.obj:7:", "out of range" },
        { TET_V "f 1 2 3\nt corner 1/1/0 -1 2\n", SS_ERR_PARSE, "t.obj:6:", "out of range" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_mesh m = { 0 };
        ss_error err = { 0 };
        ss_result r = obj(cases[i].text, &m, &err);
        CHECK(r == cases[i].code, "case %zu: code %d, want %d (%s)", i, r, cases[i].code, err.message);
        CHECK(contains(err.message, cases[i].place) && contains(err.message, cases[i].what),
              "case %zu: message '%s' lacks '%s' / '%s'", i, err.message, cases[i].place, cases[i].what);
        CHECK(m.num_vertices == 0 && !m.positions, "case %zu: mesh not left empty", i);
    }
}

SS_TEST(obj_huge_face_is_rejected)
{
    /* 70000 corners on one line: past SS_MAX_FACE_SIZE. */
    size_t n = 70000;
    char *text = malloc(32 + 3 * n);
    strcpy(text, "v 0 0 0\nf");
    size_t len = strlen(text);
    for (size_t i = 0; i < n; i++) { memcpy(text + len, " 1", 2); len += 2; }
    text[len++] = '\n';
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_result r = ss_read_obj_memory(text, len, "big.obj", &m, NULL, &err);
    CHECK(r == SS_ERR_LIMIT && contains(err.message, "big.obj:2:"), "code %d: %s", r, err.message);
    free(text);
}

SS_TEST(obj_sharpness_lines_fill_corners)
{
    /* the ssss rule: value j of a face v0..v(k-1) belongs to edge (v[j-2], v[j-1]), which
     * starts at corner j - 2 (mod k); an edge given two values keeps the larger */
    const char *text = TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
                       "fs 1 2 3\nas 2 0.5 0 0\n"     /* faces 0, 1, 2; face 3 not covered */
                       "t crease 2/1/0 1 2 7\n"        /* edge (1,2): face 0 corner 1 (2->1) and face 3 corner 0 */
                       "t corner 1/1/0 3 4.5\nt corner 2/2/0 0 1 1.5 2.5\n"
                       "t interpolateboundary 1/0/0 2\nt creasemethod 0/0/1 chaikin\n";
    ss_mesh m = { 0 };
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_obj_memory(text, strlen(text), "s.obj", &m, &w, &err) == SS_OK, "%s", err.message);
    if (!m.edge_sharpness || !m.vertex_sharpness) { CHECK(0, "sharpness arrays missing"); ss_mesh_free(&m); return; }
    /* face 0 (0,2,1): values 1 2 3 go to corners 1, 2, 0; corner 1 is edge (2,1), creased 7;
     * faces 1 (0,1,3) and 2 (0,3,2): 0.5 on corner 1, edges (1,3) and (3,2); each value
     * reaches the other face of its edge too */
    const float want[12] = { 3, 7, 2, 2, 0.5f, 0, 0, 0.5f, 3, 7, 0.5f, 0.5f };
    for (int c = 0; c < 12; c++) CHECK(m.edge_sharpness[c] == want[c], "corner %d: %g want %g", c, m.edge_sharpness[c], want[c]);
    const float vwant[4] = { 1.5f, 2.5f, 0, 4.5f };
    for (int v = 0; v < 4; v++) CHECK(m.vertex_sharpness[v] == vwant[v], "vertex %d: %g", v, m.vertex_sharpness[v]);
    CHECK(m.crease_method == SS_CREASE_CHAIKIN, "creasemethod chaikin not recorded");
    CHECK(m.boundary_request == SS_BOUNDARY_REQUEST_EDGE_ONLY && m.boundary_request_line == 14,
          "interpolateboundary 2: %d at line %u", (int)m.boundary_request, m.boundary_request_line);
    CHECK(w.count == 0, "warnings: %s", w.count ? w.lines[0] : "");
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

/* The same cube (cube4Dart's) with its sharpness as ssss face lines and as
 * OpenSubdiv tags must read to the same edge sharpness. */
#define CUBE_V "v 1 1 -1\nv 1 -1 -1\nv 1 1 1\nv 1 -1 1\nv -1 1 -1\nv -1 -1 -1\nv -1 1 1\nv -1 -1 1\n"
#define CUBE_F "f 1 5 7 3\nf 4 3 7 8\nf 8 7 5 6\nf 6 2 4 8\nf 2 1 3 4\nf 6 5 1 2\n"

static int same_sharpness(const char *a, const char *b, char *why, size_t n)
{
    ss_mesh ma = { 0 }, mb = { 0 };
    ss_error err = { 0 };
    int ok = obj(a, &ma, &err) == SS_OK && obj(b, &mb, &err) == SS_OK;
    if (!ok) snprintf(why, n, "read: %.100s", err.message);
    else if (!ma.edge_sharpness || !mb.edge_sharpness) snprintf(why, n, "no sharpness"), ok = 0;
    for (uint32_t c = 0; ok && c < ma.face_start[ma.num_faces]; c++)
        if (ma.edge_sharpness[c] != mb.edge_sharpness[c]) {
            snprintf(why, n, "corner %u (face %u): %g against %g", c, c / 4, ma.edge_sharpness[c], mb.edge_sharpness[c]);
            ok = 0;
        }
    ss_mesh_free(&ma);
    ss_mesh_free(&mb);
    return ok;
}

SS_TEST(obj_ssss_face_lines_equal_crease_tags)
{
    struct { const char *ssss, *tags; } cases[] = {
        /* cube4Dart: "fs 4 4 4 0" on face 6 5 1 2 creases (1,2), (2,6), (6,5) (1-based) */
        { CUBE_V CUBE_F "fs 0 0 0 0\nfs 0 0 0 0\nfs 0 0 0 0\nfs 0 0 0 0\nfs 0 0 0 0\nfs 4 4 4 0\n",
          CUBE_V CUBE_F "t crease 6/1/0 0 1 1 5 5 4 4\n" },
        /* distinct values on the first face, 1 5 7 3: value j on (v[j-2], v[j-1]) */
        { CUBE_V CUBE_F "fs 1 2 3 4\n", CUBE_V CUBE_F "t crease 8/4/0 6 2 2 0 0 4 4 6 1 2 3 4\n" },
        /* "as 2" stands for two such lines */
        { CUBE_V CUBE_F "as 2 0 1.5 0 2.5\n", CUBE_V CUBE_F "t crease 8/4/0 2 0 4 6 7 3 2 6 1.5 2.5 1.5 2.5\n" },
        /* an edge given two values by its faces takes the larger, in either order */
        { CUBE_V CUBE_F "fs 2 0 0 0\nfs 0 0 0 5\n", CUBE_V CUBE_F "t crease 2/1/0 6 2 5\n" },
        { CUBE_V CUBE_F "fs 5 0 0 0\nfs 0 0 0 2\n", CUBE_V CUBE_F "t crease 2/1/0 2 6 5\n" },
        /* too few values: the rest stay smooth; extra values wrap round */
        { CUBE_V CUBE_F "fs 0 0 3\n", CUBE_V CUBE_F "t crease 2/1/0 0 4 3\n" },
        { CUBE_V CUBE_F "fs 0 0 0 0 0 0 6\n", CUBE_V CUBE_F "t crease 2/1/0 0 4 6\n" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char why[160] = "";
        CHECK(same_sharpness(cases[i].ssss, cases[i].tags, why, sizeof why), "case %zu: %s", i, why);
    }
}

SS_TEST(obj_ssss_short_and_long_lines_warn)
{
    const char *text = CUBE_V CUBE_F "fs 0 0 3\nas 2 1 1 1 1 1\n";
    ss_mesh m = { 0 };
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_obj_memory(text, strlen(text), "c.obj", &m, &w, &err) == SS_OK, "%s", err.message);
    CHECK(w.count == 2, "%zu warnings, want one per short or long line", w.count);
    CHECK(w.count > 0 && contains(w.lines[0], "c.obj:15") && contains(w.lines[0], "3 sharpness values for face 0") &&
          contains(w.lines[0], "stay smooth"), "short line: %s", w.count ? w.lines[0] : "");
    CHECK(w.count > 1 && contains(w.lines[1], "c.obj:16") && contains(w.lines[1], "wrap round"),
          "long line: %s", w.count > 1 ? w.lines[1] : "");
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

/* Read text as `name` into m, which must succeed with exactly one warning
 * holding both `place` and `what`. */
static void read_one_warning(const char *text, const char *name, const char *place, const char *what, ss_mesh *m)
{
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_obj_memory(text, strlen(text), name, m, &w, &err) == SS_OK, "%s: %s", name, err.message);
    CHECK(w.count == 1 && contains(w.lines[0], place) && contains(w.lines[0], what), "%s: %zu warnings, first: %s",
          name, w.count, w.count ? w.lines[0] : "(none)");
    ss_warnings_free(&w);
}

SS_TEST(obj_sharpness_beyond_float_is_infinitely_sharp)
{
    ss_mesh m = { 0 };
    read_one_warning(TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nfs 1e39 0 0\n", "b.obj", "b.obj:9",
                     "beyond float range", &m);
    CHECK(m.edge_sharpness && m.edge_sharpness[1] == SS_INFINITELY_SHARP, "1e39 not taken as infinitely sharp");
    ss_mesh_free(&m);
}

/* The ssss dialect's "OFF 0" first line makes face indices 0-based. */
SS_TEST(obj_off0_header_means_zero_based)
{
    const char *one = TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    const char *zero = "OFF 0\n" TET_V "f 0 2 1\nf 0 1 3\nf 0 3 2\nf 1 2 3\n";
    const char *one_h = "OFF 1\n" TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    const char *texts[3] = { one, zero, one_h };
    for (int i = 0; i < 3; i++) {
        ss_mesh m = { 0 };
        ss_warnings w = { 0 };
        ss_error err = { 0 };
        CHECK(ss_read_obj_memory(texts[i], strlen(texts[i]), "z.obj", &m, &w, &err) == SS_OK, "%d: %s", i, err.message);
        CHECK(is_tet(&m), "text %d differs from the tetrahedron", i);
        CHECK(w.count == 0, "text %d: warning %s", i, w.count ? w.lines[0] : "");
        ss_warnings_free(&w);
        ss_mesh_free(&m);
    }
    /* anywhere but the first statement it is an unknown statement */
    ss_mesh m = { 0 };
    read_one_warning(TET_V "OFF 0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", "z.obj", "z.obj:5", "'OFF'", &m);
    CHECK(is_tet(&m), "a late OFF changed the faces");
    ss_mesh_free(&m);
}

SS_TEST(obj_unknown_tag_is_warned_by_name)
{
    ss_mesh m = { 0 };
    read_one_warning(TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nt hole 1/0/0 2\nt interpolateboundary 0/0/0\n",
                     "h.obj", "h.obj:9", "'hole'", &m);
    CHECK(m.boundary_request == SS_BOUNDARY_REQUEST_EDGE_AND_CORNER, "interpolateboundary without argument: %d",
          (int)m.boundary_request);
    ss_mesh_free(&m);
}

SS_TEST(obj_crease_pairs_and_per_pair_values)
{
    const char *text = TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nt crease 4/2/0 0 1 1 3 2 3\n";
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(obj(text, &m, &err) == SS_OK, "%s", err.message);
    if (!m.edge_sharpness) { CHECK(0, "no sharpness"); ss_mesh_free(&m); return; }
    /* edge (0,1) -> 2 at face 0 corner 2 (1->0) and face 1 corner 0; edge (1,3) -> 3 at face 1 corner 1, face 3 corner 2 */
    CHECK(m.edge_sharpness[2] == 2 && m.edge_sharpness[3] == 2, "edge (0,1): %g %g", m.edge_sharpness[2], m.edge_sharpness[3]);
    CHECK(m.edge_sharpness[4] == 3 && m.edge_sharpness[11] == 3, "edge (1,3): %g %g", m.edge_sharpness[4], m.edge_sharpness[11]);
    CHECK(m.edge_sharpness[0] == 0 && m.edge_sharpness[5] == 0, "other edges stay 0");
    ss_mesh_free(&m);
}


/* The reader's number parser (a fast path plus strtod) must give exactly
 * strtod's double for every decimal form, so files read the same as with the
 * C library. */
SS_TEST(number_parser_matches_strtod)
{
    uint64_t x = 0x9E3779B97F4A7C15u;
    int bad = 0;
    for (int i = 0; i < 200000; i++) {
        char buf[64];
        size_t n = 0;
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        if (x & 1) buf[n++] = (x & 2) ? '-' : '+';
        int digits = 1 + (int)((x >> 8) % 20), point = (int)((x >> 16) % 24);
        uint64_t y = x;
        for (int d = 0; d < digits; d++) {
            if (d == point) buf[n++] = '.';
            y = y * 6364136223846793005u + 1442695040888963407u;
            buf[n++] = (char)('0' + (y >> 60) % 10);
        }
        if ((x >> 24) & 1) n += (size_t)snprintf(buf + n, sizeof buf - n, "e%d", (int)((x >> 32) % 70) - 35);
        buf[n] = 0;
        double a = 0, b = strtod(buf, NULL);
        if (ss_word_double(buf, n, &a) != 0 || memcmp(&a, &b, sizeof a) != 0) {
            if (bad++ < 5) CHECK(0, "'%s': %.17g, strtod %.17g", buf, a, b);
        }
    }
    CHECK(bad == 0, "%d mismatches", bad);
    const char *rejected[] = { "", "-", ".", "1e", "1e+", "1.2.3", "0x", "12a", "--1" };
    for (size_t i = 0; i < sizeof rejected / sizeof rejected[0]; i++) {
        double v;
        CHECK(ss_word_double(rejected[i], strlen(rejected[i]), &v) != 0, "'%s' accepted", rejected[i]);
    }
    double v;
    CHECK(ss_word_double("-0", 2, &v) == 0 && v == 0 && signbit(v), "-0 keeps its sign");
}

/* ---- PLY --------------------------------------------------------------- */

static char tmpdir_path[64];

static const char *tmp_path(const char *name)
{
    static char p[256];
    if (!tmpdir_path[0]) {
        strcpy(tmpdir_path, "/tmp/ss_io_XXXXXX");
        if (!mkdtemp(tmpdir_path)) return NULL;
    }
    snprintf(p, sizeof p, "%s/%s", tmpdir_path, name);
    return p;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    *len = fread(b, 1, (size_t)n, f);
    b[*len] = 0;
    fclose(f);
    return b;
}

/* A mesh with a quad, a triangle and a hexagon and awkward coordinates. */
static void mixed_mesh(ss_mesh *m)
{
    static const double pos[] = { 0.1, 1.0 / 3, -2.5e-7, 1e10, -0.0, 3.14159265358979, 1, 1, 1, 2, 0, 0,
                                  5e-300, 7, 8, -1, -2, -3, 0.7, 0.25, 0.125, 9, 9, 9 };
    static const uint32_t fs[] = { 0, 4, 7, 13 };
    static const uint32_t fv[] = { 0, 1, 2, 3, 3, 2, 4, 4, 2, 5, 6, 7, 1 };
    ss_mesh_alloc(m, 8, 3, 13, NULL);
    memcpy(m->positions, pos, sizeof pos);
    memcpy(m->face_start, fs, sizeof fs);
    memcpy(m->face_verts, fv, sizeof fv);
}

static int same_faces(const ss_mesh *a, const ss_mesh *b)
{
    if (a->num_faces != b->num_faces || a->num_vertices != b->num_vertices) return 0;
    for (uint32_t f = 0; f <= a->num_faces; f++)
        if (a->face_start[f] != b->face_start[f]) return 0;
    return !memcmp(a->face_verts, b->face_verts, a->face_start[a->num_faces] * sizeof *a->face_verts);
}

SS_TEST(ply_round_trips_ascii_binary_float_double)
{
    ss_mesh src = { 0 };
    mixed_mesh(&src);
    ss_write_mesh wm = ss_write_mesh_of(&src);
    for (int ascii = 0; ascii < 2; ascii++)
        for (int dbl = 0; dbl < 2; dbl++) {
            ss_write_options o = { .ascii = ascii, .double_precision = dbl };
            const char *p = tmp_path("rt.ply");
            ss_error err = { 0 };
            CHECK(ss_write_ply(p, &wm, &o, &err) == SS_OK, "write: %s", err.message);
            ss_mesh back = { 0 };
            CHECK(ss_read_mesh(p, &back, NULL, &err) == SS_OK, "read ascii=%d double=%d: %s", ascii, dbl, err.message);
            CHECK(same_faces(&src, &back), "faces differ (ascii=%d double=%d)", ascii, dbl);
            for (uint32_t i = 0; i < 3 * src.num_vertices && back.positions; i++) {
                double want = dbl ? src.positions[i] : (double)(float)src.positions[i];
                CHECK(back.positions[i] == want, "value %u: %.17g want %.17g (ascii=%d double=%d)", i,
                      back.positions[i], want, ascii, dbl);
            }
            ss_mesh_free(&back);
        }
    ss_mesh_free(&src);
}

SS_TEST(obj_writer_round_trips_doubles_and_normals)
{
    ss_mesh src = { 0 };
    mixed_mesh(&src);
    double normals[24];
    for (int i = 0; i < 24; i++) normals[i] = 1.0 / (i + 3);
    ss_write_mesh wm = ss_write_mesh_of(&src);
    wm.normals = normals;
    const char *p = tmp_path("rt.obj");
    ss_error err = { 0 };
    CHECK(ss_write_obj(p, &wm, NULL, &err) == SS_OK, "%s", err.message);
    ss_mesh back = { 0 };
    CHECK(ss_read_mesh(p, &back, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(same_faces(&src, &back), "faces differ");
    for (uint32_t i = 0; i < 24 && back.positions; i++)
        CHECK(back.positions[i] == src.positions[i], "value %u: %.17g want %.17g", i, back.positions[i], src.positions[i]);
    size_t len;
    char *text = slurp(p, &len);
    CHECK(text && contains(text, "\nvn 0.33333333333333331 0.25 0.20000000000000001\n"), "vn line");
    CHECK(text && contains(text, "\nf 1//1 2//2 3//3 4//4\n"), "f i//i line");
    free(text);
    ss_mesh_free(&back);
    ss_mesh_free(&src);
}

SS_TEST(ply_writes_normals_and_extra_properties)
{
    ss_mesh src = { 0 };
    mixed_mesh(&src);
    double normals[24] = { 0 };
    float weight[16];
    for (int i = 0; i < 16; i++) weight[i] = (float)i * 0.5f;
    ss_vertex_property props[2] = { { "weight", NULL, weight, 2 }, { "nL_x", src.positions, NULL, 3 } };
    ss_write_mesh wm = ss_write_mesh_of(&src);
    wm.normals = normals;
    wm.num_properties = 2;
    wm.properties = props;
    ss_write_options o = { .ascii = 1 };
    const char *p = tmp_path("props.ply");
    ss_error err = { 0 };
    CHECK(ss_write_ply(p, &wm, &o, &err) == SS_OK, "%s", err.message);
    size_t len;
    char *text = slurp(p, &len);
    CHECK(text && contains(text, "property float nx\nproperty float ny\nproperty float nz\n"
                                 "property float weight\nproperty float nL_x\n"), "header properties");
    /* vertex 1: x y z nx ny nz weight[2] positions[3] */
    const char *l = text ? strstr(text, "end_header\n") : NULL;
    if (l) l = strchr(l + 11, '\n');
    double v[9] = { 0 };
    CHECK(l && sscanf(l + 1, "%lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]) == 8,
          "second vertex line");
    CHECK(v[6] == 1.0 && v[7] == (double)(float)1e10, "weight %g, nL_x %g", v[6], v[7]);
    ss_mesh back = { 0 };
    CHECK(ss_read_mesh(p, &back, NULL, &err) == SS_OK && same_faces(&src, &back), "read back: %s", err.message);
    ss_mesh_free(&back);
    free(text);
    props[0].name = "bad name";
    CHECK(ss_write_ply(tmp_path("bad.ply"), &wm, &o, &err) == SS_ERR_ARG && contains(err.message, "bad name"),
          "bad property name: %s", err.message);
    ss_mesh_free(&src);
}

static void put_be(unsigned char **q, uint64_t v, int n)
{
    for (int i = n - 1; i >= 0; i--) *(*q)++ = (unsigned char)(v >> (8 * i));
}

SS_TEST(ply_big_endian_with_skipped_elements)
{
    /* Big-endian: double x y z with a uchar colour between; an extra element
     * with a list before the faces; faces with ushort count, uint index and
     * a trailing float property.  The reader must skip what it does not use. */
    const char *hdr = "ply\nformat binary_big_endian 1.0\ncomment hand made\n"
                      "element vertex 4\nproperty double x\nproperty uchar red\nproperty double y\nproperty double z\n"
                      "element junk 2\nproperty list uchar short stuff\nproperty int id\n"
                      "element face 4\nproperty list ushort uint vertex_index\nproperty float quality\nend_header\n";
    unsigned char buf[1024], *q = buf;
    memcpy(q, hdr, strlen(hdr));
    q += strlen(hdr);
    for (int v = 0; v < 4; v++) {
        uint64_t u;
        double x = tet_pos[3 * v], y = tet_pos[3 * v + 1], z = tet_pos[3 * v + 2];
        memcpy(&u, &x, 8); put_be(&q, u, 8);
        put_be(&q, 200, 1);
        memcpy(&u, &y, 8); put_be(&q, u, 8);
        memcpy(&u, &z, 8); put_be(&q, u, 8);
    }
    put_be(&q, 3, 1); put_be(&q, 1, 2); put_be(&q, 2, 2); put_be(&q, 3, 2); put_be(&q, 77, 4);
    put_be(&q, 0, 1); put_be(&q, 78, 4);
    for (int f = 0; f < 4; f++) {
        put_be(&q, 3, 2);
        for (int k = 0; k < 3; k++) put_be(&q, tet_faces[3 * f + k], 4);
        put_be(&q, 0x3f800000, 4);
    }
    size_t len = (size_t)(q - buf);
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_ply_memory((const char *)buf, len, "be.ply", &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(is_tet(&m), "big-endian tetrahedron differs");
    ss_mesh_free(&m);
    /* Truncated anywhere in the body: an error naming the byte, never a crash. */
    size_t body = strlen(hdr);
    for (size_t cut = body; cut < len; cut += 7) {
        ss_result r = ss_read_ply_memory((const char *)buf, cut, "be.ply", &m, NULL, &err);
        CHECK(r == SS_ERR_PARSE && contains(err.message, "be.ply:") , "cut %zu: %d %s", cut, r, err.message);
        CHECK(cut == body || contains(err.message, "byte") || contains(err.message, "cannot fit"),
              "cut %zu: %s", cut, err.message);
    }
}

SS_TEST(ply_ascii_with_crlf_and_comments)
{
    const char *text = "ply\r\nformat ascii 1.0\r\ncomment x\r\nobj_info y\r\nelement vertex 4\r\n"
                       "property float x\r\nproperty float y\r\nproperty float z\r\nproperty float confidence\r\n"
                       "element face 4\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
                       "0 0 0 1\r\n1 0 0 1\r\n0 1 0 1\r\n0 0 1 1\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3";
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_ply_memory(text, strlen(text), "a.ply", &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(is_tet(&m), "ascii tetrahedron differs");
    CHECK(m.face_line && m.face_line[3] == 20, "face line %u", m.face_line ? m.face_line[3] : 0);
    ss_mesh_free(&m);
}

SS_TEST(ply_bad_input_names_the_place)
{
#define PH "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    struct { const char *text; ss_result code; const char *what; } cases[] = {
        { "plx\n", SS_ERR_PARSE, "p.ply:1: not a PLY" },
        { PH "element face 1\nproperty list uchar int vertex_indices\n", SS_ERR_PARSE, "p.ply:9: file ends inside the header" },
        { "ply\nformat ebcdic 1.0\n", SS_ERR_PARSE, "p.ply:2: unknown format" },
        { "ply\nformat ascii 1.0\nelement vertex 1000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n",
          SS_ERR_PARSE, "p.ply:3: element of 1000000 items cannot fit" },
        { "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\n", SS_ERR_LIMIT, "p.ply:3:" },
        { "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
          SS_ERR_PARSE, "p.ply:3: element 'vertex' needs properties x, y and z" },
        { PH "element face 1\nproperty int vertex_indices\nend_header\n", SS_ERR_PARSE, "p.ply:8: face vertex indices must be a list" },
        { PH "element face 1\nproperty list float int vertex_indices\n", SS_ERR_PARSE, "p.ply:8: list count type" },
        { PH "property blob w\n", SS_ERR_PARSE, "p.ply:7: unknown property type" },
        { PH "end_header\n0 0 0\n1 0 0\n0.5 0.25\n", SS_ERR_PARSE, "p.ply:10: file ends in vertex 2" },
        { PH "end_header\n0 0 0\n1 0 0\n0 1 x\n", SS_ERR_PARSE, "p.ply:10: bad value in vertex 2" },
        { PH "end_header\n0 0 0\n1 0 0\n0 1 1e20\n", SS_ERR_PARSE, "p.ply:10: vertex 2: coordinate" },
        { PH "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -2\n",
          SS_ERR_PARSE, "p.ply:13: face 0: bad vertex index" },
        { PH "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n",
          SS_ERR_PARSE, "p.ply:13: bad value in face 0" },
        { PH "element face 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n70000 0 1 2\n",
          SS_ERR_LIMIT, "p.ply:13: face 0 has 70000 corners" },
        { PH "element vertex 3\n", SS_ERR_PARSE, "p.ply:7: second 'vertex' element" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_mesh m = { 0 };
        ss_error err = { 0 };
        ss_result r = ss_read_ply_memory(cases[i].text, strlen(cases[i].text), "p.ply", &m, NULL, &err);
        CHECK(r == cases[i].code, "case %zu: code %d want %d: %s", i, r, cases[i].code, err.message);
        CHECK(contains(err.message, cases[i].what), "case %zu: '%s' lacks '%s'", i, err.message, cases[i].what);
    }
    /* A binary file whose face list runs past the end. */
    const char *h = "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    char buf[256];
    size_t n = strlen(h);
    memcpy(buf, h, n);
    buf[n] = (char)200;
    memset(buf + n + 1, 0, 8);
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_result r = ss_read_ply_memory(buf, n + 9, "b.ply", &m, NULL, &err);
    CHECK(r == SS_ERR_PARSE && contains(err.message, "b.ply: byte 1: face 0: list of 200 runs past the end"), "%d %s", r, err.message);
    /* A list element that uses more than its minimum size, then a fixed-size
     * element that would run past the end if skipped blindly. */
    const char *h2 = "ply\nformat binary_little_endian 1.0\nelement a 1\nproperty list uchar int l\n"
                     "element b 3\nproperty double d\nend_header\n";
    n = strlen(h2);
    memcpy(buf, h2, n);
    buf[n] = 5;
    memset(buf + n + 1, 0, 25);
    r = ss_read_ply_memory(buf, n + 26, "c.ply", &m, NULL, &err);
    CHECK(r == SS_ERR_PARSE && contains(err.message, "c.ply: byte 21: file ends in element 0"), "%d %s", r, err.message);
#undef PH
}


/* Every prefix of valid files (a truncated download) either reads or fails
 * with a message naming the file - read from an exact-size heap copy, so the
 * sanitizer build catches any read past the end. */
SS_TEST(every_truncation_fails_cleanly)
{
    ss_mesh src = { 0 };
    mixed_mesh(&src);
    ss_write_mesh wm = ss_write_mesh_of(&src);
    ss_error err = { 0 };
    CHECK(ss_write_ply(tmp_path("trunc.ply"), &wm, NULL, &err) == SS_OK, "%s", err.message);
    size_t plen = 0;
    char *ply = slurp(tmp_path("trunc.ply"), &plen);
    remove(tmp_path("trunc.ply"));
    const char *objt = TET_V "vt 0 0\nf 1/1 3/1 2/1\nf 1 2 4\nf -4 -1 -2\nf 2 3 4\nfs 1 2 3\nas 2 0 0 1\n"
                       "t crease 2/1/0 0 1 2.5\nt corner 1/1/0 2 1\n";
    const char *off = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    struct { const char *text; size_t len; const char *name; } files[] = {
        { objt, strlen(objt), "t.obj" }, { off, strlen(off), "t.off" }, { ply ? ply : "", ply ? plen : 0, "t.ply" },
    };
    for (size_t i = 0; i < 3; i++)
        for (size_t n = 0; n <= files[i].len; n++) {
            char *copy = malloc(n ? n : 1);
            memcpy(copy, files[i].text, n);
            ss_mesh m = { 0 };
            err.message[0] = 0;
            ss_result r = ss_read_mesh_memory(copy, n, files[i].name, &m, NULL, &err);
            CHECK(r == SS_OK || (contains(err.message, files[i].name) && !m.positions),
                  "%s cut at %zu: %d '%s'", files[i].name, n, r, err.message);
            ss_mesh_free(&m);
            free(copy);
        }
    free(ply);
    ss_mesh_free(&src);
}

/* ---- OFF --------------------------------------------------------------- */

SS_TEST(off_variants_parse_identically)
{
    const char *variants[] = {
        "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
        "OFF 4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3",
        "# made by hand\nOFF\n\n# counts\n4 4\n0 0 0\n1 0 0 # a comment\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
        "COFF\r\n4 4 0\r\n0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\r\n0 1 0 0 0 255 255\r\n0 0 1 9 9 9 9\r\n"
        "3 0 2 1 1 0 0\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3 0.5 0.5 0.5\r\n",
        "4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    };
    for (size_t i = 0; i < sizeof variants / sizeof variants[0]; i++) {
        ss_mesh m = { 0 };
        ss_error err = { 0 };
        ss_result r = ss_read_off_memory(variants[i], strlen(variants[i]), "t.off", &m, NULL, &err);
        CHECK(r == SS_OK, "variant %zu: %s", i, err.message);
        CHECK(r || is_tet(&m), "variant %zu differs", i);
        ss_mesh_free(&m);
    }
}

SS_TEST(off_bad_input_names_the_line)
{
    struct { const char *text; ss_result code; const char *what; } cases[] = {
        { "", SS_ERR_PARSE, "o.off:1: empty file" },
        { "OFF\n", SS_ERR_PARSE, "o.off:2: file ends before the counts" },
        { "OFF\n4 x 6\n", SS_ERR_PARSE, "o.off:2: header count 2" },
        { "OFF\n100000000 1 0\n0 0 0\n", SS_ERR_PARSE, "o.off:2: header announces 100000000 vertices" },
        { "OFF\n5000000000 1 0\n", SS_ERR_LIMIT, "o.off:2: counts" },
        { "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n", SS_ERR_PARSE, "o.off:6: file ends after 0 of 1 faces" },
        { "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\n3 0 1 2\n", SS_ERR_PARSE, "o.off:5: vertex 2: missing coordinate 3" },
        { "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n", SS_ERR_PARSE, "o.off:5: vertex 2: coordinate 3" },
        { "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", SS_ERR_PARSE, "o.off:6: face 0: 4 corners announced, 3 given" },
        { "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", SS_ERR_PARSE, "o.off:6: face 0: bad vertex index" },
        { "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n70000 0 1 2\n", SS_ERR_LIMIT, "o.off:6: face 0 has 70000 corners" },
        { "4OFF\n", SS_ERR_UNSUPPORTED, "o.off:1:" },
        { "OFF BINARY\n", SS_ERR_UNSUPPORTED, "o.off:1: binary" },
        { "PFF\n1 1 0\n", SS_ERR_PARSE, "o.off:1:" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_mesh m = { 0 };
        ss_error err = { 0 };
        ss_result r = ss_read_off_memory(cases[i].text, strlen(cases[i].text), "o.off", &m, NULL, &err);
        CHECK(r == cases[i].code, "case %zu: code %d want %d: %s", i, r, cases[i].code, err.message);
        CHECK(contains(err.message, cases[i].what), "case %zu: '%s' lacks '%s'", i, err.message, cases[i].what);
    }
}

/* ---- dispatch and files ------------------------------------------------- */

SS_TEST(dispatch_by_content_and_extension)
{
    const char *ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const char *off = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const char *objt = TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    struct { const char *text, *name; } cases[] = {
        { ply, "mesh.obj" }, { ply, "mesh" }, { off, "mesh.OFF" }, { off, "mesh.dat" }, { objt, "mesh.OBJ" }, { objt, NULL },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_mesh m = { 0 };
        ss_error err = { 0 };
        CHECK(ss_read_mesh_memory(cases[i].text, strlen(cases[i].text), cases[i].name, &m, NULL, &err) == SS_OK,
              "case %zu: %s", i, err.message);
        CHECK(is_tet(&m), "case %zu differs", i);
        ss_mesh_free(&m);
    }
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_mesh("/nonexistent/dir/x.obj", &m, NULL, &err) == SS_ERR_IO &&
          contains(err.message, "/nonexistent/dir/x.obj"), "missing file: %s", err.message);
}

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    closedir(d);
    return n;
}

SS_TEST(writer_is_atomic_and_fails_cleanly)
{
    ss_mesh src = { 0 };
    mixed_mesh(&src);
    ss_write_mesh wm = ss_write_mesh_of(&src);
    ss_error err = { 0 };
    /* A directory that does not exist: clear SS_ERR_IO naming the path. */
    CHECK(ss_write_ply("/nonexistent/dir/x.ply", &wm, NULL, &err) == SS_ERR_IO && contains(err.message, "/nonexistent/dir/x.ply"),
          "%s", err.message);
    /* The target is a directory: refused before a temporary is made. */
    char dir[64] = "/tmp/ss_atomic_XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    char target[128];
    snprintf(target, sizeof target, "%s/out.obj", dir);
    mkdir(target, 0700);
    CHECK(ss_write_obj(target, &wm, NULL, &err) == SS_ERR_IO && contains(err.message, "is a directory"), "%s",
          err.message);
    CHECK(count_entries(dir) == 1, "%d entries left in %s (temporary file not removed)", count_entries(dir), dir);
    rmdir(target);
    /* A bad description: SS_ERR_ARG before any file is created. */
    src.face_verts[2] = 99;
    CHECK(ss_write_obj(target, &wm, NULL, &err) == SS_ERR_ARG && contains(err.message, "face 0"), "%s", err.message);
    CHECK(count_entries(dir) == 0, "nothing written for a bad description");
    src.face_verts[2] = 2;
    /* A good write replaces an old file in one step and leaves only it. */
    FILE *f = fopen(target, "w");
    fputs("old", f);
    fclose(f);
    CHECK(ss_write_mesh_file(target, &wm, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(count_entries(dir) == 1, "only the output remains");
    ss_mesh back = { 0 };
    CHECK(ss_read_mesh(target, &back, NULL, &err) == SS_OK && same_faces(&src, &back), "%s", err.message);
    ss_mesh_free(&back);
    CHECK(ss_write_mesh_file("x.stl", &wm, NULL, &err) == SS_ERR_ARG, "unknown extension");
    remove(target);
    rmdir(dir);
    ss_mesh_free(&src);
}

SS_TEST(mesh_copy_is_deep)
{
    ss_mesh a = { 0 }, b = { 0 };
    const char *text = TET_V "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nfs 1 2 3\nt corner 1/1/0 2 3\n"
                       "t creasemethod 0/0/1 chaikin\nt interpolateboundary 1/0/0 0\n";
    ss_error err = { 0 };
    CHECK(obj(text, &a, &err) == SS_OK, "%s", err.message);
    CHECK(ss_mesh_copy(&b, &a, &err) == SS_OK, "%s", err.message);
    CHECK(is_tet(&b) && b.positions != a.positions && b.face_verts != a.face_verts, "copy");
    CHECK(b.edge_sharpness && b.edge_sharpness != a.edge_sharpness && b.edge_sharpness[1] == 1, "edge sharpness copied");
    CHECK(b.crease_method == SS_CREASE_CHAIKIN && b.boundary_request == SS_BOUNDARY_REQUEST_NONE &&
          b.boundary_request_line == 12, "crease method and boundary request copied");
    CHECK(b.vertex_sharpness && b.vertex_sharpness[2] == 3, "vertex sharpness copied");
    CHECK(b.face_line && b.face_line[3] == 8 && b.source_name && !strcmp(b.source_name, "t.obj"), "lines and name copied");
    ss_mesh_free(&a);
    ss_mesh_free(&b);
    CHECK(ss_mesh_alloc(&a, 3, 1, 3, &err) == SS_OK && a.face_start[1] == 3 && !a.face_line, "alloc");
    ss_mesh_free(&a);
    CHECK(ss_mesh_alloc(&a, UINT32_MAX, 1, 3, &err) == SS_ERR_LIMIT, "alloc past the limit");
}

int main(void)
{
    SS_RUN(obj_variants_parse_identically);
    SS_RUN(obj_records_face_lines_and_ngons);
    SS_RUN(obj_unknown_statement_warns_with_line);
    SS_RUN(obj_bad_input_names_the_line);
    SS_RUN(obj_huge_face_is_rejected);
    SS_RUN(obj_sharpness_lines_fill_corners);
    SS_RUN(obj_crease_pairs_and_per_pair_values);
    SS_RUN(obj_ssss_face_lines_equal_crease_tags);
    SS_RUN(obj_ssss_short_and_long_lines_warn);
    SS_RUN(obj_sharpness_beyond_float_is_infinitely_sharp);
    SS_RUN(obj_off0_header_means_zero_based);
    SS_RUN(obj_unknown_tag_is_warned_by_name);
    SS_RUN(number_parser_matches_strtod);
    SS_RUN(ply_round_trips_ascii_binary_float_double);
    SS_RUN(obj_writer_round_trips_doubles_and_normals);
    SS_RUN(ply_writes_normals_and_extra_properties);
    SS_RUN(ply_big_endian_with_skipped_elements);
    SS_RUN(ply_ascii_with_crlf_and_comments);
    SS_RUN(ply_bad_input_names_the_place);
    SS_RUN(every_truncation_fails_cleanly);
    SS_RUN(off_variants_parse_identically);
    SS_RUN(off_bad_input_names_the_line);
    SS_RUN(dispatch_by_content_and_extension);
    SS_RUN(writer_is_atomic_and_fails_cleanly);
    SS_RUN(mesh_copy_is_deep);
    if (tmpdir_path[0]) {
        remove(tmp_path("rt.ply"));
        remove(tmp_path("rt.obj"));
        remove(tmp_path("props.ply"));
        rmdir(tmpdir_path);
    }
    SS_TEST_EXIT();
}
