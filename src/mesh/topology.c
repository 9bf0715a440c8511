/* Topology: edges, ordered vertex rings and flags, built once per level
 * (see subshade/mesh.h for the ring order). */
#include "subshade/mesh.h"
#include "topology_internal.h"
#include "core/alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void ss_topology_free(ss_topology *t)
{
    if (!t) return;
    free(t->face_start);
    free(t->face_verts);
    free(t->face_edges);
    free(t->edge_verts);
    free(t->edge_faces);
    free(t->vert_start);
    free(t->vert_edges);
    free(t->vert_faces);
    free(t->vert_in_face);
    free(t->vert_flags);
    free(t->edge_corners);
    memset(t, 0, sizeof *t);
}

/* Half-edge of a corner as one key: its upper end vertex in the high word,
 * the corner (global index) in the low one.  The lower end is the bucket
 * it sits in, so a key is 8 bytes, and keys order by (hi, corner), a total
 * order: corners are unique. */
typedef uint64_t half_edge;
#define HE_HI(h) ((uint32_t)((h) >> 32))
#define HE_CORNER(h) ((uint32_t)(h))

static int cmp_key(const void *a, const void *b)
{
    half_edge x = *(const half_edge *)a, y = *(const half_edge *)b;
    return (x > y) - (x < y);
}

/* A bucket holds a vertex's edges to higher vertices, about half its
 * valence: insertion sort for those, qsort only for the rare large ones (so
 * a vertex of huge valence costs n log n).  glibc's qsort, a merge sort
 * through a comparison callback and memcpy per element, took about 15% of
 * a level-1 refinement of loop_10k; this loop a tenth of that. */
#define SMALL_BUCKET 16

static void sort_bucket(half_edge *h, uint32_t n)
{
    if (n > SMALL_BUCKET) {
        qsort(h, n, sizeof *h, cmp_key);
        return;
    }
    for (uint32_t i = 1; i < n; i++) {
        half_edge x = h[i];
        uint32_t j = i;
        for (; j > 0 && x < h[j - 1]; j--) h[j] = h[j - 1];
        h[j] = x;
    }
}

/* Face of corner c: c / k when every face has k = 3 or 4 corners (no table
 * then: its pages are most of what a small cold run costs), else a table. */
typedef struct corner_faces {
    const uint32_t *table; /* NULL when k is 3 or 4 */
    uint32_t k;
} corner_faces;

static inline uint32_t face_of(const corner_faces *cf, uint32_t c)
{
    if (cf->k == 4) return c >> 2;
    if (cf->k == 3) return c / 3;
    return cf->table[c];
}

static uint32_t next_corner(const uint32_t *fs, uint32_t f, uint32_t c)
{
    return c + 1 == fs[f + 1] ? fs[f] : c + 1;
}
static uint32_t prev_corner(const uint32_t *fs, uint32_t f, uint32_t c)
{
    return c == fs[f] ? fs[f + 1] - 1 : c - 1;
}

/* Pair half-edges into edges: counting sort by the lower end vertex, then sort
 * each bucket by the upper end (buckets are as large as a valence).  Fills
 * face_edges, edge_verts, edge_faces and edge_corners.  he (face_start[nf]
 * keys) and bucket (nv + 1) are scratch. */
