/* Limit evaluation at a refiner's last level (see subshade/limit.h).
 *
 * When the last level holds faces only (faces_only_last_level), each of its
 * vertices' one-ring is read off the parent level instead: refinement
 * creates every child ring from the parent's corners and rings
 * (child_topology.c), so the ring a full child level would store is known
 * without storing it.  The rows built here list exactly the entries
 * ss_limit_gather reads from a full child level, in the same order, so the
 * results are bit-identical to the evaluation on that full level.
 *
 * Layout of a row (limit_masks.h): the vertex, the far ends of its ring
 * edges, then (Catmull-Clark) the vertex opposite it in each ring quad.
 * Child numbering (refine.h): vertex points [0, V), Catmull-Clark face
 * points [V, V + F), edge points after them. */
#include "subshade/limit.h"
#include "core/alloc.h"
#include "core/compiler.h"
#include "core/parallel.h"
#include "limit/limit_eval.h"
#include "limit/limit_masks.h"
#include "mesh/sharpness.h"
#include "mesh/topology_internal.h"
#include "refine/child_topology.h"
#include "refine/stencil_gen.h"
#include "refine/stencils_internal.h"

#include <assert.h>
#include <stdlib.h>

typedef struct parent_job {
    const ss_topology *t;  /* parent level */
    const uint32_t *ec;    /* its edge corners (ss_edge_corners) */
    const uint8_t *flags;  /* child vertex flags */
    const ss_limit_masks *lm;
    const ss_limit_desc *d; /* points in, outputs (ss_limit_eval) */
    uint32_t degenerate;
    int failed;
} parent_job;

/* The full layout of child vertex cv of a Catmull-Clark refinement of t in
 * lay; returns its valence.  On an all-quad parent (every level after the
 * first) the corner and face helpers load neither face_start nor
 * edge_faces. */
static uint32_t catmark_layout(const parent_job *j, uint32_t cv, uint32_t *lay)
{
    const ss_topology *t = j->t;
    uint32_t V = t->num_vertices, F = t->num_faces, ev0 = V + F;
    lay[0] = cv;
    if (cv < V) { /* vertex point: edge points of its edges, face points of its faces */
        uint32_t rs = t->vert_start[cv], k = ss_valence(t, cv), nf = 0;
        for (uint32_t i = 0; i < k; i++) {
            lay[1 + i] = ev0 + t->vert_edges[rs + i];
            if (t->vert_faces[rs + i] != SS_NONE) lay[1 + k + nf++] = V + t->vert_faces[rs + i];
        }
        return k;
    }
    if (cv < ev0) { /* face point: edge points of the previous corners' edges, the corners */
        uint32_t f = cv - V, fs = t->all_quads ? 4 * f : t->face_start[f];
        uint32_t n = t->all_quads ? 4 : t->face_start[f + 1] - fs;
        for (uint32_t i = 0; i < n; i++) {
            uint32_t c = fs + i;
            lay[1 + i] = ev0 + t->face_edges[ss_corner_prev(t, f, c)];
            lay[1 + n + i] = t->face_verts[c];
        }
        return n;
    }
    uint32_t e = cv - ev0, c0 = j->ec[2 * e], c1 = j->ec[2 * e + 1];
    if (c0 != SS_NONE && c1 != SS_NONE) { /* interior edge point */
        uint32_t f0 = ss_edge_side_face(t, e, 0, c0), f1 = ss_edge_side_face(t, e, 1, c1);
        uint32_t r = ss_edge_point_ring_flipped(t, e, f0, f1) ? 2 : 0;
        lay[1 + r] = V + f0, lay[2 + r] = t->edge_verts[2 * e], lay[3 - r] = V + f1, lay[4 - r] = t->edge_verts[2 * e + 1];
        lay[5 + r] = ev0 + t->face_edges[ss_corner_prev(t, f0, c0)];
        lay[6 + r] = ev0 + t->face_edges[ss_corner_next(t, f1, c1)];
        lay[7 - r] = ev0 + t->face_edges[ss_corner_prev(t, f1, c1)];
        lay[8 - r] = ev0 + t->face_edges[ss_corner_next(t, f0, c0)];
        return 4;
    }
    uint32_t s = c0 != SS_NONE ? 0 : 1, c = s ? c1 : c0, f = ss_edge_side_face(t, e, s, c);
    lay[1] = t->edge_verts[2 * e + 1 - s], lay[2] = V + f, lay[3] = t->edge_verts[2 * e + s];
    lay[4] = ev0 + t->face_edges[ss_corner_next(t, f, c)];
    lay[5] = ev0 + t->face_edges[ss_corner_prev(t, f, c)];
    return 3;
}

