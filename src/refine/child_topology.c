/* Child topology built directly from the parent's (as OpenSubdiv's Vtr
 * refinement does), in one pass with no sorting: every child edge, edge
 * side and ring entry follows from the parent's corners and rings.
 *
 * Child edges (both schemes): parent edge e splits into halves 2e+s
 * (s = 0, 1), running from the parent's edge_verts[2e+s] to the edge point;
 * then come the edges inside parent faces: Catmull-Clark 2E + c for each
 * parent corner c (edge point of c's leading edge -> face point), Loop
 * 2E + 3f + j for each triangle f and corner j (edge point of edge j ->
 * edge point of edge j-1, cutting off corner j).
 * Child faces: Catmull-Clark quad c = (v_i, E(e_i), F(f), E(e_{i-1})) for
 * parent corner c = i of face f; Loop triangles 4f + j = (v_j, E(e_j),
 * E(e_{j-1})) and 4f + 3 = (E(e_0), E(e_1), E(e_2)). */
#include "child_topology.h"
#include "core/alloc.h"
#include "core/parallel.h"
#include "mesh/sharpness.h"

#include <stdlib.h>
#include <string.h>

/* The half of parent edge e at its end vertex v. */
static uint32_t half_at(const ss_topology *t, uint32_t e, uint32_t v)
{
    return 2 * e + (t->edge_verts[2 * e] == v ? 0u : 1u);
}

typedef struct corners_job {
    const ss_topology *t;
    uint32_t *ec;
} corners_job;

static void corners_clear(void *ctx, uint32_t begin, uint32_t end)
{
    corners_job *j = ctx;
    for (uint32_t e = begin; e < end; e++) j->ec[2 * e] = j->ec[2 * e + 1] = SS_NONE;
}

/* Each slot 2e + s is written by the one corner whose leading edge is e on
 * side s (a manifold level has one face per side), so faces can be split
 * over threads without locks. */
static void corners_fill(void *ctx, uint32_t begin, uint32_t end)
{
    corners_job *j = ctx;
    const ss_topology *t = j->t;
    for (uint32_t f = begin; f < end; f++)
        for (uint32_t c = t->face_start[f]; c < t->face_start[f + 1]; c++) {
            uint32_t e = t->face_edges[c];
            j->ec[2 * e + (t->face_verts[c] == t->edge_verts[2 * e] ? 0u : 1u)] = c;
        }
}

void ss_edge_corners(const ss_topology *t, uint32_t *edge_corner, int threads)
{
    corners_job j = { t, edge_corner };
    ss_parallel_for(t->num_edges, threads, 16384, corners_clear, &j);
    ss_parallel_for(t->num_faces, threads, 8192, corners_fill, &j);
}

static ss_result alloc_child(ss_topology *ch, uint64_t nv, uint64_t nf, uint64_t nc, uint64_t ne,
                             uint64_t nring, int threads, ss_error *err)
{
    memset(ch, 0, sizeof *ch);
    if (nv > SS_MAX_INDEX || nf > SS_MAX_INDEX || nc > SS_MAX_INDEX || ne > SS_MAX_INDEX / 2 ||
        nring > SS_MAX_INDEX)
        return ss_error_set(err, SS_ERR_LIMIT, "the refined level would exceed %u vertices, faces or edges",
                            SS_MAX_INDEX);
    ch->num_vertices = (uint32_t)nv;
    ch->num_faces = (uint32_t)nf;
    ch->num_edges = (uint32_t)ne;
    ch->face_start = ss_alloc_array((size_t)(nf + 1), sizeof(uint32_t));
    ch->face_verts = ss_alloc_array((size_t)nc, sizeof(uint32_t));
    ch->face_edges = ss_alloc_array((size_t)nc, sizeof(uint32_t));
    ch->edge_verts = ss_alloc_array((size_t)ne * 2, sizeof(uint32_t));
    ch->edge_faces = ss_alloc_array((size_t)ne * 2, sizeof(uint32_t));
    ch->vert_start = ss_alloc_array((size_t)(nv + 1), sizeof(uint32_t));
    ch->vert_edges = ss_alloc_array((size_t)nring, sizeof(uint32_t));
    ch->vert_faces = ss_alloc_array((size_t)nring, sizeof(uint32_t));
    ch->vert_in_face = ss_alloc_array((size_t)nring, sizeof(uint16_t));
    ch->vert_flags = ss_alloc_bytes((size_t)nv);
    if (!ch->face_start || !ch->face_verts || !ch->face_edges || !ch->edge_verts || !ch->edge_faces ||
        !ch->vert_start || !ch->vert_edges || !ch->vert_faces || !ch->vert_in_face || !ch->vert_flags) {
        ss_topology_free(ch);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for a refined level of %u faces", (uint32_t)nf);
    }
    /* every array is written in full by the passes that follow */
    ss_alloc_populate(ch->face_start, (size_t)(nf + 1) * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->face_verts, (size_t)nc * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->face_edges, (size_t)nc * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->edge_verts, (size_t)ne * 2 * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->edge_faces, (size_t)ne * 2 * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->vert_start, (size_t)(nv + 1) * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->vert_edges, (size_t)nring * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->vert_faces, (size_t)nring * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->vert_in_face, (size_t)nring * sizeof(uint16_t), threads);
    ss_alloc_populate(ch->vert_flags, (size_t)nv, threads);
    return SS_OK;
}

