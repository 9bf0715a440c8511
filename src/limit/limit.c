/* Limit stencils and evaluation (see subshade/limit.h).  Each vertex's row
 * lists the vertex, the far ends of its ring edges and (Catmull-Clark) the
 * vertex opposite it in each ring quad; the three masks from src/rules/
 * weight that one index list. */
#include "subshade/limit.h"
#include "refine/stencil_builder.h"
#include "rules/rules.h"
#include "core/alloc.h"
#include "core/parallel.h"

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

/* Limit masks of one vertex as a row over [v, ring edge ends, quad
 * opposites]; entries unused by all three masks are dropped (e.g. the
 * interior of a boundary vertex's ring for its position mask). */
typedef struct limit_row {
    uint32_t *idx;
    double   *w, *wu, *wv, *mw;
    uint32_t  maxk;
} limit_row;

static uint32_t limit_layout(const ss_topology *t, uint32_t v, int cc, uint32_t *idx)
{
    uint32_t rs = t->vert_start[v], k = ss_valence(t, v), n = 1;
    uint32_t nf = (t->vert_flags[v] & SS_VFLAG_BOUNDARY) ? k - 1 : k;
    idx[0] = v;
    for (uint32_t i = 0; i < k; i++) idx[n++] = ss_edge_other(t, t->vert_edges[rs + i], v);
    if (cc)
        for (uint32_t i = 0; i < nf; i++) {
            uint32_t f = t->vert_faces[rs + i];
            idx[n++] = t->face_verts[t->face_start[f] + (t->vert_in_face[rs + i] + 2u) % 4u];
        }
    return n;
}

static uint32_t limit_weights(const ss_topology *t, uint32_t v, int cc, ss_boundary boundary, limit_row *lr,
                              uint32_t n, uint16_t *kept)
{
    uint8_t fl = t->vert_flags[v];
    uint32_t maxk = lr->maxk;
    ss_mask pos = { 0, lr->mw, lr->mw + maxk, 0, 0 };
    ss_mask tu = { 0, lr->mw + 2 * (size_t)maxk, lr->mw + 3 * (size_t)maxk, 0, 0 };
    ss_mask tv = { 0, lr->mw + 4 * (size_t)maxk, lr->mw + 5 * (size_t)maxk, 0, 0 };
    ss_hood h;
    h.num_edges = (int)ss_valence(t, v);
    h.boundary = (fl & SS_VFLAG_BOUNDARY) != 0;
    h.num_faces = h.boundary ? h.num_edges - 1 : h.num_edges;
    h.sharp_corner = boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER);
    if (cc) ss_catmark_limit_masks(&h, &pos, &tu, &tv);
    else ss_loop_limit_masks(&h, &pos, &tu, &tv);
    uint32_t k = (uint32_t)h.num_edges;
    for (uint32_t i = 0; i < n; i++) {
        const ss_mask *ms[3] = { &pos, &tu, &tv };
        double *out[3] = { lr->w, lr->wu, lr->wv };
        for (int m = 0; m < 3; m++) {
            const ss_mask *q = ms[m];
            double x;
            if (i == 0) x = q->vertex;
            else if (i <= k) x = (int)(i - 1) < q->num_edges ? q->edge[i - 1] : 0.0;
            else x = (int)(i - 1 - k) < q->num_faces ? q->face[i - 1 - k] : 0.0;
            out[m][i] = x;
        }
    }
    uint32_t m = 0;
    for (uint32_t i = 0; i < n; i++)
        if (i == 0 || lr->w[i] != 0.0 || lr->wu[i] != 0.0 || lr->wv[i] != 0.0) {
            lr->idx[m] = lr->idx[i];
            lr->w[m] = lr->w[i];
            lr->wu[m] = lr->wu[i];
            lr->wv[m] = lr->wv[i];
            kept[m++] = (uint16_t)i;
        }
    return m;
}

/* Cached per key (valence, boundary, corner): the kept layout positions and
 * the three interned weight offsets. */
typedef struct limit_cached {
    int       valid;
    uint32_t  n, off[3];
    uint16_t *kept;
} limit_cached;