/* The same for Loop (no diagonals; Loop levels are all triangles). */
static uint32_t loop_layout(const parent_job *j, uint32_t cv, uint32_t *lay)
{
    const ss_topology *t = j->t;
    uint32_t V = t->num_vertices;
    lay[0] = cv;
    if (cv < V) {
        uint32_t rs = t->vert_start[cv], k = ss_valence(t, cv);
        for (uint32_t i = 0; i < k; i++) lay[1 + i] = V + t->vert_edges[rs + i];
        return k;
    }
    uint32_t e = cv - V, c0 = j->ec[2 * e], c1 = j->ec[2 * e + 1];
    const uint32_t *fe = t->face_edges;
    if (c0 != SS_NONE && c1 != SS_NONE) {
        uint32_t f0 = ss_edge_side_face(t, e, 0, c0), f1 = ss_edge_side_face(t, e, 1, c1);
        uint32_t a = ss_edge_point_ring_flipped(t, e, f0, f1) ? 3 : 0, b = 3 - a;
        lay[1 + a] = V + fe[ss_corner_prev(t, f0, c0)], lay[2 + a] = t->edge_verts[2 * e];
        lay[3 + a] = V + fe[ss_corner_next(t, f1, c1)], lay[1 + b] = V + fe[ss_corner_prev(t, f1, c1)];
        lay[2 + b] = t->edge_verts[2 * e + 1], lay[3 + b] = V + fe[ss_corner_next(t, f0, c0)];
        return 6;
    }
    uint32_t s = c0 != SS_NONE ? 0 : 1, c = s ? c1 : c0, f = ss_edge_side_face(t, e, s, c);
    lay[1] = t->edge_verts[2 * e + 1 - s];
    lay[2] = V + fe[ss_corner_next(t, f, c)], lay[3] = V + fe[ss_corner_prev(t, f, c)];
    lay[4] = t->edge_verts[2 * e + s];
    return 4;
}

/* Which limit keys (ss_limit_key_of) the child level's vertex points and
 * face points hold, marked by a pass over the parent split over threads:
 * each marker stores the same 1, so the order does not matter. */
typedef struct keys_job {
    const ss_topology *t;
    const uint8_t *flags; /* child vertex flags (vertex points come first) */
    ss_boundary boundary;
    uint8_t *present;
} keys_job;

static void mark_key(uint8_t *present, uint32_t key)
{
    if (!__atomic_load_n(&present[key], __ATOMIC_RELAXED)) __atomic_store_n(&present[key], 1, __ATOMIC_RELAXED);
}

static void keys_of_vertices(void *ctx, uint32_t begin, uint32_t end)
{
    keys_job *j = ctx;
    for (uint32_t v = begin; v < end; v++)
        mark_key(j->present, ss_limit_key_of(ss_valence(j->t, v), j->flags[v], j->boundary));
}

static void keys_of_faces(void *ctx, uint32_t begin, uint32_t end)
{
    keys_job *j = ctx;
    for (uint32_t f = begin; f < end; f++)
        mark_key(j->present, ss_limit_key_of(j->t->face_start[f + 1] - j->t->face_start[f], 0, j->boundary));
}

/* The masks of every kind the child level can hold. */
static ss_result child_masks(ss_limit_masks *lm, const ss_topology *t, const uint8_t *flags, ss_scheme scheme,
                             ss_boundary boundary, int threads, ss_error *err)
{
    int cc = scheme == SS_SCHEME_CATMARK;
    uint32_t V = t->num_vertices, F = t->num_faces, maxk = cc ? 4 : 6;
    uint32_t kv = ss_topology_max_valence(t, threads);
    maxk = kv > maxk ? kv : maxk;
    if (cc)
        for (uint32_t f = 0; f < F; f++)
            if (t->face_start[f + 1] - t->face_start[f] > maxk) maxk = t->face_start[f + 1] - t->face_start[f];
    ss_result r = ss_limit_masks_init(lm, scheme, boundary, maxk, err);
    if (r != SS_OK) return r;
    size_t nkeys = 4 * (size_t)maxk + 4;
    uint8_t *present = calloc(nkeys, 1);
    if (!present) {
        ss_limit_masks_free(lm);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit masks");
    }
    keys_job j = { t, flags, boundary, present };
    ss_parallel_for(V, threads, 16384, keys_of_vertices, &j);
    if (cc) {
        if (t->all_quads) mark_key(present, ss_limit_key_of(4, 0, boundary));
        else ss_parallel_for(F, threads, 16384, keys_of_faces, &j);
    }
    /* a key is 4 valence + 2 boundary + corner (0: an unused vertex) */
    for (size_t key = 0; key < nkeys && r == SS_OK; key++) {
        if (!present[key]) continue;
        uint8_t fl = key == 0 ? SS_VFLAG_UNUSED
                              : (uint8_t)(((key & 2) ? SS_VFLAG_BOUNDARY : 0) | ((key & 1) ? SS_VFLAG_CORNER : 0));
        r = ss_limit_masks_add(lm, (uint32_t)(key / 4), fl, err);
    }
    free(present);
    if (r == SS_OK) r = ss_limit_masks_add(lm, cc ? 4 : 6, 0, err);                 /* interior edge points */
    if (r == SS_OK) r = ss_limit_masks_add(lm, cc ? 3 : 4, SS_VFLAG_BOUNDARY, err); /* boundary edge points */
    return r;
}

