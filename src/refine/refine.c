/* Uniform refinement: child faces, child topology, and the stencils that map
 * a level's vertices to its children, from the rules in src/rules/.
 * Child vertex and face order are documented in subshade/refine.h. */
#include "subshade/refine.h"
#include "mesh/topology_internal.h"
#include "refine/child_topology.h"
#include "refine/vertex_hood.h"
#include "mesh/sharpness.h"
#include "refine/stencil_builder.h"
#include "refine/stencil_gen.h"
#include "rules/rules.h"
#include "core/alloc.h"
#include "core/parallel.h"

#include <assert.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* Scratch rows: indices and weights for one stencil row. */
typedef struct row_buf {
    uint32_t *idx;
    double   *w;
    double   *ew, *fw; /* mask scratch: edge and face weights (twice the valence: a sharp
                          vertex's child mask in the second half) */
    float    *sharp;   /* sharpness scratch: twice the valence */
    size_t    cap, mask_cap;
} row_buf;

static int row_reserve(row_buf *b, size_t n, size_t mask_n)
{
    if (n > b->cap) {
        size_t cap = n * 2;
        uint32_t *i = realloc(b->idx, cap * sizeof *i);
        if (!i) return -1;
        b->idx = i;
        double *w = realloc(b->w, cap * sizeof *w);
        if (!w) return -1;
        b->w = w;
        b->cap = cap;
    }
    if (mask_n > b->mask_cap) {
        size_t cap = mask_n * 2;
        double *e = realloc(b->ew, 2 * cap * sizeof *e);
        if (!e) return -1;
        b->ew = e;
        double *f = realloc(b->fw, 2 * cap * sizeof *f);
        if (!f) return -1;
        b->fw = f;
        float *sh = realloc(b->sharp, 2 * cap * sizeof *sh);
        if (!sh) return -1;
        b->sharp = sh;
        b->mask_cap = cap;
    }
    return 0;
}

static void row_free(row_buf *b)
{
    free(b->idx);
    free(b->w);
    free(b->ew);
    free(b->fw);
    free(b->sharp);
}

/* Drop zero weights so rows (and interned runs) stay short; kept (may be
 * NULL) receives the layout position of every entry kept. */
static uint32_t compact(row_buf *b, uint32_t n, uint32_t *kept)
{
    uint32_t m = 0;
    for (uint32_t i = 0; i < n; i++)
        if (b->w[i] != 0.0) {
            b->idx[m] = b->idx[i];
            b->w[m] = b->w[i];
            if (kept) kept[m] = i;
            m++;
        }
    return m;
}

/* Rows whose weights depend only on a small key (valence, boundary, corner;
 * or edge kind) are computed and interned once: later rows with the key just
 * gather their indices.  Valid where every face is a quad (Catmull-Clark) or
 * a triangle (Loop), so the row layout is fixed by the key. */
typedef struct cached_row {
    uint32_t  offset, n;
    uint32_t *kept;      /* layout positions of the n kept entries (rows can exceed 65535) */
    int       full;      /* every layout entry kept: the layout is the row */
} cached_row;

typedef struct row_cache {
    cached_row *rows;
    uint32_t    count;
} row_cache;

static int cache_init(row_cache *c, uint32_t count)
{
    /* count only once the rows exist: cache_free walks count rows */
    c->rows = calloc(count ? count : 1, sizeof *c->rows);
    c->count = c->rows ? count : 0;
    return c->rows ? 0 : -1;
}

static void cache_free(row_cache *c)
{
    for (uint32_t i = 0; i < c->count; i++) free(c->rows[i].kept);
    free(c->rows);
}

/* i mod k for i < 2 k: a division in these loops sat between two
 * dependent loads of every generated row (rows are rebuilt on each apply). */
static inline uint32_t wrap(uint32_t i, uint32_t k)
{
    return i >= k ? i - k : i;
}

/* The layout of v's vertex point row (see vertex_row) into idx (room for
 * 1 + k + the corners of v's faces beyond 3 each); returns its length. */
static uint32_t vertex_row_index(const ss_topology *t, uint32_t v, ss_scheme scheme, const ss_hood *h, uint32_t *idx)
{
    uint32_t rs = t->vert_start[v], k = (uint32_t)h->num_edges, nfc = (uint32_t)h->num_faces;
    idx[0] = v;
    for (uint32_t i = 0; i < k; i++) idx[1 + i] = ss_edge_other(t, t->vert_edges[rs + i], v);
    uint32_t n = 1 + k;
    if (scheme != SS_SCHEME_CATMARK) return n;
    if (t->all_quads) { /* face f starts at corner 4 f */
        for (uint32_t i = 0; i < nfc; i++)
            idx[n++] = t->face_verts[4 * (size_t)t->vert_faces[rs + i] + ((t->vert_in_face[rs + i] + 2u) & 3u)];
        return n;
    }
    for (uint32_t i = 0; i < nfc; i++) {
        uint32_t f = t->vert_faces[rs + i];
        uint32_t fs = t->face_start[f], kf = t->face_start[f + 1] - fs, c = t->vert_in_face[rs + i];
        for (uint32_t j = 2; j + 1 < kf; j++) idx[n++] = t->face_verts[fs + wrap(c + j, kf)];
    }
    return n;
}

