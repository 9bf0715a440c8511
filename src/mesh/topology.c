/* Topology: edges, ordered vertex rings and flags, built once per level
 * (see subshade/mesh.h for the ring order). */
#include "subshade/mesh.h"
#include "topology_internal.h"
#include "topology_build.h"
#include "sharpness.h"
#include "core/alloc.h"
#include "core/parallel.h"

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
    free(t->edge_sharpness);
    free(t->vertex_sharpness);
    memset(t, 0, sizeof *t);
}

static int cmp_key(const void *a, const void *b)
{
    ss_half_edge x = *(const ss_half_edge *)a, y = *(const ss_half_edge *)b;
    return (x > y) - (x < y);
}

/* A bucket holds a vertex's edges to higher vertices, about half its
 * valence: insertion sort for those, qsort only for the rare large ones (so
 * a vertex of huge valence costs n log n): glibc's qsort goes through a
 * callback and a memcpy per element, far too slow for buckets this small. */
#define SMALL_BUCKET 16

void ss_topo_sort_bucket(ss_half_edge *h, uint32_t n)
{
    if (n > SMALL_BUCKET) {
        qsort(h, n, sizeof *h, cmp_key);
        return;
    }
    for (uint32_t i = 1; i < n; i++) {
        ss_half_edge x = h[i];
        uint32_t j = i;
        for (; j > 0 && x < h[j - 1]; j--) h[j] = h[j - 1];
        h[j] = x;
    }
}

uint32_t ss_topo_count_edges(const ss_half_edge *he, uint32_t n, uint32_t *run_over)
{
    uint32_t ne = 0;
    *run_over = n;
    for (uint32_t i = 0; i < n;) {
        uint32_t j = i + 1;
        while (j < n && SS_HE_HI(he[j]) == SS_HE_HI(he[i])) j++;
        if (j - i > 2 && *run_over == n) *run_over = i;
        ne++;
        i = j;
    }
    return ne;
}

ss_result ss_topo_alloc_edges(ss_topology *t, uint32_t ne, int threads, ss_error *err)
{
    size_t nc = t->face_start[t->num_faces];
    t->num_edges = ne;
    t->edge_verts = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->edge_faces = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->edge_corners = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->face_edges = malloc(nc * sizeof(uint32_t) + 1);
    if (!t->edge_verts || !t->edge_faces || !t->edge_corners || !t->face_edges)
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory building edges");
    /* written in full (core/alloc.h: cheaper than a fault per page) */
    ss_alloc_populate(t->edge_verts, (size_t)ne * 2 * sizeof(uint32_t), threads);
    ss_alloc_populate(t->edge_faces, (size_t)ne * 2 * sizeof(uint32_t), threads);
    ss_alloc_populate(t->edge_corners, (size_t)ne * 2 * sizeof(uint32_t), threads);
    ss_alloc_populate(t->face_edges, nc * sizeof(uint32_t), threads);
    return SS_OK;
}

uint32_t ss_topo_fill_edges(ss_topology *t, const ss_corner_faces *cf, const ss_half_edge *he, uint32_t n,
                            uint32_t v, uint32_t *next_edge, uint32_t *bad_edge)
{
    uint32_t *ev = t->edge_verts, *ef = t->edge_faces, *ec = t->edge_corners, e = *next_edge;
    for (uint32_t i = 0; i < n; e++) {
        uint32_t j = i + 1, hi = SS_HE_HI(he[i]);
        while (j < n && SS_HE_HI(he[j]) == hi) j++;
        ev[2 * e] = v;
        ev[2 * e + 1] = hi;
        ef[2 * e] = ef[2 * e + 1] = SS_NONE;
        ec[2 * e] = ec[2 * e + 1] = SS_NONE;
        for (uint32_t k = i; k < j; k++) {
            uint32_t c = SS_HE_CORNER(he[k]);
            /* side 0: the face runs v -> hi along the edge; side 1: hi -> v */
            int side = t->face_verts[c] == v ? 0 : 1;
            if (ec[2 * e + side] != SS_NONE) {
                *bad_edge = e;
                return k;
            }
            ec[2 * e + side] = c;
            ef[2 * e + side] = ss_face_of(cf, c);
            t->face_edges[c] = e;
        }
        i = j;
    }
    *next_edge = e;
    return n;
}