/* Table rows from the parent (ss_limit_stencils_build_refined). */
static uint32_t child_valence(const parent_job *j, uint32_t cv)
{
    const ss_topology *t = j->t;
    uint32_t V = t->num_vertices, F = j->lm->cc ? t->num_faces : 0;
    if (cv < V) return ss_valence(t, cv);
    if (cv < V + F) return t->face_start[cv - V + 1] - t->face_start[cv - V];
    uint32_t e = cv - V - F, interior = j->ec[2 * e] != SS_NONE && j->ec[2 * e + 1] != SS_NONE;
    return j->lm->cc ? (interior ? 4 : 3) : (interior ? 6 : 4);
}

static uint32_t parent_key(const void *ctx, uint32_t cv)
{
    const parent_job *j = ctx;
    if (j->lm->own_kind && j->lm->own_kind[cv] != SS_NONE) return j->lm->own_kind[cv];
    return ss_limit_key_of(child_valence(j, cv), j->flags[cv], j->lm->boundary);
}

/* ss_limit_sharp_src's callbacks for the child level read off the parent. */
static int child_sharp(const void *ctx, uint32_t cv, float *buf, ss_vertex_rule *rule, int *a, int *b)
{
    const parent_job *j = ctx;
    return ss_level_child_sharp_limit(j->t, j->lm->cc, j->lm->boundary, cv, j->flags, buf, rule, a, b);
}

static uint32_t child_valence_of(const void *ctx, uint32_t cv)
{
    return child_valence(ctx, cv);
}

static void parent_gather(const void *ctx, uint32_t cv, const ss_limit_kind *kd, uint32_t *row, uint32_t *lay)
{
    const parent_job *j = ctx;
    if (kd->full) lay = row; /* row has room for the whole layout (2 k + 1) */
    if (j->lm->cc) catmark_layout(j, cv, lay);
    else loop_layout(j, cv, lay);
    if (!kd->full)
        for (uint32_t i = 0; i < kd->n; i++) row[i] = lay[kd->kept[i]];
}

/* One vertex: position, normal (and tangents), and the data where asked. */
static SS_ALWAYS_INLINE uint32_t eval_one(const parent_job *j, uint32_t cv, const ss_limit_kind *kd, const uint32_t *idx)
{
    const ss_limit_desc *d = j->d;
    if (!ss_limit_has_data(d, cv))
        return (uint32_t)ss_limit_eval_vertex(d->points, kd->n, idx, kd->w[0], kd->w[1], kd->w[2], d->position,
                                              d->tangent_u, d->tangent_v, d->normal, 3 * (size_t)cv);
    double *dout = d->data_out + d->width * (size_t)cv;
    if (d->width == 4 && !d->tangent_u && !d->tangent_v) /* a normal and a weight */
        return (uint32_t)ss_limit_eval_vertex_data4(d->points, kd->n, idx, kd->w[0], kd->w[1], kd->w[2], d->position,
                                                    d->normal, 3 * (size_t)cv, d->data, dout);
    uint32_t bad = (uint32_t)ss_limit_eval_vertex(d->points, kd->n, idx, kd->w[0], kd->w[1], kd->w[2], d->position,
                                                  d->tangent_u, d->tangent_v, d->normal, 3 * (size_t)cv);
    ss_limit_eval_data(d->data, d->width, kd->n, idx, kd->w[0], dout);
    return bad;
}

/* Each vertex gathers its ring entries from arrays larger than the caches,
 * and the next vertex's indices are only known after its own gather: so
 * the rows are gathered this many vertices ahead and their entries
 * prefetched, to keep several vertices' misses in flight. */
#define LOOKAHEAD 4
#define SLOTS 8 /* rows in flight: a power of two (cv % SLOTS is a mask) */
_Static_assert(SLOTS > LOOKAHEAD, "the slot of vertex cv + LOOKAHEAD must not be cv's");

/* Gather vertex cv's row into idx (scratch lay), start loading its entries'
 * points and (where it has data) data, and return its kind. */
static const ss_limit_kind *gather_ahead(const parent_job *j, uint32_t cv, uint32_t *idx, uint32_t *lay)
{
    const ss_limit_kind *kd = &j->lm->kind[parent_key(j, cv)];
    parent_gather(j, cv, kd, idx, lay);
    const ss_limit_desc *d = j->d;
    int with_data = ss_limit_has_data(d, cv);
    for (uint32_t i = 0; i < kd->n; i++) {
        SS_PREFETCH(d->points + 3 * (size_t)idx[i]);
        if (with_data) SS_PREFETCH(d->data + d->width * (size_t)idx[i]);
    }
    return kd;
}

