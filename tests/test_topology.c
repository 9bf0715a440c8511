/* Topology: ring order as documented in mesh.h, boundary and corner flags,
 * extraordinary marks, Euler characteristic across levels, and the errors
 * for non-manifold or inconsistently oriented input. */
#include "check.h"
#include "subshade.h"

/* Build a mesh from literal arrays (positions are irrelevant here). */
static void make_mesh(ss_mesh *m, uint32_t nv, uint32_t nf, const uint32_t *sizes, const uint32_t *verts)
{
    uint32_t nc = 0;
    for (uint32_t f = 0; f < nf; f++) nc += sizes[f];
    ss_error e;
    if (ss_mesh_alloc(m, nv, nf, nc, &e) != SS_OK) abort();
    for (uint32_t f = 0, c = 0; f < nf; f++) {
        m->face_start[f] = c;
        c += sizes[f];
    }
    memcpy(m->face_verts, verts, nc * sizeof *verts);
    for (uint32_t v = 0; v < nv; v++) m->positions[3 * v] = v;
}

/* Property of every ring: edge i contains v and is the leading edge of face
 * i (v -> next corner), face i's trailing edge is ring edge i+1, and
 * vert_in_face points at v. */
static int rings_consistent(const ss_topology *t, char *why, size_t n)
{
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        uint32_t rs = t->vert_start[v], k = ss_valence(t, v);
        int bnd = (t->vert_flags[v] & SS_VFLAG_BOUNDARY) != 0;
        uint32_t nfaces = bnd ? k - 1 : k;
        for (uint32_t i = 0; i < nfaces; i++) {
            uint32_t f = t->vert_faces[rs + i], fs = t->face_start[f], kf = t->face_start[f + 1] - fs;
            uint32_t c = t->vert_in_face[rs + i];
            if (t->face_verts[fs + c] != v) return snprintf(why, n, "vertex %u face %u: corner", v, f), 0;
            if (t->face_edges[fs + c] != t->vert_edges[rs + i])
                return snprintf(why, n, "vertex %u: ring edge %u is not face %u's leading edge", v, i, f), 0;
            if (t->face_edges[fs + (c + kf - 1) % kf] != t->vert_edges[rs + (i + 1) % k])
                return snprintf(why, n, "vertex %u: ring edge %u is not face %u's trailing edge", v, i + 1, f), 0;
        }
        if (bnd) {
            uint32_t e0 = t->vert_edges[rs], e1 = t->vert_edges[rs + k - 1];
            int b0 = t->edge_faces[2 * e0] == SS_NONE || t->edge_faces[2 * e0 + 1] == SS_NONE;
            int b1 = t->edge_faces[2 * e1] == SS_NONE || t->edge_faces[2 * e1 + 1] == SS_NONE;
            if (!b0 || !b1 || t->vert_faces[rs + k - 1] != SS_NONE)
                return snprintf(why, n, "boundary vertex %u: ring does not start and end on the boundary", v), 0;
        }
    }
    return 1;
}

/* Every face corner's edge joins the corner to the next one, and the edge
 * records the face on the side it runs along (side 0: edge_verts[0] -> [1]). */
static int edges_consistent(const ss_topology *t, char *why, size_t n)
{
    for (uint32_t f = 0; f < t->num_faces; f++)
        for (uint32_t c = t->face_start[f]; c < t->face_start[f + 1]; c++) {
            uint32_t nx = c + 1 == t->face_start[f + 1] ? t->face_start[f] : c + 1;
            uint32_t a = t->face_verts[c], b = t->face_verts[nx], e = t->face_edges[c];
            uint32_t e0 = t->edge_verts[2 * e], e1 = t->edge_verts[2 * e + 1];
            if (!((e0 == a && e1 == b) || (e0 == b && e1 == a)))
                return snprintf(why, n, "face %u corner %u: edge %u joins %u-%u, not %u-%u", f, c, e, e0, e1, a, b), 0;
            if (t->edge_faces[2 * e + (e0 == a ? 0 : 1)] != f)
                return snprintf(why, n, "edge %u does not record face %u on its side", e, f), 0;
        }
    return 1;
}

