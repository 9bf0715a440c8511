/* n_S on the support only (shade.h): when n_S is not asked for, ss_shade
 * carries the normals into level L and through the limit mask only near the
 * weights' support (src/shade/support.c proves the margin sufficient).  So
 * every result must be bit for bit what asking for NS as well gives: the
 * positions, n_L, each approach's b^p and n_B, on Catmull-Clark and Loop
 * levels with boundaries, corners, faces holding several extraordinary
 * vertices and a triangle-ringed pole, A2, A3 and A4 alone and together,
 * with a per-vertex p, for one and two threads, levels 1 to 4. */
#include "check.h"
#include "subshade.h"
#include "support/shade_shapes.h"

static int same_array(const double *a, const double *b, size_t n)
{
    if (!a || !b) return a == b;
    return memcmp(a, b, n * sizeof *a) == 0;
}

static size_t runs, sparse_runs;

/* fields: the approaches (and NL) asked for; NS is added for the reference. */
static void check_case(const char *name, const ss_mesh *m, ss_scheme scheme, int levels, unsigned fields,
                       const double *p_vertex, int threads)
{
    ss_shade_options o = { 0 };
    o.scheme = scheme, o.levels = levels, o.fields = fields, o.p_vertex = p_vertex, o.threads = threads;
    ss_shade_result without = { 0 }, with = { 0 };
    ss_error e = { 0 };
    ss_result r0 = ss_shade(m, &o, &without, NULL, &e);
    o.fields |= SS_FIELD_NS;
    ss_result r1 = ss_shade(m, &o, &with, NULL, &e);
    CHECK(r0 == SS_OK && r1 == SS_OK, "%s: %s", name, e.message);
    if (r0 != SS_OK || r1 != SS_OK) return;
    size_t n = with.num_vertices, zero = 0;
    int same = without.num_vertices == n && without.subdiv_normals == NULL &&
               same_array(without.positions, with.positions, 3 * n) &&
               same_array(without.limit_normals, with.limit_normals, 3 * n);
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        same = same && same_array(without.weight[a], with.weight[a], n) &&
               same_array(without.blended[a], with.blended[a], 3 * n);
        if (with.weight[a])
            for (size_t v = 0; v < n; v++) zero += with.weight[a][v] == 0.0;
    }
    CHECK(same, "%s, %s, L = %d, fields 0x%x%s, %d threads: results without NS differ from those with it", name,
          ss_scheme_name(scheme), levels, fields, p_vertex ? ", per-vertex p" : "", threads);
    runs++;
    sparse_runs += zero > n / 2; /* most of level L outside the support: the case the support is for */
    ss_shade_result_free(&without);
    ss_shade_result_free(&with);
}

static void check_mesh(const char *name, ss_mesh *m, ss_scheme scheme, int max_level, int a3)
{
    ss_error e = { 0 };
    ss_warnings w = { 0 };
    CHECK(ss_mesh_validate(m, NULL, &w, &e) == SS_OK, "%s: %s", name, e.message);
    ss_warnings_free(&w);
    double *p = malloc(m->num_vertices * sizeof *p);
    for (uint32_t v = 0; v < m->num_vertices; v++) p[v] = 0.5 + (double)((v * 2654435761u) >> 28) / 8.0;
    const unsigned sets[] = { SS_FIELD_A4, SS_FIELD_A2, SS_FIELD_A3, SS_FIELD_A2 | SS_FIELD_A3 | SS_FIELD_A4,
                              SS_FIELD_NL | SS_FIELD_A4 };
    for (int l = 1; l <= max_level; l++)
        for (size_t s = 0; s < sizeof sets / sizeof *sets; s++) {
            if ((sets[s] & SS_FIELD_A3) && !a3) continue; /* A3 needs separated EVs */
            for (int threads = 1; threads <= 2; threads++) {
                check_case(name, m, scheme, l, sets[s], NULL, threads);
                if (s == 0) check_case(name, m, scheme, l, sets[s], p, threads);
            }
        }
    free(p);
}

SS_TEST(n_B_without_n_S_equals_n_B_with_it_bit_for_bit)
{
    ss_mesh m = { 0 };
    shs_fan(&m, SS_SCHEME_CATMARK, 5, 0, 4.0, 6, 0.3); /* open: boundary and corners */
    check_mesh("cc open fan n=5", &m, SS_SCHEME_CATMARK, 4, 1);
    ss_mesh_free(&m);
    shs_fan(&m, SS_SCHEME_CATMARK, 6, 1, 0.0, 8, 0.3);
    check_mesh("cc closed fan n=6", &m, SS_SCHEME_CATMARK, 3, 1);
    ss_mesh_free(&m);
    shs_pole(&m, 12, 5, 0.2); /* triangles around the pole, then quads */
    check_mesh("cc pole n=12", &m, SS_SCHEME_CATMARK, 3, 0);
    ss_mesh_free(&m);
    shs_cube(&m, 1, 0.5); /* every face holds four EVs */
    check_mesh("cc cube k=1", &m, SS_SCHEME_CATMARK, 3, 0);
    ss_mesh_free(&m);
    shs_cube(&m, 6, 0.8);
    check_mesh("cc cube k=6", &m, SS_SCHEME_CATMARK, 3, 1);
    ss_mesh_free(&m);
    shs_fan(&m, SS_SCHEME_LOOP, 7, 1, 0.0, 6, 0.3);
    check_mesh("loop closed fan n=7", &m, SS_SCHEME_LOOP, 4, 1);
    ss_mesh_free(&m);
    shs_fan(&m, SS_SCHEME_LOOP, 4, 0, 2.5, 6, 0.3);
    check_mesh("loop open fan", &m, SS_SCHEME_LOOP, 3, 1);
    ss_mesh_free(&m);
    shs_octahedron(&m, 3, 1.0);
    check_mesh("loop octahedron k=3", &m, SS_SCHEME_LOOP, 3, 1);
    ss_mesh_free(&m);
    /* the comparison means something only if many runs have most of level
     * L outside the support */
    CHECK(sparse_runs * 4 > runs, "only %zu of %zu runs have a small support", sparse_runs, runs);
    printf("  %zu runs bit-identical without n_S, %zu with most of level L outside the support\n", runs,
           sparse_runs);
}

int main(void)
{
    SS_RUN(n_B_without_n_S_equals_n_B_with_it_bit_for_bit);
    SS_TEST_EXIT();
}
