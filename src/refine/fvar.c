/* Face-varying refinement (subshade/refine.h): per level, which vertices a
 * seam splits into several values and the tags of those values (as
 * OpenSubdiv's Vtr::FVarLevel and FVarRefinement keep them), the child
 * level's corner values, and the stencils between levels.  The rules come
 * from src/rules/fvar.c (seam values) and the vertex rules (values without
 * a seam). */
#include "subshade/refine.h"
#include "subshade/limit.h"
#include "refine/child_topology.h"
#include "mesh/sharpness.h"
#include "mesh/topology_internal.h"
#include "rules/fvar.h"
#include "rules/rules.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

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

static void topo_free(ss_fvar_topology *a)
{
    free(a->slot_start);
    free(a->slot_value);
    free(a->tag);
    free(a->span_start);
    free(a->span_size);
    free(a->edge_tag);
    memset(a, 0, sizeof *a);
}

static int topo_alloc_slots(ss_fvar_topology *a, uint32_t n)
{
    a->num_slots = n;
    a->tag = calloc((size_t)n + 1, 1);
    a->span_start = calloc((size_t)n + 1, sizeof *a->span_start);
    a->span_size = calloc((size_t)n + 1, sizeof *a->span_size);
    return a->tag && a->span_start && a->span_size ? 0 : -1;
}

static inline uint32_t slot_val(const ss_fvar_topology *a, uint32_t s)
{
    return a->slot_value ? a->slot_value[s] : s;
}

/* The corner of v in its ring face i. */
static inline uint32_t ring_corner(const ss_topology *t, uint32_t v, uint32_t i)
{
    uint32_t j = t->vert_start[v] + i;
    return t->face_start[t->vert_faces[j]] + t->vert_in_face[j];
}

static inline uint32_t ring_faces(const ss_topology *t, uint32_t v)
{
    uint32_t k = ss_valence(t, v);
    return (t->vert_flags[v] & SS_VFLAG_BOUNDARY) ? k - 1 : k;
}

/* The slot of v holding value x (one of v's). */
static uint32_t slot_of(const ss_fvar_topology *a, uint32_t v, uint32_t x)
{
    if (!a->slot_value) return x;
    for (uint32_t s = a->slot_start[v]; s + 1 < a->slot_start[v + 1]; s++)
        if (a->slot_value[s] == x) return s;
    return a->slot_start[v + 1] - 1;
}

/* The value at the far end of ring edge i of v, seen from v's side (the
 * edge carries no seam where this is asked). */
static uint32_t edge_value(const ss_topology *t, const uint32_t *cv, uint32_t v, uint32_t i)
{
    uint32_t nf = ring_faces(t, v);
    if (i < nf) {
        uint32_t f = t->vert_faces[t->vert_start[v] + i];
        return cv[ss_corner_next(t, f, ring_corner(t, v, i))];
    }
    uint32_t f = t->vert_faces[t->vert_start[v] + i - 1];
    return cv[ss_corner_prev(t, f, ring_corner(t, v, i - 1))];
}

/* The two values a crease value of v is smoothed with: along the leading
 * edge of its span's first face and the trailing edge of its last. */
static void crease_ends(const ss_topology *t, const ss_fvar_topology *a, const uint32_t *cv, uint32_t v, uint32_t s,
                        uint32_t end[2])
{
    uint32_t nf = ring_faces(t, v), st = a->span_start[s], last = (st + a->span_size[s] - 1u) % nf;
    uint32_t f0 = t->vert_faces[t->vert_start[v] + st], f1 = t->vert_faces[t->vert_start[v] + last];
    end[0] = cv[ss_corner_next(t, f0, ring_corner(t, v, st))];
    end[1] = cv[ss_corner_prev(t, f1, ring_corner(t, v, last))];
}

static ss_hood hood_of(const ss_topology *t, uint32_t v, ss_boundary boundary)
{
    ss_hood h;
    uint8_t fl = t->vert_flags[v];
    h.num_edges = (int)ss_valence(t, v);
    h.boundary = (fl & SS_VFLAG_BOUNDARY) != 0;
    h.num_faces = h.boundary ? h.num_edges - 1 : h.num_edges;
    h.sharp_corner = boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER);
    return h;
}

/* ---- level 0: seams and tags from the caller's corner values ---------- */

/* The spans of v's n values (FVarLevel's gatherValueSpans); sib[i] is the
 * value (0..n-1) of ring face i. */