static ss_result build_edges(ss_topology *t, const corner_faces *cf, half_edge *he, uint32_t *bucket, ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces;
    const uint32_t *fs = t->face_start, *fv = t->face_verts;
    memset(bucket, 0, ((size_t)nv + 1) * sizeof *bucket);
    for (uint32_t f = 0; f < nf; f++)
        for (uint32_t c = fs[f]; c < fs[f + 1]; c++) {
            uint32_t a = fv[c], b = fv[next_corner(fs, f, c)];
            bucket[(a < b ? a : b) + 1]++;
        }
    for (uint32_t v = 0; v < nv; v++) bucket[v + 1] += bucket[v];
    for (uint32_t f = 0; f < nf; f++)
        for (uint32_t c = fs[f]; c < fs[f + 1]; c++) {
            uint32_t a = fv[c], b = fv[next_corner(fs, f, c)];
            he[bucket[a < b ? a : b]++] = (half_edge)(a < b ? b : a) << 32 | c;
        }
    /* bucket[v] is now the end of v's bucket; restore starts on the fly */
    uint32_t ne = 0, start = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t end = bucket[v];
        if (end - start > 1) sort_bucket(he + start, end - start);
        for (uint32_t i = start; i < end;) {
            uint32_t j = i + 1;
            while (j < end && HE_HI(he[j]) == HE_HI(he[i])) j++;
            if (j - i > 2)
                return ss_error_set(err, SS_ERR_TOPOLOGY,
                                    "edge (%u,%u) is used by %u faces (non-manifold), e.g. face %u", v,
                                    HE_HI(he[i]), j - i, face_of(cf, HE_CORNER(he[i])));
            ne++;
            i = j;
        }
        start = end;
    }
    t->num_edges = ne;
    t->edge_verts = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->edge_faces = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->edge_corners = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->face_edges = malloc((size_t)fs[nf] * sizeof(uint32_t) + 1);
    if (!t->edge_verts || !t->edge_faces || !t->edge_corners || !t->face_edges)
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory building edges");
    /* written in full below (core/alloc.h: cheaper than a fault per page) */
    ss_alloc_populate(t->edge_verts, (size_t)ne * 2 * sizeof(uint32_t), 1);
    ss_alloc_populate(t->edge_faces, (size_t)ne * 2 * sizeof(uint32_t), 1);
    ss_alloc_populate(t->edge_corners, (size_t)ne * 2 * sizeof(uint32_t), 1);
    ss_alloc_populate(t->face_edges, (size_t)fs[nf] * sizeof(uint32_t), 1);
    uint32_t e = 0, *ec = t->edge_corners;
    start = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t end = bucket[v];
        for (uint32_t i = start; i < end;) {
            uint32_t j = i + 1, hi = HE_HI(he[i]);
            while (j < end && HE_HI(he[j]) == hi) j++;
            t->edge_verts[2 * e] = v;
            t->edge_verts[2 * e + 1] = hi;
            t->edge_faces[2 * e] = t->edge_faces[2 * e + 1] = SS_NONE;
            ec[2 * e] = ec[2 * e + 1] = SS_NONE;
            for (uint32_t k = i; k < j; k++) {
                uint32_t c = HE_CORNER(he[k]), f = face_of(cf, c);
                /* side 0: the face runs v -> hi along the edge; side 1: hi -> v */
                int side = fv[c] == v ? 0 : 1;
                if (ec[2 * e + side] != SS_NONE)
                    return ss_error_set(err, SS_ERR_TOPOLOGY,
                                        "faces %u and %u run through edge (%u,%u) in the same direction "
                                        "(inconsistent orientation)",
                                        face_of(cf, ec[2 * e + side]), f, v, hi);
                ec[2 * e + side] = c;
                t->edge_faces[2 * e + side] = f;
                t->face_edges[c] = e;
            }
            e++;
            i = j;
        }
        start = end;
    }
    return SS_OK;
}

/* The corner of the face on the other side of edge e, starting at vertex v
 * (the other face runs v -> ... along e), or SS_NONE. */
static uint32_t corner_leaving(const ss_topology *t, uint32_t e, uint32_t v)
{
    int side = t->edge_verts[2 * e] == v ? 0 : 1; /* side whose half-edge starts at v */
    return t->edge_corners[2 * e + side];
}

/* Order the rings: walk from face to face across each face's trailing edge at
 * v, which yields counter-clockwise order (ring edge i+1 = trailing edge of
 * ring face i = leading edge of ring face i+1). */