/* The vertex mask of v (OpenSubdiv's rules) into m, over b's mask scratch. */
static void vertex_mask(const ss_topology *t, uint32_t v, ss_scheme scheme, ss_boundary boundary, const ss_hood *h,
                        row_buf *b, ss_mask *m)
{
    *m = (ss_mask){ 0, b->ew, b->fw, 0, 0 };
    if (ss_level_is_sharp(t)) { /* OpenSubdiv's rules for creases and corners (src/rules/crease.c) */
        ss_crease_hood c;
        ss_level_crease_hood(t, v, boundary, b->sharp, &c);
        ss_mask child = { 0, b->ew + b->mask_cap, b->fw + b->mask_cap, 0, 0 };
        ss_crease_vertex_mask(scheme == SS_SCHEME_CATMARK, h, &c, m, &child);
    } else if (scheme == SS_SCHEME_CATMARK) ss_catmark_vertex_mask(h, m);
    else ss_loop_vertex_mask(h, m);
}

/* Vertex point row in parent vertices.  Layout: v, the far ends of the ring
 * edges, then the remaining corners of each ring face (for quads: the
 * opposite corner); a face's weight (on its centroid) is spread over its
 * corners, merged into the entries above.  Weights only when want_weights.
 * sparse: leave out the remaining corners of faces whose weight is 0 (a
 * crease or corner rule), so a vertex of a huge polygon costs its ring, not
 * the polygon; the entries left out would have weight 0. */
static int vertex_row(const ss_topology *t, uint32_t v, ss_scheme scheme, ss_boundary boundary,
                      int want_weights, int sparse, row_buf *b, uint32_t *n_out)
{
    ss_hood h = ss_vertex_hood(t, v, boundary);
    uint32_t rs = t->vert_start[v], k = (uint32_t)h.num_edges, nfc = (uint32_t)h.num_faces;
    ss_mask m = { 0 };
    if (sparse) {
        if (row_reserve(b, 1 + k, k)) return -1;
        vertex_mask(t, v, scheme, boundary, &h, b, &m);
    }
    size_t extra = 0;
    if (scheme == SS_SCHEME_CATMARK)
        for (uint32_t i = 0; i < nfc; i++) {
            uint32_t f = t->vert_faces[rs + i];
            if (!sparse || (i < (uint32_t)m.num_faces && m.face[i] != 0.0))
                extra += t->face_start[f + 1] - t->face_start[f] - 3;
        }
    if (row_reserve(b, 1 + k + extra, k)) return -1;
    uint32_t n;
    if (!sparse) n = vertex_row_index(t, v, scheme, &h, b->idx);
    else {
        n = 1 + k;
        b->idx[0] = v;
        for (uint32_t i = 0; i < k; i++) b->idx[1 + i] = ss_edge_other(t, t->vert_edges[rs + i], v);
        for (uint32_t i = 0; scheme == SS_SCHEME_CATMARK && i < nfc; i++) {
            if (!(i < (uint32_t)m.num_faces && m.face[i] != 0.0)) continue;
            uint32_t f = t->vert_faces[rs + i];
            uint32_t fs = t->face_start[f], kf = t->face_start[f + 1] - fs, c = t->vert_in_face[rs + i];
            for (uint32_t j = 2; j + 1 < kf; j++) b->idx[n++] = t->face_verts[fs + wrap(c + j, kf)];
        }
    }
    *n_out = n;
    if (!want_weights) return 0;
    m.edge = b->ew, m.face = b->fw; /* the scratch may have moved */
    if (!sparse) vertex_mask(t, v, scheme, boundary, &h, b, &m);
    b->w[0] = m.vertex;
    for (uint32_t i = 0; i < k; i++) b->w[1 + i] = i < (uint32_t)m.num_edges ? m.edge[i] : 0.0;
    for (uint32_t i = 1 + k; i < n; i++) b->w[i] = 0.0;
    for (uint32_t i = 0, o = 1 + k; i < nfc; i++) {
        uint32_t f = t->vert_faces[rs + i], kf = t->face_start[f + 1] - t->face_start[f];
        double share = i < (uint32_t)m.num_faces ? m.face[i] / (double)kf : 0.0;
        b->w[0] += share;               /* v itself */
        b->w[1 + i] += share;           /* next corner = far end of ring edge i */
        b->w[1 + (i + 1) % k] += share; /* previous corner = far end of ring edge i+1 */
        if (sparse && share == 0.0) continue;
        for (uint32_t j = 2; j + 1 < kf; j++) b->w[o++] = share;
    }
    return 0;
}

