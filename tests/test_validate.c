/* ss_mesh_validate: every fatal case with its code and a message naming the
 * face (with its source line), edge or vertex; the orientation repair (fewest
 * flips, sharpness kept on its edge, Moebius strip refused); warnings for
 * unused vertices; and meshes that must pass (high valence, boundaries). */
#include "check.h"
#include "subshade.h"

static int contains(const char *s, const char *sub) { return strstr(s, sub) != NULL; }

/* Mesh from a flat list: nv positions (xyz), faces as sizes + indices. */
static void make(ss_mesh *m, uint32_t nv, const double *pos, uint32_t nf, const uint32_t *sizes, const uint32_t *idx)
{
    uint32_t nc = 0;
    for (uint32_t f = 0; f < nf; f++) nc += sizes[f];
    ss_mesh_alloc(m, nv, nf, nc, NULL);
    if (pos) memcpy(m->positions, pos, 3 * nv * sizeof *pos);
    else
        for (uint32_t v = 0; v < 3 * nv; v++) m->positions[v] = (double)(v % 7);
    for (uint32_t f = 0; f < nf; f++) m->face_start[f + 1] = m->face_start[f] + sizes[f];
    memcpy(m->face_verts, idx, nc * sizeof *idx);
}

static const uint32_t quad4[6] = { 4, 4, 4, 4, 4, 4 };
static const uint32_t cube_idx[24] = { 0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7 };
static const double cube_pos[24] = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };

static void cube(ss_mesh *m) { make(m, 8, cube_pos, 6, quad4, cube_idx); }

/* Every edge is used once in each direction (the property the repair must
 * establish). Quadratic: only for the small meshes here. */
static int consistently_oriented(const ss_mesh *m)
{
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            uint32_t d = c + 1 < m->face_start[f + 1] ? c + 1 : m->face_start[f];
            uint32_t a = m->face_verts[c], b = m->face_verts[d];
            for (uint32_t g = 0; g < m->num_faces; g++)
                for (uint32_t e = m->face_start[g]; e < m->face_start[g + 1]; e++) {
                    uint32_t n = e + 1 < m->face_start[g + 1] ? e + 1 : m->face_start[g];
                    if (e != c && m->face_verts[e] == a && m->face_verts[n] == b) return 0;
                }
        }
    return 1;
}

static ss_result run(ss_mesh *m, int fix, ss_warnings *w, ss_error *err)
{
    ss_validate_options o = { .fix_orientation = fix };
    err->message[0] = 0;
    return ss_mesh_validate(m, &o, w, err);
}