static void gather_spans(const ss_topology *t, const ss_fvar_topology *a, uint32_t v, uint32_t n, const uint16_t *sib,
                         ss_fvar_span *sp)
{
    uint32_t rs = t->vert_start[v], k = ss_valence(t, v), nf = ring_faces(t, v);
    int bnd = nf < k;
    memset(sp, 0, n * sizeof *sp);
    if (n == 1) { /* a dart: one seam ends here; a second one, or a sharp edge, interrupts */
        for (uint32_t i = 0; i < k; i++) {
            uint32_t e = t->vert_edges[rs + i];
            float s = ss_level_edge(t, e);
            if (a->edge_tag[e] & ET_MISMATCH) {
                if (sp[0].size) {
                    sp[0].disjoint = 1;
                    break;
                }
                sp[0].size = (int)nf;
                sp[0].start = (int)i;
            } else if (ss_crease_is_infinite(s)) {
                sp[0].disjoint = 1;
                break;
            } else if (ss_crease_is_sharp(s))
                sp[0].semi++;
        }
        return;
    }
    sp[0].size = 1;
    if (!bnd && sib[nf - 1] == 0) {
        uint32_t e = t->vert_edges[rs];
        float s = ss_level_edge(t, e);
        if ((a->edge_tag[e] & ET_MISMATCH) || ss_crease_is_infinite(s)) sp[0].disjoint = 1;
        else if (ss_crease_is_sharp(s)) sp[0].semi++;
    }
    for (uint32_t i = 1; i < nf; i++) {
        ss_fvar_span *x = &sp[sib[i]];
        if (sib[i] == sib[i - 1]) {
            uint32_t e = t->vert_edges[rs + i];
            float s = ss_level_edge(t, e);
            if (a->edge_tag[e] & ET_MISMATCH) x->disjoint++;
            else if (ss_crease_is_infinite(s)) x->disjoint = 1;
            else if (ss_crease_is_sharp(s)) x->semi++;
        } else {
            if (x->size > 0) x->disjoint++;
            x->start = (int)i;
        }
        x->size++;
    }
    if (!bnd && sib[nf - 1] == 0) sp[0].disjoint--; /* value 0 wrapped round to its start */
}

static ss_result analyze_base(ss_fvar_topology *a, const ss_topology *t, const uint32_t *cv, const ss_fvar_mode *m,
                              ss_boundary boundary, ss_error *err)
{
    uint32_t nv = t->num_vertices, maxk = ss_topology_max_valence(t, 1) + 1;
    uint8_t *mismatch = calloc((size_t)nv + 1, 1);
    uint32_t *vals = malloc((size_t)maxk * sizeof *vals);
    uint16_t *sib = malloc((size_t)maxk * sizeof *sib);
    ss_fvar_span *sp = malloc((size_t)maxk * sizeof *sp);
    a->edge_tag = calloc((size_t)t->num_edges + 1, 1);
    a->slot_start = malloc(((size_t)nv + 1) * sizeof *a->slot_start);
    ss_result r = SS_OK;
    if (!mismatch || !vals || !sib || !sp || !a->edge_tag || !a->slot_start) goto nomem;
    /* first pass, in vertex order as OpenSubdiv's (a boundary vertex marked by an earlier
       neighbour's seam leaves its boundary edges without the linear tag) */
    uint64_t total = 0;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t k = ss_valence(t, v), nf = k ? ring_faces(t, v) : 0, rs = t->vert_start[v];
        int bnd = nf < k;
        a->slot_start[v] = (uint32_t)total;
        if (!nf) {
            total++;
            continue;
        }
        for (uint32_t i = 0; i < nf; i++) vals[i] = cv[ring_corner(t, v, i)];
        for (uint32_t i = bnd ? 1 : 0; i < nf; i++) {
            uint32_t prev = i ? i - 1 : nf - 1;
            if (vals[i] == vals[prev]) continue;
            uint32_t e = t->vert_edges[rs + i];
            mismatch[t->edge_verts[2 * e]] = mismatch[t->edge_verts[2 * e + 1]] = 1;
            a->edge_tag[e] |= ET_MISMATCH | (m->linear_boundaries ? ET_LINEAR : 0);
        }
        if (bnd && !mismatch[v]) {
            if (m->linear_boundaries) {
                mismatch[v] = 1;
                a->edge_tag[t->vert_edges[rs]] |= ET_LINEAR;
                a->edge_tag[t->vert_edges[rs + k - 1]] |= ET_LINEAR;
            } else if (nf == 1 && m->smooth_corners_sharp)
                mismatch[v] = 1;
        }
        uint32_t n = 0;
        for (uint32_t i = 0; i < nf; i++) {
            uint32_t j = 0;
            while (j < n && vals[j] != vals[i]) j++;
            if (j == n) vals[n++] = vals[i];
        }
        total += n;
    }
    if (total > SS_MAX_INDEX) {
        r = ss_error_set(err, SS_ERR_LIMIT, "face-varying data: more than %u values", SS_MAX_INDEX);
        goto done;
    }
    a->slot_start[nv] = (uint32_t)total;
    if (topo_alloc_slots(a, (uint32_t)total) || !(a->slot_value = malloc(((size_t)total + 1) * sizeof *a->slot_value)))
        goto nomem;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t k = ss_valence(t, v), nf = k ? ring_faces(t, v) : 0, s0 = a->slot_start[v], n = 0;
        if (!nf) {
            a->slot_value[s0] = SS_NONE; /* an unused vertex has no value */
            continue;
        }
        for (uint32_t i = 0; i < nf; i++) {
            uint32_t x = cv[ring_corner(t, v, i)], j = 0;
            while (j < n && a->slot_value[s0 + j] != x) j++;
            if (j == n) a->slot_value[s0 + n++] = x;
            sib[i] = (uint16_t)j;
        }
        if (!mismatch[v]) continue;
        float vs = ss_level_vertex(t, v, boundary);
        uint8_t *tags = a->tag + s0;
        if (ss_fvar_all_corners(m, (int)n, nf < k, ss_crease_is_infinite(vs))) {
            memset(tags, SS_FVT_MISMATCH, n);
            continue;
        }
        gather_spans(t, a, v, n, sib, sp);
        ss_fvar_value_tags(m, (int)n, ss_crease_is_sharp(vs) && !ss_crease_is_infinite(vs), sp, tags);
        for (uint32_t j = 0; j < n; j++) {
            a->span_start[s0 + j] = (uint16_t)sp[j].start;
            a->span_size[s0 + j] = (uint16_t)sp[j].size;
        }
    }
    goto done;
