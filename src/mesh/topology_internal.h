/* src/mesh/topology_internal.h - building topology straight from face
 * arrays (used by refinement, which makes each child level's faces). */
#ifndef SS_TOPOLOGY_INTERNAL_H
#define SS_TOPOLOGY_INTERNAL_H
#include "subshade/mesh.h"

/* Like ss_topology_build, but takes ownership of face_start (nf + 1) and
 * face_verts (face_start[nf]) - they are freed on failure too - and
 * builds over up to `threads` threads (the same arrays and messages for
 * any count). */
ss_result ss_topology_build_arrays(ss_topology *t, uint32_t nv, uint32_t nf, uint32_t *face_start,
                                   uint32_t *face_verts, int threads, ss_error *err);

/* ss_topology_build over up to `threads` threads (the same arrays and
 * messages for any count). */
ss_result ss_topology_build_mt(ss_topology *t, const ss_mesh *m, int threads, ss_error *err);

/* ss_topology_mark_extraordinary split over up to `threads` threads (the
 * same flags for any count). */
void ss_topology_mark_extraordinary_mt(ss_topology *t, ss_scheme scheme, int threads);

/* The largest valence among t's vertices (0 when it has none), split over
 * up to `threads` threads.  t needs its rings (vert_start). */
uint32_t ss_topology_max_valence(const ss_topology *t, int threads);
#endif
