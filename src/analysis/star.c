/* star.c - the star mesh around one extraordinary vertex: n sectors of a
 * regular grid glued around a centre of valence n.  Its two-ring is the
 * neighbourhood whose local subdivision matrix eigen.c assembles; the extra
 * rings keep the two-ring's children away from the boundary. */
#include "subshade/analysis.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SS_STAR_MAX_RINGS 16u

uint32_t ss_eigen_slots(ss_scheme scheme) { return scheme == SS_SCHEME_LOOP ? 3u : 6u; }

uint32_t ss_eigen_size(ss_scheme scheme, uint32_t valence)
{
    return ss_eigen_slots(scheme) * valence + 1u;
}

/* Grid point (i, j) of sector k -> vertex index.  Sector k owns the points
 * with i >= 1; its column i = 0 is sector k+1's row j = 0; (0,0) is the
 * centre.  Catmull-Clark sectors are (R+1) x R blocks (i = 1..R, j = 0..R);
 * Loop sectors are triangles i >= 1, j >= 0, i + j <= R. */
typedef struct star {
    ss_scheme scheme;
    uint32_t n, R, per_sector;
    uint32_t *tri_row; /* Loop: offset of row i (i = 1..R) inside a sector */
} star;

static uint32_t star_vid(const star *s, uint32_t k, uint32_t i, uint32_t j)
{
    k %= s->n;
    if (i == 0 && j == 0) return 0;
    if (i == 0) return star_vid(s, k + 1, j, 0);
    uint32_t base = 1 + k * s->per_sector;
    if (s->scheme == SS_SCHEME_CATMARK) return base + (i - 1) * (s->R + 1) + j;
    return base + s->tri_row[i] + j;
}

ss_result ss_eigen_star_mesh(ss_mesh *m, ss_scheme scheme, uint32_t valence, uint32_t rings,
                             uint32_t *slot_vertex, ss_error *err)
{
    if (rings == 0) rings = 4;
    if (valence < 3)
        return ss_error_set(err, SS_ERR_ARG, "star mesh: valence %u is below 3", valence);
    if (valence > SS_EIGEN_MAX_VALENCE)
        return ss_error_set(err, SS_ERR_LIMIT, "star mesh: valence %u exceeds the limit %u",
                            valence, SS_EIGEN_MAX_VALENCE);
    if (rings < 3 || rings > SS_STAR_MAX_RINGS)
        return ss_error_set(err, SS_ERR_ARG, "star mesh: %u rings (allowed 3..%u)", rings,
                            SS_STAR_MAX_RINGS);
    if (scheme != SS_SCHEME_CATMARK && scheme != SS_SCHEME_LOOP)
        return ss_error_set(err, SS_ERR_ARG, "star mesh: unknown scheme %d", (int)scheme);

    star s = { scheme, valence, rings, 0, NULL };
    uint32_t tri_row[SS_STAR_MAX_RINGS + 2];
    uint32_t faces_per_sector, corners;
    if (scheme == SS_SCHEME_CATMARK) {
        s.per_sector = rings * (rings + 1);
        faces_per_sector = rings * rings;
        corners = 4;
    } else {
        uint32_t off = 0;
        for (uint32_t i = 1; i <= rings; i++) { tri_row[i] = off; off += rings - i + 1; }
        s.per_sector = off;
        s.tri_row = tri_row;
        faces_per_sector = rings * rings;
        corners = 3;
    }
    /* valence <= 1000 and rings <= 16: every count below fits easily in 32 bits. */
    uint32_t nv = 1 + valence * s.per_sector;
    uint32_t nf = valence * faces_per_sector;
    ss_result r = ss_mesh_alloc(m, nv, nf, nf * corners, err);
    if (r != SS_OK) return r;

    const double two_pi = 6.283185307179586476925286766559;
    m->positions[0] = m->positions[1] = m->positions[2] = 0.0;
    for (uint32_t k = 0; k < valence; k++) {
        double a0 = two_pi * k / valence, a1 = two_pi * (k + 1) / valence;
        double e0x = cos(a0), e0y = sin(a0), e1x = cos(a1), e1y = sin(a1);
        for (uint32_t i = 1; i <= rings; i++) {
            uint32_t jmax = scheme == SS_SCHEME_CATMARK ? rings : rings - i;
            for (uint32_t j = 0; j <= jmax; j++) {
                uint32_t v = star_vid(&s, k, i, j);
                m->positions[3 * v + 0] = i * e0x + j * e1x;
                m->positions[3 * v + 1] = i * e0y + j * e1y;
                m->positions[3 * v + 2] = 0.0;
            }
        }
    }

    uint32_t f = 0, c = 0;
    for (uint32_t k = 0; k < valence; k++) {
        if (scheme == SS_SCHEME_CATMARK) {
            /* face (i, j) of sector k: index k*R*R + i*R + j, counter-clockwise */
            for (uint32_t i = 0; i < rings; i++)
                for (uint32_t j = 0; j < rings; j++) {
                    m->face_start[f++] = c;
                    m->face_verts[c++] = star_vid(&s, k, i, j);
                    m->face_verts[c++] = star_vid(&s, k, i + 1, j);
                    m->face_verts[c++] = star_vid(&s, k, i + 1, j + 1);
                    m->face_verts[c++] = star_vid(&s, k, i, j + 1);
                }
        } else {
            for (uint32_t i = 0; i < rings; i++)
                for (uint32_t j = 0; i + j < rings; j++) {
                    m->face_start[f++] = c;
                    m->face_verts[c++] = star_vid(&s, k, i, j);
                    m->face_verts[c++] = star_vid(&s, k, i + 1, j);
                    m->face_verts[c++] = star_vid(&s, k, i, j + 1);
                    if (i + j + 2 <= rings) {
                        m->face_start[f++] = c;
                        m->face_verts[c++] = star_vid(&s, k, i + 1, j);
                        m->face_verts[c++] = star_vid(&s, k, i + 1, j + 1);
                        m->face_verts[c++] = star_vid(&s, k, i, j + 1);
                    }
                }
        }
    }
    m->face_start[f] = c;

    if (slot_vertex) {
        static const uint8_t cc_slots[6][2] = { {1, 0}, {1, 1}, {2, 0}, {2, 1}, {2, 2}, {1, 2} };
        static const uint8_t loop_slots[3][2] = { {1, 0}, {2, 0}, {1, 1} };
        uint32_t ns = ss_eigen_slots(scheme);
        slot_vertex[0] = 0;
        for (uint32_t k = 0; k < valence; k++)
            for (uint32_t q = 0; q < ns; q++) {
                const uint8_t *ij = scheme == SS_SCHEME_CATMARK ? cc_slots[q] : loop_slots[q];
                slot_vertex[1 + k * ns + q] = star_vid(&s, k, ij[0], ij[1]);
            }
    }

    r = ss_mesh_validate(m, NULL, NULL, err);
    if (r != SS_OK) ss_mesh_free(m);
    return r;
}
