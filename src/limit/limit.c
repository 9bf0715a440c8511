/* Limit stencils and evaluation (see subshade/limit.h).  Each vertex's row
 * lists the vertex, the far ends of its ring edges and (Catmull-Clark) the
 * vertex opposite it in each ring quad; the three masks from src/rules/
 * weight that one index list. */
#include "subshade/limit.h"
#include "refine/stencil_builder.h"
#include "rules/rules.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ss_limit_stencils_free(ss_limit_stencils *ls)
{
    if (!ls) return;
    ss_stencils_free(&ls->tangent_u);
    ss_stencils_free(&ls->tangent_v);
    ss_stencils_free(&ls->position);
    free(ls->self_weight);
    memset(ls, 0, sizeof *ls);
}

ss_result ss_limit_stencils_build(ss_limit_stencils *ls, const ss_topology *t, ss_scheme scheme,
                                  ss_boundary boundary, ss_error *err)
{
    memset(ls, 0, sizeof *ls);
    int cc = scheme == SS_SCHEME_CATMARK;
    if (cc && !t->all_quads)
        return ss_error_set(err, SS_ERR_SCHEME,
                            "Catmull-Clark limit masks need an all-quad level: refine at least once");
    if (!cc && !t->all_triangles)
        return ss_error_set(err, SS_ERR_SCHEME, "Loop limit masks need an all-triangle level");
    uint32_t nv = t->num_vertices, maxk = 1;
    for (uint32_t v = 0; v < nv; v++)
        if (ss_valence(t, v) > maxk) maxk = ss_valence(t, v);
    size_t row_cap = 1 + 2 * (size_t)maxk;
    uint32_t *idx = malloc(row_cap * sizeof *idx);
    double *w = malloc(3 * row_cap * sizeof *w);
    double *mw = malloc(6 * (size_t)maxk * sizeof *mw);
    ls->self_weight = malloc((size_t)nv * sizeof(double) + 1);
    ss_stencil_builder bp, bu, bv;
    int live = 0;
    ss_result r = SS_OK;
    if (!idx || !w || !mw || !ls->self_weight) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit stencils");
        goto done;
    }
    size_t hint = (size_t)nv * (cc ? 9 : 7);
    if ((r = ss_sb_init(&bp, &ls->position, nv, nv, hint, err)) != SS_OK) goto done;
    live = 1;
    if ((r = ss_sb_init(&bu, &ls->tangent_u, nv, nv, 1, err)) != SS_OK) goto done;
    live = 2;
    if ((r = ss_sb_init(&bv, &ls->tangent_v, nv, nv, 1, err)) != SS_OK) goto done;
    live = 3;
    ss_mask pos = { 0, mw, mw + maxk, 0, 0 };
    ss_mask tu = { 0, mw + 2 * (size_t)maxk, mw + 3 * (size_t)maxk, 0, 0 };
    ss_mask tv = { 0, mw + 4 * (size_t)maxk, mw + 5 * (size_t)maxk, 0, 0 };
    double *wu = w + row_cap, *wv = w + 2 * row_cap;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t n = 1;
        idx[0] = v;
        if (t->vert_flags[v] & SS_VFLAG_UNUSED) {
            w[0] = 1.0;
            wu[0] = wv[0] = 0.0;
        } else {
            uint8_t fl = t->vert_flags[v];
            ss_hood h;
            h.num_edges = (int)ss_valence(t, v);
            h.boundary = (fl & SS_VFLAG_BOUNDARY) != 0;
            h.num_faces = h.boundary ? h.num_edges - 1 : h.num_edges;
            h.sharp_corner = boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER);
            if (cc) ss_catmark_limit_masks(&h, &pos, &tu, &tv);
            else ss_loop_limit_masks(&h, &pos, &tu, &tv);
            uint32_t rs = t->vert_start[v], k = (uint32_t)h.num_edges;
            w[0] = pos.vertex;
            wu[0] = tu.vertex;
            wv[0] = tv.vertex;
            for (uint32_t i = 0; i < k; i++, n++) {
                idx[n] = ss_edge_other(t, t->vert_edges[rs + i], v);
                w[n] = i < (uint32_t)pos.num_edges ? pos.edge[i] : 0.0;
                wu[n] = i < (uint32_t)tu.num_edges ? tu.edge[i] : 0.0;
                wv[n] = i < (uint32_t)tv.num_edges ? tv.edge[i] : 0.0;
            }
            if (cc)
                for (uint32_t i = 0; i < (uint32_t)h.num_faces; i++) {
                    double a = i < (uint32_t)pos.num_faces ? pos.face[i] : 0.0;
                    double b = i < (uint32_t)tu.num_faces ? tu.face[i] : 0.0;
                    double c = i < (uint32_t)tv.num_faces ? tv.face[i] : 0.0;
                    if (a == 0.0 && b == 0.0 && c == 0.0) continue;
                    uint32_t f = t->vert_faces[rs + i], fs = t->face_start[f];
                    idx[n] = t->face_verts[fs + (t->vert_in_face[rs + i] + 2u) % 4u];
                    w[n] = a;
                    wu[n] = b;
                    wv[n] = c;
                    n++;
                }
            /* drop entries unused by all three masks (e.g. interior ring of a crease) */
            uint32_t m = 1;
            for (uint32_t i = 1; i < n; i++)
                if (w[i] != 0.0 || wu[i] != 0.0 || wv[i] != 0.0) {
                    idx[m] = idx[i];
                    w[m] = w[i];
                    wu[m] = wu[i];
                    wv[m] = wv[i];
                    m++;
                }
            n = m;
        }
        ls->self_weight[v] = w[0];
        if ((r = ss_sb_add_row(&bp, n, idx, w, err)) != SS_OK) goto done;
        if ((r = ss_sb_add_row(&bu, n, idx, wu, err)) != SS_OK) goto done;
        if ((r = ss_sb_add_row(&bv, n, idx, wv, err)) != SS_OK) goto done;
    }
    ss_sb_finish(&bp);
    ss_sb_finish(&bu);
    ss_sb_finish(&bv);
    live = 0;
    /* the tangent tables share the position table's rows and indices */
    free(ls->tangent_u.row_start);
    free(ls->tangent_u.index);
    free(ls->tangent_v.row_start);
    free(ls->tangent_v.index);
    ls->tangent_u.row_start = ls->tangent_v.row_start = ls->position.row_start;
    ls->tangent_u.index = ls->tangent_v.index = ls->position.index;
    ls->tangent_u.shares_rows = ls->tangent_v.shares_rows = 1;