nomem:
    r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying topology (%u vertices)", nv);
done:
    free(mismatch);
    free(vals);
    free(sib);
    free(sp);
    return r;
}

/* ---- stencil rows ------------------------------------------------------ */

typedef struct rows {
    uint32_t  n, num;      /* rows added, rows planned */
    uint32_t *start;       /* num + 1 */
    uint32_t *idx;
    double   *w;
    size_t    len, cap;
    int       oom;
} rows;

static int rows_init(rows *r, uint32_t num)
{
    memset(r, 0, sizeof *r);
    r->num = num;
    r->start = malloc(((size_t)num + 1) * sizeof *r->start);
    if (!r->start) return -1;
    r->start[0] = 0;
    return 0;
}

static void rows_free(rows *r)
{
    free(r->start);
    free(r->idx);
    free(r->w);
    memset(r, 0, sizeof *r);
}

static void rows_add(rows *r, uint32_t i, double w)
{
    if (r->oom || w == 0.0) return;
    if (r->len == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 1024;
        uint32_t *ni = realloc(r->idx, cap * sizeof *ni);
        if (ni) r->idx = ni;
        double *nw = ni ? realloc(r->w, cap * sizeof *nw) : NULL;
        if (!nw) {
            r->oom = 1;
            return;
        }
        r->w = nw;
        r->cap = cap;
    }
    r->idx[r->len] = i;
    r->w[r->len++] = w;
}

static void rows_end(rows *r)
{
    assert(r->n < r->num);
    r->start[++r->n] = (uint32_t)r->len;
}

static ss_result rows_finish(rows *r, uint32_t num_src, ss_stencils **out, ss_error *err)
{
    ss_result res;
    if (r->oom || r->len > SS_MAX_INDEX)
        res = ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying stencils (%u rows)", r->num);
    else {
        assert(r->n == r->num);
        res = ss_stencils_create(out, r->num, num_src, r->start, r->idx, r->w, err);
    }
    rows_free(r);
    return res;
}

/* Scratch for masks: weights and sharpness for twice the largest valence. */
typedef struct scratch {
    double *ew, *fw, *cew, *cfw, *span;
    float  *sharp;
    uint32_t cap;
} scratch;

static int scratch_init(scratch *s, uint32_t maxk)
{
    s->cap = maxk + 1;
    size_t n = s->cap;
    s->ew = malloc(16 * n * sizeof *s->ew);
    s->sharp = malloc(2 * n * sizeof *s->sharp);
    if (!s->ew || !s->sharp) return -1;
    s->fw = s->ew + 2 * n;
    s->cew = s->ew + 4 * n;
    s->cfw = s->ew + 6 * n;
    s->span = s->ew + 8 * n; /* 8 n: limit masks' span scratch and tangents */
    return 0;
}

static void scratch_free(scratch *s)
{
    free(s->ew);
    free(s->sharp);
}

/* The mask weight w on face f's centroid, spread over its corners' values. */
static void add_centroid(rows *r, const ss_topology *t, const uint32_t *cv, uint32_t f, double w)
{
    uint32_t fs = t->face_start[f], kf = t->face_start[f + 1] - fs;
    for (uint32_t c = fs; c < fs + kf; c++) rows_add(r, cv[c], w / (double)kf);
}

/* The fractional weight of the corner in value slot s of v (its span's
 * interior edges and the vertex decaying from sharp to smooth). */
static double span_fraction(const ss_topology *t, const ss_fvar_topology *a, uint32_t v, uint32_t s,
                            const ss_crease_hood *c, float *pe, float *ce)
{
    uint32_t k = ss_valence(t, v), st = a->span_start[s], n = 0;
    for (uint32_t j = 1; j < a->span_size[s]; j++, n++) {
        uint32_t i = (st + j) % k;
        pe[n] = c->edge[i];
        ce[n] = c->child_edge[i];
    }
    return ss_fvar_fraction(c->vertex, c->child_vertex, (int)n, pe, ce);
}