static ss_result build_rings(ss_topology *t, const corner_faces *cf, uint32_t *scratch, ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, nc = t->face_start[nf];
    const uint32_t *fs = t->face_start, *fv = t->face_verts;
    /* corners, boundary edges and a start corner per vertex, in scratch */
    uint32_t *ncorner = scratch, *nbound = scratch + ((size_t)nv + 1), *first = scratch + 2 * ((size_t)nv + 1);
    memset(scratch, 0, 2 * ((size_t)nv + 1) * sizeof *scratch);
    t->vert_flags = calloc((size_t)nv + 1, 1);
    t->vert_start = malloc(((size_t)nv + 1) * sizeof(uint32_t));
    ss_alloc_populate(t->vert_start, ((size_t)nv + 1) * sizeof(uint32_t), 1);
    if (!t->vert_flags || !t->vert_start) return ss_error_set(err, SS_ERR_NOMEM, "out of memory building vertex rings");
    for (uint32_t v = 0; v < nv; v++) first[v] = SS_NONE;
    /* a start corner per vertex: one whose leading edge is on the boundary, if any */
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = fv[c], e = t->face_edges[c];
        ncorner[v]++;
        int is_boundary = t->edge_faces[2 * e] == SS_NONE || t->edge_faces[2 * e + 1] == SS_NONE;
        if (is_boundary) {
            /* a boundary edge counts once at each end: at its start here, at its end below */
            nbound[v]++;
            nbound[fv[next_corner(fs, face_of(cf, c), c)]]++;
            first[v] = c;
        } else if (first[v] == SS_NONE) {
            first[v] = c;
        }
    }
    uint64_t total = 0;
    for (uint32_t v = 0; v < nv; v++) {
        t->vert_start[v] = (uint32_t)total;
        if (ncorner[v] == 0) {
            t->vert_flags[v] = SS_VFLAG_UNUSED;
            continue;
        }
        if (nbound[v] != 0 && nbound[v] != 2) {
            return ss_error_set(err, SS_ERR_TOPOLOGY,
                                "vertex %u is non-manifold: %u boundary edges meet there (its faces form more "
                                "than one fan)", v, nbound[v]);
        }
        int boundary = nbound[v] == 2;
        total += ncorner[v] + (boundary ? 1u : 0u);
        if (total > SS_MAX_INDEX)
            return ss_error_set(err, SS_ERR_LIMIT, "too many ring entries (more than %u)", SS_MAX_INDEX);
        if (boundary) t->vert_flags[v] |= SS_VFLAG_BOUNDARY;
        if (boundary && ncorner[v] == 1) t->vert_flags[v] |= SS_VFLAG_CORNER;
        if (ncorner[v] + (boundary ? 1u : 0u) > SS_MAX_VALENCE)
            return ss_error_set(err, SS_ERR_LIMIT, "vertex %u has valence %u, above the limit %u", v,
                                ncorner[v] + (boundary ? 1u : 0u), SS_MAX_VALENCE);
    }
    t->vert_start[nv] = (uint32_t)total;
    t->vert_edges = malloc((size_t)total * sizeof(uint32_t) + 1);
    t->vert_faces = malloc((size_t)total * sizeof(uint32_t) + 1);
    t->vert_in_face = malloc((size_t)total * sizeof(uint16_t) + 1);
    if (!t->vert_edges || !t->vert_faces || !t->vert_in_face)
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory building vertex rings");
    ss_alloc_populate(t->vert_edges, (size_t)total * sizeof(uint32_t), 1);
    ss_alloc_populate(t->vert_faces, (size_t)total * sizeof(uint32_t), 1);
    ss_alloc_populate(t->vert_in_face, (size_t)total * sizeof(uint16_t), 1);
    for (uint32_t v = 0; v < nv; v++) {
        if (ncorner[v] == 0) continue;
        uint32_t slot = t->vert_start[v], end = t->vert_start[v + 1];
        uint32_t c = first[v];
        uint32_t visited = 0;
        for (;;) {
            uint32_t f = face_of(cf, c);
            t->vert_edges[slot] = t->face_edges[c];
            t->vert_faces[slot] = f;
            t->vert_in_face[slot] = (uint16_t)(c - fs[f]);
            slot++;
            visited++;
            uint32_t trailing = t->face_edges[prev_corner(fs, f, c)];
            uint32_t nc2 = corner_leaving(t, trailing, v);
            if (nc2 == SS_NONE) { /* reached the boundary: trailing edge closes the ring */
                if (slot < end) {
                    t->vert_edges[slot] = trailing;
                    t->vert_faces[slot] = SS_NONE;
                    t->vert_in_face[slot] = 0;
                    slot++;
                }
                break;
            }
            if (nc2 == first[v]) break;
            if (visited >= ncorner[v]) break;
            c = nc2;
        }
        if (visited != ncorner[v] || slot != end)
            return ss_error_set(err, SS_ERR_TOPOLOGY, "vertex %u is non-manifold: its %u faces form more than one fan",
                                v, ncorner[v]);
    }
    return SS_OK;
}

