/* Refinement and limit evaluation give bit-identical topology, stencils and
 * results for one and two threads (the work is split into fixed chunks that
 * each write their own memory). */
#include "check.h"
#include "subshade.h"

/* A torus grid of quads or triangles (genus 1), big enough after one level
 * that every range is split over threads. */
static void torus(ss_mesh *m, uint32_t n, int triangles)
{
    ss_error e;
    uint32_t nf = triangles ? 2 * n * n : n * n;
    if (ss_mesh_alloc(m, n * n, nf, triangles ? 6 * n * n : 4 * n * n, &e) != SS_OK) abort();
    for (uint32_t j = 0; j < n; j++)
        for (uint32_t i = 0; i < n; i++) {
            double u = 6.283185307179586 * i / n, v = 6.283185307179586 * j / n;
            double *p = m->positions + 3 * (j * n + i);
            p[0] = (2 + cos(v)) * cos(u), p[1] = (2 + cos(v)) * sin(u), p[2] = sin(v) + 0.01 * sin(7 * u);
        }
    uint32_t f = 0, c = 0;
    for (uint32_t j = 0; j < n; j++)
        for (uint32_t i = 0; i < n; i++) {
            uint32_t a = j * n + i, b = j * n + (i + 1) % n, d = ((j + 1) % n) * n + i, cc = ((j + 1) % n) * n + (i + 1) % n;
            uint32_t q[6] = { a, b, cc, a, cc, d }, k = triangles ? 3 : 4;
            if (!triangles) q[3] = d;
            for (uint32_t t = 0; t < (triangles ? 2u : 1u); t++) {
                m->face_start[f++] = c;
                for (uint32_t s = 0; s < k; s++) m->face_verts[c++] = q[3 * t + s];
            }
        }
    m->face_start[f] = c;
}

#define SAME(a, b, n) (memcmp((a), (b), (n) * sizeof *(a)) == 0)

static void compare_threads(const ss_mesh *m, ss_scheme scheme)
{
    ss_refiner r[2];
    ss_error e = { 0 };
    for (int i = 0; i < 2; i++) {
        ss_refine_options o = { 0 };
        o.scheme = scheme;
        o.levels = 2;
        o.threads = i + 1;
        CHECK(ss_refiner_build(&r[i], m, &o, &e) == SS_OK, "%s", e.message);
    }
    for (int l = 0; l <= 2; l++) {
        const ss_topology *a = &r[0].level[l], *b = &r[1].level[l];
        CHECK(a->num_vertices == b->num_vertices && a->num_edges == b->num_edges && a->num_faces == b->num_faces,
              "level %d counts differ", l);
        CHECK(SAME(a->face_verts, b->face_verts, a->face_start[a->num_faces]), "level %d faces", l);
        CHECK(SAME(a->face_edges, b->face_edges, a->face_start[a->num_faces]), "level %d face edges", l);
        CHECK(SAME(a->edge_verts, b->edge_verts, 2 * (size_t)a->num_edges), "level %d edges", l);
        CHECK(SAME(a->edge_faces, b->edge_faces, 2 * (size_t)a->num_edges), "level %d edge faces", l);
        CHECK(SAME(a->vert_start, b->vert_start, a->num_vertices + 1), "level %d ring offsets", l);
        CHECK(SAME(a->vert_edges, b->vert_edges, a->vert_start[a->num_vertices]), "level %d ring edges", l);
        CHECK(SAME(a->vert_faces, b->vert_faces, a->vert_start[a->num_vertices]), "level %d ring faces", l);
        CHECK(SAME(a->vert_flags, b->vert_flags, a->num_vertices), "level %d flags", l);
        if (l < 2) {
            const ss_stencils *s = ss_refiner_stencils(&r[0], l), *t = ss_refiner_stencils(&r[1], l);
            int same = ss_stencils_num_rows(s) == ss_stencils_num_rows(t);
            uint32_t sa[SS_STENCILS_ROW_SCRATCH], sb[SS_STENCILS_ROW_SCRATCH];
            for (uint32_t row = 0; same && row < ss_stencils_num_rows(s); row++) {
                uint32_t n, m;
                const double *w, *x;
                const uint32_t *i = ss_stencils_row(s, row, sa, &n, &w), *j = ss_stencils_row(t, row, sb, &m, &x);
                same = n == m && SAME(i, j, n) && SAME(w, x, n);
            }
            CHECK(same, "stencils %d rows, indices or weights differ", l);
        }
    }
    const ss_topology *top = &r[0].level[2];
    uint32_t nv = top->num_vertices;
    CHECK(nv > 40000, "mesh too small to split over threads (%u vertices)", nv);
    double *p = NULL, *out[2] = { malloc(nv * 3 * sizeof(double)), malloc(nv * 3 * sizeof(double)) };
    double *nrm[2] = { malloc(nv * 3 * sizeof(double)), malloc(nv * 3 * sizeof(double)) };
    CHECK(ss_refine_data(&r[0], 0, 2, m->positions, 3, &p, &e) == SS_OK, "%s", e.message);
    for (int i = 0; i < 2; i++) {
        ss_limit_stencils ls;
        CHECK(ss_limit_stencils_build(&ls, top, scheme, SS_BOUNDARY_CORNER, i + 1, &e) == SS_OK, "%s", e.message);
        ss_limit_desc ld = { .points = p, .position = out[i], .normal = nrm[i], .stencils = &ls, .threads = i + 1 };
        CHECK(ss_limit_eval(NULL, &ld, &e) == SS_OK, "%s", e.message);
        ss_limit_stencils_free(&ls);
    }
    CHECK(SAME(out[0], out[1], 3 * (size_t)nv), "limit positions differ between 1 and 2 threads");
    CHECK(SAME(nrm[0], nrm[1], 3 * (size_t)nv), "limit normals differ between 1 and 2 threads");
    free(p), free(out[0]), free(out[1]), free(nrm[0]), free(nrm[1]);
    ss_refiner_free(&r[0]);
    ss_refiner_free(&r[1]);
}

SS_TEST(catmark_is_bit_identical_for_one_and_two_threads)
{
    ss_mesh m = { 0 };
    torus(&m, 120, 0);
    compare_threads(&m, SS_SCHEME_CATMARK);
    ss_mesh_free(&m);
}

SS_TEST(loop_is_bit_identical_for_one_and_two_threads)
{
    ss_mesh m = { 0 };
    torus(&m, 90, 1);
    compare_threads(&m, SS_SCHEME_LOOP);
    ss_mesh_free(&m);
}

int main(void)
{
    SS_RUN(catmark_is_bit_identical_for_one_and_two_threads);
    SS_RUN(loop_is_bit_identical_for_one_and_two_threads);
    SS_TEST_EXIT();
}
