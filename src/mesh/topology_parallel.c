/* The level-0 topology over several threads: the serial build's steps
 * (topology_build.h) split so that every array comes out bit for bit as
 * the serial build makes it.
 *
 * Corners are cut into fixed blocks of faces, one per thread (at most 4),
 * each with counters of its own (no atomics: a locked add per corner would
 * cost as much as the serial build).  Edges: each block counts its keys per
 * bucket, the buckets are laid out block after block, each block writes
 * its keys, and every bucket is sorted on its own (keys are unique, so the
 * order of writing does not matter), counted and filled from its first
 * edge.
 * Rings: each block counts its corners and boundary edges per vertex and
 * notes its last boundary corner and its first corner there; merged in
 * block order these are the serial start corners.  On any fault the
 * arrays are dropped and the serial build runs again to name it. */
#include "topology_build.h"
#include "core/parallel.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAX_BLOCKS 4 /* more would cost 16 bytes a vertex each for little: the passes they split are short */

typedef struct par_job {
    ss_topology *t;
    const ss_corner_faces *cf;
    uint32_t nblocks;
    /* per block, nv + 1 each: bucket counters, then the rings' corner
     * counts; then (in the keys' memory, free by then) boundary-edge
     * counts, last boundary corner + 1 (0: none) and first corner
     * (SS_NONE: none) */
    uint32_t *count[MAX_BLOCKS], *bound[MAX_BLOCKS], *last_bc[MAX_BLOCKS], *first_c[MAX_BLOCKS];
    ss_half_edge *he;          /* face_start[nf] keys */
    uint32_t *bucket;          /* nv + 1: first key of each vertex's bucket */
    uint32_t *edge0;           /* nv + 1: first edge of each vertex */
    /* nv + 1 each, merged over the blocks (ncorner and nbound in bucket's
     * and edge0's memory, free by then) */
    uint32_t *ncorner, *nbound, *first;
    int failed;                /* a fault: the serial build names it */
} par_job;

static void block_faces(const par_job *j, uint32_t b, uint32_t *f0, uint32_t *f1)
{
    uint64_t nf = j->t->num_faces;
    *f0 = (uint32_t)(nf * b / j->nblocks);
    *f1 = (uint32_t)(nf * (b + 1) / j->nblocks);
}

static void fail(par_job *j)
{
    __atomic_store_n(&j->failed, 1, __ATOMIC_RELAXED);
}

static void count_keys(void *ctx, uint32_t begin, uint32_t end)
{
    par_job *j = ctx;
    const ss_topology *t = j->t;
    for (uint32_t b = begin; b < end; b++) {
        uint32_t f0, f1, lo, *n = j->count[b];
        block_faces(j, b, &f0, &f1);
        memset(n, 0, ((size_t)t->num_vertices + 1) * sizeof *n);
        for (uint32_t f = f0; f < f1; f++)
            for (uint32_t c = t->face_start[f]; c < t->face_start[f + 1]; c++) {
                (void)ss_corner_key(t, f, c, &lo);
                n[lo]++;
            }
    }
}

static void write_keys(void *ctx, uint32_t begin, uint32_t end)
{
    par_job *j = ctx;
    const ss_topology *t = j->t;
    for (uint32_t b = begin; b < end; b++) {
        uint32_t f0, f1, lo, *at = j->count[b];
        block_faces(j, b, &f0, &f1);
        for (uint32_t f = f0; f < f1; f++)
            for (uint32_t c = t->face_start[f]; c < t->face_start[f + 1]; c++) {
                ss_half_edge h = ss_corner_key(t, f, c, &lo);
                j->he[at[lo]++] = h;
            }
    }
}

static void sort_buckets(void *ctx, uint32_t begin, uint32_t end)
{
    par_job *j = ctx;
    for (uint32_t v = begin; v < end; v++) {
        uint32_t s = j->bucket[v], n = j->bucket[v + 1] - s, over;
        if (n > 1) ss_topo_sort_bucket(j->he + s, n);
        j->edge0[v] = ss_topo_count_edges(j->he + s, n, &over);
        if (over != n) fail(j);
    }
}

static void fill_edges(void *ctx, uint32_t begin, uint32_t end)
{
    par_job *j = ctx;
    for (uint32_t v = begin; v < end; v++) {
        uint32_t s = j->bucket[v], n = j->bucket[v + 1] - s, e = j->edge0[v], bad;
        if (ss_topo_fill_edges(j->t, j->cf, j->he + s, n, v, &e, &bad) != n) fail(j);
    }
}

static void count_corners(void *ctx, uint32_t begin, uint32_t end)
{
    par_job *j = ctx;
    const ss_topology *t = j->t;
    const uint32_t *fs = t->face_start, *fv = t->face_verts;
    size_t n1 = (size_t)t->num_vertices + 1;
    for (uint32_t b = begin; b < end; b++) {
        uint32_t f0, f1, *nc = j->count[b], *nb = j->bound[b], *lb = j->last_bc[b], *fc = j->first_c[b];
        block_faces(j, b, &f0, &f1);
        memset(nc, 0, n1 * sizeof *nc);
        memset(nb, 0, n1 * sizeof *nb);
        memset(lb, 0, n1 * sizeof *lb);
        memset(fc, 0xff, n1 * sizeof *fc); /* SS_NONE */
        for (uint32_t f = f0; f < f1; f++)
            for (uint32_t c = fs[f]; c < fs[f + 1]; c++) {
                uint32_t v = fv[c], e = t->face_edges[c];
                nc[v]++;
                if (fc[v] == SS_NONE) fc[v] = c;
                if (t->edge_faces[2 * e] == SS_NONE || t->edge_faces[2 * e + 1] == SS_NONE) {
                    nb[v]++; /* a boundary edge counts at both ends */
                    nb[fv[ss_next_corner(fs, f, c)]]++;
                    lb[v] = c + 1;
                }
            }
    }
}