/* Pair half-edges into edges: counting sort by the lower end vertex, then sort
 * each bucket by the upper end (buckets are as large as a valence).  Fills
 * face_edges, edge_verts, edge_faces and edge_corners.  he (face_start[nf]
 * keys) and bucket (nv + 1) are scratch. */
static ss_result build_edges(ss_topology *t, const ss_corner_faces *cf, ss_half_edge *he, uint32_t *bucket,
                             ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, lo;
    const uint32_t *fs = t->face_start;
    memset(bucket, 0, ((size_t)nv + 1) * sizeof *bucket);
    for (uint32_t f = 0; f < nf; f++)
        for (uint32_t c = fs[f]; c < fs[f + 1]; c++) {
            (void)ss_corner_key(t, f, c, &lo);
            bucket[lo + 1]++;
        }
    for (uint32_t v = 0; v < nv; v++) bucket[v + 1] += bucket[v];
    for (uint32_t f = 0; f < nf; f++)
        for (uint32_t c = fs[f]; c < fs[f + 1]; c++) {
            ss_half_edge h = ss_corner_key(t, f, c, &lo);
            he[bucket[lo]++] = h;
        }
    /* bucket[v] is now the end of v's bucket; starts are the ends before */
    uint32_t ne = 0, start = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t end = bucket[v], over;
        if (end - start > 1) ss_topo_sort_bucket(he + start, end - start);
        ne += ss_topo_count_edges(he + start, end - start, &over);
        if (over != end - start) {
            ss_half_edge h = he[start + over];
            uint32_t j = start + over + 1;
            while (j < end && SS_HE_HI(he[j]) == SS_HE_HI(h)) j++;
            return ss_error_set(err, SS_ERR_TOPOLOGY,
                                "edge (%u,%u) is used by %u faces (non-manifold), e.g. face %u", v, SS_HE_HI(h),
                                j - (start + over), ss_face_of(cf, SS_HE_CORNER(h)));
        }
        start = end;
    }
    ss_result r = ss_topo_alloc_edges(t, ne, 1, err);
    if (r != SS_OK) return r;
    uint32_t e = 0;
    start = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t end = bucket[v], n = end - start, bad, k = ss_topo_fill_edges(t, cf, he + start, n, v, &e, &bad);
        if (k != n) {
            uint32_t c = SS_HE_CORNER(he[start + k]), side = t->face_verts[c] == v ? 0 : 1;
            return ss_error_set(err, SS_ERR_TOPOLOGY,
                                "faces %u and %u run through edge (%u,%u) in the same direction "
                                "(inconsistent orientation)",
                                ss_face_of(cf, t->edge_corners[2 * bad + side]), ss_face_of(cf, c), v,
                                SS_HE_HI(he[start + k]));
        }
        start = end;
    }
    return SS_OK;
}
ss_result ss_topo_ring_offsets(ss_topology *t, const uint32_t *ncorner, const uint32_t *nbound, ss_error *err)
{
    uint32_t nv = t->num_vertices;
    t->vert_flags = calloc((size_t)nv + 1, 1);
    t->vert_start = malloc(((size_t)nv + 1) * sizeof(uint32_t));
    if (!t->vert_flags || !t->vert_start) return ss_error_set(err, SS_ERR_NOMEM, "out of memory building vertex rings");
    ss_alloc_populate(t->vert_start, ((size_t)nv + 1) * sizeof(uint32_t), 1);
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
    return SS_OK;
}

