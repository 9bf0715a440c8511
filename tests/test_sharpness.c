/* Sharpness at level 0: OpenSubdiv's vertex rules (smooth, dart, crease,
 * corner from the sharp edges and the vertex's sharpness, boundary edges
 * infinitely sharp, corners per boundary mode), sharpening by dihedral angle,
 * dropping, and limits at creases and corners evaluated alike on a full
 * and a faces-only last level.  Refinement with sharpness is checked against OpenSubdiv in
 * test_osd.c. */
#include "check.h"
#include "subshade.h"
#include "shapes.h"

static void read_obj(const char *text, ss_mesh *m, ss_topology *t)
{
    ss_error err = { 0 };
    ss_result r = ss_read_obj_memory(text, strlen(text), "s.obj", m, NULL, &err);
    if (r == SS_OK) r = ss_mesh_validate(m, NULL, NULL, &err);
    if (r == SS_OK) r = ss_topology_build(t, m, &err);
    if (r != SS_OK) {
        fprintf(stderr, "test mesh: %s\n", err.message);
        abort();
    }
}

#define CUBE "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n" \
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
/* a 2 x 2 grid of quads: vertices j*3+i at (i, j) */
#define GRID "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n" \
             "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\n"

SS_TEST(vertex_rules_follow_sdc)
{
    /* vertex 0 meets edges (0,1) sharp and (0,3) sharp: crease; 1 has one: dart;
     * 2 meets (1,2), (2,3), (2,6) all sharp: corner; 4 has vertex sharpness: corner */
    ss_mesh m = { 0 };
    ss_topology t = { 0 };
    read_obj(CUBE "t crease 8/4/0 0 1 0 3 1 2 2 3 0.5 1 2 3\nt crease 2/1/0 2 6 0.25\nt corner 1/1/0 4 0.1\n", &m, &t);
    const ss_vertex_rule want[8] = { SS_RULE_CREASE, SS_RULE_CREASE, SS_RULE_CORNER, SS_RULE_CREASE,
                                     SS_RULE_CORNER, SS_RULE_SMOOTH, SS_RULE_DART, SS_RULE_SMOOTH };
    for (uint32_t v = 0; v < 8; v++)
        CHECK(ss_vertex_rule_at(&t, &m, SS_BOUNDARY_CORNER, v) == want[v], "vertex %u: rule %d, want %d", v,
              (int)ss_vertex_rule_at(&t, &m, SS_BOUNDARY_CORNER, v), (int)want[v]);
    for (uint32_t e = 0; e < t.num_edges; e++) {
        uint32_t a = t.edge_verts[2 * e], b = t.edge_verts[2 * e + 1];
        float s = ss_edge_sharpness(&t, &m, e);
        if ((a == 2 && b == 6) || (a == 6 && b == 2)) CHECK(s == 0.25f, "edge (2,6): %g", s);
    }
    ss_topology_free(&t);
    ss_mesh_free(&m);

    /* open grid: boundary vertices are creases, its four corners corners only
     * under SS_BOUNDARY_CORNER; a crease across the middle makes 4 a crease and
     * 3, 5 (boundary, one more sharp edge) corners */
    read_obj(GRID "t crease 4/1/0 3 4 4 5 1\n", &m, &t);
    for (uint32_t v = 0; v < 9; v++) {
        int corner = v == 0 || v == 2 || v == 6 || v == 8;
        ss_vertex_rule rc = ss_vertex_rule_at(&t, &m, SS_BOUNDARY_CORNER, v);
        ss_vertex_rule re = ss_vertex_rule_at(&t, &m, SS_BOUNDARY_EDGE, v);
        ss_vertex_rule w = v == 4 ? SS_RULE_CREASE : (v == 3 || v == 5) ? SS_RULE_CORNER : SS_RULE_CREASE;
        CHECK(rc == (corner ? SS_RULE_CORNER : w), "vertex %u corner mode: %d", v, (int)rc);
        CHECK(re == w, "vertex %u edge mode: %d", v, (int)re);
    }
    ss_topology_free(&t);
    ss_mesh_free(&m);
}

