/* src/rules/sector.h - rules of one sector: the faces of a vertex between two
 * edges still sharp at a level, which the shading treats apart (one normal
 * and one blend weight on each side of a crease).  Computed from the
 * sector's own neighbourhood, as the rest of src/rules/.
 *
 * A sector is a span of the vertex's ring: ring edges 0 .. n (its two
 * bounding sharp edges first and last) and faces 0 .. n-1 between them, in
 * the ring's counter-clockwise order (rules.h). */
#ifndef SS_RULES_SECTOR_H
#define SS_RULES_SECTOR_H

#include "rules.h"
#include "subshade/mesh.h"

/* The one-sided limit position and tangent masks of a sector of n faces
 * (cc: Catmull-Clark, else Loop) over the span's layout (mask edge i: span
 * edge i, face i: span face i).  crease: the sector seen as a boundary
 * vertex's neighbourhood, so its masks are OpenSubdiv's crease masks taken
 * from this side (position 2/3 v + 1/6 the two sharp ends, the same on
 * every side; tangent u along the crease, v across the sector's own faces).
 * corner: the vertex stays, tangent u along span edge 0, v along span edge
 * n (the two sharp edges that bound it, as a corner's crease curves leave
 * the vertex).  m: room for n + 1 edges and n faces each. */
void ss_sector_limit_masks(int cc, int corner, int n, ss_mask *pos, ss_mask *tu, ss_mask *tv);

/* Which rule counts a sharp vertex's sector as extraordinary for the blend
 * weights (ss_shade_options.sharp_weights; see shade.h for the maths). */
typedef enum ss_sector_ev_rule {
    SS_SECTOR_EV_THEORY = 0,   /* Theorem 1 per sector: regular only where the sector's
                                  subdivision matrix has the regular spectrum 1, 1/2, 1/2, 1/4 */
    SS_SECTOR_EV_REGULAR = 1,  /* ssss "sharp is regular": the interior valence rule */
    SS_SECTOR_EV_BOUNDARY = 2, /* ssss "sharp is boundary": the boundary valence rule on the
                                  whole vertex's valence */
    SS_SECTOR_EV_ZERO = 3      /* ssss "sharp is 0": never, and no weight at all there */
} ss_sector_ev_rule;

/* Whether a sector of `faces` faces at a vertex of `valence` edges whose rule
 * (at the last level) is `rule` is extraordinary for the blend.  smooth_ev:
 * the valence rule's verdict for the vertex (ss_topology_mark_extraordinary),
 * which smooth vertices keep. */
int ss_sector_is_extraordinary(int cc, ss_sector_ev_rule how, ss_vertex_rule rule, int faces, int valence,
                               int smooth_ev);

#endif
