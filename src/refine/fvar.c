/* Face-varying refinement (subshade/refine.h): per level, which vertices a
 * seam splits into several values and the tags of those values (as
 * OpenSubdiv's Vtr::FVarLevel and FVarRefinement keep them), the child
 * level's corner values, and the stencils between levels.  The rules come
 * from src/rules/fvar.c (seam values) and the vertex rules (values without
 * a seam). */
#include "subshade/refine.h"
#include "refine/fvar_internal.h"
#include "refine/child_topology.h"
#include "mesh/sharpness.h"
#include "mesh/topology_internal.h"
#include "rules/fvar.h"
#include "rules/rules.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

/* The mask weight w on face f's centroid, spread over its corners' values. */
static void add_centroid(ss_fvar_rows *r, const ss_topology *t, const uint32_t *cv, uint32_t f, double w)
{
    uint32_t fs = t->face_start[f], kf = t->face_start[f + 1] - fs;
    for (uint32_t c = fs; c < fs + kf; c++) ss_fvar_rows_add(r, cv[c], w / (double)kf);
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
static void vertex_rows(ss_fvar_rows *r, const ss_topology *t, const ss_fvar_topology *a, const uint32_t *cv,
                        const ss_fvar_mode *m, ss_boundary boundary, int cc, uint32_t v, ss_fvar_scratch *sc, uint8_t *ctag)
{
    uint32_t s0 = a->slot_start[v], n = a->slot_start[v + 1] - s0, k = ss_valence(t, v);
    ss_crease_hood ch = { 0 };
    int sharp = k && ss_level_is_sharp(t); /* else no semi-sharp values and the smooth masks */
    if (sharp) ss_level_crease_hood(t, v, boundary, sc->sharp, &ch);
    if (sharp) child_vertex_tags(t, a, m, v, &ch, ctag);
    else memcpy(ctag, a->tag + s0, n);
    if (!k) { /* unused: no value to carry */
        ss_fvar_rows_end(r);
        return;
    }
    if (!(a->tag[s0] & SS_FVT_MISMATCH)) {
        if (m->linear_all) ss_fvar_rows_add(r, ss_fvar_value_of(a, s0), 1.0);
        else { /* the vertex's own mask, on the values around it */
            ss_hood h = ss_vertex_hood(t, v, boundary);
            ss_mask mk = { 0, sc->ew, sc->fw, 0, 0 }, child = { 0, sc->cew, sc->cfw, 0, 0 };
            if (sharp) ss_crease_vertex_mask(cc, &h, &ch, &mk, &child);
            else if (cc) ss_catmark_vertex_mask(&h, &mk);
            else ss_loop_vertex_mask(&h, &mk);
            for (int i = 0; i < mk.num_faces; i++)
                add_centroid(r, t, cv, t->vert_faces[t->vert_start[v] + (uint32_t)i], mk.face[i]);
            for (int i = 0; i < mk.num_edges; i++) ss_fvar_rows_add(r, ss_fvar_edge_value(t, cv, v, (uint32_t)i), mk.edge[i]);
            ss_fvar_rows_add(r, ss_fvar_value_of(a, s0), mk.vertex);
        }
        ss_fvar_rows_end(r);
        return;
    }
    float *pe = (float *)sc->span, *ce = pe + sc->cap;
    for (uint32_t p = 0; p < n; p++) {
        uint32_t s = s0 + p;
        if (m->linear_all || !(ctag[p] & SS_FVT_CREASE)) ss_fvar_rows_add(r, ss_fvar_value_of(a, s), 1.0);
        else {
            uint32_t end[2];
            ss_fvar_crease_ends(t, a, cv, v, s, end);
            double corner = 0.0, vw, ew;
            if (sharp && (a->tag[s] & SS_FVT_SEMI)) /* a dependent value decays with the other one */
                corner = span_fraction(t, a, v, (a->tag[s] & SS_FVT_DEP) ? s0 + (1 - p) : s, &ch, pe, ce);
            ss_fvar_crease_mask(corner, &vw, &ew);
            ss_fvar_rows_add(r, end[0], ew);
            ss_fvar_rows_add(r, end[1], ew);
            ss_fvar_rows_add(r, ss_fvar_value_of(a, s), vw);
        }
        ss_fvar_rows_end(r);
    }
}

/* Rows of edge e's child values (one per side along a seam). */
static void edge_rows(ss_fvar_rows *r, const ss_topology *t, const ss_fvar_topology *a, const uint32_t *ec, const uint32_t *cv,
                      const ss_fvar_mode *m, int cc, uint32_t e, float *sharp)
{
    uint8_t tag = a->edge_tag[e];
    uint32_t side0 = ec[2 * e] != SS_NONE ? 0 : 1;
    if (tag & (ET_MISMATCH | ET_LINEAR)) { /* each side its own midpoint */
        uint32_t nside = (tag & ET_MISMATCH) ? 2 : 1;
        for (uint32_t s = 0; s < nside; s++) {
            uint32_t sd = (tag & ET_MISMATCH) ? s : side0, c = ec[2 * e + sd];
            uint32_t f = ss_edge_side_face(t, e, sd, c);
            ss_fvar_rows_add(r, cv[c], 0.5);
            ss_fvar_rows_add(r, cv[ss_corner_next(t, f, c)], 0.5);
            ss_fvar_rows_end(r);
        }
        return;
    }
    uint32_t c = ec[2 * e + side0], f = ss_edge_side_face(t, e, side0, c);
    uint32_t end[2] = { cv[c], cv[ss_corner_next(t, f, c)] }; /* edge_verts order on side 0 */
    if (side0 == 1) end[0] = cv[ss_corner_next(t, f, c)], end[1] = cv[c];
    if (m->linear_all) {
        ss_fvar_rows_add(r, end[0], 0.5);
        ss_fvar_rows_add(r, end[1], 0.5);
        ss_fvar_rows_end(r);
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
            else ss_fvar_rows_add(r, cv[ss_corner_prev(t, fs, cs)], fw[s]);
        }
    ss_fvar_rows_add(r, end[0], vw[0]);
    ss_fvar_rows_add(r, end[1], vw[1]);
    ss_fvar_rows_end(r);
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
    uint32_t s0 = ca->slot_start[u], nf = ss_fvar_ring_faces(ch, u);
    for (uint32_t p = 0; p < 2; p++) {
        uint32_t size = 0, start = 0;
        for (uint32_t i = 0; i < nf; i++) {
            int here = ccv[ss_fvar_ring_corner(ch, u, i)] == s0 + p;
            int before = ccv[ss_fvar_ring_corner(ch, u, (i + nf - 1) % nf)] == s0 + p;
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
    ss_fvar_scratch sc = { 0 };
    ss_fvar_rows r = { 0 };
    ss_result res = SS_OK;
    ca->slot_start = malloc(((size_t)ch->num_vertices + 1) * sizeof *ca->slot_start);
    cl->corner_values = malloc(((size_t)ch->face_start[ch->num_faces] + 1) * sizeof *cl->corner_values);
    if (!ec || !ca->slot_start || !cl->corner_values || ss_fvar_scratch_init(&sc, ss_topology_max_valence(t, 1)))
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
    if (ss_fvar_topo_alloc_slots(ca, (uint32_t)total) || ss_fvar_rows_init(&r, (uint32_t)total)) goto nomem;

    /* child corners (child_topology.c's faces) */
    uint32_t *ccv = cl->corner_values;
    for (uint32_t f = 0; f < F; f++)
        for (uint32_t c = t->face_start[f]; c < t->face_start[f + 1]; c++) {
            uint32_t v = t->face_verts[c], cp = ss_corner_prev(t, f, c);
            uint32_t vs = ca->slot_start[v] + (ss_fvar_slot_of(a, v, cv[c]) - a->slot_start[v]);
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
        ss_fvar_rows_end(&r);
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
    res = ss_fvar_rows_finish(&r, num_src, out, err);
    goto done;
nomem:
    res = ss_error_set(err, SS_ERR_NOMEM, "out of memory refining face-varying data (%u vertices)", V);
done:
    ss_fvar_rows_free(&r);
    ss_fvar_scratch_free(&sc);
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
    for (int l = 0; fv->topology && l <= fv->levels; l++) ss_fvar_topo_free(&fv->topology[l]);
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
    ss_result res = ss_fvar_analyze_base(&fv->topology[0], t0, corner_values, &m, r->opts.boundary, err);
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