SS_TEST(sharpen_angle_marks_edges_above_the_angle)
{
    ss_mesh m = { 0 };
    ss_topology t = { 0 };
    ss_error err = { 0 };
    /* a cube's faces meet at dihedral angles of 90 degrees */
    read_obj(CUBE, &m, &t);
    uint32_t marked = 99;
    CHECK(ss_mesh_sharpen_angle(&m, &t, 89.0, &marked, &err) == SS_OK && marked == 12, "89: %u marked", marked);
    for (uint32_t e = 0; e < t.num_edges; e++)
        CHECK(ss_edge_sharpness(&t, &m, e) == SS_INFINITELY_SHARP, "edge %u not infinitely sharp", e);
    ss_mesh_drop_sharpness(&m);
    CHECK(!m.edge_sharpness && !m.vertex_sharpness, "drop left arrays");
    CHECK(ss_mesh_sharpen_angle(&m, &t, 91.0, &marked, &err) == SS_OK && marked == 0, "91: %u marked", marked);
    CHECK(ss_mesh_sharpen_angle(&m, &t, -1.0, &marked, &err) == SS_ERR_ARG, "negative angle accepted");
    ss_topology_free(&t);
    ss_mesh_free(&m);
    /* a flat grid has no angle at all; its boundary edges are left as they are */
    read_obj(GRID, &m, &t);
    CHECK(ss_mesh_sharpen_angle(&m, &t, 0.0, &marked, &err) == SS_OK && marked == 0, "flat grid: %u marked", marked);
    ss_topology_free(&t);
    ss_mesh_free(&m);
}

/* Refine m to `levels` (faces_only: the last level without edges) and build
 * its limit stencils. */
static ss_result limit_at(ss_mesh *m, ss_boundary b, int levels, int faces_only, ss_error *err)
{
    ss_refine_options o = { 0 };
    o.levels = levels;
    o.boundary = b;
    o.faces_only_last_level = faces_only;
    ss_refiner r;
    ss_result res = ss_refiner_build(&r, m, &o, err);
    if (res != SS_OK) return res;
    ss_limit_stencils ls;
    res = faces_only ? ss_limit_stencils_build_refined(&ls, &r, 1, err)
                     : ss_limit_stencils_build(&ls, &r.level[levels], SS_SCHEME_CATMARK, b, 1, err);
    if (res == SS_OK) ss_limit_stencils_free(&ls);
    ss_refiner_free(&r);
    return res;
}

/* Limits at creases and corners that sharpness brings are evaluated on a
 * full last level and read off the parent of a faces-only one, with the same
 * bits (test_osd.c compares them with OpenSubdiv); boundary-mode-dependent
 * tags change the limit only where the boundary mode lets them. */
static int same_limit(ss_mesh *m, ss_scheme s, ss_boundary b, int levels)
{
    ss_refine_options o = { 0 };
    o.scheme = s;
    o.levels = levels;
    o.boundary = b;
    ss_refiner full, lite;
    ss_error err = { 0 };
    if (ss_refiner_build(&full, m, &o, &err) != SS_OK) return 0;
    o.faces_only_last_level = 1;
    if (ss_refiner_build(&lite, m, &o, &err) != SS_OK) {
        ss_refiner_free(&full);
        return 0;
    }
    double *pts = NULL;
    int same = ss_refine_data(&full, 0, levels, m->positions, 3, &pts, &err) == SS_OK;
    uint32_t n = full.level[levels].num_vertices;
    double *a = malloc(6 * sizeof(double) * n), *c = malloc(6 * sizeof(double) * n);
    same = same && a && c &&
           ss_limit_eval(&full, &(ss_limit_desc){ .points = pts, .position = a, .normal = a + 3 * (size_t)n }, &err) ==
               SS_OK &&
           ss_limit_eval(&lite, &(ss_limit_desc){ .points = pts, .position = c, .normal = c + 3 * (size_t)n }, &err) ==
               SS_OK &&
           !memcmp(a, c, 6 * sizeof(double) * n);
    free(a), free(c), free(pts);
    ss_refiner_free(&full);
    ss_refiner_free(&lite);
    return same;
}