typedef struct child_ctx {
    const ss_topology *t;
    const uint32_t *ec;
    ss_topology *ch;
    int cc;
    uint32_t fv0, ev0, ie0; /* first face point, edge point and inner edge */
} child_ctx;

/* Ring entries of the vertex points: the parent rings, edge for edge. */
static void vertex_point_rings(void *ctx, uint32_t begin, uint32_t end)
{
    const child_ctx *x = ctx;
    const ss_topology *t = x->t;
    ss_topology *ch = x->ch;
    for (uint32_t v = begin; v < end; v++) {
        uint32_t rs = t->vert_start[v], re = t->vert_start[v + 1];
        ch->vert_start[v] = rs;
        ch->vert_flags[v] = t->vert_flags[v] & (uint8_t)~SS_VFLAG_EXTRAORDINARY;
        for (uint32_t i = rs; i < re; i++) {
            ch->vert_edges[i] = half_at(t, t->vert_edges[i], v);
            uint32_t f = t->vert_faces[i];
            ch->vert_in_face[i] = 0;
            if (f == SS_NONE) ch->vert_faces[i] = SS_NONE;
            else ch->vert_faces[i] = x->cc ? t->face_start[f] + t->vert_in_face[i] : 4 * f + t->vert_in_face[i];
        }
    }
}

/* Child faces on the two sides of the halves of parent edge e.  Side 0 of
 * half s is the child face at the corner whose leading edge is e on parent
 * side s; side 1 is the child face at the next corner on the other parent
 * side. */
static uint32_t child_face(const ss_topology *t, int cc, uint32_t f, uint32_t c)
{
    return cc ? c : 4 * f + (c - t->face_start[f]);
}

static void half_edges(void *ctx, uint32_t begin, uint32_t end)
{
    const child_ctx *x = ctx;
    const ss_topology *t = x->t;
    ss_topology *ch = x->ch;
    for (uint32_t e = begin; e < end; e++)
        for (uint32_t s = 0; s < 2; s++) {
            uint32_t h = 2 * e + s, c = x->ec[2 * e + s], o = x->ec[2 * e + 1 - s];
            uint32_t fc = t->edge_faces[2 * e + s], fo = t->edge_faces[2 * e + 1 - s];
            ch->edge_verts[2 * h] = t->edge_verts[2 * e + s];
            ch->edge_verts[2 * h + 1] = x->ev0 + e;
            ch->edge_faces[2 * h] = c == SS_NONE ? SS_NONE : child_face(t, x->cc, fc, c);
            ch->edge_faces[2 * h + 1] = o == SS_NONE ? SS_NONE : child_face(t, x->cc, fo, ss_corner_next(t, fo, o));
        }
}