ss_result ss_topo_alloc_rings(ss_topology *t, int threads, ss_error *err)
{
    size_t total = t->vert_start[t->num_vertices];
    t->vert_edges = malloc(total * sizeof(uint32_t) + 1);
    t->vert_faces = malloc(total * sizeof(uint32_t) + 1);
    t->vert_in_face = malloc(total * sizeof(uint16_t) + 1);
    if (!t->vert_edges || !t->vert_faces || !t->vert_in_face)
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory building vertex rings");
    ss_alloc_populate(t->vert_edges, total * sizeof(uint32_t), threads);
    ss_alloc_populate(t->vert_faces, total * sizeof(uint32_t), threads);
    ss_alloc_populate(t->vert_in_face, total * sizeof(uint16_t), threads);
    return SS_OK;
}

static uint32_t prev_corner(const uint32_t *fs, uint32_t f, uint32_t c)
{
    return c == fs[f] ? fs[f + 1] - 1 : c - 1;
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
uint32_t ss_topo_walk_rings(ss_topology *t, const ss_corner_faces *cf, const uint32_t *ncorner,
                            const uint32_t *first, uint32_t v0, uint32_t v1)
{
    const uint32_t *fs = t->face_start;
    for (uint32_t v = v0; v < v1; v++) {
        if (ncorner[v] == 0) continue;
        uint32_t slot = t->vert_start[v], end = t->vert_start[v + 1];
        uint32_t c = first[v];
        uint32_t visited = 0;
        for (;;) {
            uint32_t f = ss_face_of(cf, c);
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
        if (visited != ncorner[v] || slot != end) return v;
    }
    return SS_NONE;
}

/* Each vertex's corners, boundary edges and start corner, then the rings.
 * scratch: 3 (nv + 1) counters. */
static ss_result build_rings(ss_topology *t, const ss_corner_faces *cf, uint32_t *scratch, ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, nc = t->face_start[nf];
    const uint32_t *fs = t->face_start, *fv = t->face_verts;
    uint32_t *ncorner = scratch, *nbound = scratch + ((size_t)nv + 1), *first = scratch + 2 * ((size_t)nv + 1);
    memset(scratch, 0, 2 * ((size_t)nv + 1) * sizeof *scratch);
    for (uint32_t v = 0; v < nv; v++) first[v] = SS_NONE;
    /* a start corner per vertex: one whose leading edge is on the boundary, if any */
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = fv[c], e = t->face_edges[c];
        ncorner[v]++;
        int is_boundary = t->edge_faces[2 * e] == SS_NONE || t->edge_faces[2 * e + 1] == SS_NONE;
        if (is_boundary) {
            /* a boundary edge counts once at each end: at its start here, at its end below */
            nbound[v]++;
            nbound[fv[ss_next_corner(fs, ss_face_of(cf, c), c)]]++;
            first[v] = c;
        } else if (first[v] == SS_NONE) {
            first[v] = c;
        }
    }
    ss_result r = ss_topo_ring_offsets(t, ncorner, nbound, err);
    if (r == SS_OK) r = ss_topo_alloc_rings(t, 1, err);
    if (r != SS_OK) return r;
    uint32_t bad = ss_topo_walk_rings(t, cf, ncorner, first, 0, nv);
    if (bad != SS_NONE)
        return ss_error_set(err, SS_ERR_TOPOLOGY, "vertex %u is non-manifold: its %u faces form more than one fan",
                            bad, ncorner[bad]);
    return SS_OK;
}

/* Fewer corners than this build on one thread: waking a second costs more
 * than it saves. */
#define PARALLEL_MIN_CORNERS 65536

ss_result ss_topology_build_arrays(ss_topology *t, uint32_t nv, uint32_t nf, uint32_t *face_start,
                                   uint32_t *face_verts, int threads, ss_error *err)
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
                uint32_t v = face_verts[c]; /* freed with t */
                ss_topology_free(t);
                return ss_error_set(err, SS_ERR_TOPOLOGY, "face %u refers to vertex %u of %u", f, v, nv);
            }
    }
#if SIZE_MAX / 16 < UINT32_MAX /* only where size_t is 32 bits: the sizes below could overflow */
    if ((size_t)nc > SIZE_MAX / 16 || (size_t)nv > SIZE_MAX / 16) {
        ss_topology_free(t);
        return ss_error_set(err, SS_ERR_LIMIT, "%u corners and %u vertices do not fit in memory", nc, nv);
    }
