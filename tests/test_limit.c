/* Limit evaluation: straight from the topology it gives the same bits as
 * through the stencil tables; the vertex's own weight w_n is n/(n+5) for
 * interior Catmull-Clark vertices and 2/3 on a boundary; unused vertices stay. */
#include "check.h"
#include "subshade.h"

static void grid(ss_mesh *m, uint32_t n, int triangles)
{
    ss_error e;
    uint32_t nv = (n + 1) * (n + 1), nf = triangles ? 2 * n * n : n * n;
    if (ss_mesh_alloc(m, nv + 1, nf, triangles ? 6 * n * n : 4 * n * n, &e) != SS_OK) abort(); /* +1: unused */
    for (uint32_t j = 0; j <= n; j++)
        for (uint32_t i = 0; i <= n; i++) {
            double *p = m->positions + 3 * (j * (n + 1) + i);
            p[0] = i, p[1] = j, p[2] = 0.3 * sin(1.7 * i + 2.3 * j);
        }
    m->positions[3 * nv] = 99; /* the unused vertex */
    uint32_t f = 0, c = 0;
    for (uint32_t j = 0; j < n; j++)
        for (uint32_t i = 0; i < n; i++) {
            uint32_t a = j * (n + 1) + i, b = a + 1, d = a + n + 1, cc = d + 1;
            if (triangles) {
                uint32_t t[6] = { a, b, cc, a, cc, d };
                for (int s = 0; s < 2; s++) {
                    m->face_start[f++] = c;
                    for (int k = 0; k < 3; k++) m->face_verts[c++] = t[3 * s + k];
                }
            } else {
                m->face_start[f++] = c;
                m->face_verts[c++] = a, m->face_verts[c++] = b, m->face_verts[c++] = cc, m->face_verts[c++] = d;
            }
        }
    m->face_start[f] = c;
}

static void compare(const ss_mesh *m, ss_scheme scheme, ss_boundary boundary, int levels)
{
    ss_refine_options o = { 0 };
    o.scheme = scheme, o.boundary = boundary, o.levels = levels;
    ss_refiner r;
    ss_error e = { 0 };
    CHECK(ss_refiner_build(&r, m, &o, &e) == SS_OK, "%s", e.message);
    const ss_topology *t = &r.level[levels];
    double *p = NULL;
    ss_refine_data(&r, 0, levels, m->positions, 3, &p, &e);
    size_t n3 = 3 * (size_t)t->num_vertices;
    double *a[4], *b[4];
    for (int i = 0; i < 4; i++) a[i] = calloc(n3, sizeof(double)), b[i] = calloc(n3, sizeof(double));
    ss_limit_stencils ls;
    CHECK(ss_limit_stencils_build(&ls, t, scheme, boundary, &e) == SS_OK, "%s", e.message);
    uint32_t da = 0, db = 0;
    ss_limit_evaluate(&ls, p, a[0], a[1], a[2], a[3], &da, 1);
    CHECK(ss_limit_evaluate_direct(t, scheme, boundary, p, b[0], b[1], b[2], b[3], &db, 2, &e) == SS_OK, "%s",
          e.message);
    for (int i = 0; i < 4; i++)
        CHECK(memcmp(a[i], b[i], n3 * sizeof(double)) == 0, "%s %s level %d: output %d differs", ss_scheme_name(scheme),
              ss_boundary_name(boundary), levels, i);
    /* unused vertices have no tangents: theirs are the only degenerate normals */
    uint32_t unused = 0;
    for (uint32_t v = 0; v < t->num_vertices; v++) unused += (t->vert_flags[v] & SS_VFLAG_UNUSED) != 0;
    CHECK(da == unused && db == unused, "degenerate normals %u %u, unused vertices %u", da, db, unused);
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        uint8_t fl = t->vert_flags[v];
        double w = ls.self_weight[v], n = ss_valence(t, v);
        if (fl & SS_VFLAG_UNUSED) {
            CHECK(w == 1.0 && a[0][3 * v] == p[3 * v], "unused vertex %u moved", v);
        } else if ((fl & SS_VFLAG_CORNER) && boundary == SS_BOUNDARY_CORNER) {
            CHECK(w == 1.0, "corner %u weight %g", v, w);
        } else if (fl & SS_VFLAG_BOUNDARY) {
            CHECK(fabs(w - 2.0 / 3.0) < 1e-15, "boundary %u weight %g", v, w);
        } else if (scheme == SS_SCHEME_CATMARK) {
            CHECK(fabs(w - n / (n + 5.0)) < 1e-15, "vertex %u valence %g weight %g", v, n, w);
        }
    }
    ss_limit_stencils_free(&ls);
    for (int i = 0; i < 4; i++) free(a[i]), free(b[i]);
    free(p);
    ss_refiner_free(&r);
}

SS_TEST(direct_evaluation_equals_the_tables_bit_for_bit)
{
    ss_mesh dm = { 0 }, q = { 0 }, tr = { 0 };
    ss_error e;
    CHECK(ss_default_mesh(&dm, &e) == SS_OK, "default mesh");
    grid(&q, 6, 0);
    grid(&tr, 6, 1);
    for (int l = 1; l <= 3; l++) {
        compare(&dm, SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, l);
        for (int bnd = 0; bnd < 2; bnd++) {
            compare(&q, SS_SCHEME_CATMARK, (ss_boundary)bnd, l);
            compare(&tr, SS_SCHEME_LOOP, (ss_boundary)bnd, l);
        }
    }
    compare(&q, SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 0); /* all quads: level 0 works */
    ss_mesh_free(&dm);
    ss_mesh_free(&q);
    ss_mesh_free(&tr);
}

SS_TEST(limit_needs_quads_or_triangles)
{
    ss_mesh dm = { 0 };
    ss_error e = { 0 };
    ss_default_mesh(&dm, &e);
    ss_refiner r;
    ss_refine_options o = { 0 };
    CHECK(ss_refiner_build(&r, &dm, &o, &e) == SS_OK, "%s", e.message);
    double out[3 * 64];
    ss_result res = ss_limit_evaluate_direct(&r.level[0], SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, dm.positions, out,
                                             NULL, NULL, NULL, NULL, 1, &e);
    CHECK(res == SS_ERR_SCHEME && strstr(e.message, "all-quad"), "got %d: %s", (int)res, e.message);
    ss_refiner_free(&r);
    ss_mesh_free(&dm);
}

int main(void)
{
    SS_RUN(direct_evaluation_equals_the_tables_bit_for_bit);
    SS_RUN(limit_needs_quads_or_triangles);
    SS_TEST_EXIT();
}
