/* The limit masks of a level's vertex kinds, from src/rules/ (see
 * limit_masks.h). */
#include "limit_masks.h"
#include "mesh/topology_internal.h"
#include "rules/rules.h"
#include "mesh/sharpness.h"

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
    free(lm->own_kind);
    memset(lm, 0, sizeof *lm);
}

/* A vertex's crease or corner that sharpness brings: rule, sharp ring edges a < b. */
typedef struct sharp_rule {
    ss_vertex_rule rule;
    int a, b;
} sharp_rule;

/* The masks of the kind (valence k, flags fl; sr non-NULL: a sharp vertex's
 * own) over its full layout, then the entries that any of the three masks
 * uses. */
static int make_kind(const ss_limit_masks *lm, uint32_t valence, uint8_t fl, const sharp_rule *sr, ss_limit_kind *kd,
                     double *scratch)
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
        if (sr) { /* OpenSubdiv's crease and corner limit masks (src/rules/crease.c) */
            double *sw = mw + 6 * (size_t)maxk;
            ss_mask span[3] = { { 0, sw, sw + maxk, 0, 0 },
                                { 0, sw + 2 * (size_t)maxk, sw + 3 * (size_t)maxk, 0, 0 },
                                { 0, sw + 4 * (size_t)maxk, sw + 5 * (size_t)maxk, 0, 0 } };
            ss_crease_limit_masks(lm->cc, &h, sr->rule, sr->a, sr->b, &ms[0], &ms[1], &ms[2], span);
        } else if (lm->cc) ss_catmark_limit_masks(&h, &ms[0], &ms[1], &ms[2]);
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
    lm->scratch = malloc((3 * (2 * (size_t)lm->max_valence + 1) + 12 * (size_t)lm->max_valence) * sizeof *lm->scratch);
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
    if (make_kind(lm, valence, flags, NULL, kd, lm->scratch)) {
        ss_limit_masks_free(lm);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit masks");
    }
    return SS_OK;
}

ss_result ss_limit_masks_add_sharp(ss_limit_masks *lm, const ss_limit_sharp_src *src, ss_error *err)
{
    float *buf = malloc((2 * (size_t)lm->max_valence + 1) * sizeof *buf);
    uint32_t count = 0, nv = src->num_vertices, base = lm->num_kinds;
    if (!buf || !(lm->own_kind = malloc(((size_t)nv + 1) * sizeof *lm->own_kind))) goto nomem;
    sharp_rule sr;
    for (uint32_t v = 0; v < nv; v++)
        lm->own_kind[v] = src->sharp(src->ctx, v, buf, &sr.rule, &sr.a, &sr.b) ? base + count++ : SS_NONE;
    if (count) {
        ss_limit_kind *k = realloc(lm->kind, ((size_t)base + count) * sizeof *k);
        if (!k) goto nomem;
        lm->kind = k;
        memset(k + base, 0, (size_t)count * sizeof *k);
        lm->num_kinds = base + count; /* made kinds are freed with lm, unmade ones are zero */
        for (uint32_t v = 0; v < nv; v++) {
            if (lm->own_kind[v] == SS_NONE) continue;
            src->sharp(src->ctx, v, buf, &sr.rule, &sr.a, &sr.b);
            if (make_kind(lm, src->valence(src->ctx, v), src->flags[v], &sr, &lm->kind[lm->own_kind[v]], lm->scratch))
                goto nomem;
        }
    }
    free(buf);
    return SS_OK;
nomem:
    free(buf);
    ss_limit_masks_free(lm);
    return ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit masks");
}

typedef struct topo_sharp_ctx {
    const ss_topology *t;
    ss_boundary boundary;
} topo_sharp_ctx;

static int topo_sharp(const void *ctx, uint32_t v, float *buf, ss_vertex_rule *rule, int *a, int *b)
{
    const topo_sharp_ctx *c = ctx;
    return ss_level_sharp_limit(c->t, v, c->boundary, buf, rule, a, b);
}

static uint32_t topo_valence(const void *ctx, uint32_t v)
{
    return ss_valence(((const topo_sharp_ctx *)ctx)->t, v);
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
    if (r == SS_OK && ss_level_is_sharp(t)) {
        topo_sharp_ctx ctx = { t, boundary };
        ss_limit_sharp_src src = { t->num_vertices, topo_sharp, topo_valence, t->vert_flags, &ctx };
        r = ss_limit_masks_add_sharp(lm, &src, err);
    }
    return r;
}
