/* Where the last level needs n_S: the support of the blend weights.
 *
 * Outside the support of b the blend is n_B = n_L bit for bit (blend.c
 * never reads n_S where b^p = 0), so when the caller does not ask for n_S
 * itself the pipeline carries the normal bundle into level L, and takes its
 * limit, only where that can reach a non-zero weight.  The sets are derived
 * from the level L-1 bundle (computed in full) and the L-1 topology, with a
 * margin that is proved sufficient below; every vertex left out gets
 * b = 0 exactly, as the full computation gives it there (0 * w summed).
 *
 * d(v) at level L-1: 0 where a weight of the bundle is non-zero, else
 * 1 + the least d over the vertices of v's faces (so "d <= k" is the
 * k-fold face dilation).  For a child vertex c of level L born on element e
 * of level L-1 (a vertex, an edge, a Catmull-Clark face: refine.h's child
 * ranges) let D(c) = the largest d over e's vertices.  Then:
 *   - every refinement row of a child of e reads only vertices of the faces
 *     around e (Catmull-Clark and Loop, interior, boundary and corner rules
 *     alike), so a child whose weight is non-zero has D <= 1;
 *   - the level-L limit position mask of c reads c and vertices sharing a
 *     level-L face with it, and a level-L face lies inside one face of level
 *     L-1 holding both children's elements: b(c) != 0 needs D(c) <= 2;
 *   - the same step again: the limit at every c with D(c) <= 2 reads only
 *     children with D <= 3.
 * So rows are computed where D <= 3 and limits where D <= 2. */
#include "shade_internal.h"
#include "core/alloc.h"

#include <assert.h>
#include <stdlib.h>

enum { FAR = 4 }; /* d is capped here: only d <= 3 matters */

typedef struct support_ctx {
    const ss_topology *t;
    const double *bundle;
    size_t width;
    const int *slots;
    int nslots;
    uint8_t *vd, *fd;
    int cc;
    uint8_t *need;
    uint32_t rows; /* rows with SS_SHADE_NEED_ROW (summed under the atomic) */
} support_ctx;

static void seed_range(void *vctx, uint32_t begin, uint32_t end)
{
    support_ctx *c = vctx;
    for (uint32_t v = begin; v < end; v++) {
        const double *b = c->bundle + c->width * (size_t)v;
        uint8_t d = FAR;
        for (int k = 0; k < c->nslots; k++)
            if (b[c->slots[k]] != 0.0) d = 0;
        c->vd[v] = d;
    }
}

static void face_range(void *vctx, uint32_t begin, uint32_t end)
{
    support_ctx *c = vctx;
    const ss_topology *t = c->t;
    for (uint32_t f = begin; f < end; f++) {
        uint8_t m = FAR;
        for (uint32_t i = t->face_start[f]; i < t->face_start[f + 1]; i++)
            if (c->vd[t->face_verts[i]] < m) m = c->vd[t->face_verts[i]];
        c->fd[f] = m;
    }
}

static void vertex_range(void *vctx, uint32_t begin, uint32_t end)
{
    support_ctx *c = vctx;
    const ss_topology *t = c->t;
    for (uint32_t v = begin; v < end; v++) {
        uint8_t d = c->vd[v];
        for (uint32_t i = t->vert_start[v]; i < t->vert_start[v + 1]; i++) {
            uint32_t f = t->vert_faces[i];
            if (f != SS_NONE && c->fd[f] + 1 < d) d = (uint8_t)(c->fd[f] + 1);
        }
        c->vd[v] = d;
    }
}

static uint8_t need_of(uint8_t D)
{
    return (uint8_t)((D <= 3 ? SS_SHADE_NEED_ROW : 0) | (D <= 2 ? SS_SHADE_NEED_LIMIT : 0));
}

static void need_range(void *vctx, uint32_t begin, uint32_t end)
{
    support_ctx *c = vctx;
    const ss_topology *t = c->t;
    uint32_t V = t->num_vertices, F = c->cc ? t->num_faces : 0, rows = 0;
    for (uint32_t r = begin; r < end; r++) {
        uint8_t D;
        if (r < V) {
            D = c->vd[r];
        } else if (r < V + F) {
            uint32_t f = r - V;
            D = 0;
            for (uint32_t i = t->face_start[f]; i < t->face_start[f + 1]; i++)
                if (c->vd[t->face_verts[i]] > D) D = c->vd[t->face_verts[i]];
        } else {
            const uint32_t *ev = t->edge_verts + 2 * (size_t)(r - V - F);
            D = c->vd[ev[0]] > c->vd[ev[1]] ? c->vd[ev[0]] : c->vd[ev[1]];
        }
        c->need[r] = need_of(D);
        rows += D <= 3;
    }
    __atomic_fetch_add(&c->rows, rows, __ATOMIC_RELAXED);
}

uint8_t *ss_shade_support_need(const ss_topology *parent, ss_scheme scheme, const double *bundle, size_t width,
                               const int *slots, int nslots, uint32_t child_count, uint32_t *rows, int threads)
{
    uint32_t V = parent->num_vertices, F = parent->num_faces;
    uint32_t expect = V + parent->num_edges + (scheme == SS_SCHEME_CATMARK ? F : 0);
    assert(child_count == expect && parent->vert_start);
    (void)expect;
    uint8_t *need = ss_alloc_array(child_count ? child_count : 1, 1);
    uint8_t *vd = malloc(V ? V : 1), *fd = malloc(F ? F : 1);
    if (!need || !vd || !fd) {
        free(need);
        free(vd);
        free(fd);
        return NULL;
    }
    support_ctx c = { parent, bundle, width, slots, nslots, vd, fd, scheme == SS_SCHEME_CATMARK, need, 0 };
    ss_parallel_for(V, threads, 16384, seed_range, &c);
    for (int k = 1; k <= 3; k++) {
        ss_parallel_for(F, threads, 16384, face_range, &c);
        ss_parallel_for(V, threads, 16384, vertex_range, &c);
    }
    ss_parallel_for(child_count, threads, 16384, need_range, &c);
    free(vd);
    free(fd);
    *rows = c.rows;
    return need;
}
