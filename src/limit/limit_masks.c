/* The limit masks of a level's vertex kinds, from src/rules/ (see
 * limit_masks.h). */
#include "limit_masks.h"
#include "mesh/topology_internal.h"
#include "rules/rules.h"

#include <stdlib.h>
#include <string.h>

void ss_limit_masks_free(ss_limit_masks *lm)
{
    if (!lm) return;
    for (uint32_t i = 0; lm->kind && i < lm->num_kinds; i++) {
        free(lm->kind[i].kept);
        free(lm->kind[i].w[0]);
    }
    free(lm->kind);
    free(lm->scratch);
    memset(lm, 0, sizeof *lm);
}

/* The masks of the kind (valence k, flags fl) over its full layout, then
 * the entries that any of the three masks uses. */
static int make_kind(const ss_limit_masks *lm, uint32_t valence, uint8_t fl, ss_limit_kind *kd, double *scratch)
{
    uint32_t maxk = lm->max_valence, n = 1;
    double *lw[3] = { scratch, scratch + (2 * (size_t)maxk + 1), scratch + 2 * (2 * (size_t)maxk + 1) };
    uint32_t *kept = malloc((2 * (size_t)maxk + 1) * sizeof *kept);
    if (!kept) return -1;
    if (fl & SS_VFLAG_UNUSED) { /* stays where it is, no tangents */
        lw[0][0] = 1.0, lw[1][0] = lw[2][0] = 0.0;
    } else {
        double *mw = scratch + 3 * (2 * (size_t)maxk + 1);
        ss_mask ms[3] = { { 0, mw, mw + maxk, 0, 0 },
                          { 0, mw + 2 * (size_t)maxk, mw + 3 * (size_t)maxk, 0, 0 },
                          { 0, mw + 4 * (size_t)maxk, mw + 5 * (size_t)maxk, 0, 0 } };
        ss_hood h;
        h.num_edges = (int)valence;
        h.boundary = (fl & SS_VFLAG_BOUNDARY) != 0;
        h.num_faces = h.boundary ? h.num_edges - 1 : h.num_edges;
        h.sharp_corner = lm->boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER);
        if (lm->cc) ss_catmark_limit_masks(&h, &ms[0], &ms[1], &ms[2]);
        else ss_loop_limit_masks(&h, &ms[0], &ms[1], &ms[2]);
        uint32_t k = (uint32_t)h.num_edges;
        n = 1 + k + (lm->cc ? (uint32_t)h.num_faces : 0);
        for (int m = 0; m < 3; m++)
            for (uint32_t i = 0; i < n; i++) {
                const ss_mask *q = &ms[m];
                if (i == 0) lw[m][i] = q->vertex;
                else if (i <= k) lw[m][i] = (int)(i - 1) < q->num_edges ? q->edge[i - 1] : 0.0;
                else lw[m][i] = (int)(i - 1 - k) < q->num_faces ? q->face[i - 1 - k] : 0.0;
            }
    }
    uint32_t m = 0;
    for (uint32_t i = 0; i < n; i++)
        if (i == 0 || lw[0][i] != 0.0 || lw[1][i] != 0.0 || lw[2][i] != 0.0) {
            for (int c = 0; c < 3; c++) lw[c][m] = lw[c][i];
            kept[m++] = i;
        }
    double *w = malloc(3 * (size_t)m * sizeof *w);
    if (!w) {
        free(kept);
        return -1;
    }
    for (int c = 0; c < 3; c++) {
        kd->w[c] = w + (size_t)c * m;
        memcpy(kd->w[c], lw[c], m * sizeof *w);
    }
    kd->kept = kept;
    kd->n = m;
    kd->full = m == n;
    kd->valid = 1;
    return 0;
}

ss_result ss_limit_masks_init(ss_limit_masks *lm, ss_scheme scheme, ss_boundary boundary, uint32_t max_valence,
                              ss_error *err)
{
    memset(lm, 0, sizeof *lm);
    lm->cc = scheme == SS_SCHEME_CATMARK;
    lm->boundary = boundary;
    lm->max_valence = max_valence < 1 ? 1 : max_valence;
    lm->num_kinds = 4 * (lm->max_valence + 1);
    lm->kind = calloc(lm->num_kinds, sizeof *lm->kind);
    lm->scratch = malloc((3 * (2 * (size_t)lm->max_valence + 1) + 6 * (size_t)lm->max_valence) * sizeof *lm->scratch);
    if (!lm->kind || !lm->scratch) {
        ss_limit_masks_free(lm);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit masks");
    }
    return SS_OK;
}

ss_result ss_limit_masks_add(ss_limit_masks *lm, uint32_t valence, uint8_t flags, ss_error *err)
{
    ss_limit_kind *kd = &lm->kind[ss_limit_key_of(valence, flags, lm->boundary)];
    if (kd->valid) return SS_OK;
    if (make_kind(lm, valence, flags, kd, lm->scratch)) {
        ss_limit_masks_free(lm);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit masks");
    }
    return SS_OK;
}

ss_result ss_limit_masks_build(ss_limit_masks *lm, const ss_topology *t, ss_scheme scheme, ss_boundary boundary,
                               ss_error *err)
{
    memset(lm, 0, sizeof *lm);
    int cc = scheme == SS_SCHEME_CATMARK;
    if (!t->vert_start)
        return ss_error_set(err, SS_ERR_ARG,
                            "this level holds faces only (faces_only_last_level): evaluate its limit with "
                            "ss_limit_eval of its refiner");
    if (cc && !t->all_quads)
        return ss_error_set(err, SS_ERR_SCHEME,
                            "Catmull-Clark limit masks need an all-quad level: refine at least once");
    if (!cc && !t->all_triangles)
        return ss_error_set(err, SS_ERR_SCHEME, "Loop limit masks need an all-triangle level");
    uint32_t maxk = ss_topology_max_valence(t, 1);
    if (maxk < 1) maxk = 1;
    ss_result r = ss_limit_masks_init(lm, scheme, boundary, maxk, err);
    for (uint32_t v = 0; v < t->num_vertices && r == SS_OK; v++)
        r = ss_limit_masks_add(lm, ss_valence(t, v), t->vert_flags[v], err);
    return r;
}
