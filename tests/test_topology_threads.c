/* The level-0 topology built over several threads (src/mesh/
 * topology_parallel.c) equals the serial build array for array, bit for
 * bit, on every test shape and on meshes large enough for the threaded
 * path of ss_topology_build_mt; on faulty input it gives up without
 * leaving arrays behind, and the build then names the fault exactly as
 * the serial one does. */
#include "check.h"
#include "subshade.h"
#include "mesh/topology_build.h"
#include "mesh/topology_internal.h"
#include "shapes.h"

static int same_u32(const uint32_t *a, const uint32_t *b, size_t n)
{
    return n == 0 || (a && b && memcmp(a, b, n * sizeof *a) == 0);
}

/* Names the first array in which s and p differ, or returns NULL. */
static const char *first_difference(const ss_topology *s, const ss_topology *p)
{
    uint32_t nv = s->num_vertices, nc = s->face_start[s->num_faces];
    if (p->num_edges != s->num_edges) return "num_edges";
    size_t ne2 = 2 * (size_t)s->num_edges;
    if (!same_u32(s->face_edges, p->face_edges, nc)) return "face_edges";
    if (!same_u32(s->edge_verts, p->edge_verts, ne2)) return "edge_verts";
    if (!same_u32(s->edge_faces, p->edge_faces, ne2)) return "edge_faces";
    if (!same_u32(s->edge_corners, p->edge_corners, ne2)) return "edge_corners";
    if (!same_u32(s->vert_start, p->vert_start, (size_t)nv + 1)) return "vert_start";
    size_t nr = s->vert_start[nv];
    if (!same_u32(s->vert_edges, p->vert_edges, nr)) return "vert_edges";
    if (!same_u32(s->vert_faces, p->vert_faces, nr)) return "vert_faces";
    if (memcmp(s->vert_in_face, p->vert_in_face, nr * sizeof *s->vert_in_face)) return "vert_in_face";
    if (memcmp(s->vert_flags, p->vert_flags, nv)) return "vert_flags";
    return NULL;
}

/* The faces of m as a topology to build from (as ss_topology_build_arrays
 * sets it up), with its corner-to-face lookup. */
static void faces_of(ss_topology *t, ss_corner_faces *cf, uint32_t **table, const ss_mesh *m)
{
    uint32_t nf = m->num_faces, nc = m->face_start[nf];
    memset(t, 0, sizeof *t);
    t->num_vertices = m->num_vertices, t->num_faces = nf;
    t->face_start = malloc(((size_t)nf + 1) * sizeof(uint32_t));
    t->face_verts = malloc((size_t)nc * sizeof(uint32_t));
    *table = malloc((size_t)nc * sizeof(uint32_t));
    if (!t->face_start || !t->face_verts || !*table) abort();
    memcpy(t->face_start, m->face_start, ((size_t)nf + 1) * sizeof(uint32_t));
    memcpy(t->face_verts, m->face_verts, (size_t)nc * sizeof(uint32_t));
    t->all_quads = t->all_triangles = 1;
    for (uint32_t f = 0; f < nf; f++) {
        uint32_t k = m->face_start[f + 1] - m->face_start[f];
        t->all_quads &= k == 4;
        t->all_triangles &= k == 3;
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) (*table)[c] = f;
    }
    cf->k = t->all_quads ? 4 : t->all_triangles ? 3 : 0;
    cf->table = cf->k ? NULL : *table;
}

SS_TEST(threaded_level0_equals_serial_on_every_shape)
{
    static const int threads[] = { 2, 3, 8 };
    for (size_t i = 0; i < ss_test_num_shapes; i++) {
        ss_mesh m = { 0 };
        ss_test_shapes[i].build(&m);
        ss_topology s;
        ss_error e;
        CHECK(ss_topology_build(&s, &m, &e) == SS_OK, "%s: %s", ss_test_shapes[i].name, e.message);
        for (size_t k = 0; k < sizeof threads / sizeof *threads; k++) {
            ss_topology p;
            ss_corner_faces cf;
            uint32_t *table;
            faces_of(&p, &cf, &table, &m);
            int built = ss_topo_build_parallel(&p, &cf, threads[k]);
            CHECK(built, "%s, %d threads: not built", ss_test_shapes[i].name, threads[k]);
            const char *d = built ? first_difference(&s, &p) : NULL;
            CHECK(!d, "%s, %d threads: %s differs from the serial build", ss_test_shapes[i].name, threads[k], d);
            ss_topology_free(&p);
            free(table);
        }
        ss_topology_free(&s);
        ss_mesh_free(&m);
    }
}

/* A grid of nx * ny cells, all split into two triangles or (mixed) every
 * third one; a mixed grid also has an unused vertex at the end. */
static void big_grid(ss_mesh *m, int nx, int ny, int mixed, int triangles)
{
    sst_builder b = { 0 };
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) sst_vert(&b, i, j, 0.01 * sst_noise(7, (uint64_t)(j * (nx + 1) + i)));
    if (mixed) sst_vert(&b, -1, -1, 0);
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            uint32_t a = (uint32_t)(j * (nx + 1) + i), q1 = a + 1, q2 = a + (uint32_t)nx + 2, q3 = a + (uint32_t)nx + 1;
            if (triangles || (mixed && (i + 2 * j) % 3 == 0)) {
                sst_tri(&b, a, q1, q2);
                sst_tri(&b, a, q2, q3);
            } else {
                sst_quad(&b, a, q1, q2, q3);
            }
        }
    sst_finish(&b, m);
}