/* Child tags of v's values: the parent's, semi-sharp ones turned into
 * creases once what made them sharp decays (FVarRefinement's
 * reclassifySemisharpValues). */
static void child_vertex_tags(const ss_topology *t, const ss_fvar_topology *a, const ss_fvar_mode *m, uint32_t v,
                              const ss_crease_hood *c, uint8_t *out)
{
    uint32_t s0 = a->slot_start[v], n = a->slot_start[v + 1] - s0, k = ss_valence(t, v);
    memcpy(out, a->tag + s0, n);
    if (!(out[0] & SS_FVT_MISMATCH) || m->linear_boundaries) return;
    int parent_semi = ss_crease_is_sharp(c->vertex) && !ss_crease_is_infinite(c->vertex);
    int child_semi = 0;
    for (uint32_t i = 0; i < k; i++) {
        parent_semi |= ss_crease_is_sharp(c->edge[i]) && !ss_crease_is_infinite(c->edge[i]);
        child_semi |= ss_crease_is_sharp(c->child_edge[i]) && !ss_crease_is_infinite(c->child_edge[i]);
    }
    if (!parent_semi || ss_crease_is_sharp(c->child_vertex)) return;
    for (uint32_t j = 0; j < n; j++) {
        if (!(out[j] & SS_FVT_SEMI) || (child_semi && (out[j] & SS_FVT_DEP))) continue;
        int still = 0;
        for (uint32_t q = 1; child_semi && q < a->span_size[s0 + j]; q++) {
            float x = c->child_edge[(a->span_start[s0 + j] + q) % k];
            still |= ss_crease_is_sharp(x) && !ss_crease_is_infinite(x);
        }
        if (!still) out[j] = SS_FVT_MISMATCH | SS_FVT_CREASE;
    }
    if (child_semi && n == 2 && m->dependent) {
        if ((out[0] & SS_FVT_DEP) && !(out[1] & SS_FVT_SEMI)) out[0] &= (uint8_t)~SS_FVT_DEP;
        else if ((out[1] & SS_FVT_DEP) && !(out[0] & SS_FVT_SEMI)) out[1] &= (uint8_t)~SS_FVT_DEP;
    }
}

/* Rows of v's child values (vertex point), and their tags. */
static void vertex_rows(rows *r, const ss_topology *t, const ss_fvar_topology *a, const uint32_t *cv,
                        const ss_fvar_mode *m, ss_boundary boundary, int cc, uint32_t v, scratch *sc, uint8_t *ctag)
{
    uint32_t s0 = a->slot_start[v], n = a->slot_start[v + 1] - s0, k = ss_valence(t, v);
    ss_crease_hood ch = { 0 };
    int sharp = k && ss_level_is_sharp(t); /* else no semi-sharp values and the smooth masks */
    if (sharp) ss_level_crease_hood(t, v, boundary, sc->sharp, &ch);
    if (sharp) child_vertex_tags(t, a, m, v, &ch, ctag);
    else memcpy(ctag, a->tag + s0, n);
    if (!k) { /* unused: no value to carry */
        rows_end(r);
        return;
    }
    if (!(a->tag[s0] & SS_FVT_MISMATCH)) {
        if (m->linear_all) rows_add(r, slot_val(a, s0), 1.0);
        else { /* the vertex's own mask, on the values around it */
            ss_hood h = hood_of(t, v, boundary);
            ss_mask mk = { 0, sc->ew, sc->fw, 0, 0 }, child = { 0, sc->cew, sc->cfw, 0, 0 };
            if (sharp) ss_crease_vertex_mask(cc, &h, &ch, &mk, &child);
            else if (cc) ss_catmark_vertex_mask(&h, &mk);
            else ss_loop_vertex_mask(&h, &mk);
            for (int i = 0; i < mk.num_faces; i++)
                add_centroid(r, t, cv, t->vert_faces[t->vert_start[v] + (uint32_t)i], mk.face[i]);
            for (int i = 0; i < mk.num_edges; i++) rows_add(r, edge_value(t, cv, v, (uint32_t)i), mk.edge[i]);
            rows_add(r, slot_val(a, s0), mk.vertex);
        }
        rows_end(r);
        return;
    }
    float *pe = (float *)sc->span, *ce = pe + sc->cap;
    for (uint32_t p = 0; p < n; p++) {
        uint32_t s = s0 + p;
        if (m->linear_all || !(ctag[p] & SS_FVT_CREASE)) rows_add(r, slot_val(a, s), 1.0);
        else {
            uint32_t end[2];
            crease_ends(t, a, cv, v, s, end);
            double corner = 0.0, vw, ew;
            if (sharp && (a->tag[s] & SS_FVT_SEMI)) /* a dependent value decays with the other one */
                corner = span_fraction(t, a, v, (a->tag[s] & SS_FVT_DEP) ? s0 + (1 - p) : s, &ch, pe, ce);
            ss_fvar_crease_mask(corner, &vw, &ew);
            rows_add(r, end[0], ew);
            rows_add(r, end[1], ew);
            rows_add(r, slot_val(a, s), vw);
        }
        rows_end(r);
    }
}

