/* src/limit/limit_masks.h - the limit masks of a level, one per vertex kind.
 *
 * On an all-quad (Catmull-Clark) or all-triangle (Loop) level a vertex's
 * limit masks depend only on its key: valence, boundary and sharp corner.
 * The cache holds, per key present in the level, the layout positions kept
 * (layout: the vertex, the far ends of its ring edges, then for
 * Catmull-Clark the vertex opposite it in each ring quad) and the three
 * weight runs (position, tangent u, tangent v) over them. */
#ifndef SS_LIMIT_MASKS_H
#define SS_LIMIT_MASKS_H
#include "subshade/mesh.h"

typedef struct ss_limit_kind {
    int       valid;
    uint32_t  n;        /* entries kept */
    uint32_t *kept;     /* n layout positions (a valence-k layout has up to 2k + 1) */
    int       full;     /* every layout position kept (kept[i] = i): the layout is the row */
    double   *w[3];     /* n weights each: position, tangent u, tangent v */
} ss_limit_kind;

typedef struct ss_limit_masks {
    int            cc;        /* Catmull-Clark (else Loop) */
    ss_boundary    boundary;
    uint32_t       max_valence;
    uint32_t       num_kinds;
    ss_limit_kind *kind;      /* indexed by ss_limit_key (then the own kinds) */
    double        *scratch;   /* working space of ss_limit_masks_add */
    uint32_t      *own_kind;  /* NULL, or per vertex of a sharp level: the kind of its own for a
                                 crease or corner that sharpness brings, SS_NONE elsewhere */
} ss_limit_masks;

/* Compute the masks of every kind present in t (which must suit the scheme). */
ss_result ss_limit_masks_build(ss_limit_masks *lm, const ss_topology *t, ss_scheme scheme, ss_boundary boundary,
                               ss_error *err);
/* Or kind by kind: an empty cache for valences up to max_valence, then the
 * kind of each (valence, SS_VFLAG_* flags) met (no-op when present).  On
 * failure lm is freed. */
ss_result ss_limit_masks_init(ss_limit_masks *lm, ss_scheme scheme, ss_boundary boundary, uint32_t max_valence,
                              ss_error *err);
ss_result ss_limit_masks_add(ss_limit_masks *lm, uint32_t valence, uint8_t flags, ss_error *err);
/* Then, on a level with sharpness, a kind of its own for every vertex that
 * sharpness makes a crease or corner (lm->own_kind): sharp(ctx, v, buf,
 * rule, a, b) says which (ss_level_sharp_limit; buf has room for
 * 2 * lm->max_valence), valence(ctx, v) and flags[v] give the vertex's kind.
 * On failure lm is freed. */
typedef struct ss_limit_sharp_src {
    uint32_t num_vertices;
    int (*sharp)(const void *ctx, uint32_t v, float *buf, ss_vertex_rule *rule, int *a, int *b);
    uint32_t (*valence)(const void *ctx, uint32_t v);
    const uint8_t *flags;
    const void *ctx;
} ss_limit_sharp_src;
ss_result ss_limit_masks_add_sharp(ss_limit_masks *lm, const ss_limit_sharp_src *src, ss_error *err);
void ss_limit_masks_free(ss_limit_masks *lm);

static inline uint32_t ss_limit_key_of(uint32_t valence, uint8_t fl, ss_boundary boundary)
{
    if (fl & SS_VFLAG_UNUSED) return 0;
    return 4 * valence + ((fl & SS_VFLAG_BOUNDARY) ? 2u : 0u) +
           ((boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER)) ? 1u : 0u);
}
static inline uint32_t ss_limit_key(const ss_topology *t, uint32_t v, ss_boundary boundary)
{
    return ss_limit_key_of(ss_valence(t, v), t->vert_flags[v], boundary);
}
/* The kind of v in masks built by ss_limit_masks_build for t. */
static inline uint32_t ss_limit_kind_of(const ss_limit_masks *lm, const ss_topology *t, uint32_t v)
{
    if (lm->own_kind && lm->own_kind[v] != SS_NONE) return lm->own_kind[v];
    return ss_limit_key(t, v, lm->boundary);
}

/* Where a limit table build takes its rows from: key(ctx, v) is vertex v's
 * ss_limit_key; gather(ctx, v, kind, row, scratch) writes v's kind->n kept
 * entries to row (scratch: room for 2 * lm->max_valence + 2 entries). */
typedef struct ss_limit_rows {
    uint32_t (*key)(const void *ctx, uint32_t v);
    void (*gather)(const void *ctx, uint32_t v, const ss_limit_kind *k, uint32_t *row, uint32_t *scratch);
    const void *ctx;
    const ss_limit_masks *lm;
} ss_limit_rows;

struct ss_limit_stencils;
/* The three limit tables of nv vertices from src (filled with up to
 * `threads` threads; the same tables for any count).  ls is overwritten. */
ss_result ss_limit_tables_build(struct ss_limit_stencils *ls, const ss_limit_rows *src, uint32_t nv, int threads,
                                ss_error *err);

/* ss_limit_eval at a faces-only last level (r->levels >= 1): each
 * vertex's ring read off the parent (limit_refined.c). */
struct ss_refiner;
struct ss_limit_desc;
ss_result ss_limit_eval_from_parent(const struct ss_refiner *r, const struct ss_limit_desc *d, ss_error *err);

/* Write the kept entries of v's layout to idx (room for the kind's n);
 * returns n. */
static inline uint32_t ss_limit_gather(const ss_limit_masks *lm, const ss_topology *t, uint32_t v,
                                       const ss_limit_kind *k, uint32_t *idx)
{
    uint32_t rs = t->vert_start[v], kv = ss_valence(t, v);
    for (uint32_t i = 0; i < k->n; i++) {
        uint32_t p = k->kept[i];
        if (p == 0) idx[i] = v;
        else if (p <= kv) idx[i] = ss_edge_other(t, t->vert_edges[rs + p - 1], v);
        else {
            /* Catmull-Clark levels are all quads, so face f starts at 4 f:
             * one dependent (cache-missing) load less than face_start[f] */
            uint32_t j = rs + p - 1 - kv, f = t->vert_faces[j];
            idx[i] = t->face_verts[4 * (size_t)f + ((t->vert_in_face[j] + 2u) & 3u)];
        }
    }
    (void)lm;
    return k->n;
}
#endif
