/* Initial blend weights of approaches A1, A2, A4 at level K_w, A1's linear
 * interpolation refinement, and A3's separation test (the paper's section 3
 * and, for A1 and A2, Alexa & Boubekeur's "Subdivision shading", 2008). */
#include "shade_internal.h"

#include <string.h>

static int is_ev(const ss_topology *t, uint32_t v)
{
    return (t->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0;
}

void ss_shade_init_weights(const ss_topology *t, ss_approach a, double *w)
{
    for (uint32_t v = 0; v < t->num_vertices; v++) w[v] = is_ev(t, v) ? 1.0 : 0.0;
    if (a != SS_APPROACH_A4) return;
    /* A4: also 1 at every vertex of every face around an EV (its one ring
     * of faces N_1), so b = 1 with a vanishing gradient on a whole
     * neighbourhood of the EP. */
    for (uint32_t f = 0; f < t->num_faces; f++) {
        uint32_t b = t->face_start[f], e = t->face_start[f + 1], any = 0;
        for (uint32_t i = b; i < e && !any; i++) any = is_ev(t, t->face_verts[i]);
        if (!any) continue;
        for (uint32_t i = b; i < e; i++) w[t->face_verts[i]] = 1.0;
    }
}

void ss_shade_refine_linear(const ss_topology *parent, ss_scheme scheme, const double *src,
                            double *dst, uint32_t child_count)
{
    uint32_t nv = parent->num_vertices, nf = parent->num_faces, ne = parent->num_edges;
    /* Vertex points keep their parent's weight. */
    memcpy(dst, src, (size_t)nv * sizeof *dst);
    uint32_t next = nv;
    if (scheme == SS_SCHEME_CATMARK) {
        /* Face points: mean of the face's corners (bilinear centre). */
        for (uint32_t f = 0; f < nf && next < child_count; f++, next++) {
            uint32_t b = parent->face_start[f], e = parent->face_start[f + 1];
            double sum = 0.0;
            for (uint32_t i = b; i < e; i++) sum += src[parent->face_verts[i]];
            dst[next] = sum / (double)(e - b);
        }
    }
    /* Edge points: mean of the two ends (linear along the edge). */
    for (uint32_t e = 0; e < ne && next < child_count; e++, next++)
        dst[next] = 0.5 * (src[parent->edge_verts[2 * e]] + src[parent->edge_verts[2 * e + 1]]);
    /* child_count always equals the ranges above for a refiner's levels;
     * anything else is left zero rather than read out of range. */
    for (; next < child_count; next++) dst[next] = 0.0;
}

int ss_shade_find_shared_face(const ss_topology *t, const uint8_t *ev, uint32_t *face, uint32_t *v0, uint32_t *v1)
{
    for (uint32_t f = 0; f < t->num_faces; f++) {
        uint32_t b = t->face_start[f], e = t->face_start[f + 1], first = SS_NONE;
        for (uint32_t i = b; i < e; i++) {
            uint32_t v = t->face_verts[i];
            if (ev ? !ev[v] : !is_ev(t, v)) continue;
            if (first == SS_NONE) {
                first = v;
                continue;
            }
            *face = f, *v0 = first, *v1 = v;
            return 1;
        }
    }
    return 0;
}