static void check_levels(const ss_mesh *m, ss_scheme scheme, int levels, long chi_expected)
{
    ss_refine_options o = { 0 };
    o.levels = levels;
    o.scheme = scheme;
    ss_refiner r;
    ss_error e = { 0 };
    CHECK(ss_refiner_build(&r, m, &o, &e) == SS_OK, "%s", e.message);
    for (int l = 0; l <= r.levels; l++) {
        const ss_topology *t = &r.level[l];
        char why[256];
        CHECK(rings_consistent(t, why, sizeof why), "%s level %d: %s", ss_scheme_name(scheme), l, why);
        CHECK(edges_consistent(t, why, sizeof why), "%s level %d: %s", ss_scheme_name(scheme), l, why);
        long chi = (long)t->num_vertices - (long)t->num_edges + (long)t->num_faces;
        CHECK(chi == chi_expected, "%s level %d: Euler characteristic %ld, expected %ld", ss_scheme_name(scheme), l,
              chi, chi_expected);
        uint64_t ring_total = 0;
        for (uint32_t v = 0; v < t->num_vertices; v++) ring_total += ss_valence(t, v);
        CHECK(ring_total == 2ull * t->num_edges, "level %d: valences sum to %llu, edges %u", l,
              (unsigned long long)ring_total, t->num_edges);
    }
    ss_refiner_free(&r);
}

SS_TEST(refined_levels_are_consistent_for_both_schemes)
{
    /* an open triangulated 4x4 grid (a disk, chi = 1) and an octahedron (chi = 2) */
    uint32_t sizes[32], verts[96], f = 0;
    for (uint32_t j = 0; j < 4; j++)
        for (uint32_t i = 0; i < 4; i++) {
            uint32_t a = 5 * j + i;
            uint32_t t2[6] = { a, a + 1, a + 6, a, a + 6, a + 5 };
            memcpy(verts + 3 * f, t2, sizeof t2);
            sizes[f++] = 3;
            sizes[f++] = 3;
        }
    ss_mesh grid = { 0 };
    make_mesh(&grid, 25, 32, sizes, verts);
    check_levels(&grid, SS_SCHEME_LOOP, 3, 1);
    check_levels(&grid, SS_SCHEME_CATMARK, 3, 1);
    static const uint32_t octa[24] = { 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5 };
    ss_mesh oc = { 0 };
    make_mesh(&oc, 6, 8, sizes, octa);
    check_levels(&oc, SS_SCHEME_LOOP, 3, 2);
    ss_mesh dm = { 0 };
    ss_error e;
    CHECK(ss_default_mesh(&dm, &e) == SS_OK, "default mesh");
    check_levels(&dm, SS_SCHEME_CATMARK, 3, 2);
    ss_mesh_free(&grid);
    ss_mesh_free(&oc);
    ss_mesh_free(&dm);
}

/* edge_corners of a level-0 topology: side s of edge e names the corner of
 * face edge_faces[2e+s] whose half-edge is e, starting at edge_verts[2e+s]
 * (side 0 runs v0 -> v1), and SS_NONE exactly on an open side. */
static int edge_corners_consistent(const ss_topology *t, char *why, size_t n)
{
    if (!t->edge_corners) return snprintf(why, n, "no edge_corners"), 0;
    for (uint32_t e = 0; e < t->num_edges; e++)
        for (int s = 0; s < 2; s++) {
            uint32_t c = t->edge_corners[2 * e + s], f = t->edge_faces[2 * e + s];
            if ((c == SS_NONE) != (f == SS_NONE)) return snprintf(why, n, "edge %u side %d: open on one list", e, s), 0;
            if (c == SS_NONE) continue;
            if (c < t->face_start[f] || c >= t->face_start[f + 1] || t->face_edges[c] != e ||
                t->face_verts[c] != t->edge_verts[2 * e + s])
                return snprintf(why, n, "edge %u side %d: corner %u is not face %u's half-edge", e, s, c, f), 0;
        }
    return 1;
}

SS_TEST(level0_edge_corners_name_each_sides_corner)
{
    static const uint32_t quad4[4] = { 4, 4, 4, 4 }, cube_sizes[6] = { 4, 4, 4, 4, 4, 4 }, tri3[8] = { 3, 3, 3, 3, 3, 3, 3, 3 };
    static const uint32_t cube[24] = { 0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7 };
    static const uint32_t octa[24] = { 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5 };
    static const uint32_t grid[16] = { 0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 7, 6, 4, 5, 8, 7 }; /* open 2x2 quads */
    ss_mesh ms[4] = { { 0 } };
    make_mesh(&ms[0], 8, 6, cube_sizes, cube);   /* every face 4 corners */
    make_mesh(&ms[1], 6, 8, tri3, octa);         /* every face 3 corners */
    make_mesh(&ms[2], 9, 4, quad4, grid);        /* quads with a boundary */
    ss_error e;
    CHECK(ss_default_mesh(&ms[3], &e) == SS_OK, "default mesh"); /* quads and triangles */
    for (int i = 0; i < 4; i++) {
        ss_topology t;
        char why[160];
        CHECK(ss_topology_build(&t, &ms[i], &e) == SS_OK, "mesh %d: %s", i, e.message);
        CHECK(edge_corners_consistent(&t, why, sizeof why), "mesh %d: %s", i, why);
        ss_topology_free(&t);
        ss_mesh_free(&ms[i]);
    }
}

