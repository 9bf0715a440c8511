/* Topology: edges, ordered vertex rings and flags, built once per level
 * (see subshade/mesh.h for the ring order). */
#include "subshade/mesh.h"
#include "topology_internal.h"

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
    memset(t, 0, sizeof *t);
}

/* Half-edge of corner c of face f: from face_verts[c] to the next corner. */
typedef struct half_edge {
    uint32_t lo, hi;   /* sorted end vertices */
    uint32_t corner;   /* global corner index */
} half_edge;

static int cmp_hi(const void *a, const void *b)
{
    const half_edge *x = a, *y = b;
    if (x->hi != y->hi) return x->hi < y->hi ? -1 : 1;
    return x->corner < y->corner ? -1 : (x->corner > y->corner);
}

/* cmp_hi's order (a total one: corners are unique) */
static int before_hi(const half_edge *x, const half_edge *y)
{
    return x->hi != y->hi ? x->hi < y->hi : x->corner < y->corner;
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
        qsort(h, n, sizeof *h, cmp_hi);
        return;
    }
    for (uint32_t i = 1; i < n; i++) {
        half_edge x = h[i];
        uint32_t j = i;
        for (; j > 0 && before_hi(&x, &h[j - 1]); j--) h[j] = h[j - 1];
        h[j] = x;
    }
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
 * face_edges, edge_verts, edge_faces and edge_corner (per side: the corner of
 * the half-edge, SS_NONE on a boundary). */
static ss_result build_edges(ss_topology *t, const uint32_t *corner_face, uint32_t **edge_corner_out,
                             ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, nc = t->face_start[nf];
    const uint32_t *fs = t->face_start, *fv = t->face_verts;
    half_edge *he = malloc((size_t)nc * sizeof *he + 1);
    uint32_t *bucket = calloc((size_t)nv + 1, sizeof *bucket);
    if (!he || !bucket) { free(he); free(bucket); return ss_error_set(err, SS_ERR_NOMEM, "out of memory building edges"); }
    for (uint32_t f = 0; f < nf; f++)
        for (uint32_t c = fs[f]; c < fs[f + 1]; c++) {
            uint32_t a = fv[c], b = fv[next_corner(fs, f, c)];
            bucket[(a < b ? a : b) + 1]++;
        }
    for (uint32_t v = 0; v < nv; v++) bucket[v + 1] += bucket[v];
    for (uint32_t f = 0; f < nf; f++)
        for (uint32_t c = fs[f]; c < fs[f + 1]; c++) {
            uint32_t a = fv[c], b = fv[next_corner(fs, f, c)];
            uint32_t lo = a < b ? a : b;
            half_edge h = { lo, a < b ? b : a, c };
            he[bucket[lo]++] = h;
        }
    /* bucket[v] is now the end of v's bucket; restore starts on the fly */
    uint32_t ne = 0, start = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t end = bucket[v];
        if (end - start > 1) sort_bucket(he + start, end - start);
        for (uint32_t i = start; i < end;) {
            uint32_t j = i + 1;
            while (j < end && he[j].hi == he[i].hi) j++;
            if (j - i > 2) {
                uint32_t f = corner_face[he[i].corner];
                ss_error_set(err, SS_ERR_TOPOLOGY,
                             "edge (%u,%u) is used by %u faces (non-manifold), e.g. face %u",
                             he[i].lo, he[i].hi, j - i, f);
                free(he); free(bucket);
                return SS_ERR_TOPOLOGY;
            }
            ne++;
            i = j;
        }
        start = end;
    }
    t->num_edges = ne;
    t->edge_verts = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->edge_faces = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    uint32_t *edge_corner = malloc((size_t)ne * 2 * sizeof(uint32_t) + 1);
    t->face_edges = malloc((size_t)nc * sizeof(uint32_t) + 1);
    if (!t->edge_verts || !t->edge_faces || !edge_corner || !t->face_edges) {
        free(he); free(bucket); free(edge_corner);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory building edges");
    }
    uint32_t e = 0;
    start = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t end = bucket[v];
        for (uint32_t i = start; i < end;) {
            uint32_t j = i + 1;
            while (j < end && he[j].hi == he[i].hi) j++;
            t->edge_verts[2 * e] = he[i].lo;
            t->edge_verts[2 * e + 1] = he[i].hi;
            t->edge_faces[2 * e] = t->edge_faces[2 * e + 1] = SS_NONE;
            edge_corner[2 * e] = edge_corner[2 * e + 1] = SS_NONE;
            for (uint32_t k = i; k < j; k++) {
                uint32_t c = he[k].corner;
                /* side 0: the face runs lo -> hi along the edge; side 1: hi -> lo */
                int side = fv[c] == he[k].lo ? 0 : 1;
                if (edge_corner[2 * e + side] != SS_NONE) {
                    ss_error_set(err, SS_ERR_TOPOLOGY,
                                 "faces %u and %u run through edge (%u,%u) in the same direction "
                                 "(inconsistent orientation)",
                                 corner_face[edge_corner[2 * e + side]], corner_face[c], he[k].lo, he[k].hi);
                    free(he); free(bucket); free(edge_corner);
                    return SS_ERR_TOPOLOGY;
                }
                edge_corner[2 * e + side] = c;
                t->edge_faces[2 * e + side] = corner_face[c];
                t->face_edges[c] = e;
            }
            e++;
            i = j;
        }
        start = end;
    }
    free(he);
    free(bucket);
    *edge_corner_out = edge_corner;
    return SS_OK;
}

/* The corner of the face on the other side of edge e, starting at vertex v
 * (the other face runs v -> ... along e), or SS_NONE. */