/* The layout of edge e's row (see edge_row) into idx; returns its length. */
static uint32_t edge_row_index(const ss_topology *t, const uint32_t *ec, uint32_t e, uint32_t *idx)
{
    uint32_t c0 = ec[2 * e], c1 = ec[2 * e + 1];
    idx[0] = t->edge_verts[2 * e];
    idx[1] = t->edge_verts[2 * e + 1];
    if (c0 == SS_NONE || c1 == SS_NONE) return 2;
    const uint32_t *fv = t->face_verts;
    if (t->all_triangles) { /* the corner opposite e precedes its leading corner */
        idx[2] = fv[ss_tri_prev(c0)];
        idx[3] = fv[ss_tri_prev(c1)];
        return 4;
    }
    if (t->all_quads) {
        idx[2] = fv[ss_quad_step(c0, 2)], idx[3] = fv[ss_quad_step(c0, 3)];
        idx[4] = fv[ss_quad_step(c1, 2)], idx[5] = fv[ss_quad_step(c1, 3)];
        return 6;
    }
    uint32_t n = 2;
    for (uint32_t s = 0; s < 2; s++) {
        uint32_t f = t->edge_faces[2 * e + s];
        uint32_t fs = t->face_start[f], kf = t->face_start[f + 1] - fs, ci = ec[2 * e + s] - fs;
        for (uint32_t j = 2; j < kf; j++) idx[n++] = fv[fs + wrap(ci + j, kf)];
    }
    return n;
}

/* Edge point row.  Layout: the two ends, then the other corners of the face
 * on side 0 and on side 1 (Loop: the single opposite corner). */
static int edge_row(const ss_topology *t, const uint32_t *ec, uint32_t e, int cc, row_buf *b, uint32_t *n_out)
{
    int bnd = ss_edge_is_boundary(ec, e);
    size_t need = 2;
    if (!bnd)
        for (uint32_t s = 0; s < 2; s++) {
            uint32_t f = t->edge_faces[2 * e + s];
            need += t->face_start[f + 1] - t->face_start[f] - 2;
        }
    if (row_reserve(b, need, ss_level_is_sharp(t) ? 1 + ss_valence(t, t->edge_verts[2 * e]) +
                                                        ss_valence(t, t->edge_verts[2 * e + 1]) : 1))
        return -1;
    double vw[2], fw[2];
    if (ss_level_is_sharp(t)) /* the edge's sharpness and its child's rule (src/rules/crease.c) */
        ss_crease_edge_mask(cc, ss_level_edge(t, e), ss_level_edge_child_rule(t, e, b->sharp), vw, fw);
    else if (cc) ss_catmark_edge_mask(bnd, vw, fw);
    else ss_loop_edge_mask(bnd, vw, fw);
    uint32_t n = edge_row_index(t, ec, e, b->idx);
    b->w[0] = vw[0];
    b->w[1] = vw[1];
    if (!bnd)
        for (uint32_t s = 0, o = 2; s < 2; s++) {
            uint32_t f = t->edge_faces[2 * e + s], kf = t->face_start[f + 1] - t->face_start[f];
            /* Catmull-Clark: the centroid's weight spread over the face's corners;
             * Loop: the corner opposite the edge */
            double share = cc ? fw[s] / (double)kf : fw[s];
            if (cc) {
                b->w[0] += share;
                b->w[1] += share;
            }
            for (uint32_t j = 2; j < kf; j++) b->w[o++] = share;
        }
    *n_out = n;
    return 0;
}

/* ---- fixed-layout levels: weights per key first, then indices in parallel ---- */

static uint32_t vertex_key(const ss_topology *t, uint32_t v, ss_boundary boundary)
{
    uint8_t fl = t->vert_flags[v];
    if (fl & SS_VFLAG_UNUSED) return 0; /* valence 0: the row is the vertex itself */
    return 4 * ss_valence(t, v) + ((fl & SS_VFLAG_BOUNDARY) ? 2u : 0u) +
           ((boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER)) ? 1u : 0u);
}

/* Intern the weights of the row in b (full layout of n entries) as cache
 * entry cr. */
static ss_result cache_fill(ss_stencil_builder *sb, cached_row *cr, row_buf *b, uint32_t n, ss_error *err)
{
    cr->kept = malloc((size_t)n * sizeof *cr->kept + 1);
    if (!cr->kept) return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
    cr->n = compact(b, n, cr->kept);
    cr->full = cr->n == n;
    return ss_sb_intern(sb, cr->n, b->w, &cr->offset, err);
}

/* Where the indices of a fixed-layout table's rows come from: the level,
 * and the kept layout positions of each row kind (pass 1 of stencils_fixed).
 * Pass 2 writes every row from it; a generated table (faces-only last level)
 * keeps it and rebuilds rows when they are applied. */
struct ss_stencil_gen {
    const ss_topology *t;   /* parent level (owned by the refiner) */
    const uint32_t *ec;     /* its edge corners: the level's own (edge_corners) or owned */
    int owns_ec;            /* 1: ec was computed for the generator and is freed with it */
    ss_scheme scheme;
    ss_boundary boundary;
    row_cache vcache, ecache;
    uint32_t edge_row0;     /* first edge row */
    uint32_t face_off;      /* weights of a Catmull-Clark face row (4 x 1/4) */
};