SS_TEST(default_mesh_rings_flags_and_euler_characteristic)
{
    ss_mesh m = { 0 };
    ss_error e = { 0 };
    CHECK(ss_default_mesh(&m, &e) == SS_OK, "%s", e.message);
    ss_refine_options o = { 0 };
    o.levels = 3;
    ss_refiner r;
    CHECK(ss_refiner_build(&r, &m, &o, &e) == SS_OK, "%s", e.message);
    for (int l = 0; l <= r.levels; l++) {
        const ss_topology *t = &r.level[l];
        char why[256];
        CHECK(rings_consistent(t, why, sizeof why), "level %d: %s", l, why);
        long chi = (long)t->num_vertices - (long)t->num_edges + (long)t->num_faces;
        CHECK(chi == 2, "level %d: Euler characteristic %ld of a sphere-like mesh", l, chi);
        if (l > 0) CHECK(t->all_quads, "level %d not all quads", l);
    }
    /* level 0: valence-3 (three), 5 (one) and 6 (the triangle-ringed pole) EVs */
    const ss_topology *t0 = &r.level[0];
    int hist[8] = { 0 };
    for (uint32_t v = 0; v < t0->num_vertices; v++)
        if (t0->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) hist[ss_valence(t0, v) < 8 ? ss_valence(t0, v) : 7]++;
    CHECK(hist[3] == 3 && hist[5] == 1 && hist[6] == 1, "EV valences 3:%d 5:%d 6:%d", hist[3], hist[5], hist[6]);
    /* an EV keeps its index and valence at every level */
    for (uint32_t v = 0; v < t0->num_vertices; v++)
        for (int l = 1; l <= r.levels; l++) {
            CHECK(ss_valence(&r.level[l], v) == ss_valence(t0, v), "vertex %u valence changes at level %d", v, l);
        }
    ss_refiner_free(&r);
    ss_mesh_free(&m);
}

