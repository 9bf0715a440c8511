/* ss_refine_estimate_bytes: it covers what the refiner holds, and a huge
 * polygon costs memory in proportion to its corners (its face point's row
 * holds them once; no row holds them per edge). */
#include "check.h"
#include "subshade.h"

/* One n-gon, a circle in the plane. */
static void ngon(ss_mesh *m, uint32_t n)
{
    ss_error e;
    if (ss_mesh_alloc(m, n, 1, n, &e) != SS_OK) abort();
    for (uint32_t i = 0; i < n; i++) {
        double a = 6.283185307179586 * i / n;
        m->positions[3 * i] = cos(a), m->positions[3 * i + 1] = sin(a), m->positions[3 * i + 2] = 0;
        m->face_verts[i] = i;
    }
    m->face_start[0] = 0;
    m->face_start[1] = n;
}

/* Bytes the refiner certainly holds: every level's faces, and the last
 * level's positions in double. */
static double held_bytes(const ss_refiner *r)
{
    double b = 0;
    for (int l = 0; l <= r->levels; l++) {
        const ss_topology *t = &r->level[l];
        b += 4.0 * (t->num_faces + 1) + 4.0 * t->face_start[t->num_faces];
    }
    return b + 24.0 * r->level[r->levels].num_vertices;
}

SS_TEST(estimate_covers_the_levels_of_a_huge_polygon)
{
    for (int levels = 1; levels <= 2; levels++) {
        ss_mesh m = { 0 };
        ngon(&m, 60000);
        ss_refine_options o = { 0 };
        o.levels = levels;
        ss_refiner r;
        ss_error e = { 0 };
        double est = (double)ss_refine_estimate_bytes(&m, &o);
        CHECK(ss_refiner_build(&r, &m, &o, &e) == SS_OK, "%s", e.message);
        double held = held_bytes(&r);
        CHECK(est >= held, "level %d: estimate %.0f below the %.0f bytes of faces and positions", levels, est, held);
        CHECK(est <= 16 * held, "level %d: estimate %.0f is over 16 times the %.0f bytes held", levels, est, held);
        ss_refiner_free(&r);
        ss_mesh_free(&m);
    }
}

SS_TEST(estimate_grows_linearly_with_the_size_of_a_polygon)
{
    ss_mesh a = { 0 }, b = { 0 };
    ngon(&a, 20000);
    ngon(&b, 40000);
    ss_refine_options o = { 0 };
    o.levels = 1;
    double ea = (double)ss_refine_estimate_bytes(&a, &o), eb = (double)ss_refine_estimate_bytes(&b, &o);
    CHECK(eb < 2.2 * ea, "twice the corners, %.2f times the estimate", eb / ea);
    ss_mesh_free(&a);
    ss_mesh_free(&b);
}

int main(void)
{
    SS_RUN(estimate_covers_the_levels_of_a_huge_polygon);
    SS_RUN(estimate_grows_linearly_with_the_size_of_a_polygon);
    SS_TEST_EXIT();
}