/* Ring offsets of the edge points (4 or 3 entries for Catmull-Clark, 6 or
 * 4 for Loop, as the edge is interior or on the boundary) are a running
 * sum over the edges: two parallel passes over EDGE_CHUNKS fixed chunks,
 * the first counting each chunk's boundary edges (edge_scan_count, before
 * the child is allocated: the ring size needs the total), the second
 * writing the offsets from each chunk's start (edge_scan_offsets). */
#define EDGE_CHUNKS 64

typedef struct edge_scan {
    const uint32_t *ec;
    uint32_t num_edges;
    uint32_t boundary_in[EDGE_CHUNKS]; /* boundary edges per chunk */
    uint32_t slot0[EDGE_CHUNKS];       /* pass 2: the chunk's first offset */
    uint32_t *offsets;                 /* pass 2: the edge points' vert_start */
    uint32_t interior, boundary;       /* ring entries of an interior / boundary edge point */
} edge_scan;

static uint32_t chunk_begin(uint32_t n, uint32_t k)
{
    return (uint32_t)((uint64_t)n * k / EDGE_CHUNKS);
}

static int threads_for(uint32_t n, int threads)
{
    return n >= 32768 ? threads : 1; /* a small level is not worth waking threads for */
}

static void count_chunks(void *ctx, uint32_t begin, uint32_t end)
{
    edge_scan *x = ctx;
    const uint32_t *ec = x->ec;
    for (uint32_t k = begin; k < end; k++) {
        uint32_t n = 0;
        for (uint32_t e = chunk_begin(x->num_edges, k), e1 = chunk_begin(x->num_edges, k + 1); e < e1; e++)
            n += ss_edge_is_boundary(ec, e);
        x->boundary_in[k] = n;
    }
}

static void offset_chunks(void *ctx, uint32_t begin, uint32_t end)
{
    const edge_scan *x = ctx;
    /* in locals: the stores below could alias x's fields */
    const uint32_t *ec = x->ec, interior = x->interior, boundary = x->boundary;
    uint32_t *offsets = x->offsets;
    for (uint32_t k = begin; k < end; k++) {
        uint32_t slot = x->slot0[k];
        for (uint32_t e = chunk_begin(x->num_edges, k), e1 = chunk_begin(x->num_edges, k + 1); e < e1; e++) {
            offsets[e] = slot;
            slot += ss_edge_is_boundary(ec, e) ? boundary : interior;
        }
    }
}

/* Pass 1; returns the number of boundary edges. */
static uint64_t edge_scan_count(edge_scan *x, const ss_topology *t, const uint32_t *ec, int threads)
{
    x->ec = ec;
    x->num_edges = t->num_edges;
    ss_parallel_for(EDGE_CHUNKS, threads_for(t->num_edges, threads), 1, count_chunks, x);
    uint64_t n = 0;
    for (int k = 0; k < EDGE_CHUNKS; k++) n += x->boundary_in[k];
    return n;
}

/* Pass 2: offsets[e] for every edge, from slot; returns the end.  The sums
 * fit: the caller checked the child's ring size. */
static uint32_t edge_scan_offsets(edge_scan *x, uint32_t *offsets, uint32_t slot, uint32_t interior,
                                  uint32_t boundary, int threads)
{
    x->offsets = offsets, x->interior = interior, x->boundary = boundary;
    for (uint32_t k = 0; k < EDGE_CHUNKS; k++) {
        uint32_t nb = x->boundary_in[k], n = chunk_begin(x->num_edges, k + 1) - chunk_begin(x->num_edges, k);
        x->slot0[k] = slot;
        slot += (n - nb) * interior + nb * boundary;
    }
    ss_parallel_for(EDGE_CHUNKS, threads_for(x->num_edges, threads), 1, offset_chunks, x);
    return slot;
}

/* ---- Catmull-Clark ---- */