/* Rows of edge e's child values (one per side along a seam). */
static void edge_rows(rows *r, const ss_topology *t, const ss_fvar_topology *a, const uint32_t *ec, const uint32_t *cv,
                      const ss_fvar_mode *m, int cc, uint32_t e, float *sharp)
{
    uint8_t tag = a->edge_tag[e];
    uint32_t side0 = ec[2 * e] != SS_NONE ? 0 : 1;
    if (tag & (ET_MISMATCH | ET_LINEAR)) { /* each side its own midpoint */
        uint32_t nside = (tag & ET_MISMATCH) ? 2 : 1;
        for (uint32_t s = 0; s < nside; s++) {
            uint32_t sd = (tag & ET_MISMATCH) ? s : side0, c = ec[2 * e + sd];
            uint32_t f = ss_edge_side_face(t, e, sd, c);
            rows_add(r, cv[c], 0.5);
            rows_add(r, cv[ss_corner_next(t, f, c)], 0.5);
            rows_end(r);
        }
        return;
    }
    uint32_t c = ec[2 * e + side0], f = ss_edge_side_face(t, e, side0, c);
    uint32_t end[2] = { cv[c], cv[ss_corner_next(t, f, c)] }; /* edge_verts order on side 0 */
    if (side0 == 1) end[0] = cv[ss_corner_next(t, f, c)], end[1] = cv[c];
    if (m->linear_all) {
        rows_add(r, end[0], 0.5);
        rows_add(r, end[1], 0.5);
        rows_end(r);
        return;
    }
    int bnd = ss_edge_is_boundary(ec, e);
    double vw[2], fw[2];
    if (ss_level_is_sharp(t)) ss_crease_edge_mask(cc, ss_level_edge(t, e), ss_level_edge_child_rule(t, e, sharp), vw, fw);
    else if (cc) ss_catmark_edge_mask(bnd, vw, fw);
    else ss_loop_edge_mask(bnd, vw, fw);
    if (!bnd)
        for (uint32_t s = 0; s < 2; s++) {
            uint32_t cs = ec[2 * e + s], fs = ss_edge_side_face(t, e, s, cs);
            if (cc) add_centroid(r, t, cv, fs, fw[s]);
            else rows_add(r, cv[ss_corner_prev(t, fs, cs)], fw[s]);
        }
    rows_add(r, end[0], vw[0]);
    rows_add(r, end[1], vw[1]);
    rows_end(r);
}

/* ---- one refinement step ----------------------------------------------- */

/* The slot of the child of edge e on the side of the face whose corner c leads along e. */
static inline uint32_t edge_child_slot(const ss_fvar_topology *ca, const ss_fvar_topology *a, const uint32_t *ec,
                                       uint32_t ev0, uint32_t e, uint32_t c)
{
    uint32_t s = ca->slot_start[ev0 + e];
    return (a->edge_tag[e] & ET_MISMATCH) && ec[2 * e + 1] == c ? s + 1 : s;
}

/* Child spans of a seam's edge point: the run of ring faces of each of its two values. */
static void edge_point_spans(const ss_topology *ch, ss_fvar_topology *ca, const uint32_t *ccv, uint32_t u)
{
    uint32_t s0 = ca->slot_start[u], nf = ring_faces(ch, u);
    for (uint32_t p = 0; p < 2; p++) {
        uint32_t size = 0, start = 0;
        for (uint32_t i = 0; i < nf; i++) {
            int here = ccv[ring_corner(ch, u, i)] == s0 + p;
            int before = ccv[ring_corner(ch, u, (i + nf - 1) % nf)] == s0 + p;
            size += (uint32_t)here;
            if (here && !before) start = i;
        }
        ca->span_start[s0 + p] = (uint16_t)start;
        ca->span_size[s0 + p] = (uint16_t)size;
    }
}

