/* src/mesh/topology_internal.h - building topology straight from face
 * arrays (used by refinement, which makes each child level's faces). */
#ifndef SS_TOPOLOGY_INTERNAL_H
#define SS_TOPOLOGY_INTERNAL_H
#include "subshade/mesh.h"

/* Like ss_topology_build, but takes ownership of face_start (nf + 1) and
 * face_verts (face_start[nf]) - they are freed on failure too. */
ss_result ss_topology_build_arrays(ss_topology *t, uint32_t nv, uint32_t nf, uint32_t *face_start,
                                   uint32_t *face_verts, ss_error *err);
#endif