static void cc_faces(void *ctx, uint32_t begin, uint32_t end)
{
    const child_ctx *x = ctx;
    const ss_topology *t = x->t;
    ss_topology *ch = x->ch;
    for (uint32_t f = begin; f < end; f++) {
        /* the face point: interior, one ring entry per corner */
        ch->vert_start[x->fv0 + f] = t->vert_start[t->num_vertices] + t->face_start[f];
        ch->vert_flags[x->fv0 + f] = 0;
        for (uint32_t c = t->face_start[f]; c < t->face_start[f + 1]; c++) {
            uint32_t v = t->face_verts[c], p = ss_corner_prev(t, f, c);
            uint32_t e = t->face_edges[c], ep = t->face_edges[p];
            uint32_t *q = ch->face_verts + 4 * (size_t)c, *qe = ch->face_edges + 4 * (size_t)c;
            ch->face_start[c] = 4 * c;
            q[0] = v, q[1] = x->ev0 + e, q[2] = x->fv0 + f, q[3] = x->ev0 + ep;
            qe[0] = half_at(t, e, v), qe[1] = x->ie0 + c, qe[2] = x->ie0 + p, qe[3] = half_at(t, ep, v);
            /* inner edge of corner c: edge point of its leading edge -> face point */
            uint32_t i = x->ie0 + c;
            ch->edge_verts[2 * i] = x->ev0 + e;
            ch->edge_verts[2 * i + 1] = x->fv0 + f;
            ch->edge_faces[2 * i] = c;
            ch->edge_faces[2 * i + 1] = ss_corner_next(t, f, c);
            /* ring of the face point: quads in corner order, leading edge = inner edge of the previous corner */
            uint32_t slot = x->ch->vert_start[x->fv0 + f] + (c - t->face_start[f]);
            ch->vert_edges[slot] = x->ie0 + p;
            ch->vert_faces[slot] = c;
            ch->vert_in_face[slot] = 2;
        }
    }
}

static void cc_edge_point_rings(void *ctx, uint32_t begin, uint32_t end)
{
    const child_ctx *x = ctx;
    const ss_topology *t = x->t;
    ss_topology *ch = x->ch;
    for (uint32_t e = begin; e < end; e++) {
        uint32_t c0 = x->ec[2 * e], c1 = x->ec[2 * e + 1], slot = ch->vert_start[x->ev0 + e];
        uint32_t *re = ch->vert_edges + slot, *rf = ch->vert_faces + slot;
        uint16_t *ri = ch->vert_in_face + slot;
        if (c0 != SS_NONE && c1 != SS_NONE) {
            uint32_t n0 = ss_corner_next(t, t->edge_faces[2 * e], c0);
            uint32_t n1 = ss_corner_next(t, t->edge_faces[2 * e + 1], c1);
            uint32_t r = ss_edge_point_ring_flipped(t, e, t->edge_faces[2 * e], t->edge_faces[2 * e + 1]) ? 2 : 0;
            rf[r] = c0, rf[r + 1] = n1, rf[2 - r] = c1, rf[3 - r] = n0;
            re[r] = x->ie0 + c0, re[r + 1] = 2 * e, re[2 - r] = x->ie0 + c1, re[3 - r] = 2 * e + 1;
            ri[0] = 1, ri[1] = 3, ri[2] = 1, ri[3] = 3;
            ch->vert_flags[x->ev0 + e] = 0;
        } else {
            uint32_t s = c0 != SS_NONE ? 0 : 1, c = s ? c1 : c0;
            uint32_t n = ss_corner_next(t, t->edge_faces[2 * e + s], c);
            rf[0] = n, rf[1] = c, rf[2] = SS_NONE;
            re[0] = 2 * e + 1 - s, re[1] = x->ie0 + c, re[2] = 2 * e + s;
            ri[0] = 3, ri[1] = 1, ri[2] = 0;
            ch->vert_flags[x->ev0 + e] = SS_VFLAG_BOUNDARY;
        }
    }
}