static void eval_parent_range(void *ctx, uint32_t begin, uint32_t end)
{
    parent_job *j = ctx;
    size_t room = 2 * (size_t)j->lm->max_valence + 2;
    /* lay, then SLOTS rows in flight, vertex cv's in slot cv % SLOTS */
    uint32_t *lay = malloc((1 + SLOTS) * room * sizeof *lay), *rows = lay + room, bad = 0;
    if (!lay) {
        j->failed = 1;
        return;
    }
    const ss_limit_kind *kinds[SLOTS];
    for (uint32_t cv = begin; cv < end && cv - begin < LOOKAHEAD; cv++)
        kinds[cv % SLOTS] = gather_ahead(j, cv, rows + room * (cv % SLOTS), lay);
    for (uint32_t cv = begin; cv < end; cv++) {
        uint32_t nx = cv + LOOKAHEAD;
        if (nx < end) kinds[nx % SLOTS] = gather_ahead(j, nx, rows + room * (nx % SLOTS), lay);
        bad += eval_one(j, cv, kinds[cv % SLOTS], rows + room * (cv % SLOTS));
    }
    free(lay);
    __atomic_fetch_add(&j->degenerate, bad, __ATOMIC_RELAXED);
}

/* What both entry points need from a faces-only last level's parent: its
 * edge corners (*ec, caller frees) and the masks of every child kind (lm,
 * caller frees); j gets the parent, ec, flags and masks. */
static ss_result parent_setup(const ss_refiner *r, parent_job *j, uint32_t **ec, ss_limit_masks *lm, ss_error *err)
{
    const ss_topology *last = &r->level[r->levels], *t = &r->level[r->levels - 1];
    const ss_stencil_gen *gen = r->stencils[r->levels - 1].gen;
    *ec = NULL;
    if (gen) { /* the generated last step already holds them */
        j->ec = ss_stencil_gen_edge_corners(gen);
    } else {
        *ec = ss_alloc_array(2 * (size_t)t->num_edges + 1, sizeof **ec);
        if (!*ec) return ss_error_set(err, SS_ERR_NOMEM, "out of memory for the limit of level %d", r->levels);
        ss_edge_corners(t, *ec, r->opts.threads);
        j->ec = *ec;
    }
    ss_result res = child_masks(lm, t, last->vert_flags, r->opts.scheme, r->opts.boundary, r->opts.threads, err);
    j->t = t, j->flags = last->vert_flags, j->lm = lm;
    if (res == SS_OK && ss_level_is_sharp(t)) { /* creases and corners: kinds of their own */
        ss_limit_sharp_src src = { last->num_vertices, child_sharp, child_valence_of, last->vert_flags, j };
        res = ss_limit_masks_add_sharp(lm, &src, err);
    }
    if (res != SS_OK) {
        free(*ec);
        *ec = NULL;
        return res;
    }
    return SS_OK;
}

ss_result ss_limit_stencils_build_refined(ss_limit_stencils *ls, const ss_refiner *r, int threads, ss_error *err)
{
    const ss_topology *last = &r->level[r->levels];
    memset(ls, 0, sizeof *ls);
    if (last->vert_start || r->levels == 0)
        return ss_limit_stencils_build(ls, last, r->opts.scheme, r->opts.boundary, threads, err);
    parent_job j = { 0 };
    uint32_t *ec;
    ss_limit_masks lm;
    ss_result res = parent_setup(r, &j, &ec, &lm, err);
    if (res != SS_OK) return res;
    ss_limit_rows src = { parent_key, parent_gather, &j, &lm };
    res = ss_limit_tables_build(ls, &src, last->num_vertices, threads, err);
    ss_limit_masks_free(&lm);
    free(ec);
    return res;
}

ss_result ss_limit_eval_from_parent(const ss_refiner *r, const ss_limit_desc *d, ss_error *err)
{
    const ss_topology *last = &r->level[r->levels];
    assert(!last->vert_start && r->levels >= 1);
    parent_job j = { 0 };
    uint32_t *ec;
    ss_limit_masks lm;
    ss_result res = parent_setup(r, &j, &ec, &lm, err);
    if (res != SS_OK) return res;
    j.d = d;
    ss_parallel_for(last->num_vertices, d->threads, 4096, eval_parent_range, &j);
    ss_limit_masks_free(&lm);
    free(ec);
    if (j.failed) return ss_error_set(err, SS_ERR_NOMEM, "out of memory evaluating the limit");
    if (d->num_degenerate) *d->num_degenerate = j.degenerate;
    return SS_OK;
}