SS_TEST(good_cube_passes_without_warnings)
{
    ss_mesh m = { 0 };
    cube(&m);
    ss_warnings w = { 0 };
    ss_error err;
    CHECK(run(&m, 0, &w, &err) == SS_OK, "%s", err.message);
    CHECK(w.count == 0, "unexpected warning %s", w.count ? w.lines[0] : "");
    CHECK(ss_mesh_validate(&m, NULL, NULL, &err) == SS_OK, "NULL options and warnings: %s", err.message);
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

/* Build a cube, break it with edit(), and check code and message. */
typedef struct bad_case {
    const char *name;
    void (*edit)(ss_mesh *m);
    ss_result code;
    const char *what1, *what2;
} bad_case;

static void e_empty(ss_mesh *m) { m->num_faces = 0; }
static void e_two_corners(ss_mesh *m)
{
    /* face 1 loses two corners: sizes 4,2,... (the rest shift) */
    m->face_start[2] = 6;
}
static void e_out_of_range(ss_mesh *m) { m->face_verts[9] = 8; }
static void e_repeat(ss_mesh *m) { m->face_verts[10] = m->face_verts[8]; }
static void e_nan(ss_mesh *m) { m->positions[3 * 5 + 1] = NAN; }
static void e_inf(ss_mesh *m) { m->positions[3 * 2] = -INFINITY; }
static void e_absurd(ss_mesh *m) { m->positions[3 * 7 + 2] = 2e15; }
static void e_flip_one(ss_mesh *m)
{
    uint32_t *v = m->face_verts + 8; /* reverse face 2 */
    uint32_t t = v[1]; v[1] = v[3]; v[3] = t;
}
static void e_lines_no_name(ss_mesh *m)
{
    m->face_line = calloc(m->num_faces, sizeof *m->face_line);
    m->face_line[4] = 40;
    m->face_start[5] = 18; /* face 4 has 2 corners */
}
static void e_no_arrays(ss_mesh *m)
{
    free(m->face_verts);
    m->face_verts = NULL;
}
static void e_with_lines(ss_mesh *m)
{
    m->face_line = calloc(m->num_faces, sizeof *m->face_line);
    for (uint32_t f = 0; f < m->num_faces; f++) m->face_line[f] = 10 + f;
    m->source_name = malloc(8);
    strcpy(m->source_name, "c.obj");
    m->face_verts[5] = 6; /* face 1 = 4 6 6 7: repeated vertex */
}

SS_TEST(bad_meshes_name_the_place)
{
    const bad_case cases[] = {
        { "empty", e_empty, SS_ERR_TOPOLOGY, "empty mesh", "0 faces" },
        { "two corners", e_two_corners, SS_ERR_TOPOLOGY, "face 1 has 2 corners", "at least 3" },
        { "index out of range", e_out_of_range, SS_ERR_TOPOLOGY, "face 2: corner 1 refers to vertex 8", "8 vertices" },
        { "repeated vertex", e_repeat, SS_ERR_TOPOLOGY, "face 2: vertex 0 appears twice", "" },
        { "nan", e_nan, SS_ERR_TOPOLOGY, "vertex 5: coordinate 1", "not finite" },
        { "inf", e_inf, SS_ERR_TOPOLOGY, "vertex 2: coordinate 0", "not finite" },
        { "absurd", e_absurd, SS_ERR_TOPOLOGY, "vertex 7: coordinate 2", "absurd" },
        { "orientation", e_flip_one, SS_ERR_TOPOLOGY, "edge (0,1): face 0 and face 2 both run 1->0", "inconsistent orientation" },
        { "line without name", e_lines_no_name, SS_ERR_TOPOLOGY, "face 4 (line 40) has 2 corners", "" },
        { "missing arrays", e_no_arrays, SS_ERR_ARG, "mesh arrays missing", "" },
        { "lines", e_with_lines, SS_ERR_TOPOLOGY, "face 1 (c.obj:11): vertex 6 appears twice", "" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_mesh m = { 0 };
        cube(&m);
        cases[i].edit(&m);
        ss_error err;
        ss_result r = run(&m, 0, NULL, &err);
        CHECK(r == cases[i].code, "%s: code %d: %s", cases[i].name, r, err.message);
        CHECK(contains(err.message, cases[i].what1) && contains(err.message, cases[i].what2),
              "%s: '%s' lacks '%s' / '%s'", cases[i].name, err.message, cases[i].what1, cases[i].what2);
        ss_mesh_free(&m);
    }
}

SS_TEST(face_size_limits)
{
    /* A polygon of SS_MAX_FACE_SIZE + 1 corners is refused with SS_ERR_LIMIT. */
    uint32_t n = SS_MAX_FACE_SIZE + 1;
    ss_mesh m = { 0 };
    ss_mesh_alloc(&m, n, 1, n, NULL);
    for (uint32_t i = 0; i < n; i++) m.face_verts[i] = i;
    ss_error err;
    CHECK(run(&m, 0, NULL, &err) == SS_ERR_LIMIT && contains(err.message, "face 0 has 65536 corners"), "%s", err.message);
    ss_mesh_free(&m);
}

SS_TEST(edge_with_three_faces_is_non_manifold)
{
    /* Three triangles on the edge (0,1), a "book" with three pages. */
    static const uint32_t sizes[3] = { 3, 3, 3 };
    static const uint32_t idx[9] = { 0, 1, 2, 1, 0, 3, 0, 1, 4 };
    ss_mesh m = { 0 };
    make(&m, 5, NULL, 3, sizes, idx);
    ss_error err;
    CHECK(run(&m, 1, NULL, &err) == SS_ERR_TOPOLOGY && contains(err.message, "edge (0,1) is used by 3 faces") &&
          contains(err.message, "face 0, face 1, face 2"), "%s", err.message);
    ss_mesh_free(&m);
}

SS_TEST(two_fans_at_a_vertex_are_non_manifold)
{
    /* Bow tie: two triangles sharing only vertex 0. */
    static const uint32_t s2[2] = { 3, 3 };
    static const uint32_t bow[6] = { 0, 1, 2, 0, 3, 4 };
    ss_mesh m = { 0 };
    make(&m, 5, NULL, 2, s2, bow);
    ss_error err;
    CHECK(run(&m, 0, NULL, &err) == SS_ERR_TOPOLOGY && contains(err.message, "vertex 0 is non-manifold") &&
          contains(err.message, "face 0 and face 1 meet only at it"), "%s", err.message);
    ss_mesh_free(&m);
    /* Two closed cones (tetrahedra without ... sharing apex 0): every edge has
     * two faces, yet vertex 0 has two cycles of faces. */
    static const uint32_t s6[6] = { 3, 3, 3, 3, 3, 3 };
    static const uint32_t cones[18] = { 0, 1, 2, 0, 2, 3, 0, 3, 1, 0, 4, 5, 0, 5, 6, 0, 6, 4 };
    /* close each cone's base is not needed: base edges are boundary, apex has 2 cycles */
    make(&m, 7, NULL, 6, s6, cones);
    CHECK(run(&m, 0, NULL, &err) == SS_ERR_TOPOLOGY && contains(err.message, "vertex 0 is non-manifold") &&
          contains(err.message, "face 0 and face 3 meet only at it"), "%s", err.message);
    ss_mesh_free(&m);
}

static ss_result run_split(ss_mesh *m, ss_warnings *w, ss_error *err)
{
    ss_validate_options o = { .split_nonmanifold = 1 };
    err->message[0] = 0;
    return ss_mesh_validate(m, &o, w, err);
}

/* Copies of vertex v after a split: v itself and the appended ones at v's position. */
static uint32_t copies_at(const ss_mesh *m, uint32_t nv0, uint32_t v)
{
    uint32_t n = 1;
    for (uint32_t u = nv0; u < m->num_vertices; u++)
        n += !memcmp(m->positions + 3 * (size_t)u, m->positions + 3 * (size_t)v, 3 * sizeof(double));
    return n;
}

SS_TEST(split_makes_a_book_manifold_and_sharp)
{
    static const uint32_t sizes[3] = { 3, 3, 3 };
    static const uint32_t idx[9] = { 0, 1, 2, 1, 0, 3, 0, 1, 4 };
    static const double pos[15] = { 0, 0, 0, 0, 1, 0, 1, 0.5, 0, -1, 0.5, 0, 0, 0.5, 1 };
    ss_mesh m = { 0 };
    make(&m, 5, pos, 3, sizes, idx);
    ss_warnings w = { 0 };
    ss_error err;
    CHECK(run_split(&m, &w, &err) == SS_OK, "%s", err.message);
    /* each page its own copy of both spine ends: 5 + 2 + 2 vertices */
    CHECK(m.num_vertices == 9 && copies_at(&m, 5, 0) == 3 && copies_at(&m, 5, 1) == 3, "%u vertices",
          m.num_vertices);
    CHECK(w.count == 1 && contains(w.lines[0], "1 edges with more than two faces") &&
          contains(w.lines[0], "2 vertices split"), "%s", w.count ? w.lines[0] : "no warning");
    for (uint32_t v = 0; v < m.num_vertices; v++) {
        int spine = v < 2 || v >= 5;
        CHECK((m.vertex_sharpness[v] >= SS_INFINITELY_SHARP) == spine, "vertex %u sharpness %g", v,
              m.vertex_sharpness[v]);
    }
    for (uint32_t f = 0; f < 3; f++) { /* corner 0 of each page runs along the spine */
        uint32_t c = 3 * f;
        CHECK(m.edge_sharpness[c] >= SS_INFINITELY_SHARP, "page %u: spine sharpness %g", f, m.edge_sharpness[c]);
    }
    ss_topology t = { 0 };
    CHECK(ss_topology_build(&t, &m, &err) == SS_OK, "topology: %s", err.message);
    ss_topology_free(&t);
    ss_warnings_free(&w);
    ss_mesh_free(&m);
    /* without the option the book is still refused */
    make(&m, 5, pos, 3, sizes, idx);
    CHECK(run(&m, 0, NULL, &err) == SS_ERR_TOPOLOGY && m.num_vertices == 5, "%s", err.message);
    ss_mesh_free(&m);
}

SS_TEST(split_gives_a_bow_tie_one_vertex_per_fan)
{
    static const uint32_t s2[2] = { 3, 3 };
    static const uint32_t bow[6] = { 0, 1, 2, 0, 3, 4 };
    ss_mesh m = { 0 };
    make(&m, 5, NULL, 2, s2, bow);
    ss_error err;
    CHECK(run_split(&m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(m.num_vertices == 6 && m.face_verts[0] == 0 && m.face_verts[3] == 5, "%u vertices, face 1 starts at %u",
          m.num_vertices, m.face_verts[3]);
    CHECK(m.vertex_sharpness[0] >= SS_INFINITELY_SHARP && m.vertex_sharpness[5] >= SS_INFINITELY_SHARP &&
              m.vertex_sharpness[1] == 0,
          "sharpness %g %g %g", m.vertex_sharpness[0], m.vertex_sharpness[5], m.vertex_sharpness[1]);
    ss_mesh_free(&m);
}

/* Three pages of two quads on a spine 0-1-2: vertex 1 is a fin's line
 * (OpenSubdiv keeps the crease rule there), 0 and 2 become corners. */
static void book_of_quads(ss_mesh *m)
{
    static const uint32_t sizes[6] = { 4, 4, 4, 4, 4, 4 };
    uint32_t idx[24];
    double pos[36];
    for (uint32_t j = 0; j < 3; j++) pos[3 * j] = 0, pos[3 * j + 1] = j, pos[3 * j + 2] = 0;
    for (uint32_t p = 0; p < 3; p++)
        for (uint32_t j = 0; j < 3; j++) {
            double *q = pos + 3 * (3 + 3 * p + j);
            q[0] = p == 0 ? 1 : -0.5, q[1] = j, q[2] = p == 0 ? 0 : p == 1 ? 0.8 : -0.8;
        }
    for (uint32_t p = 0; p < 3; p++)
        for (uint32_t j = 0; j < 2; j++) {
            uint32_t *f = idx + 8 * p + 4 * j, a = 3 + 3 * p + j;
            f[0] = j, f[1] = a, f[2] = a + 1, f[3] = j + 1;
        }
    make(m, 12, pos, 6, sizes, idx);
}

SS_TEST(split_keeps_the_crease_rule_on_a_fin_line)
{
    ss_mesh m = { 0 };
    book_of_quads(&m);
    ss_error err;
    CHECK(run_split(&m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(m.num_vertices == 12 + 6 && copies_at(&m, 12, 1) == 3, "%u vertices", m.num_vertices);
    for (uint32_t v = 0; v < m.num_vertices; v++) {
        int corner = !memcmp(m.positions + 3 * (size_t)v, m.positions, 3 * sizeof(double)) ||
                     !memcmp(m.positions + 3 * (size_t)v, m.positions + 6, 3 * sizeof(double));
        CHECK((m.vertex_sharpness[v] >= SS_INFINITELY_SHARP) == corner, "vertex %u sharpness %g", v,
              m.vertex_sharpness[v]);
    }
    ss_mesh_free(&m);
    /* a semi-sharp edge at the fin's line is refused, naming the vertex */
    book_of_quads(&m);
    m.edge_sharpness = calloc(24, sizeof(float));
    m.edge_sharpness[2] = m.edge_sharpness[4] = 0.5f; /* edge (4, 1) of page 0 */
    m.source_name = strdup("fin.obj");
    CHECK(run_split(&m, NULL, &err) == SS_ERR_UNSUPPORTED && contains(err.message, "fin.obj: vertex 1:") &&
              m.num_vertices == 12,
          "%s", err.message);
    ss_mesh_free(&m);
}

SS_TEST(orientation_repair_flips_fewest_faces)
{
    ss_mesh m = { 0 };
    cube(&m);
    e_flip_one(&m);
    m.edge_sharpness = calloc(24, sizeof *m.edge_sharpness);
    /* Mark edge (1,5) of face 2 (corners 8..11 = 0 5 1... after the flip: 0 4 5 1) */
    for (int c = 0; c < 24; c++) m.edge_sharpness[c] = 0;
    uint32_t *v = m.face_verts + 8;
    for (int i = 0; i < 4; i++)
        if (v[i] == 5 && v[(i + 1) % 4] == 1) m.edge_sharpness[8 + i] = 3.5f;
    ss_mesh before = { 0 };
    ss_mesh_copy(&before, &m, NULL);
    ss_warnings w = { 0 };
    ss_error err;
    CHECK(run(&m, 1, &w, &err) == SS_OK, "%s", err.message);
    CHECK(consistently_oriented(&m), "still inconsistent after the repair");
    int changed = 0;
    for (uint32_t f = 0; f < 6; f++)
        changed += memcmp(m.face_verts + 4 * f, before.face_verts + 4 * f, 4 * sizeof(uint32_t)) != 0;
    CHECK(changed == 1 && memcmp(m.face_verts + 8, cube_idx + 8, 4 * sizeof(uint32_t)) == 0,
          "%d faces changed; face 2 should be restored", changed);
    /* The sharpness stays on the edge {1,5}, now on the corner running 1->5. */
    for (int i = 0; i < 4; i++) {
        uint32_t a = m.face_verts[8 + i], b = m.face_verts[8 + (i + 1) % 4];
        float want = (a == 1 && b == 5) ? 3.5f : 0.0f;
        CHECK(m.edge_sharpness[8 + i] == want, "corner %d (%u->%u): %g", i, a, b, m.edge_sharpness[8 + i]);
    }
    CHECK(w.count == 1 && contains(w.lines[0], "1 face flipped"), "warning: %s", w.count ? w.lines[0] : "(none)");
    ss_warnings_free(&w);
    ss_mesh_free(&before);
    ss_mesh_free(&m);
}

SS_TEST(orientation_repair_keeps_the_majority_per_component)
{
    /* Two open boxes (cubes without face 1: separate components with a
     * boundary); in the second, flip 4 of its 5 faces: the majority rule
     * flips back only the fifth, and the first box is untouched. */
    uint32_t idx[40], sizes[10];
    double pos[48];
    for (int f = 0, g = 0; f < 6; f++) {
        if (f == 1) continue;
        memcpy(idx + 4 * g, cube_idx + 4 * f, 4 * sizeof *idx);
        for (int k = 0; k < 4; k++) idx[20 + 4 * g + k] = cube_idx[4 * f + k] + 8;
        g++;
    }
    memcpy(pos, cube_pos, sizeof cube_pos);
    for (int i = 0; i < 24; i++) pos[24 + i] = cube_pos[i] + 5;
    for (int f = 6; f < 10; f++) { uint32_t t = idx[4 * f + 1]; idx[4 * f + 1] = idx[4 * f + 3]; idx[4 * f + 3] = t; }
    for (int f = 0; f < 10; f++) sizes[f] = 4;
    ss_mesh m = { 0 };
    make(&m, 16, pos, 10, sizes, idx);
    ss_error err;
    CHECK(run(&m, 0, NULL, &err) == SS_ERR_TOPOLOGY, "without the option the mesh is refused");
    ss_warnings w = { 0 };
    CHECK(run(&m, 1, &w, &err) == SS_OK, "%s", err.message);
    CHECK(consistently_oriented(&m), "inconsistent after repair");
    CHECK(memcmp(m.face_verts, idx, 20 * sizeof(uint32_t)) == 0, "first box changed");
    CHECK(memcmp(m.face_verts + 24, idx + 24, 16 * sizeof(uint32_t)) == 0, "majority of the second box changed");
    CHECK(w.count == 1 && contains(w.lines[0], "1 face flipped in 1 connected component"), "%s", w.count ? w.lines[0] : "");
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

SS_TEST(orientation_repair_turns_closed_components_outward)
{
    /* A cube with 5 of its 6 faces reversed: the majority faces inward, but
     * a closed surface is repaired to enclose a positive volume, i.e. back
     * to the original outward cube. */
    uint32_t idx[24];
    memcpy(idx, cube_idx, sizeof idx);
    for (int f = 1; f < 6; f++) { uint32_t t = idx[4 * f + 1]; idx[4 * f + 1] = idx[4 * f + 3]; idx[4 * f + 3] = t; }
    ss_mesh m = { 0 };
    make(&m, 8, cube_pos, 6, quad4, idx);
    ss_warnings w = { 0 };
    ss_error err;
    CHECK(run(&m, 1, &w, &err) == SS_OK, "%s", err.message);
    CHECK(memcmp(m.face_verts, cube_idx, sizeof cube_idx) == 0, "not the outward cube");
    CHECK(w.count == 1 && contains(w.lines[0], "5 faces flipped"), "%s", w.count ? w.lines[0] : "");
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

SS_TEST(moebius_strip_cannot_be_oriented)
{
    /* n quads around a loop with a half twist: top t_i = i, bottom b_i = n + i. */
    enum { N = 6 };
    uint32_t idx[4 * N], sizes[N];
    for (uint32_t i = 0; i < N; i++) {
        sizes[i] = 4;
        if (i + 1 < N) { idx[4 * i] = i; idx[4 * i + 1] = N + i; idx[4 * i + 2] = N + i + 1; idx[4 * i + 3] = i + 1; }
        else { idx[4 * i] = i; idx[4 * i + 1] = N + i; idx[4 * i + 2] = 0; idx[4 * i + 3] = N; }
    }
    ss_mesh m = { 0 };
    make(&m, 2 * N, NULL, N, sizes, idx);
    ss_error err;
    CHECK(run(&m, 0, NULL, &err) == SS_ERR_TOPOLOGY && contains(err.message, "inconsistent orientation"), "%s", err.message);
    CHECK(run(&m, 1, NULL, &err) == SS_ERR_TOPOLOGY && contains(err.message, "not orientable") && contains(err.message, "edge ("),
          "%s", err.message);
    ss_mesh_free(&m);
}

SS_TEST(unused_vertices_warn_and_are_kept)
{
    ss_mesh m = { 0 };
    double pos[3 * 20] = { 0 };
    memcpy(pos, cube_pos, sizeof cube_pos);
    make(&m, 20, pos, 6, quad4, cube_idx);
    ss_warnings w = { 0 };
    ss_error err;
    CHECK(run(&m, 0, &w, &err) == SS_OK, "%s", err.message);
    CHECK(m.num_vertices == 20, "vertices kept");
    CHECK(w.count == 11 && contains(w.lines[0], "vertex 8 is unused") && contains(w.lines[9], "vertex 17 is unused") &&
          contains(w.lines[10], "12 unused vertices"), "warnings: %zu", w.count);
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

SS_TEST(high_valence_fan_and_open_grid_pass)
{
    /* A disk of 100000 triangles around vertex 0 (valence 100000: the checks
     * are sort based, nothing loops over a vertex's neighbourhood). */
    uint32_t n = 100000;
    ss_mesh m = { 0 };
    ss_mesh_alloc(&m, n + 1, n, 3 * n, NULL);
    for (uint32_t i = 0; i < n; i++) {
        double a = 2 * 3.141592653589793 * i / n;
        m.positions[3 * (i + 1)] = cos(a);
        m.positions[3 * (i + 1) + 1] = sin(a);
        m.face_start[i + 1] = 3 * (i + 1);
        m.face_verts[3 * i] = 0;
        m.face_verts[3 * i + 1] = 1 + i;
        m.face_verts[3 * i + 2] = 1 + (i + 1) % n;
    }
    ss_error err;
    CHECK(run(&m, 0, NULL, &err) == SS_OK, "closed fan: %s", err.message);
    /* Open it: drop the last triangle -> vertex 0 on the boundary, one fan. */
    m.num_faces = n - 1;
    CHECK(run(&m, 0, NULL, &err) == SS_OK, "open fan: %s", err.message);
    ss_mesh_free(&m);
}

int main(void)
{
    SS_RUN(good_cube_passes_without_warnings);
    SS_RUN(bad_meshes_name_the_place);
    SS_RUN(face_size_limits);
    SS_RUN(edge_with_three_faces_is_non_manifold);
    SS_RUN(two_fans_at_a_vertex_are_non_manifold);
    SS_RUN(split_makes_a_book_manifold_and_sharp);
    SS_RUN(split_gives_a_bow_tie_one_vertex_per_fan);
    SS_RUN(split_keeps_the_crease_rule_on_a_fin_line);
    SS_RUN(orientation_repair_flips_fewest_faces);
    SS_RUN(orientation_repair_keeps_the_majority_per_component);
    SS_RUN(orientation_repair_turns_closed_components_outward);
    SS_RUN(moebius_strip_cannot_be_oriented);
    SS_RUN(unused_vertices_warn_and_are_kept);
    SS_RUN(high_valence_fan_and_open_grid_pass);
    SS_TEST_EXIT();
}