ss_result ss_child_topology_catmark(const ss_topology *t, const uint32_t *ec, ss_topology *ch, int threads,
                                    ss_error *err)
{
    uint32_t V = t->num_vertices, F = t->num_faces, E = t->num_edges, C = t->face_start[F];
    edge_scan scan;
    uint64_t nbe = edge_scan_count(&scan, t, ec, threads);
    uint64_t nring = (uint64_t)t->vert_start[V] + C + 4ull * (E - nbe) + 3ull * nbe;
    ss_result r = alloc_child(ch, (uint64_t)V + F + E, C, 4ull * C, 2ull * E + C, nring, threads, err);
    if (r != SS_OK) return r;
    child_ctx x = { t, ec, ch, 1, V, V + F, 2 * E };
    ch->all_quads = 1;
    ch->all_triangles = 0;
    ch->face_start[C] = 4 * C;
    ch->vert_start[V + F + E] = edge_scan_offsets(&scan, ch->vert_start + V + F, t->vert_start[V] + C, 4, 3, threads);
    ss_parallel_for(F, threads, 4096, cc_faces, &x);
    ss_parallel_for(E, threads, 4096, half_edges, &x);
    ss_parallel_for(V, threads, 4096, vertex_point_rings, &x);
    ss_parallel_for(E, threads, 4096, cc_edge_point_rings, &x);
    return SS_OK;
}

/* ---- Loop ---- */

static void loop_faces(void *ctx, uint32_t begin, uint32_t end)
{
    const child_ctx *x = ctx;
    const ss_topology *t = x->t;
    ss_topology *ch = x->ch;
    for (uint32_t f = begin; f < end; f++) {
        uint32_t fs = t->face_start[f];
        uint32_t *tv = ch->face_verts + 12 * (size_t)f, *te = ch->face_edges + 12 * (size_t)f;
        for (uint32_t j = 0; j < 3; j++) {
            uint32_t v = t->face_verts[fs + j], e = t->face_edges[fs + j], ep = t->face_edges[fs + (j + 2) % 3];
            tv[3 * j] = v, tv[3 * j + 1] = x->ev0 + e, tv[3 * j + 2] = x->ev0 + ep;
            te[3 * j] = half_at(t, e, v), te[3 * j + 1] = x->ie0 + 3 * f + j, te[3 * j + 2] = half_at(t, ep, v);
            /* middle triangle: edge point j, its edge runs to edge point j+1 */
            tv[9 + j] = x->ev0 + e;
            te[9 + j] = x->ie0 + 3 * f + (j + 1) % 3;
            /* inner edge j cuts off corner j: edge point j -> edge point j-1 */
            uint32_t i = x->ie0 + 3 * f + j;
            ch->edge_verts[2 * i] = x->ev0 + e;
            ch->edge_verts[2 * i + 1] = x->ev0 + ep;
            ch->edge_faces[2 * i] = 4 * f + j;
            ch->edge_faces[2 * i + 1] = 4 * f + 3;
        }
        for (uint32_t j = 0; j < 4; j++) ch->face_start[4 * f + j] = 12 * f + 3 * j;
    }
}

static void loop_edge_point_rings(void *ctx, uint32_t begin, uint32_t end)
{
    const child_ctx *x = ctx;
    const ss_topology *t = x->t;
    ss_topology *ch = x->ch;
    for (uint32_t e = begin; e < end; e++) {
        uint32_t slot = ch->vert_start[x->ev0 + e];
        uint32_t *re = ch->vert_edges + slot, *rf = ch->vert_faces + slot;
        uint16_t *ri = ch->vert_in_face + slot;
        uint32_t side[2], jj[2] = { 0, 0 }, ct[2] = { 0, 0 }, ctn[2] = { 0, 0 }, mid[2] = { 0, 0 };
        for (uint32_t s = 0; s < 2; s++) {
            uint32_t c = x->ec[2 * e + s];
            side[s] = c != SS_NONE;
            if (!side[s]) continue;
            uint32_t f = t->edge_faces[2 * e + s];
            jj[s] = c - t->face_start[f];
            ct[s] = 4 * f + jj[s];
            ctn[s] = 4 * f + (jj[s] + 1) % 3;
            mid[s] = 4 * f + 3;
        }
#define INNER(s, j) (x->ie0 + 3 * (mid[s] / 4) + (j) % 3)
        if (side[0] && side[1]) {
            uint32_t a = ss_edge_point_ring_flipped(t, e, t->edge_faces[2 * e], t->edge_faces[2 * e + 1]) ? 3 : 0;
            uint32_t b = 3 - a;
            rf[a] = ct[0], rf[a + 1] = ctn[1], rf[a + 2] = mid[1], rf[b] = ct[1], rf[b + 1] = ctn[0], rf[b + 2] = mid[0];
            re[a] = INNER(0, jj[0]), re[a + 1] = 2 * e, re[a + 2] = INNER(1, jj[1] + 1);
            re[b] = INNER(1, jj[1]), re[b + 1] = 2 * e + 1, re[b + 2] = INNER(0, jj[0] + 1);
            ri[a] = 1, ri[a + 1] = 2, ri[a + 2] = (uint16_t)jj[1], ri[b] = 1, ri[b + 1] = 2, ri[b + 2] = (uint16_t)jj[0];
            ch->vert_flags[x->ev0 + e] = 0;
        } else {
            uint32_t s = side[0] ? 0 : 1;
            rf[0] = ctn[s], rf[1] = mid[s], rf[2] = ct[s], rf[3] = SS_NONE;
            re[0] = 2 * e + 1 - s, re[1] = INNER(s, jj[s] + 1), re[2] = INNER(s, jj[s]), re[3] = 2 * e + s;
            ri[0] = 2, ri[1] = (uint16_t)jj[s], ri[2] = 1, ri[3] = 0;
            ch->vert_flags[x->ev0 + e] = SS_VFLAG_BOUNDARY;
        }
#undef INNER
    }
}

