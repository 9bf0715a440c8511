/* A face-varying channel's topology at level 0: which vertices seams split,
 * into which values, and the values' tags (as OpenSubdiv's Vtr::FVarLevel
 * completes them from the face values), with the rules' decisions from
 * src/rules/fvar.c. */
#include "refine/fvar_internal.h"
#include "mesh/sharpness.h"
#include "mesh/topology_internal.h"
#include "rules/crease.h"

#include <stdlib.h>
#include <string.h>

void ss_fvar_topo_free(ss_fvar_topology *a)
{
    free(a->slot_start);
    free(a->slot_value);
    free(a->tag);
    free(a->span_start);
    free(a->span_size);
    free(a->edge_tag);
    memset(a, 0, sizeof *a);
}

int ss_fvar_topo_alloc_slots(ss_fvar_topology *a, uint32_t n)
{
    a->num_slots = n;
    a->tag = calloc((size_t)n + 1, 1);
    a->span_start = calloc((size_t)n + 1, sizeof *a->span_start);
    a->span_size = calloc((size_t)n + 1, sizeof *a->span_size);
    return a->tag && a->span_start && a->span_size ? 0 : -1;
}

/* The slot of v holding value x (one of v's). */
uint32_t ss_fvar_slot_of(const ss_fvar_topology *a, uint32_t v, uint32_t x)
{
    if (!a->slot_value) return x;
    for (uint32_t s = a->slot_start[v]; s + 1 < a->slot_start[v + 1]; s++)
        if (a->slot_value[s] == x) return s;
    return a->slot_start[v + 1] - 1;
}

/* ---- level 0: seams and tags from the caller's corner values ---------- */

/* The spans of v's n values (FVarLevel's gatherValueSpans); sib[i] is the
 * value (0..n-1) of ring face i. */
static void gather_spans(const ss_topology *t, const ss_fvar_topology *a, uint32_t v, uint32_t n, const uint16_t *sib,
                         ss_fvar_span *sp)
{
    uint32_t rs = t->vert_start[v], k = ss_valence(t, v), nf = ss_fvar_ring_faces(t, v);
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

ss_result ss_fvar_analyze_base(ss_fvar_topology *a, const ss_topology *t, const uint32_t *cv, const ss_fvar_mode *m,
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
        uint32_t k = ss_valence(t, v), nf = k ? ss_fvar_ring_faces(t, v) : 0, rs = t->vert_start[v];
        int bnd = nf < k;
        a->slot_start[v] = (uint32_t)total;
        if (!nf) {
            total++;
            continue;
        }
        for (uint32_t i = 0; i < nf; i++) vals[i] = cv[ss_fvar_ring_corner(t, v, i)];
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
    if (ss_fvar_topo_alloc_slots(a, (uint32_t)total) || !(a->slot_value = malloc(((size_t)total + 1) * sizeof *a->slot_value)))
        goto nomem;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t k = ss_valence(t, v), nf = k ? ss_fvar_ring_faces(t, v) : 0, s0 = a->slot_start[v], n = 0;
        if (!nf) {
            a->slot_value[s0] = SS_NONE; /* an unused vertex has no value */
            continue;
        }
        for (uint32_t i = 0; i < nf; i++) {
            uint32_t x = cv[ss_fvar_ring_corner(t, v, i)], j = 0;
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