/* Row r's indices: written to out, or (face rows) a pointer into the
 * level's faces; *n its length and *woff its weights' offset.  lay: room
 * for the row's full layout (1 + 2 k + 8). */
static const uint32_t *cached_row_indices(const ss_stencil_gen *g, uint32_t r, uint32_t *out, uint32_t *lay,
                                          uint32_t *n, uint32_t *woff)
{
    const ss_topology *t = g->t;
    uint32_t nv = t->num_vertices;
    const cached_row *cr;
    if (r < nv) {
        if (t->vert_flags[r] & SS_VFLAG_UNUSED) { /* valence 0: the row is the vertex itself (key 0) */
            *n = g->vcache.rows[0].n, *woff = g->vcache.rows[0].offset;
            out[0] = r;
            return out;
        }
        ss_hood h = ss_vertex_hood(t, r, g->boundary);
        cr = &g->vcache.rows[vertex_key(t, r, g->boundary)];
        vertex_row_index(t, r, g->scheme, &h, cr->full ? out : lay);
    } else if (r < g->edge_row0) { /* Catmull-Clark face point: the quad's corners */
        *n = 4, *woff = g->face_off;
        return t->face_verts + t->face_start[r - nv];
    } else {
        uint32_t e = r - g->edge_row0;
        cr = &g->ecache.rows[ss_edge_is_boundary(g->ec, e)];
        edge_row_index(t, g->ec, e, cr->full ? out : lay);
    }
    *n = cr->n, *woff = cr->offset;
    if (cr->full) return out; /* out has room: the row is the whole layout */
    for (uint32_t i = 0; i < cr->n; i++) out[i] = lay[cr->kept[i]];
    return out;
}

const uint32_t *ss_stencil_gen_row(const ss_stencil_gen *g, uint32_t r, uint32_t *scratch, uint32_t *n,
                                   uint32_t *weight_offset)
{
    uint32_t lay[SS_STENCILS_ROW_SCRATCH]; /* full layouts fit: valence <= SS_STENCIL_GEN_MAX_VALENCE */
    return cached_row_indices(g, r, scratch, lay, n, weight_offset);
}

typedef struct fill_ctx {
    const ss_stencil_gen *g;
    ss_stencils *st;
    size_t row_cap;
    int failed; /* scratch allocation failed in some chunk */
} fill_ctx;

/* Pass 2 of stencils_fixed: rows [begin, end) into the index array. */
static void fill_rows(void *ctx, uint32_t begin, uint32_t end)
{
    fill_ctx *c = ctx;
    uint32_t *lay = malloc(c->row_cap * sizeof *lay);
    if (!lay) {
        c->failed = 1;
        return;
    }
    for (uint32_t r = begin; r < end; r++) {
        uint32_t *out = c->st->index + c->st->row_start[r], n, woff;
        const uint32_t *row = cached_row_indices(c->g, r, out, lay, &n, &woff);
        if (row != out) memcpy(out, row, n * sizeof *out);
    }
    free(lay);
}

const uint32_t *ss_stencil_gen_edge_corners(const ss_stencil_gen *g)
{
    return g->ec;
}

void ss_stencil_gen_free(ss_stencil_gen *g)
{
    if (!g) return;
    if (g->owns_ec) free((void *)g->ec);
    cache_free(&g->vcache);
    cache_free(&g->ecache);
    free(g);
}

/* Pass 1 of stencils_fixed in three steps: the kinds (keys) present and
 * the smallest vertex or edge of each, by a scan split over threads; each
 * kind's weights once, in key order (a handful of kinds, serial); then
 * every row's length and weight offset, split over threads again. */
typedef struct kinds_job {
    const ss_topology *t;
    const uint32_t *ec;
    ss_boundary boundary;
    uint32_t nkeys;
    uint32_t *vrep;         /* per vertex key: its smallest vertex, or SS_NONE */
    uint32_t erep[2];       /* per edge kind (interior, boundary): its smallest edge */
    const row_cache *vcache, *ecache;
    ss_stencil_builder *sb;
    uint32_t edge_row0, face_off;
    int failed;
    pthread_mutex_t lock;
} kinds_job;

static void vertex_kinds(void *ctx, uint32_t begin, uint32_t end)
{
    kinds_job *j = ctx;
    uint32_t *first = malloc((size_t)j->nkeys * sizeof *first);
    if (!first) {
        __atomic_store_n(&j->failed, 1, __ATOMIC_RELAXED);
        return;
    }
    for (uint32_t k = 0; k < j->nkeys; k++) first[k] = SS_NONE;
    for (uint32_t v = begin; v < end; v++) {
        uint32_t key = vertex_key(j->t, v, j->boundary);
        if (first[key] == SS_NONE) first[key] = v;
    }
    pthread_mutex_lock(&j->lock);
    for (uint32_t k = 0; k < j->nkeys; k++)
        if (first[k] < j->vrep[k]) j->vrep[k] = first[k];
    pthread_mutex_unlock(&j->lock);
    free(first);
}