static ss_result refine_step(const ss_topology *t, const ss_fvar_topology *a, const uint32_t *cv, uint32_t num_src,
                             const ss_topology *ch, const ss_fvar_mode *m, ss_boundary boundary, int cc,
                             ss_fvar_topology *ca, ss_fvar_level *cl, ss_stencils **out, ss_error *err)
{
    uint32_t V = t->num_vertices, F = t->num_faces, E = t->num_edges, ev0 = cc ? V + F : V;
    uint32_t *ec = malloc(((size_t)E * 2 + 1) * sizeof *ec);
    scratch sc = { 0 };
    rows r = { 0 };
    ss_result res = SS_OK;
    ca->slot_start = malloc(((size_t)ch->num_vertices + 1) * sizeof *ca->slot_start);
    cl->corner_values = malloc(((size_t)ch->face_start[ch->num_faces] + 1) * sizeof *cl->corner_values);
    if (!ec || !ca->slot_start || !cl->corner_values || scratch_init(&sc, ss_topology_max_valence(t, 1)))
        goto nomem;
    ss_edge_corners(t, ec, 1);
    uint64_t total = 0;
    for (uint32_t v = 0; v < V; v++) {
        ca->slot_start[v] = (uint32_t)total;
        total += a->slot_start[v + 1] - a->slot_start[v];
    }
    for (uint32_t f = 0; cc && f < F; f++) ca->slot_start[V + f] = (uint32_t)total++;
    for (uint32_t e = 0; e < E; e++) {
        ca->slot_start[ev0 + e] = (uint32_t)total;
        total += (a->edge_tag[e] & ET_MISMATCH) ? 2 : 1;
    }
    if (total > SS_MAX_INDEX) {
        res = ss_error_set(err, SS_ERR_LIMIT, "face-varying data: more than %u values", SS_MAX_INDEX);
        goto done;
    }
    ca->slot_start[ch->num_vertices] = (uint32_t)total;
    cl->num_values = (uint32_t)total;
    if (topo_alloc_slots(ca, (uint32_t)total) || rows_init(&r, (uint32_t)total)) goto nomem;

    /* child corners (child_topology.c's faces) */
    uint32_t *ccv = cl->corner_values;
    for (uint32_t f = 0; f < F; f++)
        for (uint32_t c = t->face_start[f]; c < t->face_start[f + 1]; c++) {
            uint32_t v = t->face_verts[c], cp = ss_corner_prev(t, f, c);
            uint32_t vs = ca->slot_start[v] + (slot_of(a, v, cv[c]) - a->slot_start[v]);
            uint32_t en = edge_child_slot(ca, a, ec, ev0, t->face_edges[c], c);
            uint32_t ep = edge_child_slot(ca, a, ec, ev0, t->face_edges[cp], cp);
            if (cc) {
                uint32_t *q = ccv + 4 * (size_t)c;
                q[0] = vs, q[1] = en, q[2] = ca->slot_start[V + f], q[3] = ep;
            } else {
                uint32_t j = c - 3 * f, *q = ccv + 12 * (size_t)f;
                q[3 * j] = vs, q[3 * j + 1] = en, q[3 * j + 2] = ep;
                q[9 + j] = en;
            }
        }

    /* rows in child value order, and the child's tags */
    for (uint32_t v = 0; v < V; v++)
        vertex_rows(&r, t, a, cv, m, boundary, cc, v, &sc, ca->tag + ca->slot_start[v]);
    for (uint32_t v = 0; v < V; v++) /* vertex points keep their spans (the same ring slots) */
        for (uint32_t s = a->slot_start[v], p = ca->slot_start[v]; s < a->slot_start[v + 1]; s++, p++) {
            ca->span_start[p] = a->span_start[s];
            ca->span_size[p] = a->span_size[s];
        }
    for (uint32_t f = 0; cc && f < F; f++) {
        add_centroid(&r, t, cv, f, 1.0);
        rows_end(&r);
    }
    for (uint32_t e = 0; e < E; e++) {
        edge_rows(&r, t, a, ec, cv, m, cc, e, sc.sharp);
        uint8_t et = a->edge_tag[e], tag = 0;
        if (et & (ET_MISMATCH | ET_LINEAR)) tag = m->linear_boundaries ? SS_FVT_MISMATCH : SS_FVT_MISMATCH | SS_FVT_CREASE;
        for (uint32_t s = ca->slot_start[ev0 + e]; s < ca->slot_start[ev0 + e + 1]; s++) ca->tag[s] = tag;
        if ((et & ET_MISMATCH) && ch->vert_start) edge_point_spans(ch, ca, ccv, ev0 + e);
    }
    if (ch->num_edges) { /* halves of a parent edge keep its tags, edges inside faces have none */
        if (!(ca->edge_tag = calloc((size_t)ch->num_edges + 1, 1))) goto nomem;
        for (uint32_t e = 0; e < E; e++) ca->edge_tag[2 * e] = ca->edge_tag[2 * e + 1] = a->edge_tag[e];
    }
    res = rows_finish(&r, num_src, out, err);
    goto done;
nomem:
    res = ss_error_set(err, SS_ERR_NOMEM, "out of memory refining face-varying data (%u vertices)", V);
done:
    rows_free(&r);
    scratch_free(&sc);
    free(ec);
    return res;
}

/* ---- public ------------------------------------------------------------ */

static const char *const linear_names[] = { "all", "none", "corners-only", "corners-plus1", "corners-plus2",
                                            "boundaries" };

const char *ss_fvar_linear_name(ss_fvar_linear l)
{
    return (unsigned)l < sizeof linear_names / sizeof *linear_names ? linear_names[l] : "?";
}