static uint32_t corner_leaving(const ss_topology *t, const uint32_t *edge_corner, uint32_t e, uint32_t v)
{
    int side = t->edge_verts[2 * e] == v ? 0 : 1; /* side whose half-edge starts at v */
    return edge_corner[2 * e + side];
}

/* Order the rings: walk from face to face across each face's trailing edge at
 * v, which yields counter-clockwise order (ring edge i+1 = trailing edge of
 * ring face i = leading edge of ring face i+1). */
static ss_result build_rings(ss_topology *t, const uint32_t *corner_face, const uint32_t *edge_corner,
                             ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, nc = t->face_start[nf];
    const uint32_t *fs = t->face_start, *fv = t->face_verts;
    uint32_t *ncorner = calloc((size_t)nv + 1, sizeof(uint32_t));
    uint32_t *nbound = calloc((size_t)nv + 1, sizeof(uint32_t));
    uint32_t *first = malloc(((size_t)nv + 1) * sizeof(uint32_t));
    ss_result r = SS_OK;
    t->vert_flags = calloc((size_t)nv + 1, 1);
    t->vert_start = malloc(((size_t)nv + 1) * sizeof(uint32_t));
    if (!ncorner || !nbound || !first || !t->vert_flags || !t->vert_start) goto nomem;
    for (uint32_t v = 0; v < nv; v++) first[v] = SS_NONE;
    /* a start corner per vertex: one whose leading edge is on the boundary, if any */
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = fv[c], e = t->face_edges[c];
        ncorner[v]++;
        int is_boundary = t->edge_faces[2 * e] == SS_NONE || t->edge_faces[2 * e + 1] == SS_NONE;
        if (is_boundary) {
            /* a boundary edge counts once at each end: at its start here, at its end below */
            nbound[v]++;
            nbound[fv[next_corner(fs, corner_face[c], c)]]++;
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
            r = ss_error_set(err, SS_ERR_TOPOLOGY,
                             "vertex %u is non-manifold: %u boundary edges meet there (its faces form more than "
                             "one fan)", v, nbound[v]);
            goto out;
        }
        int boundary = nbound[v] == 2;
        total += ncorner[v] + (boundary ? 1u : 0u);
        if (total > SS_MAX_INDEX) {
            r = ss_error_set(err, SS_ERR_LIMIT, "too many ring entries (more than %u)", SS_MAX_INDEX);
            goto out;
        }
        if (boundary) t->vert_flags[v] |= SS_VFLAG_BOUNDARY;
        if (boundary && ncorner[v] == 1) t->vert_flags[v] |= SS_VFLAG_CORNER;
        if (ncorner[v] + (boundary ? 1u : 0u) > SS_MAX_VALENCE) {
            r = ss_error_set(err, SS_ERR_LIMIT, "vertex %u has valence %u, above the limit %u", v,
                             ncorner[v] + (boundary ? 1u : 0u), SS_MAX_VALENCE);
            goto out;
        }
    }
    t->vert_start[nv] = (uint32_t)total;
    t->vert_edges = malloc((size_t)total * sizeof(uint32_t) + 1);
    t->vert_faces = malloc((size_t)total * sizeof(uint32_t) + 1);
    t->vert_in_face = malloc((size_t)total * sizeof(uint16_t) + 1);
    if (!t->vert_edges || !t->vert_faces || !t->vert_in_face) goto nomem;
    for (uint32_t v = 0; v < nv; v++) {
        if (ncorner[v] == 0) continue;
        uint32_t slot = t->vert_start[v], end = t->vert_start[v + 1];
        uint32_t c = first[v];
        uint32_t visited = 0;
        for (;;) {
            uint32_t f = corner_face[c];
            t->vert_edges[slot] = t->face_edges[c];
            t->vert_faces[slot] = f;
            t->vert_in_face[slot] = (uint16_t)(c - fs[f]);
            slot++;
            visited++;
            uint32_t trailing = t->face_edges[prev_corner(fs, f, c)];
            uint32_t nc2 = corner_leaving(t, edge_corner, trailing, v);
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
        if (visited != ncorner[v] || slot != end) {
            r = ss_error_set(err, SS_ERR_TOPOLOGY, "vertex %u is non-manifold: its %u faces form more than one fan",
                             v, ncorner[v]);
            goto out;
        }
    }
    goto out;
nomem:
    r = ss_error_set(err, SS_ERR_NOMEM, "out of memory building vertex rings");
out:
    free(ncorner);
    free(nbound);
    free(first);
    return r;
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
    uint32_t *corner_face = malloc((size_t)nc * sizeof(uint32_t) + 1);
    uint32_t *edge_corner = NULL;
    ss_result r = SS_OK;
    if (!corner_face) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory building topology");
        goto done;
    }
    t->all_quads = t->all_triangles = 1;
    for (uint32_t f = 0; f < nf; f++) {
        uint32_t k = face_start[f + 1] - face_start[f];
        if (face_start[f + 1] < face_start[f] || k < 3 || k > SS_MAX_FACE_SIZE) {
            r = ss_error_set(err, SS_ERR_TOPOLOGY, "face %u has %u corners", f, k);
            goto done;
        }
        if (k != 4) t->all_quads = 0;
        if (k != 3) t->all_triangles = 0;
        for (uint32_t c = face_start[f]; c < face_start[f + 1]; c++) {
            if (face_verts[c] >= nv) {
                r = ss_error_set(err, SS_ERR_TOPOLOGY, "face %u refers to vertex %u of %u", f,
                                 face_verts[c], nv);
                goto done;
            }
            corner_face[c] = f;
        }
    }
    r = build_edges(t, corner_face, &edge_corner, err);
    if (r == SS_OK) r = build_rings(t, corner_face, edge_corner, err);
done:
    free(corner_face);
    free(edge_corner);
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
