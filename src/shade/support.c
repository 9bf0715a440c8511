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
 * ranges) let D(c) be the largest and m(c) the least d over e's vertices.
 * Two facts about one step of refinement, both schemes, interior, boundary
 * and corner rules alike:
 *   (a) every refinement row of a child of e reads only vertices of the
 *       faces that contain e, and each of those shares a face with every
 *       vertex of e;
 *   (b) the children in one level-L face are born on elements of one level
 *       L-1 face F that share a vertex pairwise: a Catmull-Clark corner quad
 *       (v_k, E(e_k), F(f), E(e_k-1)) and a Loop corner triangle are born on
 *       corner k, the edges at k and F; the Loop centre triangle on F's
 *       three edges.
 * Then:
 *   - a child whose weight is non-zero has D <= 1 (by (a): a seed shares a
 *     face with each vertex of e);
 *   - the level-L limit position mask of c reads c and children c' that
 *     share a level-L face with it.  If one of them has a non-zero weight,
 *     a seed shares a face with every vertex of e(c'), among them one of
 *     e(c) (by (b)): b(c) != 0 needs m(c) <= 1;
 *   - every vertex of such a c' lies in F with a vertex of e(c) whose d is
 *     at most 1: the limits at the children with m <= 1 read only rows with
 *     D <= 2.
 * So rows are computed where D <= 2 and limits where m <= 1, and d is only
 * needed up to 2.
 *
 * d is found by two rounds that expand the previous round's frontier
 * (the vertices with d = r - 1, found by a scan of d eight bytes at a time),
 * then the children of the vertices reached are marked, each edge and face
 * by one owner, its first vertex: the work follows the support, not the
 * level.
 *
 * When a quarter or more of level L-1's vertices are seeds the support
 * covers most of level L and is not worth finding: the caller computes
 * everywhere (same results, b = 0 exactly outside). */
#include "shade_internal.h"
#include "core/alloc.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

enum { FAR = 3 }; /* d is capped here: only d <= 2 matters */
/* the support is found only when fewer than one vertex in this many of
 * level L-1 is a seed */
#define SUPPORT_SEEDS 4

/* The search's state, shared by the passes over the parent's vertices. */
typedef struct support {
    const ss_topology *t; /* the parent level */
    const double *bundle;
    size_t width;
    const int *slots;
    int nslots;
    uint8_t *vd;         /* d per parent vertex */
    const uint8_t *prev; /* during a round: d before it (vd is written) */
    uint8_t round;
    int cc;              /* Catmull-Clark: face children too */
    uint8_t *need;       /* child_count bytes, or NULL (dense) */
    uint32_t seeds;      /* parent vertices with a weight (summed under an atomic) */
} support;

static void seed_range(void *vctx, uint32_t begin, uint32_t end)
{
    support *c = vctx;
    uint32_t seeds = 0;
    for (uint32_t v = begin; v < end; v++) {
        const double *b = c->bundle + c->width * (size_t)v;
        uint8_t d = FAR;
        for (int k = 0; k < c->nslots; k++)
            if (b[c->slots[k]] != 0.0) d = 0;
        c->vd[v] = d;
        seeds += d == 0;
    }
    __atomic_fetch_add(&c->seeds, seeds, __ATOMIC_RELAXED);
}

/* The marks of a child with D <= 2 (its row is read) and m = lo. */
static uint8_t need_of(uint8_t lo)
{
    return (uint8_t)(SS_SHADE_NEED_ROW | (lo <= 1 ? SS_SHADE_NEED_LIMIT : 0));
}

/* Eight d values at once: whether any is below n (n <= 128; the classic
 * "has less" test on a 64-bit word). */
#define ONES 0x0101010101010101ull
#define HIGHS 0x8080808080808080ull
static int word_has_less(const uint8_t *p, uint8_t n)
{
    uint64_t x;
    memcpy(&x, p, 8);
    return ((x - ONES * n) & ~x & HIGHS) != 0;
}

static int word_has(const uint8_t *p, uint8_t value)
{
    uint64_t x;
    memcpy(&x, p, 8);
    x ^= ONES * value;
    return ((x - ONES) & ~x & HIGHS) != 0;
}

/* Round r: every vertex of a face around a frontier vertex (prev = r - 1)
 * that is not reached yet (prev = FAR) gets d = r in vd.  Threads may
 * write the same byte; they write the same value.  On a triangle level the
 * vertices sharing a face with v are the ends of v's edges (one edge row
 * each instead of a face's corners twice over). */
static void expand_range(void *vctx, uint32_t begin, uint32_t end)
{
    support *c = vctx;
    const ss_topology *t = c->t;
    const uint8_t r = c->round, front = (uint8_t)(r - 1);
    for (uint32_t v = begin; v < end; v++) {
        if ((v & 7) == 0 && end - v >= 8 && !word_has(c->prev + v, front)) {
            v += 7;
            continue;
        }
        if (c->prev[v] != front) continue;
        if (t->all_triangles) {
            for (uint32_t j = t->vert_start[v]; j < t->vert_start[v + 1]; j++) {
                const uint32_t *ev = t->edge_verts + 2 * (size_t)t->vert_edges[j];
                uint32_t w = ev[0] ^ ev[1] ^ v;
                if (c->prev[w] == FAR) __atomic_store_n(&c->vd[w], r, __ATOMIC_RELAXED);
            }
            continue;
        }
        for (uint32_t j = t->vert_start[v]; j < t->vert_start[v + 1]; j++) {
            uint32_t f = t->vert_faces[j];
            if (f == SS_NONE) continue;
            uint32_t k0 = t->all_quads ? 4 * f : t->face_start[f], k1 = t->all_quads ? k0 + 4 : t->face_start[f + 1];
            for (uint32_t k = k0; k < k1; k++)
                if (c->prev[t->face_verts[k]] == FAR) __atomic_store_n(&c->vd[t->face_verts[k]], r, __ATOMIC_RELAXED);
        }
    }
}

/* The children of the elements whose vertices all have d <= 2, found
 * from each such vertex: its own child, and the edges and (Catmull-Clark)
 * faces it is the first vertex of. */
static void mark_range(void *vctx, uint32_t begin, uint32_t end)
{
    support *c = vctx;
    const ss_topology *t = c->t;
    const uint8_t *vd = c->vd;
    const uint32_t V = t->num_vertices, edge0 = V + (c->cc ? t->num_faces : 0);
    for (uint32_t v = begin; v < end; v++) {
        if ((v & 7) == 0 && end - v >= 8 && !word_has_less(vd + v, FAR)) {
            v += 7;
            continue;
        }
        if (vd[v] >= FAR) continue;
        c->need[v] = need_of(vd[v]);
        for (uint32_t j = t->vert_start[v]; j < t->vert_start[v + 1]; j++) {
            uint32_t e = t->vert_edges[j];
            const uint32_t *ev = t->edge_verts + 2 * (size_t)e;
            if (ev[0] == v) {
                uint8_t a = vd[ev[0]], b = vd[ev[1]], hi = a > b ? a : b, lo = a < b ? a : b;
                if (hi < FAR) c->need[edge0 + e] = need_of(lo);
            }
            uint32_t f = c->cc ? t->vert_faces[j] : SS_NONE;
            if (f == SS_NONE || t->face_verts[t->face_start[f]] != v) continue;
            uint8_t hi = 0, lo = FAR;
            for (uint32_t k = t->face_start[f]; k < t->face_start[f + 1]; k++) {
                uint8_t d = vd[t->face_verts[k]];
                hi = d > hi ? d : hi, lo = d < lo ? d : lo;
            }
            if (hi < FAR) c->need[V + f] = need_of(lo);
        }
    }
}

static void clear_range(void *vctx, uint32_t begin, uint32_t end)
{
    support *c = vctx;
    memset(c->need + begin, 0, end - begin);
}

ss_result ss_shade_support_need(const ss_topology *parent, ss_scheme scheme, const double *bundle, size_t width,
                                const int *slots, int nslots, uint32_t child_count, uint8_t **need, int threads)
{
    uint32_t V = parent->num_vertices;
    uint32_t expect = V + parent->num_edges + (scheme == SS_SCHEME_CATMARK ? parent->num_faces : 0);
    assert(child_count == expect && parent->vert_start);
    (void)expect;
    support c = { parent, bundle, width, slots, nslots, NULL, NULL, 0, scheme == SS_SCHEME_CATMARK, NULL, 0 };
    *need = NULL;
    uint8_t *aux = NULL;
    if (!(c.vd = malloc(V ? V : 1))) goto fail;
    ss_parallel_for(V, threads, 16384, seed_range, &c);
    if ((uint64_t)c.seeds * SUPPORT_SEEDS >= V) { /* most of the level: not worth it */
        free(c.vd);
        return SS_OK;
    }
    c.need = ss_alloc_array(child_count ? child_count : 1, 1);
    if (!c.need || !(aux = malloc(V ? V : 1))) goto fail;
    c.prev = aux;
    for (uint8_t r = 1; r < FAR; r++) {
        memcpy(aux, c.vd, V);
        c.round = r;
        ss_parallel_for(V, threads, 16384, expand_range, &c);
    }
    c.prev = NULL;
    free(aux);
    ss_parallel_for(child_count, threads, 65536, clear_range, &c);
    ss_parallel_for(V, threads, 16384, mark_range, &c);
    free(c.vd);
    *need = c.need;
    return SS_OK;
fail:
    free(c.need);
    free(c.vd);
    free(aux);
    return SS_ERR_NOMEM;
}
