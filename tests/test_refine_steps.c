/* ss_refiner_build one level at a time (src/refine/refiner_steps.h, used by
 * the shading pipeline to choose the last step's rows late): the levels and
 * stencils are those of ss_refiner_build bit for bit, whichever way the
 * last step keeps its rows, and the child vertex count that sizes the
 * caller's arrays before the last level exists is the level's own, checked
 * against SS_MAX_INDEX before it can wrap. */
#include "check.h"
#include "shapes.h"
#include "subshade.h"
#include "refine/refiner_steps.h"

#include <string.h>

static int same_doubles(const double *a, const double *b, size_t n)
{
    return memcmp(a, b, n * sizeof *a) == 0;
}

/* Every shape, both schemes it suits, levels 1-3, the last level full or
 * faces only, its rows stored or generated: built step by step and in one
 * call, the level counts, faces and refined positions agree bit for bit;
 * the generated last step stores no indices where the refiner generates
 * rows (all quads or triangles at the level before), the stored one does. */
SS_TEST(building_one_level_at_a_time_gives_the_bits_of_ss_refiner_build)
{
    int generated_seen = 0;
    for (size_t si = 0; si < ss_test_num_shapes; si++) {
        ss_mesh m = { 0 };
        ss_test_shapes[si].build(&m);
        ss_warnings w = { 0 };
        ss_error e = { 0 };
        if (ss_mesh_validate(&m, NULL, &w, &e) != SS_OK) {
            ss_warnings_free(&w);
            ss_mesh_free(&m);
            continue;
        }
        ss_warnings_free(&w);
        for (int scheme = 0; scheme < 2; scheme++) {
            if (!(ss_test_shapes[si].schemes & (1u << scheme))) continue;
            for (int levels = 1; levels <= 3; levels++)
                for (int variant = 0; variant < 4; variant++) {
                    ss_refine_options o = { 0 };
                    o.scheme = (ss_scheme)scheme, o.levels = levels;
                    o.faces_only_last_level = variant / 2, o.keep_last_stencils = variant % 2;
                    ss_refiner whole, steps;
                    if (ss_refiner_build(&whole, &m, &o, &e) != SS_OK) { /* whole is freed: nothing to compare */
                        CHECK(0, "%s: %s", ss_test_shapes[si].name, e.message);
                        continue;
                    }
                    ss_result res = ss_refiner_begin(&steps, &m, &o, &e);
                    while (res == SS_OK && steps.levels < levels - 1) res = ss_refiner_next_level(&steps, 1, &e);
                    uint32_t nv = 0;
                    if (res == SS_OK) res = ss_refine_child_vertices(&steps.level[levels - 1], o.scheme, &nv, &e);
                    if (res == SS_OK) res = ss_refiner_next_level(&steps, o.keep_last_stencils, &e);
                    CHECK(res == SS_OK, "%s: %s", ss_test_shapes[si].name, e.message);
                    if (res != SS_OK) {
                        ss_refiner_free(&whole);
                        continue;
                    }
                    const char *name = ss_test_shapes[si].name;
                    const ss_topology *a = &whole.level[levels], *b = &steps.level[levels];
                    CHECK(steps.levels == levels && nv == a->num_vertices && b->num_vertices == a->num_vertices &&
                              b->num_faces == a->num_faces,
                          "%s %s L = %d: counts %u/%u/%u vertices, %u/%u faces", name, ss_scheme_name(o.scheme),
                          levels, nv, b->num_vertices, a->num_vertices, b->num_faces, a->num_faces);
                    CHECK(memcmp(a->face_start, b->face_start, ((size_t)a->num_faces + 1) * sizeof(uint32_t)) == 0 &&
                              memcmp(a->face_verts, b->face_verts, a->face_start[a->num_faces] * sizeof(uint32_t)) == 0,
                          "%s L = %d: faces differ", name, levels);
                    const ss_stencils *sa = &whole.stencils[levels - 1], *sb = &steps.stencils[levels - 1];
                    CHECK(!sa->index == !sb->index, "%s L = %d: one table stores rows, the other not", name, levels);
                    if (o.keep_last_stencils || !o.faces_only_last_level)
                        CHECK(sb->index != NULL, "%s L = %d: rows not stored", name, levels);
                    generated_seen += sb->index == NULL;
                    double *pa = NULL, *pb = NULL;
                    CHECK(ss_refine_data(&whole, 0, levels, m.positions, 3, &pa, &e) == SS_OK &&
                              ss_refine_data(&steps, 0, levels, m.positions, 3, &pb, &e) == SS_OK,
                          "%s: %s", name, e.message);
                    if (pa && pb)
                        CHECK(same_doubles(pa, pb, 3 * (size_t)a->num_vertices), "%s %s L = %d (variant %d): positions differ",
                              name, ss_scheme_name(o.scheme), levels, variant);
                    free(pa);
                    free(pb);
                    ss_refiner_free(&whole);
                    ss_refiner_free(&steps);
                }
        }
        ss_mesh_free(&m);
    }
    CHECK(generated_seen > 0, "no shape reached a generated last step: the case is not tested");
}

/* The counts come from the topology's header only, so a level too large to
 * build can be described: V + F + E (Catmull-Clark) or V + E (Loop) past
 * SS_MAX_INDEX, or the child corners past it, is SS_ERR_LIMIT with
 * ss_refiner_build's message, not a wrapped count. */
SS_TEST(child_vertex_count_is_refused_before_it_exceeds_the_index_range)
{
    uint32_t face_start[1] = { 0 };
    ss_topology t;
    memset(&t, 0, sizeof t);
    t.face_start = face_start;
    ss_error e = { 0 };
    uint32_t nv = 7;
    t.num_vertices = 2200000000u, t.num_edges = 2200000000u;
    CHECK(ss_refine_child_vertices(&t, SS_SCHEME_LOOP, &nv, &e) == SS_ERR_LIMIT && nv == 7,
          "Loop: 4.4e9 child vertices accepted (count %u)", nv);
    CHECK(strstr(e.message, "would exceed") != NULL, "message: %s", e.message);
    t.num_vertices = 2000000000u, t.num_edges = 1000000000u;
    CHECK(ss_refine_child_vertices(&t, SS_SCHEME_LOOP, &nv, &e) == SS_OK && nv == 3000000000u,
          "Loop: 3e9 child vertices: %s (count %u)", e.message, nv);
    t.num_faces = 0;
    t.num_vertices = SS_MAX_INDEX, t.num_edges = 1;
    CHECK(ss_refine_child_vertices(&t, SS_SCHEME_CATMARK, &nv, &e) == SS_ERR_LIMIT,
          "Catmull-Clark: SS_MAX_INDEX + 1 child vertices accepted");
}

int main(void)
{
    SS_RUN(building_one_level_at_a_time_gives_the_bits_of_ss_refiner_build);
    SS_RUN(child_vertex_count_is_refused_before_it_exceeds_the_index_range);
    SS_TEST_EXIT();
}
