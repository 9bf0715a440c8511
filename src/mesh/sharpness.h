/* src/mesh/sharpness.h - where a mesh's sharpness would change the surface. */
#ifndef SS_MESH_SHARPNESS_H
#define SS_MESH_SHARPNESS_H
#include "subshade/mesh.h"

/* SS_ERR_UNSUPPORTED naming the first edge or vertex of m (t its level-0
 * topology) whose tagged sharpness changes the surface under `boundary`
 * (tags on boundary edges, and on corners kept sharp by SS_BOUNDARY_CORNER,
 * change nothing): the refinement rules do not apply sharpness yet, and a
 * smooth surface in its place would be silently wrong.  SS_OK otherwise. */
ss_result ss_sharpness_unsupported(const ss_topology *t, const ss_mesh *m, ss_boundary boundary, ss_error *err);
#endif