SS_TEST(open_grid_boundary_and_corner_flags)
{
    /* 3x3 quads on a 4x4 vertex grid */
    uint32_t sizes[9], verts[36];
    for (uint32_t j = 0, f = 0; j < 3; j++)
        for (uint32_t i = 0; i < 3; i++, f++) {
            sizes[f] = 4;
            uint32_t a = 4 * j + i;
            uint32_t q[4] = { a, a + 1, a + 5, a + 4 };
            memcpy(verts + 4 * f, q, sizeof q);
        }
    ss_mesh m = { 0 };
    make_mesh(&m, 16, 9, sizes, verts);
    ss_topology t;
    ss_error e = { 0 };
    CHECK(ss_topology_build(&t, &m, &e) == SS_OK, "%s", e.message);
    ss_topology_mark_extraordinary(&t, SS_SCHEME_CATMARK);
    int nb = 0, nc = 0, nev = 0;
    for (uint32_t v = 0; v < 16; v++) {
        nb += (t.vert_flags[v] & SS_VFLAG_BOUNDARY) != 0;
        nc += (t.vert_flags[v] & SS_VFLAG_CORNER) != 0;
        nev += (t.vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0;
    }
    CHECK(nb == 12 && nc == 4 && nev == 0, "boundary %d corner %d extraordinary %d", nb, nc, nev);
    CHECK(t.num_edges == 24, "edges %u", t.num_edges);
    char why[256];
    CHECK(rings_consistent(&t, why, sizeof why), "%s", why);
    ss_topology_free(&t);
    ss_mesh_free(&m);
}

static void expect_topology_error(uint32_t nv, uint32_t nf, const uint32_t *sizes, const uint32_t *verts,
                                  const char *needle)
{
    ss_mesh m = { 0 };
    make_mesh(&m, nv, nf, sizes, verts);
    ss_topology t;
    ss_error e = { 0 };
    ss_result r = ss_topology_build(&t, &m, &e);
    CHECK(r == SS_ERR_TOPOLOGY, "expected a topology error for '%s', got %d", needle, (int)r);
    CHECK(strstr(e.message, needle) != NULL, "message '%s' lacks '%s'", e.message, needle);
    if (r == SS_OK) ss_topology_free(&t);
    ss_mesh_free(&m);
}

SS_TEST(non_manifold_and_misoriented_input_is_refused)
{
    /* three triangles on edge (0,1) */
    static const uint32_t s3[3] = { 3, 3, 3 }, fin[9] = { 0, 1, 2, 1, 0, 3, 0, 1, 4 };
    expect_topology_error(5, 3, s3, fin, "edge (0,1) is used by 3 faces");
    /* two triangles sharing only vertex 0 (bowtie) */
    static const uint32_t s2[2] = { 3, 3 }, bow[6] = { 0, 1, 2, 0, 3, 4 };
    expect_topology_error(5, 2, s2, bow, "vertex 0 is non-manifold");
    /* two triangles running through edge (0,1) the same way */
    static const uint32_t flip[6] = { 0, 1, 2, 0, 1, 3 };
    expect_topology_error(4, 2, s2, flip, "inconsistent orientation");
}

SS_TEST(triangulation_keeps_area_orientation_and_sharpness)
{
    /* a planar pentagon and a quad sharing an edge, with edge sharpness */
    static const uint32_t sizes[2] = { 5, 4 }, verts[9] = { 0, 1, 2, 3, 4, 1, 0, 6, 5 };
    static const double pos[21] = { 0, 0, 0, 2, 0, 0, 2.5, 1.5, 0, 1, 2.5, 0, -0.5, 1.5, 0, 2, -1, 0, 0, -1, 0 };
    ss_mesh m = { 0 }, t = { 0 };
    make_mesh(&m, 7, 2, sizes, verts);
    memcpy(m.positions, pos, sizeof pos);
    m.edge_sharpness = calloc(9, sizeof(float));
    for (int i = 0; i < 9; i++) m.edge_sharpness[i] = (float)(i + 1);
    ss_error e = { 0 };
    CHECK(ss_mesh_triangulate(&t, &m, &e) == SS_OK, "%s", e.message);
    CHECK(t.num_faces == 3 + 2, "triangles %u", t.num_faces);
    /* twice the signed area (z of the summed cross products) is unchanged */
    double area[2] = { 0, 0 };
    const ss_mesh *ms[2] = { &m, &t };
    for (int k = 0; k < 2; k++)
        for (uint32_t f = 0; f < ms[k]->num_faces; f++) {
            uint32_t fs = ms[k]->face_start[f], n = ms[k]->face_start[f + 1] - fs;
            for (uint32_t i = 0; i < n; i++) {
                const double *a = ms[k]->positions + 3 * ms[k]->face_verts[fs + i];
                const double *b = ms[k]->positions + 3 * ms[k]->face_verts[fs + (i + 1) % n];
                area[k] += a[0] * b[1] - a[1] * b[0];
            }
        }
    CHECK(fabs(area[0] - area[1]) < 1e-12 && area[0] > 0, "area %g vs %g", area[0], area[1]);
    ss_topology top;
    CHECK(ss_topology_build(&top, &t, &e) == SS_OK, "triangulation does not build: %s", e.message);
    ss_topology_free(&top);
    /* every original edge keeps its sharpness; diagonals get 0 */
    float total[2] = { 0, 0 };
    for (uint32_t c = 0; c < 9; c++) total[0] += m.edge_sharpness[c];
    for (uint32_t c = 0; c < 15; c++) total[1] += t.edge_sharpness[c];
    CHECK(total[0] == total[1], "sharpness sum %g vs %g", total[0], total[1]);
    ss_mesh_free(&m);
    ss_mesh_free(&t);
}

int main(void)
{
    SS_RUN(default_mesh_rings_flags_and_euler_characteristic);
    SS_RUN(level0_edge_corners_name_each_sides_corner);
    SS_RUN(refined_levels_are_consistent_for_both_schemes);
    SS_RUN(open_grid_boundary_and_corner_flags);
    SS_RUN(non_manifold_and_misoriented_input_is_refused);
    SS_RUN(triangulation_keeps_area_orientation_and_sharpness);
    SS_TEST_EXIT();
}
