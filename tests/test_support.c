/* ss_shade_support_need (src/shade/support.c) marks exactly what its proof
 * asks for: with d(v) the number of "shares a face" steps from v to the
 * nearest vertex with a non-zero weight, and D of a child the largest d over
 * the vertices of the element it is born on and m the least, a child's row
 * is needed iff D <= 2 and its limit iff m <= 1.  The reference here
 * computes d by dense relaxation over the faces; the library's frontier
 * search must give it, on Catmull-Clark and Loop levels with boundaries,
 * corners, faces holding several extraordinary vertices and a
 * triangle-ringed pole, for one to three threads; the row count must match
 * too.  With the automatic choice
 * it must decline (no array: compute everywhere) exactly when a quarter or
 * more of the level's vertices are seeds, and find the same marks
 * otherwise. */
#include "check.h"
#include "subshade.h"
#include "support/shade_shapes.h"
#include "shade/shade_internal.h"

enum { W = 5 }; /* bundle width: a normal, then two weight channels at 3 and 4 */

/* d by relaxation: d = 0 at seeds, then twice d(v) = min(d(v),
 * 1 + min over the vertices u of v's faces of d(u)), from a copy so that
 * each round sees the last one's values; capped at 3. */
static void reference_d(const ss_topology *t, const uint8_t *seed, uint8_t *d)
{
    uint32_t V = t->num_vertices;
    uint8_t *prev = malloc(V);
    for (uint32_t v = 0; v < V; v++) d[v] = seed[v] ? 0 : 3;
    for (int round = 0; round < 2; round++) {
        memcpy(prev, d, V);
        for (uint32_t f = 0; f < t->num_faces; f++) {
            uint8_t m = 3;
            for (uint32_t i = t->face_start[f]; i < t->face_start[f + 1]; i++)
                if (prev[t->face_verts[i]] < m) m = prev[t->face_verts[i]];
            for (uint32_t i = t->face_start[f]; i < t->face_start[f + 1]; i++)
                if (m + 1 < d[t->face_verts[i]]) d[t->face_verts[i]] = (uint8_t)(m + 1);
        }
    }
    free(prev);
}

static uint8_t expected_need(uint8_t D, uint8_t m)
{
    return (uint8_t)((D <= 2 ? SS_SHADE_NEED_ROW : 0) | (m <= 1 ? SS_SHADE_NEED_LIMIT : 0));
}

/* seeds: 0 none, 1 every vertex, 2 a scattered pattern in both channels */
static void check_level(const char *name, const ss_topology *t, ss_scheme scheme, int seeds, int finest)
{
    uint32_t V = t->num_vertices, F = t->num_faces, E = t->num_edges;
    int cc = scheme == SS_SCHEME_CATMARK;
    uint32_t children = V + E + (cc ? F : 0);
    double *bundle = malloc((size_t)W * V * sizeof *bundle);
    uint8_t *seed = malloc(V), *d = malloc(V), *want = malloc(children);
    for (uint32_t v = 0; v < V; v++) {
        uint32_t h = (v * 2654435761u) >> 7;
        double *b = bundle + (size_t)W * v;
        b[0] = b[1] = b[2] = 1.0; /* the normal: never a seed */
        b[3] = seeds == 1 || (seeds == 2 && h % 61 == 0) ? 0.25 : 0.0;
        b[4] = seeds == 2 && h % 83 == 5 ? -1e-300 : 0.0; /* tiny, negative: still non-zero */
        seed[v] = b[3] != 0.0 || b[4] != 0.0;
    }
    reference_d(t, seed, d);
    uint32_t want_rows = 0;
    for (uint32_t r = 0; r < children; r++) {
        uint8_t D = 0, m = 3;
        if (r < V) {
            D = m = d[r];
        } else if (cc && r < V + F) {
            uint32_t f = r - V;
            for (uint32_t i = t->face_start[f]; i < t->face_start[f + 1]; i++) {
                if (d[t->face_verts[i]] > D) D = d[t->face_verts[i]];
                if (d[t->face_verts[i]] < m) m = d[t->face_verts[i]];
            }
        } else {
            const uint32_t *ev = t->edge_verts + 2 * (size_t)(r - V - (cc ? F : 0));
            D = d[ev[0]] > d[ev[1]] ? d[ev[0]] : d[ev[1]];
            m = d[ev[0]] < d[ev[1]] ? d[ev[0]] : d[ev[1]];
        }
        want[r] = expected_need(D, m);
        want_rows += D <= 2;
    }
    static const int slots[2] = { 3, 4 };
    uint32_t nseeds = 0;
    for (uint32_t v = 0; v < V; v++) nseeds += seed[v];
    static const char *const method_name[] = { "auto", "find" };
    for (int method = SS_SUPPORT_AUTO; method <= SS_SUPPORT_FIND; method++)
        for (int threads = 1; threads <= 3; threads++) {
            uint32_t rows = 0;
            uint8_t *need = NULL;
            ss_result res = ss_shade_support_need_by(t, scheme, bundle, W, slots, 2, children, &need, &rows,
                                                     threads, (ss_shade_support_method)method);
            CHECK(res == SS_OK, "%s: out of memory", name);
            /* the quarter rule: AUTO declines exactly when 4 seeds >= V */
            int declines = method == SS_SUPPORT_AUTO && 4ull * nseeds >= V;
            CHECK((need == NULL) == declines, "%s, seeds %d (%u of %u), %s: support %s", name, seeds, nseeds, V,
                  method_name[method], need ? "found, should decline" : "declined");
            if (!need) {
                CHECK(rows == children, "%s, seeds %d: declined with %u rows, not all %u", name, seeds, rows,
                      children);
                continue;
            }
            uint32_t wrong = 0, first = UINT32_MAX;
            for (uint32_t r = 0; r < children; r++)
                if (need[r] != want[r] && !wrong++) first = r;
            CHECK(wrong == 0,
                  "%s, seeds %d, %s, %d threads: %u of %u children marked wrongly (first: %u, %u instead of %u)",
                  name, seeds, method_name[method], threads, wrong, children, first, wrong ? need[first] : 0,
                  wrong ? want[first] : 0);
            CHECK(rows == want_rows, "%s, seeds %d, %s, %d threads: %u rows counted, %u marked", name, seeds,
                  method_name[method], threads, rows, want_rows);
            free(need);
        }
    /* the test means something only if the scattered seeds leave some
     * children out and take some in (on the coarse levels they may take
     * everything) */
    if (seeds == 2 && finest) {
        uint32_t in = 0;
        for (uint32_t r = 0; r < children; r++) in += want[r] != 0;
        CHECK(in > 0 && in < children, "%s: %u of %u children in the support", name, in, children);
    }
    free(bundle);
    free(seed);
    free(d);
    free(want);
}