ss_result ss_child_topology_loop(const ss_topology *t, const uint32_t *ec, ss_topology *ch, int threads,
                                 ss_error *err)
{
    uint32_t V = t->num_vertices, F = t->num_faces, E = t->num_edges;
    edge_scan scan;
    uint64_t nbe = edge_scan_count(&scan, t, ec, threads);
    uint64_t nring = (uint64_t)t->vert_start[V] + 6ull * (E - nbe) + 4ull * nbe;
    ss_result r = alloc_child(ch, (uint64_t)V + E, 4ull * F, 12ull * F, 2ull * E + 3ull * F, nring, threads, err);
    if (r != SS_OK) return r;
    child_ctx x = { t, ec, ch, 0, 0, V, 2 * E };
    ch->all_quads = 0;
    ch->all_triangles = 1;
    ch->face_start[4 * F] = 12 * F;
    ch->vert_start[V + E] = edge_scan_offsets(&scan, ch->vert_start + V, t->vert_start[V], 6, 4, threads);
    ss_parallel_for(F, threads, 4096, loop_faces, &x);
    ss_parallel_for(E, threads, 4096, half_edges, &x);
    ss_parallel_for(V, threads, 4096, vertex_point_rings, &x);
    ss_parallel_for(E, threads, 4096, loop_edge_point_rings, &x);
    return SS_OK;
}

/* ---- faces only (the last level, when the caller asks for no more) ---- */

typedef struct faces_ctx {
    const ss_topology *t;
    const uint32_t *ec;
    ss_topology *ch;
    ss_scheme scheme;
} faces_ctx;

static void child_faces_write(const ss_topology *t, ss_scheme scheme, ss_topology *ch, uint32_t begin, uint32_t end)
{
    uint32_t V = t->num_vertices, F = t->num_faces;
    for (uint32_t f = begin; f < end; f++) {
        uint32_t fs = t->face_start[f], fe = t->face_start[f + 1];
        for (uint32_t c = fs; c < fe; c++) {
            uint32_t v = t->face_verts[c], p = ss_corner_prev(t, f, c);
            uint32_t e = t->face_edges[c], ep = t->face_edges[p];
            if (scheme == SS_SCHEME_CATMARK) { /* as cc_faces */
                uint32_t *q = ch->face_verts + 4 * (size_t)c;
                ch->face_start[c] = 4 * c;
                q[0] = v, q[1] = V + F + e, q[2] = V + f, q[3] = V + F + ep;
            } else { /* as loop_faces */
                uint32_t j = c - fs, *tv = ch->face_verts + 12 * (size_t)f;
                tv[3 * j] = v, tv[3 * j + 1] = V + e, tv[3 * j + 2] = V + ep;
                tv[9 + j] = V + e;
                ch->face_start[4 * f + j] = 12 * f + 3 * j;
                if (j == 2) ch->face_start[4 * f + 3] = 12 * f + 9;
            }
        }
    }
}

