/* What the scheme's vertex rules need to know of vertex v of a level: its
 * valence, faces, boundary and whether it is a boundary corner kept sharp
 * (the ss_hood of rules/rules.h, read off the topology). */
#ifndef SS_REFINE_VERTEX_HOOD_H
#define SS_REFINE_VERTEX_HOOD_H

#include "subshade/mesh.h"
#include "rules/rules.h"

static inline ss_hood ss_vertex_hood(const ss_topology *t, uint32_t v, ss_boundary boundary)
{
    ss_hood h;
    uint8_t fl = t->vert_flags[v];
    h.num_edges = (int)ss_valence(t, v);
    h.boundary = (fl & SS_VFLAG_BOUNDARY) != 0;
    h.num_faces = h.boundary ? h.num_edges - 1 : h.num_edges;
    h.sharp_corner = boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER);
    return h;
}

#endif