static uint32_t limit_key(const ss_topology *t, uint32_t v, ss_boundary boundary)
{
    uint8_t fl = t->vert_flags[v];
    if (fl & SS_VFLAG_UNUSED) return 0;
    return 4 * ss_valence(t, v) + ((fl & SS_VFLAG_BOUNDARY) ? 2u : 0u) +
           ((boundary == SS_BOUNDARY_CORNER && (fl & SS_VFLAG_CORNER)) ? 1u : 0u);
}

typedef struct limit_fill_ctx {
    const ss_topology *t;
    int cc;
    ss_boundary boundary;
    const limit_cached *cache;
    ss_stencils *pos;
    uint32_t maxk;
    int failed;
} limit_fill_ctx;

static void limit_fill(void *ctx, uint32_t begin, uint32_t end)
{
    limit_fill_ctx *c = ctx;
    uint32_t *idx = malloc((2 * (size_t)c->maxk + 2) * sizeof *idx);
    if (!idx) {
        c->failed = 1;
        return;
    }
    for (uint32_t v = begin; v < end; v++) {
        uint32_t *out = c->pos->index + c->pos->row_start[v];
        if (c->t->vert_flags[v] & SS_VFLAG_UNUSED) {
            out[0] = v;
            continue;
        }
        const limit_cached *k = &c->cache[limit_key(c->t, v, c->boundary)];
        limit_layout(c->t, v, c->cc, idx);
        for (uint32_t i = 0; i < k->n; i++) out[i] = idx[k->kept[i]];
    }
    free(idx);
}

ss_result ss_limit_stencils_build(ss_limit_stencils *ls, const ss_topology *t, ss_scheme scheme,
                                  ss_boundary boundary, ss_error *err)
{
    return ss_limit_stencils_build_threaded(ls, t, scheme, boundary, 1, err);
}

ss_result ss_limit_stencils_build_threaded(ss_limit_stencils *ls, const ss_topology *t, ss_scheme scheme,
                                           ss_boundary boundary, int threads, ss_error *err)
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
    limit_row lr = { 0 };
    lr.maxk = maxk;
    lr.idx = malloc(row_cap * sizeof *lr.idx);
    lr.w = malloc(3 * row_cap * sizeof *lr.w);
    lr.mw = malloc(6 * (size_t)maxk * sizeof *lr.mw);
    uint16_t *kept = malloc(row_cap * sizeof *kept);
    limit_cached *cache = calloc(4 * ((size_t)maxk + 1), sizeof *cache);
    ls->self_weight = ss_alloc_array((size_t)nv + 1, sizeof(double));
    ss_stencil_builder b[3];
    int live = 0;
    ss_result r = SS_OK;
    if (!lr.idx || !lr.w || !lr.mw || !kept || !cache || !ls->self_weight) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit stencils");
        goto done;
    }
    lr.wu = lr.w + row_cap;
    lr.wv = lr.w + 2 * row_cap;
    if ((r = ss_sb_init(&b[0], &ls->position, nv, nv, 1, err)) != SS_OK) goto done;
    live = 1;
    if ((r = ss_sb_init_weights_only(&b[1], &ls->tangent_u, nv, nv, err)) != SS_OK) goto done;
    live = 2;
    if ((r = ss_sb_init_weights_only(&b[2], &ls->tangent_v, nv, nv, err)) != SS_OK) goto done;
    live = 3;
    /* pass 1: each key's masks once; every row's length and weights */
    for (uint32_t v = 0; v < nv; v++) {
        limit_cached *c = &cache[limit_key(t, v, boundary)];
        if (!c->valid) {
            uint32_t n = 1;
            if (t->vert_flags[v] & SS_VFLAG_UNUSED) { /* stays where it is, no tangents */
                lr.w[0] = 1.0;
                lr.wu[0] = lr.wv[0] = 0.0;
                kept[0] = 0;
            } else {
                n = limit_weights(t, v, cc, boundary, &lr, limit_layout(t, v, cc, lr.idx), kept);
            }
            const double *w3[3] = { lr.w, lr.wu, lr.wv };
            for (int m = 0; m < 3; m++)
                if ((r = ss_sb_intern(&b[m], n, w3[m], &c->off[m], err)) != SS_OK) goto done;
            c->kept = malloc(n * sizeof *c->kept);
            if (!c->kept) {
                r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit stencils");
                goto done;
            }
            memcpy(c->kept, kept, n * sizeof *kept);
            c->n = n;
            c->valid = 1;
        }
        for (int m = 0; m < 3; m++) ss_sb_set_row(&b[m], v, c->n, c->off[m]);
        ls->self_weight[v] = ls->position.weights[c->off[0]];
    }
    for (int m = 0; m < 3; m++)
        if ((r = ss_sb_layout(&b[m], err)) != SS_OK) goto done;
    /* pass 2: the shared indices, in parallel */
    limit_fill_ctx fc = { t, cc, boundary, cache, &ls->position, maxk, 0 };
    ss_parallel_for(nv, threads, 8192, limit_fill, &fc);
    if (fc.failed) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit stencils");
        goto done;
    }
    for (int m = 0; m < 3; m++) ss_sb_finish(&b[m]);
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
    for (int m = 0; m < live && r != SS_OK; m++) ss_sb_abort(&b[m]);
    if (cache)
        for (size_t i = 0; i < 4 * ((size_t)maxk + 1); i++) free(cache[i].kept);
    free(cache);
    free(kept);
    free(lr.idx);
    free(lr.w);
    free(lr.mw);
    if (r != SS_OK) ss_limit_stencils_free(ls);
    return r;
}

