/* src/mesh/topology_build.h - the steps of building a level-0 topology,
 * shared by the serial build (topology.c) and the parallel one
 * (topology_parallel.c), so that both give the same arrays bit for bit.
 *
 * Edges are numbered by (lower end, upper end); each vertex's ring starts
 * at its last corner (in corner order) whose leading edge is on the
 * boundary, else at its first corner. */
#ifndef SS_TOPOLOGY_BUILD_H
#define SS_TOPOLOGY_BUILD_H
#include "subshade/mesh.h"

#include <stdint.h>

/* Half-edge of a corner as one key: its upper end vertex in the high word,
 * the corner (global index) in the low one.  The lower end is the bucket
 * it sits in, so a key is 8 bytes, and keys order by (hi, corner), a total
 * order: corners are unique, so any sort puts a bucket in the same order. */
typedef uint64_t ss_half_edge;
#define SS_HE_HI(h) ((uint32_t)((h) >> 32))
#define SS_HE_CORNER(h) ((uint32_t)(h))

/* Face of corner c: c / k when every face has k = 3 or 4 corners (no table
 * then: its pages are most of what a small cold run costs), else a table. */
typedef struct ss_corner_faces {
    const uint32_t *table; /* NULL when k is 3 or 4 */
    uint32_t k;
} ss_corner_faces;

static inline uint32_t ss_face_of(const ss_corner_faces *cf, uint32_t c)
{
    if (cf->k == 4) return c >> 2;
    if (cf->k == 3) return c / 3;
    return cf->table[c];
}

static inline uint32_t ss_next_corner(const uint32_t *fs, uint32_t f, uint32_t c)
{
    return c + 1 == fs[f + 1] ? fs[f] : c + 1;
}

/* The key of corner c of face f: its edge's upper end and c; *lo gets the
 * lower end (the bucket). */
static inline ss_half_edge ss_corner_key(const ss_topology *t, uint32_t f, uint32_t c, uint32_t *lo)
{
    uint32_t a = t->face_verts[c], b = t->face_verts[ss_next_corner(t->face_start, f, c)];
    *lo = a < b ? a : b;
    return (ss_half_edge)(a < b ? b : a) << 32 | c;
}

/* Sort one bucket of keys in place. */
void ss_topo_sort_bucket(ss_half_edge *h, uint32_t n);

/* Edges in the sorted bucket he[0, n) of vertex v.  *run_over gets the
 * first key of an edge used by more than two faces, or n when there is
 * none. */
uint32_t ss_topo_count_edges(const ss_half_edge *he, uint32_t n, uint32_t *run_over);

/* Allocates edge_verts, edge_faces, edge_corners (2 ne each) and
 * face_edges (face_start[nf]), pages faulted in over `threads` threads. */
ss_result ss_topo_alloc_edges(ss_topology *t, uint32_t ne, int threads, ss_error *err);

/* Writes the edges of vertex v's sorted bucket he[0, n), numbered from
 * *next_edge (which gets the number after them): both ends, both sides'
 * faces and corners, and face_edges of their corners.  Returns n, or the
 * index of the key whose side was taken already (two faces run through
 * the edge in the same direction), *bad_edge then that edge. */
uint32_t ss_topo_fill_edges(ss_topology *t, const ss_corner_faces *cf, const ss_half_edge *he, uint32_t n,
                            uint32_t v, uint32_t *next_edge, uint32_t *bad_edge);

/* Ring offsets and flags from each vertex's corner and boundary-edge
 * counts: allocates vert_flags and vert_start, sets vert_start and the
 * unused, boundary and corner flags, and checks the fans and limits (the
 * message names the first vertex at fault). */
ss_result ss_topo_ring_offsets(ss_topology *t, const uint32_t *ncorner, const uint32_t *nbound, ss_error *err);

/* Allocates vert_edges, vert_faces and vert_in_face for vert_start[nv]
 * entries, pages faulted in over `threads` threads. */
ss_result ss_topo_alloc_rings(ss_topology *t, int threads, ss_error *err);

/* Walks the rings of vertices [v0, v1) from their start corners first[],
 * filling vert_edges, vert_faces and vert_in_face.  Returns the first
 * vertex whose faces form more than one fan, or SS_NONE. */
uint32_t ss_topo_walk_rings(ss_topology *t, const ss_corner_faces *cf, const uint32_t *ncorner,
                            const uint32_t *first, uint32_t v0, uint32_t v1);

/* The edges and rings of t (faces, counts and flags all_quads and
 * all_triangles set) over `threads` threads.  Returns 1 when built; 0 when
 * the mesh has a fault or memory ran out, with every array it made freed,
 * so that the serial build can run and name the fault. */
int ss_topo_build_parallel(ss_topology *t, const ss_corner_faces *cf, int threads);

#endif