static void check_mesh(const char *name, ss_mesh *m, ss_scheme scheme, int levels)
{
    ss_error e = { 0 };
    ss_warnings w = { 0 };
    CHECK(ss_mesh_validate(m, NULL, &w, &e) == SS_OK, "%s: %s", name, e.message);
    ss_warnings_free(&w);
    for (int l = 0; l <= levels; l++) {
        ss_refiner r;
        ss_refine_options o = { 0 };
        o.scheme = scheme;
        o.levels = l;
        if (ss_refiner_build(&r, m, &o, &e) != SS_OK) {
            CHECK(0, "%s: %s", name, e.message);
            return;
        }
        char label[128];
        snprintf(label, sizeof label, "%s, level %d", name, l);
        for (int seeds = 0; seeds <= 2; seeds++) check_level(label, &r.level[l], scheme, seeds, l == levels);
        ss_refiner_free(&r);
    }
}

SS_TEST(support_marks_exactly_the_children_within_the_margin)
{
    ss_mesh m = { 0 };
    shs_fan(&m, SS_SCHEME_CATMARK, 5, 0, 4.0, 6, 0.3); /* open: boundary and corners */
    check_mesh("cc open fan n=5", &m, SS_SCHEME_CATMARK, 2);
    ss_mesh_free(&m);
    shs_pole(&m, 12, 5, 0.2); /* triangles around the pole, then quads */
    check_mesh("cc pole n=12", &m, SS_SCHEME_CATMARK, 2);
    ss_mesh_free(&m);
    shs_cube(&m, 1, 0.5); /* every face holds four EVs */
    check_mesh("cc cube k=1", &m, SS_SCHEME_CATMARK, 3);
    ss_mesh_free(&m);
    shs_fan(&m, SS_SCHEME_LOOP, 7, 1, 0.0, 6, 0.3);
    check_mesh("loop closed fan n=7", &m, SS_SCHEME_LOOP, 2);
    ss_mesh_free(&m);
    shs_fan(&m, SS_SCHEME_LOOP, 4, 0, 2.5, 6, 0.3);
    check_mesh("loop open fan", &m, SS_SCHEME_LOOP, 2);
    ss_mesh_free(&m);
    shs_octahedron(&m, 3, 1.0);
    check_mesh("loop octahedron k=3", &m, SS_SCHEME_LOOP, 3);
    ss_mesh_free(&m);
}

int main(void)
{
    SS_RUN(support_marks_exactly_the_children_within_the_margin);
    SS_TEST_EXIT();
}
