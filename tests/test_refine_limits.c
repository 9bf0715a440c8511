/* Refinement refuses a level too large to index: the child vertex count
 * that sizes the next level's arrays (ss_refine_child_vertices,
 * src/refine/child_topology.h, which refine_level calls before it
 * allocates) is checked against SS_MAX_INDEX before it can wrap.  Such a
 * level cannot be built on a test machine, so the check is called on a
 * topology header that only claims the counts. */
#include "check.h"
#include "subshade.h"
#include "refine/child_topology.h"

#include <string.h>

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
    SS_RUN(child_vertex_count_is_refused_before_it_exceeds_the_index_range);
    SS_TEST_EXIT();
}