static void edge_kinds(void *ctx, uint32_t begin, uint32_t end)
{
    kinds_job *j = ctx;
    uint32_t first[2] = { SS_NONE, SS_NONE };
    for (uint32_t e = begin; e < end; e++) {
        int bnd = ss_edge_is_boundary(j->ec, e);
        if (first[bnd] == SS_NONE) first[bnd] = e;
    }
    pthread_mutex_lock(&j->lock);
    for (int k = 0; k < 2; k++)
        if (first[k] < j->erep[k]) j->erep[k] = first[k];
    pthread_mutex_unlock(&j->lock);
}

static void vertex_rows(void *ctx, uint32_t begin, uint32_t end)
{
    kinds_job *j = ctx;
    for (uint32_t v = begin; v < end; v++) {
        const cached_row *cr = &j->vcache->rows[vertex_key(j->t, v, j->boundary)];
        ss_sb_set_row(j->sb, v, cr->n, cr->offset);
    }
}

static void face_rows(void *ctx, uint32_t begin, uint32_t end)
{
    kinds_job *j = ctx;
    for (uint32_t f = begin; f < end; f++) ss_sb_set_row(j->sb, j->t->num_vertices + f, 4, j->face_off);
}

static void edge_rows(void *ctx, uint32_t begin, uint32_t end)
{
    kinds_job *j = ctx;
    for (uint32_t e = begin; e < end; e++) {
        const cached_row *cr = &j->ecache->rows[ss_edge_is_boundary(j->ec, e)];
        ss_sb_set_row(j->sb, j->edge_row0 + e, cr->n, cr->offset);
    }
}

static ss_result pass1(const ss_topology *t, const uint32_t *ec, ss_scheme scheme, ss_boundary boundary,
                       int threads, row_buf *b, row_cache *vcache, row_cache *ecache, ss_stencil_builder *sb,
                       uint32_t *face_off, ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, ne = t->num_edges;
    int cc = scheme == SS_SCHEME_CATMARK;
    kinds_job j = { t, ec, boundary, vcache->count, NULL, { SS_NONE, SS_NONE }, vcache, ecache, sb,
                    nv + (cc ? nf : 0), 0, 0, PTHREAD_MUTEX_INITIALIZER };
    ss_result r = SS_OK;
    if (!(j.vrep = malloc((size_t)j.nkeys * sizeof *j.vrep))) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (uint32_t k = 0; k < j.nkeys; k++) j.vrep[k] = SS_NONE;
    ss_parallel_for(nv, threads, 16384, vertex_kinds, &j);
    ss_parallel_for(ne, threads, 16384, edge_kinds, &j);
    if (j.failed) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (uint32_t k = 0; k < j.nkeys && r == SS_OK; k++) {
        uint32_t v = j.vrep[k], n = 1;
        if (v == SS_NONE) continue;
        if (t->vert_flags[v] & SS_VFLAG_UNUSED) {
            b->idx[0] = v;
            b->w[0] = 1.0;
        } else if (vertex_row(t, v, scheme, boundary, 1, 0, b, &n)) {
            r = ss_error_set(err, SS_ERR_NOMEM, "out of memory");
            break;
        }
        r = cache_fill(sb, &vcache->rows[k], b, n, err);
    }
    for (int k = 0; k < 2 && r == SS_OK; k++) {
        uint32_t n;
        if (j.erep[k] == SS_NONE) continue;
        if (edge_row(t, ec, j.erep[k], cc, b, &n)) r = ss_error_set(err, SS_ERR_NOMEM, "out of memory");
        else r = cache_fill(sb, &ecache->rows[k], b, n, err);
    }
    if (cc && r == SS_OK) {
        for (int i = 0; i < 4; i++) b->w[i] = 0.25;
        r = ss_sb_intern(sb, 4, b->w, &j.face_off, err);
    }
    *face_off = j.face_off;
    if (r != SS_OK || !sb->s->row_start) goto done; /* a generated table keeps no row lengths */
    ss_parallel_for(nv, threads, 16384, vertex_rows, &j);
    if (cc) ss_parallel_for(nf, threads, 16384, face_rows, &j);
    ss_parallel_for(ne, threads, 16384, edge_rows, &j);
done:
    free(j.vrep);
    pthread_mutex_destroy(&j.lock);
    return r;
}