#endif
    ss_corner_faces cf = { NULL, t->all_quads ? 4u : t->all_triangles ? 3u : 0u };
    uint32_t *table = NULL;
    if (!cf.k && (table = malloc((size_t)nc * sizeof *table + 1)))
        for (uint32_t f = 0; f < nf; f++)
            for (uint32_t c = face_start[f]; c < face_start[f + 1]; c++) table[c] = f;
    cf.table = table;
    if (threads > 1 && nc >= PARALLEL_MIN_CORNERS && (cf.k || table) && ss_topo_build_parallel(t, &cf, threads)) {
        free(table);
        return SS_OK;
    }
    /* One scratch block for both steps, so that the rings' counters reuse
     * the pages the half-edges touched: nc keys and nv + 1 buckets, then
     * 3 (nv + 1) counters. */
    size_t edges_bytes = (size_t)nc * sizeof(ss_half_edge) + ((size_t)nv + 1) * sizeof(uint32_t);
    size_t rings_bytes = 3 * ((size_t)nv + 1) * sizeof(uint32_t);
    ss_half_edge *scratch = malloc(edges_bytes > rings_bytes ? edges_bytes : rings_bytes);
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
    return ss_topology_build_mt(t, m, 1, err);
}

ss_result ss_topology_build_mt(ss_topology *t, const ss_mesh *m, int threads, ss_error *err)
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
    ss_result r = ss_topology_build_arrays(t, m->num_vertices, nf, fs, fv, threads, err);
    if (r == SS_OK && (r = ss_topology_take_sharpness(t, m, err)) != SS_OK) ss_topology_free(t);
    return r;
}

typedef struct mark_job {
    ss_topology *t;
    uint32_t regular_interior, regular_boundary;
} mark_job;

static void mark_range(void *ctx, uint32_t begin, uint32_t end)
{
    const mark_job *j = ctx;
    ss_topology *t = j->t;
    for (uint32_t v = begin; v < end; v++) {
        uint8_t fl = t->vert_flags[v] & (uint8_t)~SS_VFLAG_EXTRAORDINARY;
        uint32_t k = ss_valence(t, v);
        int ev;
        if (fl & (SS_VFLAG_UNUSED | SS_VFLAG_CORNER)) ev = 0;
        else if (fl & SS_VFLAG_BOUNDARY) ev = k != j->regular_boundary;
        else ev = k != j->regular_interior;
        t->vert_flags[v] = (uint8_t)(fl | (ev ? SS_VFLAG_EXTRAORDINARY : 0));
    }
}

void ss_topology_mark_extraordinary_mt(ss_topology *t, ss_scheme scheme, int threads)
{
    if (!t->vert_start) return; /* a faces-only level: its flags were set when it was built */
    mark_job j = { t, scheme == SS_SCHEME_LOOP ? 6u : 4u, scheme == SS_SCHEME_LOOP ? 4u : 3u };
    ss_parallel_for(t->num_vertices, threads, 16384, mark_range, &j);
}

void ss_topology_mark_extraordinary(ss_topology *t, ss_scheme scheme)
{
    ss_topology_mark_extraordinary_mt(t, scheme, 1);
}

typedef struct valence_job {
    const ss_topology *t;
    uint32_t max; /* atomic: raised once per block */
} valence_job;

static void valence_range(void *ctx, uint32_t begin, uint32_t end)
{
    valence_job *j = ctx;
    uint32_t m = 0;
    for (uint32_t v = begin; v < end; v++) {
        uint32_t k = ss_valence(j->t, v);
        m = k > m ? k : m;
    }
    uint32_t seen = __atomic_load_n(&j->max, __ATOMIC_RELAXED);
    while (m > seen && !__atomic_compare_exchange_n(&j->max, &seen, m, 1, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
    }
}

uint32_t ss_topology_max_valence(const ss_topology *t, int threads)
{
    valence_job j = { t, 0 };
    ss_parallel_for(t->num_vertices, threads, 16384, valence_range, &j);
    return j.max;
}