SS_TEST(threaded_build_mt_equals_serial_on_large_meshes)
{
    struct { int nx, ny, mixed, triangles; const char *name; } g[] = {
        { 150, 120, 0, 0, "quads (c / 4)" },
        { 110, 100, 0, 1, "triangles (c / 3)" },
        { 130, 120, 1, 0, "quads and triangles (corner table)" },
    };
    for (size_t i = 0; i < sizeof g / sizeof *g; i++) {
        ss_mesh m = { 0 };
        big_grid(&m, g[i].nx, g[i].ny, g[i].mixed, g[i].triangles);
        CHECK(m.face_start[m.num_faces] >= 65536, "%s: too small for the threaded path", g[i].name);
        ss_topology s, p;
        ss_error e;
        CHECK(ss_topology_build(&s, &m, &e) == SS_OK, "%s: %s", g[i].name, e.message);
        CHECK(ss_topology_build_mt(&p, &m, 2, &e) == SS_OK, "%s: %s", g[i].name, e.message);
        const char *d = first_difference(&s, &p);
        CHECK(!d, "%s: %s differs from the serial build", g[i].name, d);
        ss_topology_free(&s);
        ss_topology_free(&p);
        ss_mesh_free(&m);
    }
}

/* Each fault the serial build names, in a mesh large enough for threads:
 * the threaded build gives the same result code and message. */
SS_TEST(threaded_build_names_faults_as_the_serial_one)
{
    for (int fault = 0; fault < 4; fault++) {
        ss_mesh m = { 0 };
        big_grid(&m, 150, 120, 0, 0);
        uint32_t *fv = m.face_verts, f = 5000 + 37 * (uint32_t)fault, *q = fv + m.face_start[f];
        const char *what = "";
        if (fault == 0) { /* a face turned over: both neighbours run its edges the same way */
            uint32_t x = q[1];
            q[1] = q[3], q[3] = x;
            what = "inconsistent orientation";
        } else if (fault == 1) { /* a second copy of a face: three faces on its edges */
            q[0] = fv[m.face_start[f + 1]], q[1] = fv[m.face_start[f + 1] + 1];
            q[2] = fv[m.face_start[f + 1] + 2], q[3] = fv[m.face_start[f + 1] + 3];
            what = "is used by";
        } else if (fault == 2) { /* a face moved away so that two fans meet at one vertex */
            uint32_t far = fv[m.face_start[f + 4000]];
            q[0] = far;
            what = "non-manifold";
        } else { /* a vertex index out of range: caught before either build, by the shared check
                  * (this case found that its message read a freed array) */
            q[2] = m.num_vertices;
            what = "refers to vertex";
        }
        ss_topology s, p;
        ss_error es = { 0 }, ep = { 0 };
        ss_result rs = ss_topology_build(&s, &m, &es), rp = ss_topology_build_mt(&p, &m, 2, &ep);
        CHECK(rs != SS_OK, "fault %d: the serial build accepts it", fault);
        CHECK(rp == rs, "fault %d: result %d threaded, %d serial", fault, (int)rp, (int)rs);
        CHECK(strcmp(es.message, ep.message) == 0, "fault %d: '%s' threaded, '%s' serial", fault, ep.message,
              es.message);
        CHECK(strstr(es.message, what) != NULL, "fault %d: message '%s' lacks '%s'", fault, es.message, what);
        if (rs == SS_OK) ss_topology_free(&s);
        if (rp == SS_OK) ss_topology_free(&p);
        ss_mesh_free(&m);
    }
}

/* On faulty input the threaded steps give up and leave only the faces. */
SS_TEST(threaded_steps_give_up_cleanly_on_faults)
{
    static const uint32_t s3[3] = { 3, 3, 3 }, fin[9] = { 0, 1, 2, 1, 0, 3, 0, 1, 4 };
    static const uint32_t s2[2] = { 3, 3 }, bow[6] = { 0, 1, 2, 0, 3, 4 }, flip[6] = { 0, 1, 2, 0, 1, 3 };
    struct { uint32_t nv, nf; const uint32_t *sizes, *verts; } bad[] = {
        { 5, 3, s3, fin }, { 5, 2, s2, bow }, { 4, 2, s2, flip },
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        ss_mesh m = { 0 };
        ss_error e;
        uint32_t nc = 0;
        for (uint32_t f = 0; f < bad[i].nf; f++) nc += bad[i].sizes[f];
        if (ss_mesh_alloc(&m, bad[i].nv, bad[i].nf, nc, &e) != SS_OK) abort();
        for (uint32_t f = 0, c = 0; f < bad[i].nf; c += bad[i].sizes[f], f++) m.face_start[f] = c;
        memcpy(m.face_verts, bad[i].verts, nc * sizeof(uint32_t));
        ss_topology p;
        ss_corner_faces cf;
        uint32_t *table;
        faces_of(&p, &cf, &table, &m);
        CHECK(!ss_topo_build_parallel(&p, &cf, 2), "fault %zu: built", i);
        CHECK(!p.edge_verts && !p.face_edges && !p.vert_start && !p.vert_flags && !p.vert_edges && p.num_edges == 0,
              "fault %zu: arrays left behind", i);
        CHECK(p.face_start && p.face_verts && p.num_faces == bad[i].nf, "fault %zu: the faces are gone", i);
        ss_topology_free(&p);
        free(table);
        ss_mesh_free(&m);
    }
}

int main(void)
{
    SS_RUN(threaded_level0_equals_serial_on_every_shape);
    SS_RUN(threaded_build_mt_equals_serial_on_large_meshes);
    SS_RUN(threaded_build_names_faults_as_the_serial_one);
    SS_RUN(threaded_steps_give_up_cleanly_on_faults);
    SS_TEST_EXIT();
}
