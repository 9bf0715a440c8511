/* Limits of face-varying data at a refiner's last level, as OpenSubdiv's
 * Far::PrimvarRefiner::LimitFaceVarying takes them (subshade/limit.h). */
#include "subshade/limit.h"
#include "refine/fvar_internal.h"
#include "mesh/sharpness.h"
#include "mesh/topology_internal.h"

#include <stdlib.h>
#include <string.h>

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
    ss_fvar_rows rw;
    ss_fvar_scratch sc = { 0 };
    ss_result res = SS_OK;
    if (ss_fvar_rows_init(&rw, a->num_slots) || ss_fvar_scratch_init(&sc, maxk)) goto nomem;
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        uint32_t s0 = a->slot_start[v], n = a->slot_start[v + 1] - s0, k = ss_valence(t, v);
        if (!k || m.linear_all) {
            for (uint32_t p = 0; p < n; p++) {
                if (k) ss_fvar_rows_add(&rw, ss_fvar_value_of(a, s0 + p), 1.0);
                ss_fvar_rows_end(&rw);
            }
            continue;
        }
        if (!(a->tag[s0] & SS_FVT_MISMATCH)) { /* the vertex's limit mask, on the values around it */
            ss_hood h = ss_vertex_hood(t, v, boundary);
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
                ss_fvar_rows_add(&rw, cv[ss_quad_step(ss_fvar_ring_corner(t, v, (uint32_t)i), 2)], pos.face[i]);
            for (int i = 0; i < pos.num_edges; i++) ss_fvar_rows_add(&rw, ss_fvar_edge_value(t, cv, v, (uint32_t)i), pos.edge[i]);
            ss_fvar_rows_add(&rw, ss_fvar_value_of(a, s0), pos.vertex);
            ss_fvar_rows_end(&rw);
            continue;
        }
        for (uint32_t p = 0; p < n; p++) {
            uint32_t s = s0 + p;
            if (a->tag[s] & SS_FVT_CREASE) {
                uint32_t end[2];
                double vw, ew;
                ss_fvar_crease_ends(t, a, cv, v, s, end);
                ss_fvar_crease_limit_mask(&vw, &ew);
                ss_fvar_rows_add(&rw, end[0], ew);
                ss_fvar_rows_add(&rw, end[1], ew);
                ss_fvar_rows_add(&rw, ss_fvar_value_of(a, s), vw);
            } else ss_fvar_rows_add(&rw, ss_fvar_value_of(a, s), 1.0);
            ss_fvar_rows_end(&rw);
        }
    }
    if (a->slot_value) { /* reorder slot rows into value ss_fvar_rows */
        ss_fvar_rows byv;
        if (rw.oom || !(row_of = malloc(((size_t)nvals + 1) * sizeof *row_of)) || ss_fvar_rows_init(&byv, nvals)) goto nomem;
        for (uint32_t x = 0; x < nvals; x++) row_of[x] = SS_NONE;
        for (uint32_t s = a->num_slots; s-- > 0;)
            if (a->slot_value[s] != SS_NONE) row_of[a->slot_value[s]] = s;
        for (uint32_t x = 0; x < nvals; x++) {
            if (row_of[x] == SS_NONE) ss_fvar_rows_add(&byv, x, 1.0);
            else
                for (uint32_t j = rw.start[row_of[x]]; j < rw.start[row_of[x] + 1]; j++)
                    ss_fvar_rows_add(&byv, rw.idx[j], rw.w[j]);
            ss_fvar_rows_end(&byv);
        }
        ss_fvar_rows_free(&rw);
        rw = byv;
    }
    res = ss_fvar_rows_finish(&rw, nvals, out, err);
    goto done;
nomem:
    res = ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying limit stencils");
done:
    ss_fvar_rows_free(&rw);
    ss_fvar_scratch_free(&sc);
    free(row_of);
    return res;
}