ss_result ss_topology_build_arrays(ss_topology *t, uint32_t nv, uint32_t nf, uint32_t *face_start,
                                   uint32_t *face_verts, ss_error *err)
{
    memset(t, 0, sizeof *t);
    t->num_vertices = nv;
    t->num_faces = nf;
    t->face_start = face_start;
    t->face_verts = face_verts;
    if (!nf || !nv) {
        ss_topology_free(t);
        return ss_error_set(err, SS_ERR_TOPOLOGY, "the mesh is empty");
    }
    uint32_t nc = face_start[nf];
    t->all_quads = t->all_triangles = 1;
    for (uint32_t f = 0; f < nf; f++) {
        uint32_t k = face_start[f + 1] - face_start[f];
        if (face_start[f + 1] < face_start[f] || k < 3 || k > SS_MAX_FACE_SIZE) {
            ss_topology_free(t);
            return ss_error_set(err, SS_ERR_TOPOLOGY, "face %u has %u corners", f, k);
        }
        if (k != 4) t->all_quads = 0;
        if (k != 3) t->all_triangles = 0;
        for (uint32_t c = face_start[f]; c < face_start[f + 1]; c++)
            if (face_verts[c] >= nv) {
                ss_topology_free(t);
                return ss_error_set(err, SS_ERR_TOPOLOGY, "face %u refers to vertex %u of %u", f, face_verts[c],
                                    nv);
            }
    }
#if SIZE_MAX / 16 < UINT32_MAX /* only where size_t is 32 bits: the sizes below could overflow */
    if ((size_t)nc > SIZE_MAX / 16 || (size_t)nv > SIZE_MAX / 16) {
        ss_topology_free(t);
        return ss_error_set(err, SS_ERR_LIMIT, "%u corners and %u vertices do not fit in memory", nc, nv);
    }
#endif
    corner_faces cf = { NULL, t->all_quads ? 4u : t->all_triangles ? 3u : 0u };
    uint32_t *table = NULL;
    if (!cf.k && (table = malloc((size_t)nc * sizeof *table + 1)))
        for (uint32_t f = 0; f < nf; f++)
            for (uint32_t c = face_start[f]; c < face_start[f + 1]; c++) table[c] = f;
    cf.table = table;
    /* One scratch block for both steps, so that the rings' counters reuse
     * the pages the half-edges touched: nc keys and nv + 1 buckets, then
     * 3 (nv + 1) counters. */
    size_t edges_bytes = (size_t)nc * sizeof(half_edge) + ((size_t)nv + 1) * sizeof(uint32_t);
    size_t rings_bytes = 3 * ((size_t)nv + 1) * sizeof(uint32_t);
    half_edge *scratch = malloc(edges_bytes > rings_bytes ? edges_bytes : rings_bytes);
    ss_alloc_populate(scratch, edges_bytes, 1);
    ss_result r;
    if (!scratch || (!cf.k && !table)) r = ss_error_set(err, SS_ERR_NOMEM, "out of memory building topology");
    else r = build_edges(t, &cf, scratch, (uint32_t *)(scratch + nc), err);
    if (r == SS_OK) r = build_rings(t, &cf, (uint32_t *)scratch, err);
    free(scratch);
    free(table);
    if (r != SS_OK) ss_topology_free(t);
    return r;
}

ss_result ss_topology_build(ss_topology *t, const ss_mesh *m, ss_error *err)
{
    memset(t, 0, sizeof *t);
    if (!m->num_faces || !m->num_vertices || !m->face_start)
        return ss_error_set(err, SS_ERR_TOPOLOGY, "the mesh is empty");
    uint32_t nf = m->num_faces, nc = m->face_start[nf];
    uint32_t *fs = malloc(((size_t)nf + 1) * sizeof(uint32_t));
    uint32_t *fv = malloc((size_t)nc * sizeof(uint32_t) + 1);
    if (!fs || !fv) {
        free(fs);
        free(fv);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory building topology");
    }
    ss_alloc_populate(fs, ((size_t)nf + 1) * sizeof(uint32_t), 1);
    ss_alloc_populate(fv, (size_t)nc * sizeof(uint32_t), 1);
    memcpy(fs, m->face_start, ((size_t)nf + 1) * sizeof(uint32_t));
    memcpy(fv, m->face_verts, (size_t)nc * sizeof(uint32_t));
    return ss_topology_build_arrays(t, m->num_vertices, nf, fs, fv, err);
}

void ss_topology_mark_extraordinary(ss_topology *t, ss_scheme scheme)
{
    uint32_t regular_interior = scheme == SS_SCHEME_LOOP ? 6 : 4;
    uint32_t regular_boundary = scheme == SS_SCHEME_LOOP ? 4 : 3;
    if (!t->vert_start) return; /* a faces-only level: its flags were set when it was built */
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        uint8_t fl = t->vert_flags[v] & (uint8_t)~SS_VFLAG_EXTRAORDINARY;
        uint32_t k = ss_valence(t, v);
        int ev;
        if (fl & (SS_VFLAG_UNUSED | SS_VFLAG_CORNER)) ev = 0;
        else if (fl & SS_VFLAG_BOUNDARY) ev = k != regular_boundary;
        else ev = k != regular_interior;
        t->vert_flags[v] = (uint8_t)(fl | (ev ? SS_VFLAG_EXTRAORDINARY : 0));
    }
}