/* The serial rule (topology_build.h): the last boundary corner, else the
 * first corner; blocks are in corner order. */
static void merge_counts(void *ctx, uint32_t begin, uint32_t end)
{
    par_job *j = ctx;
    for (uint32_t v = begin; v < end; v++) {
        uint32_t nc = 0, nb = 0, lb = 0, fc = SS_NONE;
        for (uint32_t b = 0; b < j->nblocks; b++) {
            nc += j->count[b][v];
            nb += j->bound[b][v];
            if (j->last_bc[b][v]) lb = j->last_bc[b][v];
            if (fc == SS_NONE) fc = j->first_c[b][v];
        }
        j->ncorner[v] = nc;
        j->nbound[v] = nb;
        j->first[v] = lb ? lb - 1 : fc;
    }
}

static void walk_rings(void *ctx, uint32_t begin, uint32_t end)
{
    par_job *j = ctx;
    if (ss_topo_walk_rings(j->t, j->cf, j->ncorner, j->first, begin, end) != SS_NONE) fail(j);
}

/* The serial prefix sums: bucket layout block after block, first edges. */
static void layout_buckets(par_job *j)
{
    uint32_t nv = j->t->num_vertices, pos = 0;
    for (uint32_t v = 0; v < nv; v++) {
        j->bucket[v] = pos;
        for (uint32_t b = 0; b < j->nblocks; b++) {
            uint32_t n = j->count[b][v];
            j->count[b][v] = pos;
            pos += n;
        }
    }
    j->bucket[nv] = pos;
}

static uint32_t number_edges(par_job *j)
{
    uint32_t nv = j->t->num_vertices, ne = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t n = j->edge0[v];
        j->edge0[v] = ne;
        ne += n;
    }
    return ne;
}

static void drop_derived(ss_topology *t)
{
    uint32_t *fs = t->face_start, *fv = t->face_verts;
    t->face_start = t->face_verts = NULL;
    uint32_t nv = t->num_vertices, nf = t->num_faces;
    int q = t->all_quads, tr = t->all_triangles;
    ss_topology_free(t);
    t->face_start = fs, t->face_verts = fv;
    t->num_vertices = nv, t->num_faces = nf;
    t->all_quads = q, t->all_triangles = tr;
}

int ss_topo_build_parallel(ss_topology *t, const ss_corner_faces *cf, int threads)
{
    uint32_t nv = t->num_vertices, nc = t->face_start[t->num_faces];
    size_t n1 = (size_t)nv + 1;
    par_job j;
    memset(&j, 0, sizeof j);
    j.t = t, j.cf = cf;
    /* one block per thread: every block costs a set of counters (pages a
     * cold run pays for) and a pass over them when they are merged */
    j.nblocks = threads > MAX_BLOCKS ? MAX_BLOCKS : (uint32_t)threads;
    if (j.nblocks > t->num_faces) j.nblocks = t->num_faces;
#if SIZE_MAX / 16 < UINT32_MAX /* 32-bit size_t: the scratch below could overflow (the caller checked nc * 16) */
    if (n1 > SIZE_MAX / sizeof(uint32_t) / (3 * MAX_BLOCKS + 3)) return 0;
#endif
    /* Scratch, the pages fault in on the threads that first write them:
     * the counters (nblocks + 3 arrays of nv + 1), and one block for the
     * keys, then the rings' per-block counters. */
    size_t words = (j.nblocks + 3) * n1, keys = (size_t)nc * sizeof *j.he, rings = 3 * j.nblocks * n1 * sizeof(uint32_t);
    uint32_t *counters = malloc(words * sizeof(uint32_t));
    void *keys_block = malloc(keys > rings ? keys : rings);
    ss_error err;
    int ok = counters && keys_block;
    if (ok) {
        j.he = keys_block;
        for (uint32_t b = 0; b < j.nblocks; b++) {
            uint32_t *r = (uint32_t *)keys_block + 3 * b * n1;
            j.count[b] = counters + b * n1;
            j.bound[b] = r, j.last_bc[b] = r + n1, j.first_c[b] = r + 2 * n1;
        }
        j.bucket = counters + j.nblocks * n1, j.edge0 = j.bucket + n1, j.first = j.edge0 + n1;
        j.ncorner = j.bucket, j.nbound = j.edge0;
        ss_parallel_for(j.nblocks, threads, 1, count_keys, &j);
        layout_buckets(&j);
        ss_parallel_for(j.nblocks, threads, 1, write_keys, &j);
        ss_parallel_for(nv, threads, 4096, sort_buckets, &j);
        ok = !j.failed && ss_topo_alloc_edges(t, number_edges(&j), threads, &err) == SS_OK;
    }
    if (ok) {
        ss_parallel_for(nv, threads, 4096, fill_edges, &j);
        ok = !j.failed;
    }
    if (ok) { /* the keys, buckets and first edges are done with */
        ss_parallel_for(j.nblocks, threads, 1, count_corners, &j);
        ss_parallel_for(nv, threads, 16384, merge_counts, &j);
        ok = ss_topo_ring_offsets(t, j.ncorner, j.nbound, &err) == SS_OK &&
             ss_topo_alloc_rings(t, threads, &err) == SS_OK;
    }
    if (ok) {
        ss_parallel_for(nv, threads, 4096, walk_rings, &j);
        ok = !j.failed;
    }
    free(counters);
    free(keys_block);
    if (!ok) drop_derived(t);
    return ok;
}
