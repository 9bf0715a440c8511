/* Welding coincident vertices (see ss_mesh_weld in subshade/mesh.h): a grid of cells as wide as
 * the tolerance, so each vertex is compared with the vertices of its own and the 26 cells
 * around it only; vertices closer than the tolerance join one cluster (union-find, the lowest
 * index its root). */
#include "subshade/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct cell_key { int64_t k[3]; uint32_t v; } cell_key;

static int key_cmp(const void *a, const void *b)
{
    const cell_key *x = a, *y = b;
    for (int d = 0; d < 3; d++)
        if (x->k[d] != y->k[d]) return x->k[d] < y->k[d] ? -1 : 1;
    return x->v < y->v ? -1 : x->v > y->v;
}

static int64_t cell_of(double x, double h)
{
    double c = floor(x / h);
    return c > 4e18 ? (int64_t)4e18 : c < -4e18 ? (int64_t)-4e18 : (int64_t)c;
}

static uint32_t find(uint32_t *parent, uint32_t v)
{
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

/* The bounding box diagonal of the vertices. */
static double diagonal(const ss_mesh *m)
{
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (uint32_t v = 0; v < m->num_vertices; v++) {
        for (int d = 0; d < 3; d++) {
            double x = m->positions[3 * (size_t)v + d];
            lo[d] = fmin(lo[d], x), hi[d] = fmax(hi[d], x);
        }
    }
    if (!(hi[0] >= lo[0])) return 0;
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* parent[v]: v's cluster root (v itself when alone); vertices outside mask stay alone.
   -1 out of memory. */
static int cluster(const ss_mesh *m, double tolerance, const uint8_t *mask, uint32_t *parent)
{
    uint32_t nv = m->num_vertices, n = 0;
    for (uint32_t v = 0; v < nv; v++) parent[v] = v;
    double eps = tolerance * diagonal(m);
    double h = eps > 0 && isfinite(eps) ? eps : 1.0; /* tolerance 0: equal positions only */
    cell_key *keys = malloc(((size_t)nv + 1) * sizeof *keys);
    if (!keys) return -1;
    for (uint32_t v = 0; v < nv; v++) {
        if (mask && !mask[v]) continue;
        const double *p = m->positions + 3 * (size_t)v;
        keys[n++] = (cell_key){ { cell_of(p[0], h), cell_of(p[1], h), cell_of(p[2], h) }, v };
    }
    qsort(keys, n, sizeof *keys, key_cmp);
    for (uint32_t i = 0; i < n; i++) {
        const double *p = m->positions + 3 * (size_t)keys[i].v;
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dz = -1; dz <= 1; dz++) {
                    cell_key want = { { keys[i].k[0] + dx, keys[i].k[1] + dy, keys[i].k[2] + dz }, 0 };
                    size_t lo = 0, hi = n; /* first key of that cell */
                    while (lo < hi) {
                        size_t mid = (lo + hi) / 2;
                        if (key_cmp(&keys[mid], &want) < 0) lo = mid + 1;
                        else hi = mid;
                    }
                    for (size_t j = lo; j < n && !memcmp(keys[j].k, want.k, sizeof want.k); j++) {
                        uint32_t u = keys[j].v;
                        if (u >= keys[i].v) continue; /* each pair once */
                        const double *q = m->positions + 3 * (size_t)u;
                        double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                    (p[2] - q[2]) * (p[2] - q[2]);
                        if (!(d2 <= eps * eps)) continue;
                        uint32_t a = find(parent, u), b = find(parent, keys[i].v);
                        if (a != b) parent[a > b ? a : b] = a < b ? a : b;
                    }
                }
    }
    free(keys);
    for (uint32_t v = 0; v < nv; v++) parent[v] = find(parent, v);
    return 0;
}

uint32_t ss_mesh_coincident(const ss_mesh *m, double tolerance, const uint8_t *mask)
{
    uint32_t *parent = malloc(((size_t)m->num_vertices + 1) * sizeof *parent), n = 0;
    if (!parent || cluster(m, tolerance, mask, parent)) {
        free(parent);
        return SS_NONE;
    }
    for (uint32_t v = 0; v < m->num_vertices; v++) n += parent[v] != v;
    free(parent);
    return n;
}

ss_result ss_mesh_weld(ss_mesh *m, double tolerance, uint32_t *merged, ss_error *err)
{
    if (merged) *merged = 0;
    if (!(tolerance >= 0) || !isfinite(tolerance))
        return ss_error_set(err, SS_ERR_ARG, "weld: tolerance %g must be 0 or more", tolerance);
    uint32_t nv = m->num_vertices, nc = m->face_start[m->num_faces];
    uint32_t *parent = malloc(((size_t)nv + 1) * sizeof *parent), *index = malloc(((size_t)nv + 1) * sizeof *index);
    if (!parent || !index || cluster(m, tolerance, NULL, parent)) {
        free(parent), free(index);
        return ss_error_set(err, SS_ERR_NOMEM, "weld: out of memory for %u vertices", nv);
    }
    uint32_t n = 0;
    for (uint32_t v = 0; v < nv; v++)
        if (parent[v] == v) index[v] = n++;
    /* a face that would hold a vertex twice is refused before anything changes: stamp[root] is
       the last face seen at that cluster, through vertex who[root] */
    uint32_t *stamp = malloc(2 * ((size_t)nv + 1) * sizeof *stamp), *who = stamp + nv + 1;
    if (!stamp) {
        free(parent), free(index);
        return ss_error_set(err, SS_ERR_NOMEM, "weld: out of memory for %u vertices", nv);
    }
    for (uint32_t v = 0; v < nv; v++) stamp[v] = SS_NONE;
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            uint32_t v = m->face_verts[c], r = parent[v];
            if (stamp[r] == f && who[r] != v) {
                ss_result res = ss_error_set(err, SS_ERR_TOPOLOGY,
                                             "%s:%u: welding merges vertices %u and %u of face %u: use a smaller tolerance",
                                             m->source_name ? m->source_name : "mesh", m->face_line ? m->face_line[f] : 0,
                                             who[r], v, f);
                free(parent), free(index), free(stamp);
                return res;
            }
            stamp[r] = f, who[r] = v;
        }
    free(stamp);
    for (uint32_t c = 0; c < nc; c++) m->face_verts[c] = index[parent[m->face_verts[c]]];
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t to = index[parent[v]];
        if (parent[v] == v) memmove(m->positions + 3 * (size_t)to, m->positions + 3 * (size_t)v, 3 * sizeof *m->positions);
        if (m->vertex_sharpness) {
            float s = m->vertex_sharpness[v];
            if (parent[v] == v) m->vertex_sharpness[to] = s;
            else if (s > m->vertex_sharpness[to]) m->vertex_sharpness[to] = s;
        }
    }
    if (merged) *merged = nv - n;
    m->num_vertices = n;
    free(parent), free(index);
    return SS_OK;
}