SS_TEST(sharp_limits_read_off_the_parent_equal_the_full_level)
{
    ss_mesh m = { 0 };
    ss_topology t = { 0 };
    ss_error err = { 0 };
    read_obj(GRID "t crease 4/1/0 3 4 4 5 2.5\nt crease 2/1/0 1 4 10\nt corner 1/1/0 8 1.5\n", &m, &t);
    for (int level = 1; level <= 3; level++)
        for (int b = 0; b < 2; b++) {
            CHECK(limit_at(&m, (ss_boundary)b, level, 0, &err) == SS_OK, "full level %d: %s", level, err.message);
            CHECK(limit_at(&m, (ss_boundary)b, level, 1, &err) == SS_OK, "faces only %d: %s", level, err.message);
            CHECK(same_limit(&m, SS_SCHEME_CATMARK, (ss_boundary)b, level), "level %d boundary %d: the two limits differ",
                  level, b);
        }
    ss_topology_free(&t);
    ss_mesh_free(&m);
    /* Loop: an octahedron with a crease loop (its equator) and a corner */
    read_obj("v 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
             "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 2 1 6\nf 3 2 6\nf 4 3 6\nf 1 4 6\n"
             "t crease 8/1/0 0 1 1 2 2 3 3 0 2.5\nt corner 1/1/0 4 1.5\n", &m, &t);
    for (int level = 1; level <= 3; level++)
        CHECK(same_limit(&m, SS_SCHEME_LOOP, SS_BOUNDARY_CORNER, level), "Loop level %d: the two limits differ", level);
    ss_topology_free(&t);
    ss_mesh_free(&m);
    /* darts (both ends of one semi-sharp edge) take the smooth limit masks */
    read_obj(CUBE "t crease 2/1/0 0 1 2\n", &m, &t);
    CHECK(limit_at(&m, SS_BOUNDARY_CORNER, 0, 0, &err) == SS_OK, "dart: %s", err.message);
    ss_topology_free(&t);
    ss_mesh_free(&m);
    /* a boundary corner's tag, which matters under the edge-only rule only */
    read_obj(GRID "t crease 2/1/0 0 1 3\nt corner 1/1/0 0 2\n", &m, &t);
    for (int b = 0; b < 2; b++)
        CHECK(same_limit(&m, SS_SCHEME_CATMARK, (ss_boundary)b, 1), "boundary tags, boundary %d: the two limits differ",
              b);
    ss_topology_free(&t);
    ss_mesh_free(&m);
}

/* Refined and limit positions of a sharp mesh: the same bits for 1 and 3 threads. */
static double *sharp_run(ss_mesh *m, int threads, uint32_t *n)
{
    ss_refine_options o = { 0 };
    o.levels = 3;
    o.threads = threads;
    o.faces_only_last_level = 1;
    ss_refiner r;
    ss_error err = { 0 };
    double *pts = NULL, *out = NULL;
    if (ss_refiner_build(&r, m, &o, &err) != SS_OK) return NULL;
    *n = r.level[3].num_vertices;
    if (ss_refine_data(&r, 0, 3, m->positions, 3, &pts, &err) == SS_OK && (out = malloc(9 * sizeof(double) * *n))) {
        memcpy(out, pts, 3 * sizeof(double) * *n);
        ss_limit_desc d = { .points = pts, .position = out + 3 * (size_t)*n, .normal = out + 6 * (size_t)*n,
                            .threads = threads };
        if (ss_limit_eval(&r, &d, &err) != SS_OK) {
            free(out);
            out = NULL;
        }
    }
    free(pts);
    ss_refiner_free(&r);
    return out;
}

SS_TEST(sharp_results_do_not_depend_on_threads)
{
    /* big enough that the passes split over threads (their chunks are thousands of rows) */
    ss_mesh m = { 0 };
    sst_grid(&m, 64, 64, 0);
    for (uint32_t v = 0; v < m.num_vertices; v++) m.positions[3 * v + 2] = sst_noise(3, v);
    for (uint32_t i = 0; i < 64; i++) {
        sst_sharp_edge(&m, 32 * 65 + i, 32 * 65 + i + 1, 0.5f + 0.1f * (float)(i % 30));
        sst_sharp_edge(&m, i * 65 + 20, (i + 1) * 65 + 20, 10.0f);
    }
    sst_sharp_vertex(&m, 10 * 65 + 10, 1.5f);
    m.crease_method = SS_CREASE_CHAIKIN;
    uint32_t n1 = 0, n3 = 0;
    double *a = sharp_run(&m, 1, &n1), *b = sharp_run(&m, 3, &n3);
    CHECK(a && b && n1 == n3 && n1 > 200000 && !memcmp(a, b, 9 * sizeof(double) * n1),
          "1 and 3 threads differ (%u vertices)", n1);
    free(a);
    free(b);
    ss_mesh_free(&m);
}

int main(void)
{
    SS_RUN(vertex_rules_follow_sdc);
    SS_RUN(sharpen_angle_marks_edges_above_the_angle);
    SS_RUN(sharp_limits_read_off_the_parent_equal_the_full_level);
    SS_RUN(sharp_results_do_not_depend_on_threads);
    SS_TEST_EXIT();
}