int ss_fvar_linear_parse(const char *name, ss_fvar_linear *out)
{
    for (unsigned i = 0; name && i < sizeof linear_names / sizeof *linear_names; i++)
        if (!strcmp(name, linear_names[i])) {
            *out = (ss_fvar_linear)i;
            return 0;
        }
    return -1;
}

void ss_fvar_free(ss_fvar *fv)
{
    if (!fv) return;
    for (int l = 0; fv->level && l <= fv->levels; l++) free(fv->level[l].corner_values);
    for (int l = 0; fv->stencils && l < fv->levels; l++) ss_stencils_destroy(fv->stencils[l]);
    for (int l = 0; fv->topology && l <= fv->levels; l++) topo_free(&fv->topology[l]);
    free(fv->level);
    free(fv->stencils);
    free(fv->topology);
    memset(fv, 0, sizeof *fv);
}

ss_result ss_fvar_build(ss_fvar *fv, const ss_refiner *r, uint32_t num_values, const uint32_t *corner_values,
                        ss_fvar_linear linear, ss_error *err)
{
    memset(fv, 0, sizeof *fv);
    if (!r || !r->level || !corner_values)
        return ss_error_set(err, SS_ERR_ARG, "face-varying data: no refiner or no corner values");
    if ((unsigned)linear > SS_FVAR_LINEAR_BOUNDARIES)
        return ss_error_set(err, SS_ERR_ARG, "face-varying data: unknown linear interpolation mode %d", (int)linear);
    const ss_topology *t0 = &r->level[0];
    uint32_t nc = t0->face_start[t0->num_faces];
    for (uint32_t c = 0; c < nc; c++)
        if (corner_values[c] >= num_values)
            return ss_error_set(err, SS_ERR_ARG, "face-varying data: corner %u uses value %u of %u", c,
                                corner_values[c], num_values);
    fv->linear = linear;
    fv->levels = r->levels;
    fv->level = calloc((size_t)r->levels + 1, sizeof *fv->level);
    fv->stencils = calloc((size_t)r->levels + 1, sizeof *fv->stencils);
    fv->topology = calloc((size_t)r->levels + 1, sizeof *fv->topology);
    if (!fv->level || !fv->stencils || !fv->topology ||
        !(fv->level[0].corner_values = malloc(((size_t)nc + 1) * sizeof *corner_values))) {
        ss_fvar_free(fv);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying data");
    }
    memcpy(fv->level[0].corner_values, corner_values, (size_t)nc * sizeof *corner_values);
    fv->level[0].num_values = num_values;
    ss_fvar_mode m;
    ss_fvar_mode_of(linear, r->opts.boundary, &m);
    int cc = r->opts.scheme == SS_SCHEME_CATMARK;
    ss_result res = analyze_base(&fv->topology[0], t0, corner_values, &m, r->opts.boundary, err);
    for (int l = 0; l < r->levels && res == SS_OK; l++)
        res = refine_step(&r->level[l], &fv->topology[l], fv->level[l].corner_values, fv->level[l].num_values,
                          &r->level[l + 1], &m, r->opts.boundary, cc, &fv->topology[l + 1], &fv->level[l + 1],
                          &fv->stencils[l], err);
    if (res != SS_OK) ss_fvar_free(fv);
    return res;
}

const ss_stencils *ss_fvar_stencils(const ss_fvar *fv, int l)
{
    return l >= 0 && l < fv->levels ? fv->stencils[l] : NULL;
}

ss_result ss_fvar_refine_data(const ss_fvar *fv, int from, int to, const double *src, size_t width, double **out,
                              ss_error *err)
{
    *out = NULL;
    if (from < 0 || to < from || to > fv->levels || width == 0 || !src)
        return ss_error_set(err, SS_ERR_ARG, "face-varying data: bad levels %d..%d or width", from, to);
    size_t n = (size_t)fv->level[from].num_values * width;
    double *cur = malloc((n ? n : 1) * sizeof *cur);
    if (!cur) return ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying data");
    memcpy(cur, src, n * sizeof *cur);
    for (int l = from; l < to; l++) {
        size_t m = (size_t)fv->level[l + 1].num_values * width;
        double *next = malloc((m ? m : 1) * sizeof *next);
        if (!next) {
            free(cur);
            return ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying data");
        }
        ss_stencils_apply(fv->stencils[l], cur, width, next, width, width, 1);
        free(cur);
        cur = next;
    }
    *out = cur;
    return SS_OK;
}