static ss_result stencils_fixed(const ss_topology *t, const uint32_t *ec, ss_scheme scheme, ss_boundary boundary,
                                uint32_t maxk, int threads, ss_stencil_builder *sb, ss_stencil_gen *gen,
                                ss_error *err)
{
    uint32_t edge_row0 = t->num_vertices + (scheme == SS_SCHEME_CATMARK ? t->num_faces : 0);
    row_buf b = { 0 };
    row_cache vcache = { 0 }, ecache = { 0 };
    ss_result r = SS_OK;
    size_t row_cap = 1 + 2 * (size_t)maxk + 8;
    if (row_reserve(&b, row_cap, maxk + 1) || cache_init(&vcache, 4 * (maxk + 1)) || cache_init(&ecache, 2)) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory");
        goto done;
    }
    /* pass 1: each key's weights once; every row's length and weights */
    uint32_t face_off = 0;
    r = pass1(t, ec, scheme, boundary, threads, &b, &vcache, &ecache, sb, &face_off, err);
    if (r == SS_OK && !gen) r = ss_sb_layout(sb, err);
    if (r != SS_OK) goto done;
    ss_stencil_gen rows = { .t = t, .ec = ec, .scheme = scheme, .boundary = boundary, .vcache = vcache,
                            .ecache = ecache, .edge_row0 = edge_row0, .face_off = face_off };
    if (gen) { /* no stored indices: the caches move to the generator (it takes ec in refine_level) */
        *gen = rows;
        vcache = (row_cache){ 0 }, ecache = (row_cache){ 0 };
        goto done;
    }
    /* pass 2: indices, in parallel */
    fill_ctx c = { &rows, sb->s, row_cap, 0 };
    ss_parallel_for(sb->s->num_rows, threads, 8192, fill_rows, &c);
    if (c.failed) r = ss_error_set(err, SS_ERR_NOMEM, "out of memory");
done:
    cache_free(&vcache);
    cache_free(&ecache);
    row_free(&b);
    return r;
}

/* ---- any level: rows one after another, weights interned per row ---- */

static ss_result stencils_generic(const ss_topology *t, const uint32_t *ec, ss_scheme scheme, ss_boundary boundary,
                                  ss_stencil_builder *sb, ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, ne = t->num_edges;
    int cc = scheme == SS_SCHEME_CATMARK;
    row_buf b = { 0 };
    ss_result r = SS_OK;
    for (uint32_t v = 0; v < nv && r == SS_OK; v++) {
        uint32_t n = 1;
        if (t->vert_flags[v] & SS_VFLAG_UNUSED) { /* keeps its data */
            if (row_reserve(&b, 1, 1)) goto nomem;
            b.idx[0] = v;
            b.w[0] = 1.0;
        } else if (vertex_row(t, v, scheme, boundary, 1, 1, &b, &n)) {
            goto nomem;
        }
        r = ss_sb_add_row(sb, compact(&b, n, NULL), b.idx, b.w, err);
    }
    for (uint32_t f = 0; cc && f < nf && r == SS_OK; f++) {
        uint32_t fs = t->face_start[f], k = t->face_start[f + 1] - fs;
        if (row_reserve(&b, k, 1)) goto nomem;
        for (uint32_t i = 0; i < k; i++) {
            b.idx[i] = t->face_verts[fs + i];
            b.w[i] = 1.0 / (double)k;
        }
        r = ss_sb_add_row(sb, k, b.idx, b.w, err);
    }
    for (uint32_t e = 0; e < ne && r == SS_OK; e++) {
        uint32_t n;
        if (edge_row(t, ec, e, cc, &b, &n)) goto nomem;
        r = ss_sb_add_row(sb, compact(&b, n, NULL), b.idx, b.w, err);
    }
    row_free(&b);
    return r;
nomem:
    row_free(&b);
    return ss_error_set(err, SS_ERR_NOMEM, "out of memory refining %u faces", nf);
}

ss_result ss_refine_child_vertices(const ss_topology *t, ss_scheme scheme, uint32_t *num_vertices, ss_error *err)
{
    uint32_t nf = t->num_faces, nc = t->face_start[nf];
    int cc = scheme == SS_SCHEME_CATMARK;
    uint64_t cnv = (uint64_t)t->num_vertices + (cc ? nf : 0) + t->num_edges;
    if (cnv > SS_MAX_INDEX || (cc ? 4ull * nc : 12ull * nf) > SS_MAX_INDEX)
        return ss_error_set(err, SS_ERR_LIMIT,
                            "refining %u faces would exceed %u vertices, faces or corners", nf, SS_MAX_INDEX);
    *num_vertices = (uint32_t)cnv;
    return SS_OK;
}