/* One pass over the shared rows computes position, both tangents and the
 * normal of each vertex. */
typedef struct eval_job {
    const ss_limit_stencils *ls;
    const double *points;
    double *position, *tangent_u, *tangent_v, *normal;
    uint32_t degenerate; /* summed atomically: the total is the same for any split */
} eval_job;

static void eval_range(void *ctx, uint32_t begin, uint32_t end)
{
    eval_job *j = ctx;
    const ss_stencils *sp = &j->ls->position;
    const uint32_t *rs = sp->row_start, *ix = sp->index;
    const uint32_t *rp = sp->row_weights, *ru = j->ls->tangent_u.row_weights, *rv = j->ls->tangent_v.row_weights;
    const double *wp = sp->weights, *wu = j->ls->tangent_u.weights, *wv = j->ls->tangent_v.weights;
    uint32_t bad = 0;
    for (uint32_t r = begin; r < end; r++) {
        const double *a = wp + rp[r], *b = wu + ru[r], *c = wv + rv[r];
        double p[3] = { 0, 0, 0 }, u[3] = { 0, 0, 0 }, v[3] = { 0, 0, 0 };
        for (uint32_t e = rs[r], n = rs[r + 1], i = 0; e < n; e++, i++) {
            const double *q = j->points + 3 * (size_t)ix[e];
            for (int d = 0; d < 3; d++) {
                p[d] += a[i] * q[d];
                u[d] += b[i] * q[d];
                v[d] += c[i] * q[d];
            }
        }
        size_t o = 3 * (size_t)r;
        if (j->position) memcpy(j->position + o, p, sizeof p);
        if (j->tangent_u) memcpy(j->tangent_u + o, u, sizeof u);
        if (j->tangent_v) memcpy(j->tangent_v + o, v, sizeof v);
        if (j->normal) {
            double nn[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
            double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
            double *d = j->normal + o;
            if (len > 0.0 && isfinite(len)) {
                d[0] = nn[0] / len;
                d[1] = nn[1] / len;
                d[2] = nn[2] / len;
            } else {
                d[0] = d[1] = d[2] = 0.0;
                bad++;
            }
        }
    }
    __atomic_fetch_add(&j->degenerate, bad, __ATOMIC_RELAXED);
}

void ss_limit_evaluate(const ss_limit_stencils *ls, const double *points, double *position,
                       double *tangent_u, double *tangent_v, double *normal, uint32_t *num_degenerate,
                       int threads)
{
    eval_job j = { ls, points, position, tangent_u, tangent_v, normal, 0 };
    ss_parallel_for(ls->position.num_rows, threads, 4096, eval_range, &j);
    if (num_degenerate) *num_degenerate = j.degenerate;
}