ss_result ss_fvar_limit_stencils(ss_stencils **out, const ss_fvar *fv, const ss_refiner *r, ss_error *err)
{
    *out = NULL;
    if (!fv || !fv->level || !r || fv->levels != r->levels)
        return ss_error_set(err, SS_ERR_ARG, "face-varying limit: the channel is not of this refiner");
    const ss_topology *t = &r->level[r->levels];
    const ss_fvar_topology *a = &fv->topology[r->levels];
    const uint32_t *cv = fv->level[r->levels].corner_values;
    int cc = r->opts.scheme == SS_SCHEME_CATMARK;
    ss_boundary boundary = r->opts.boundary;
    if (!t->vert_start || (t->num_edges && !a->edge_tag))
        return ss_error_set(err, SS_ERR_ARG,
                            "face-varying limit: the last level holds faces only (faces_only_last_level)");
    if (cc ? !t->all_quads : !t->all_triangles)
        return ss_error_set(err, SS_ERR_SCHEME, cc ? "face-varying limit: Catmull-Clark needs an all-quad level"
                                                   : "face-varying limit: Loop needs an all-triangle level");
    ss_fvar_mode m;
    ss_fvar_mode_of(fv->linear, boundary, &m);
    uint32_t nvals = fv->level[r->levels].num_values, maxk = ss_topology_max_valence(t, 1);
    /* level 0: rows by the caller's values (a value left unused keeps itself) */
    uint32_t *row_of = NULL;
    rows rw;
    scratch sc = { 0 };
    ss_result res = SS_OK;
    if (rows_init(&rw, a->num_slots) || scratch_init(&sc, maxk)) goto nomem;
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        uint32_t s0 = a->slot_start[v], n = a->slot_start[v + 1] - s0, k = ss_valence(t, v);
        if (!k || m.linear_all) {
            for (uint32_t p = 0; p < n; p++) {
                if (k) rows_add(&rw, slot_val(a, s0 + p), 1.0);
                rows_end(&rw);
            }
            continue;
        }
        if (!(a->tag[s0] & SS_FVT_MISMATCH)) { /* the vertex's limit mask, on the values around it */
            ss_hood h = hood_of(t, v, boundary);
            double *sw = sc.span;
            ss_mask pos = { 0, sc.ew, sc.fw, 0, 0 }, tu = { 0, sc.cew, sc.cew + sc.cap, 0, 0 },
                    tv = { 0, sc.cfw, sc.cfw + sc.cap, 0, 0 };
            ss_mask span[3] = { { 0, sw, sw + sc.cap, 0, 0 },
                                { 0, sw + 2 * (size_t)sc.cap, sw + 3 * (size_t)sc.cap, 0, 0 },
                                { 0, sw + 4 * (size_t)sc.cap, sw + 5 * (size_t)sc.cap, 0, 0 } };
            ss_vertex_rule rule;
            int ia, ib;
            if (ss_level_is_sharp(t) && ss_level_sharp_limit(t, v, boundary, sc.sharp, &rule, &ia, &ib))
                ss_crease_limit_masks(cc, &h, rule, ia, ib, &pos, &tu, &tv, span);
            else if (cc) ss_catmark_limit_masks(&h, &pos, &tu, &tv);
            else ss_loop_limit_masks(&h, &pos, &tu, &tv);
            for (int i = 0; i < pos.num_faces; i++)
                rows_add(&rw, cv[ss_quad_step(ring_corner(t, v, (uint32_t)i), 2)], pos.face[i]);
            for (int i = 0; i < pos.num_edges; i++) rows_add(&rw, edge_value(t, cv, v, (uint32_t)i), pos.edge[i]);
            rows_add(&rw, slot_val(a, s0), pos.vertex);
            rows_end(&rw);
            continue;
        }
        for (uint32_t p = 0; p < n; p++) {
            uint32_t s = s0 + p;
            if (a->tag[s] & SS_FVT_CREASE) {
                uint32_t end[2];
                double vw, ew;
                crease_ends(t, a, cv, v, s, end);
                ss_fvar_crease_limit_mask(&vw, &ew);
                rows_add(&rw, end[0], ew);
                rows_add(&rw, end[1], ew);
                rows_add(&rw, slot_val(a, s), vw);
            } else rows_add(&rw, slot_val(a, s), 1.0);
            rows_end(&rw);
        }
    }
    if (a->slot_value) { /* reorder slot rows into value rows */
        rows byv;
        if (rw.oom || !(row_of = malloc(((size_t)nvals + 1) * sizeof *row_of)) || rows_init(&byv, nvals)) goto nomem;
        for (uint32_t x = 0; x < nvals; x++) row_of[x] = SS_NONE;
        for (uint32_t s = a->num_slots; s-- > 0;)
            if (a->slot_value[s] != SS_NONE) row_of[a->slot_value[s]] = s;
        for (uint32_t x = 0; x < nvals; x++) {
            if (row_of[x] == SS_NONE) rows_add(&byv, x, 1.0);
            else
                for (uint32_t j = rw.start[row_of[x]]; j < rw.start[row_of[x] + 1]; j++)
                    rows_add(&byv, rw.idx[j], rw.w[j]);
            rows_end(&byv);
        }
        rows_free(&rw);
        rw = byv;
    }
    res = rows_finish(&rw, nvals, out, err);
    goto done;
nomem:
    res = ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying limit stencils");
done:
    rows_free(&rw);
    scratch_free(&sc);
    free(row_of);
    return res;
}