static ss_result refine_level(const ss_topology *t, const ss_refine_options *o, int faces_only, ss_topology *child,
                              ss_stencils *st, ss_error *err)
{
    uint32_t nv = t->num_vertices, nf = t->num_faces, ne = t->num_edges;
    uint32_t nc = t->face_start[nf];
    int cc = o->scheme == SS_SCHEME_CATMARK;
    uint32_t cnv;
    ss_result lim = ss_refine_child_vertices(t, o->scheme, &cnv, err);
    if (lim != SS_OK) return lim;
    uint32_t maxk = ss_topology_max_valence(t, o->threads);
    /* Edge corners: the level's own when it has them (level 0), else derived. */
    uint32_t *ec_made = NULL;
    const uint32_t *ec = t->edge_corners;
    if (!ec) {
        if (!(ec_made = ss_alloc_array((size_t)ne * 2 + 1, sizeof(uint32_t))))
            return ss_error_set(err, SS_ERR_NOMEM, "out of memory refining %u faces", nf);
        ss_edge_corners(t, ec_made, o->threads);
        ec = ec_made;
    }
    ss_stencil_builder sb;
    size_t hint = (size_t)(cc ? 9ull * nv + nc + 6ull * ne : 7ull * nv + 4ull * ne);
    /* sharp levels take the generic path: their rows depend on more than the vertex kind */
    int fixed = (cc ? t->all_quads : t->all_triangles) && !ss_level_is_sharp(t);
    /* The last step into a faces-only level keeps no index array: its rows
     * are generated from this level when applied (about 25 bytes per child
     * face less). */
    ss_stencil_gen *gen = NULL;
    if (faces_only && fixed && !o->keep_last_stencils && maxk <= SS_STENCIL_GEN_MAX_VALENCE &&
        !(gen = calloc(1, sizeof *gen))) {
        free(ec_made);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory refining %u faces", nf);
    }
    ss_result r = gen ? ss_sb_init_generated(&sb, st, (uint32_t)cnv, nv, err)
                      : ss_sb_init(&sb, st, (uint32_t)cnv, nv, fixed ? 1 : hint, err);
    if (r == SS_OK) {
        if (fixed) r = stencils_fixed(t, ec, o->scheme, o->boundary, maxk, o->threads, &sb, gen, err);
        else r = stencils_generic(t, ec, o->scheme, o->boundary, &sb, err);
        if (r == SS_OK) ss_sb_finish(&sb);
        else ss_sb_abort(&sb);
    }
    if (gen && r == SS_OK) {
        free(st->index);
        st->index = NULL;
        st->gen = gen; /* stencils_fixed filled it */
        gen->owns_ec = ec_made != NULL; /* ec_made is the generator's now (freed with st) */
        ec_made = NULL;
    } else if (gen) {
        ss_stencil_gen_free(gen);
    } else if (r == SS_OK && faces_only) {
        /* stored rows into a faces-only level: a generator that only keeps
         * ec, for the limit off this level (ss_limit_eval would
         * rebuild it: a pass over every edge) */
        if ((st->gen = calloc(1, sizeof *st->gen))) {
            st->gen->t = t, st->gen->ec = ec, st->gen->scheme = o->scheme, st->gen->boundary = o->boundary;
            st->gen->owns_ec = ec_made != NULL;
            ec_made = NULL;
        }
    }
    if (r == SS_OK) {
        if (faces_only) r = ss_child_faces_only(t, ec, o->scheme, child, o->threads, err);
        else r = cc ? ss_child_topology_catmark(t, ec, child, o->threads, err)
                    : ss_child_topology_loop(t, ec, child, o->threads, err);
        if (r == SS_OK) r = ss_level_child_sharpness(t, nv + (cc ? nf : 0), child, err);
        if (r != SS_OK) ss_stencils_free(st);
    }
    free(ec_made);
    return r;
}

void ss_refiner_free(ss_refiner *r)
{
    if (!r) return;
    if (r->level)
        for (int l = 0; l <= r->levels; l++) ss_topology_free(&r->level[l]);
    if (r->stencils)
        for (int l = 0; l < r->levels; l++) ss_stencils_free(&r->stencils[l]);
    free(r->level);
    free(r->stencils);
    memset(r, 0, sizeof *r);
}

uint64_t ss_refine_estimate_bytes(const ss_mesh *m, const ss_refine_options *opts)
{
    ss_refine_options o = opts ? *opts : (ss_refine_options){ 0 };
    double v = m->num_vertices, f = m->num_faces, c = m->face_start ? m->face_start[m->num_faces] : 0;
    double e = c / 2.0 + 1.0, total = 0.0;
    /* a k-gon's face point row holds its k corners once, which the
     * stencils' entries per vertex below already cover */
    for (int l = 0;; l++) {
        /* topology: faces, corners (verts + edges), edges (verts + faces), rings, flags;
         * stencils ~ 10 entries per vertex; data: positions in double */
        double rings = c + v;
        int lite = l == o.levels && l > 0 && o.faces_only_last_level; /* faces only */
        if (lite) total += 4 * (f + 1) + 4 * c + v;
        else total += 4 * (f + 1) + 8 * c + 16 * e + 4 * (v + 1) + 10 * rings + v;
        total += 8 * v + (lite && !o.keep_last_stencils ? 0 : 4 * 10 * v) + 24 * v; /* rows generated */
        if (l == o.levels) break;
        double nv, nf, nc, ne;
        if (o.scheme == SS_SCHEME_LOOP) {
            nv = v + e;
            nf = 4 * f;
            nc = 12 * f;
            ne = 2 * e + 3 * f;
        } else {
            nv = v + f + e;
            nf = c;
            nc = 4 * c;
            ne = 2 * e + c;
        }
        v = nv, f = nf, c = nc, e = ne;
    }
    total *= 1.2; /* temporaries while building a level */
    return total > 1.8e19 ? UINT64_MAX : (uint64_t)total;
}