static void faces_only_faces(void *ctx, uint32_t begin, uint32_t end)
{
    const faces_ctx *x = ctx;
    child_faces_write(x->t, x->scheme, x->ch, begin, end);
}

/* The flags as the full child level and ss_topology_mark_extraordinary give
 * them: vertex points keep the parent's (same valence and boundary), face
 * points are extraordinary when the face is not a quad, edge points are
 * regular (valence 4 / 3, Loop 6 / 4) and on the boundary when their edge
 * is. */
static void vertex_point_flags(void *ctx, uint32_t begin, uint32_t end)
{
    const faces_ctx *x = ctx;
    memcpy(x->ch->vert_flags + begin, x->t->vert_flags + begin, end - begin);
}

static void face_point_flags(void *ctx, uint32_t begin, uint32_t end)
{
    const faces_ctx *x = ctx;
    const uint32_t *fs = x->t->face_start;
    uint8_t *fl = x->ch->vert_flags + x->t->num_vertices;
    for (uint32_t f = begin; f < end; f++) fl[f] = fs[f + 1] - fs[f] != 4 ? SS_VFLAG_EXTRAORDINARY : 0;
}

static void edge_point_flags(void *ctx, uint32_t begin, uint32_t end)
{
    const faces_ctx *x = ctx;
    const uint32_t *ec = x->ec;
    uint8_t *fl = x->ch->vert_flags + x->t->num_vertices + (x->scheme == SS_SCHEME_CATMARK ? x->t->num_faces : 0);
    for (uint32_t e = begin; e < end; e++)
        fl[e] = ss_edge_is_boundary(ec, e) ? SS_VFLAG_BOUNDARY : 0;
}

ss_result ss_child_faces_only(const ss_topology *t, const uint32_t *ec, ss_scheme scheme, ss_topology *ch,
                              int threads, ss_error *err)
{
    int cc = scheme == SS_SCHEME_CATMARK;
    uint32_t V = t->num_vertices, F = t->num_faces, E = t->num_edges, C = t->face_start[F];
    uint64_t nv = (uint64_t)V + (cc ? F : 0) + E, nf = cc ? C : 4ull * F, nc = cc ? 4ull * C : 12ull * F;
    memset(ch, 0, sizeof *ch);
    if (nv > SS_MAX_INDEX || nf > SS_MAX_INDEX || nc > SS_MAX_INDEX)
        return ss_error_set(err, SS_ERR_LIMIT, "the refined level would exceed %u vertices, faces or corners",
                            SS_MAX_INDEX);
    ch->num_vertices = (uint32_t)nv;
    ch->num_faces = (uint32_t)nf;
    ch->face_start = ss_alloc_array((size_t)nf + 1, sizeof(uint32_t));
    ch->face_verts = ss_alloc_array((size_t)nc, sizeof(uint32_t));
    ch->vert_flags = ss_alloc_bytes((size_t)nv);
    if (!ch->face_start || !ch->face_verts || !ch->vert_flags) {
        ss_topology_free(ch);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for a refined level of %u faces", (uint32_t)nf);
    }
    ss_alloc_populate(ch->vert_flags, (size_t)nv, threads);
    ch->all_quads = cc;
    ch->all_triangles = !cc;
    faces_ctx x = { t, ec, ch, scheme };
    ss_alloc_populate(ch->face_start, (size_t)(nf + 1) * sizeof(uint32_t), threads);
    ss_alloc_populate(ch->face_verts, (size_t)nc * sizeof(uint32_t), threads);
    ss_parallel_for(F, threads, 4096, faces_only_faces, &x);
    ch->face_start[nf] = (uint32_t)nc;
    ss_parallel_for(V, threads, 65536, vertex_point_flags, &x);
    if (cc) ss_parallel_for(F, threads, 65536, face_point_flags, &x);
    ss_parallel_for(E, threads, 65536, edge_point_flags, &x);
    return SS_OK;
}