done:
    if (live >= 1 && r != SS_OK) ss_sb_abort(&bp);
    if (live >= 2 && r != SS_OK) ss_sb_abort(&bu);
    if (live >= 3 && r != SS_OK) ss_sb_abort(&bv);
    free(idx);
    free(w);
    free(mw);
    if (r != SS_OK) ss_limit_stencils_free(ls);
    return r;
}

void ss_limit_evaluate(const ss_limit_stencils *ls, const double *points, double *position,
                       double *tangent_u, double *tangent_v, double *normal, uint32_t *num_degenerate,
                       int threads)
{
    uint32_t nv = ls->position.num_rows;
    if (position) ss_stencils_apply(&ls->position, points, 3, position, 3, 3, threads);
    if (num_degenerate) *num_degenerate = 0;
    if (!tangent_u && !tangent_v && !normal) return;
    double *tu = tangent_u, *tv = tangent_v;
    double *own_u = NULL, *own_v = NULL;
    if (!tu) tu = own_u = malloc((size_t)nv * 3 * sizeof(double) + 1);
    if (!tv) tv = own_v = malloc((size_t)nv * 3 * sizeof(double) + 1);
    if (!tu || !tv) { /* cannot compute normals without scratch: report all degenerate */
        if (normal) memset(normal, 0, (size_t)nv * 3 * sizeof(double));
        if (num_degenerate) *num_degenerate = nv;
        free(own_u);
        free(own_v);
        return;
    }
    ss_stencils_apply(&ls->tangent_u, points, 3, tu, 3, 3, threads);
    ss_stencils_apply(&ls->tangent_v, points, 3, tv, 3, 3, threads);
    if (normal) {
        uint32_t bad = 0;
        for (uint32_t v = 0; v < nv; v++) {
            const double *a = tu + 3 * (size_t)v, *b = tv + 3 * (size_t)v;
            double n[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
            double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            double *d = normal + 3 * (size_t)v;
            if (len > 0.0 && isfinite(len)) {
                d[0] = n[0] / len;
                d[1] = n[1] / len;
                d[2] = n[2] / len;
            } else {
                d[0] = d[1] = d[2] = 0.0;
                bad++;
            }
        }
        if (num_degenerate) *num_degenerate = bad;
    }
    free(own_u);
    free(own_v);
}