ss_result ss_refiner_build(ss_refiner *r, const ss_mesh *m, const ss_refine_options *opts, ss_error *err)
{
    memset(r, 0, sizeof *r);
    ss_refine_options o = opts ? *opts : (ss_refine_options){ 0 };
    if (o.levels < 0 || o.levels > SS_MAX_LEVEL)
        return ss_error_set(err, SS_ERR_ARG, "levels must be between 0 and %d (got %d)", SS_MAX_LEVEL, o.levels);
    if (o.scheme != SS_SCHEME_CATMARK && o.scheme != SS_SCHEME_LOOP)
        return ss_error_set(err, SS_ERR_ARG, "unknown subdivision scheme %d", (int)o.scheme);
    if (o.boundary != SS_BOUNDARY_CORNER && o.boundary != SS_BOUNDARY_EDGE)
        return ss_error_set(err, SS_ERR_ARG, "unknown boundary mode %d", (int)o.boundary);
    if (o.scheme == SS_SCHEME_LOOP && m->face_start)
        for (uint32_t f = 0; f < m->num_faces; f++)
            if (m->face_start[f + 1] - m->face_start[f] != 3) {
                if (m->face_line && m->face_line[f])
                    return ss_error_set(err, SS_ERR_SCHEME,
                                        "%s:%u: face %u has %u corners: Loop subdivision needs triangles "
                                        "(use Catmull-Clark, or triangulate it: --triangulate)",
                                        m->source_name ? m->source_name : "mesh", m->face_line[f], f,
                                        m->face_start[f + 1] - m->face_start[f]);
                return ss_error_set(err, SS_ERR_SCHEME,
                                    "face %u has %u corners: Loop subdivision needs triangles "
                                    "(use Catmull-Clark, or triangulate it: --triangulate)",
                                    f, m->face_start[f + 1] - m->face_start[f]);
            }
    r->opts = o;
    r->level = calloc((size_t)o.levels + 1, sizeof *r->level);
    r->stencils = calloc((size_t)o.levels + 1, sizeof *r->stencils);
    if (!r->level || !r->stencils) {
        ss_refiner_free(r);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
    }
    ss_result res = ss_topology_build_mt(&r->level[0], m, o.threads, err);
    if (res != SS_OK) {
        ss_refiner_free(r);
        return res;
    }
    ss_topology_mark_extraordinary_mt(&r->level[0], o.scheme, o.threads);
    for (int l = 0; l < o.levels; l++) {
        int faces_only = o.faces_only_last_level && l + 1 == o.levels;
        res = refine_level(&r->level[l], &o, faces_only, &r->level[l + 1], &r->stencils[l], err);
        if (res != SS_OK) {
            ss_refiner_free(r);
            return res;
        }
        r->levels = l + 1;
        if (!faces_only) ss_topology_mark_extraordinary_mt(&r->level[l + 1], o.scheme, o.threads); /* else set already */
    }
    return SS_OK;
}

const ss_stencils *ss_refiner_stencils(const ss_refiner *r, int l)
{
    assert(l >= 0 && l < r->levels);
    return &r->stencils[l];
}

ss_result ss_refine_data(const ss_refiner *r, int from, int to, const double *src, size_t width,
                         double **out, ss_error *err)
{
    *out = NULL;
    if (from < 0 || to < from || to > r->levels || width == 0)
        return ss_error_set(err, SS_ERR_ARG, "cannot refine data from level %d to level %d of %d", from, to,
                            r->levels);
    /* the last level has the most vertices: no product below can overflow */
    if (width > (SIZE_MAX / sizeof(double) - 1) / ((size_t)r->level[to].num_vertices + 1))
        return ss_error_set(err, SS_ERR_LIMIT, "%zu values per vertex at %u vertices do not fit in memory", width,
                            r->level[to].num_vertices);
    if (from == to) { /* nothing to refine: the caller still gets its own copy */
        size_t n = (size_t)r->level[from].num_vertices * width;
        double *copy = ss_alloc_array(n + 1, sizeof *copy);
        if (!copy) return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
        memcpy(copy, src, n * sizeof *copy);
        *out = copy;
        return SS_OK;
    }
    /* The first step reads src itself: a copy of it would only add its
     * pages (first touches are most of a small cold run). */
    const double *prev = src;
    double *cur = NULL;
    for (int l = from; l < to; l++) {
        size_t m = (size_t)r->level[l + 1].num_vertices * width;
        double *next = ss_alloc_array(m + 1, sizeof *next);
        if (!next) {
            free(cur);
            return ss_error_set(err, SS_ERR_NOMEM, "out of memory refining data to level %d", l + 1);
        }
        ss_alloc_populate(next, m * sizeof *next, r->opts.threads); /* the apply writes all of it */
        ss_stencils_apply(&r->stencils[l], prev, width, next, width, width, r->opts.threads);
        free(cur);
        prev = cur = next;
    }
    *out = cur;
    return SS_OK;
}
