/* src/mesh/validate_internal.h - the half-edge list ss_mesh_validate sorts,
 * shared with the non-manifold split (nonmanifold.c). */
#ifndef SS_VALIDATE_INTERNAL_H
#define SS_VALIDATE_INTERNAL_H
#include "subshade/mesh.h"

#include <stddef.h>
#include <stdint.h>

typedef struct ss_vhalf {
    uint64_t key;     /* (min vertex << 32) | max vertex */
    uint32_t corner;  /* the corner the half-edge starts at */
    uint32_t face;
} ss_vhalf;

/* The corner after c in face f (wrapping). */
static inline uint32_t ss_vnext(const ss_mesh *m, uint32_t f, uint32_t c)
{
    return c + 1 < m->face_start[f + 1] ? c + 1 : m->face_start[f];
}

/* The corner before c in face f (wrapping). */
static inline uint32_t ss_vprev(const ss_mesh *m, uint32_t f, uint32_t c)
{
    return c > m->face_start[f] ? c - 1 : m->face_start[f + 1] - 1;
}

/* Union-find over corners: the root of x (paths halved) and the union of a
 * and b (the smaller root wins, so every root is its set's first corner). */
uint32_t ss_vfind(uint32_t *parent, uint32_t x);
void     ss_vunite(uint32_t *parent, uint32_t a, uint32_t b);

/* Split m's non-manifold edges and vertices into manifold fans as
 * ss_validate_options.split_nonmanifold describes (mesh.h).  h: the nc
 * half-edges sorted by (key, corner), orientation already consistent
 * across every edge with two faces.  *split receives 1 when m changed. */
ss_result ss_mesh_split_fans(ss_mesh *m, const ss_vhalf *h, size_t nc, int *split, ss_warnings *w,
                             ss_error *err);
#endif
