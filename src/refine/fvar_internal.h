/* src/refine/fvar_internal.h - the layout of a face-varying channel's
 * per-level topology (subshade/refine.h's ss_fvar_topology is opaque), the
 * neighbourhood look-ups and the stencil row builder shared by the
 * refinement (fvar.c, fvar_topology.c) and the limit (src/limit/fvar_limit.c). */
#ifndef SS_REFINE_FVAR_INTERNAL_H
#define SS_REFINE_FVAR_INTERNAL_H
#include "subshade/refine.h"
#include "refine/child_topology.h"
#include "rules/fvar.h"
#include "rules/rules.h"
#include "refine/vertex_hood.h"

enum { ET_MISMATCH = 1, ET_LINEAR = 2 }; /* edge tags: a seam; linear boundary constraint */

/* A level's face-varying topology.  Slots are a vertex's values, numbered
 * vertex by vertex; on refined levels slot s is value s, on level 0 slot s
 * holds the caller's value slot_value[s]. */
struct ss_fvar_topology {
    uint32_t  num_slots;
    uint32_t *slot_start; /* num_vertices + 1 */
    uint32_t *slot_value; /* level 0 only */
    uint8_t  *tag;        /* per slot: SS_FVT_* */
    uint16_t *span_start, *span_size; /* per slot: its run of ring faces (creases) */
    uint8_t  *edge_tag;   /* per edge, NULL on a level without edges */
};

/* The value slot s holds. */
static inline uint32_t ss_fvar_value_of(const ss_fvar_topology *a, uint32_t s)
{
    return a->slot_value ? a->slot_value[s] : s;
}

/* The corner of v in its ring face i. */
static inline uint32_t ss_fvar_ring_corner(const ss_topology *t, uint32_t v, uint32_t i)
{
    uint32_t j = t->vert_start[v] + i;
    return t->face_start[t->vert_faces[j]] + t->vert_in_face[j];
}

/* Faces around v (one fewer than its edges on the boundary). */
static inline uint32_t ss_fvar_ring_faces(const ss_topology *t, uint32_t v)
{
    uint32_t k = ss_valence(t, v);
    return (t->vert_flags[v] & SS_VFLAG_BOUNDARY) ? k - 1 : k;
}

/* The value at the far end of ring edge i of v, seen from v's side (the
 * edge carries no seam where this is asked). */
static inline uint32_t ss_fvar_edge_value(const ss_topology *t, const uint32_t *cv, uint32_t v, uint32_t i)
{
    uint32_t nf = ss_fvar_ring_faces(t, v);
    if (i < nf) {
        uint32_t f = t->vert_faces[t->vert_start[v] + i];
        return cv[ss_corner_next(t, f, ss_fvar_ring_corner(t, v, i))];
    }
    uint32_t f = t->vert_faces[t->vert_start[v] + i - 1];
    return cv[ss_corner_prev(t, f, ss_fvar_ring_corner(t, v, i - 1))];
}

/* The two values a crease value of v is smoothed with: along the leading
 * edge of its span's first face and the trailing edge of its last. */
static inline void ss_fvar_crease_ends(const ss_topology *t, const ss_fvar_topology *a, const uint32_t *cv,
                                       uint32_t v, uint32_t s, uint32_t end[2])
{
    uint32_t nf = ss_fvar_ring_faces(t, v), st = a->span_start[s], last = (st + a->span_size[s] - 1u) % nf;
    uint32_t f0 = t->vert_faces[t->vert_start[v] + st], f1 = t->vert_faces[t->vert_start[v] + last];
    end[0] = cv[ss_corner_next(t, f0, ss_fvar_ring_corner(t, v, st))];
    end[1] = cv[ss_corner_prev(t, f1, ss_fvar_ring_corner(t, v, last))];
}

/* fvar_topology.c: free a level's topology; allocate its per-slot arrays (0 or -1). */
void ss_fvar_topo_free(ss_fvar_topology *a);
int  ss_fvar_topo_alloc_slots(ss_fvar_topology *a, uint32_t n);
/* The slot of v holding value x (one of v's). */
uint32_t ss_fvar_slot_of(const ss_fvar_topology *a, uint32_t v, uint32_t x);
/* Level 0's seams, slots and value tags from the caller's corner values. */
ss_result ss_fvar_analyze_base(ss_fvar_topology *a, const ss_topology *t, const uint32_t *cv, const ss_fvar_mode *m,
                               ss_boundary boundary, ss_error *err);

/* ---- stencil rows (fvar_rows.c) ----------------------------------------- */

typedef struct ss_fvar_rows {
    uint32_t  n, num;      /* rows added, rows planned */
    uint32_t *start;       /* num + 1 */
    uint32_t *idx;
    double   *w;
    size_t    len, cap;
    int       oom;
} ss_fvar_rows;

int  ss_fvar_rows_init(ss_fvar_rows *r, uint32_t num);  /* 0, or -1 out of memory */
void ss_fvar_rows_free(ss_fvar_rows *r);
void ss_fvar_rows_add(ss_fvar_rows *r, uint32_t i, double w); /* an entry of the open row (w = 0 dropped) */
void ss_fvar_rows_end(ss_fvar_rows *r);                       /* close the open row */
/* The table of the num rows over num_src sources (r is freed). */
ss_result ss_fvar_rows_finish(ss_fvar_rows *r, uint32_t num_src, ss_stencils **out, ss_error *err);

/* Scratch for masks: weights and sharpness for twice the largest valence. */
typedef struct ss_fvar_scratch {
    double *ew, *fw, *cew, *cfw, *span;
    float  *sharp;
    uint32_t cap;
} ss_fvar_scratch;
int  ss_fvar_scratch_init(ss_fvar_scratch *s, uint32_t maxk); /* 0, or -1 out of memory */
void ss_fvar_scratch_free(ss_fvar_scratch *s);
#endif
