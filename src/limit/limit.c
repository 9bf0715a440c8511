/* Limit stencils and evaluation (see subshade/limit.h).  Each vertex's row
 * lists the vertex, the far ends of its ring edges and (Catmull-Clark) the
 * vertex opposite it in each ring quad; the three masks of its kind
 * (limit_masks.h) weight that one index list. */
#include "subshade/limit.h"
#include "limit/limit_masks.h"
#include "refine/stencil_builder.h"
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

typedef struct fill_ctx {
    const ss_topology *t;
    const ss_limit_masks *lm;
    ss_stencils *pos;
} fill_ctx;

static void fill_rows(void *ctx, uint32_t begin, uint32_t end)
{
    const fill_ctx *c = ctx;
    for (uint32_t v = begin; v < end; v++) {
        const ss_limit_kind *k = &c->lm->kind[ss_limit_key(c->t, v, c->lm->boundary)];
        ss_limit_gather(c->lm, c->t, v, k, c->pos->index + c->pos->row_start[v]);
    }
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
    ss_limit_masks lm;
    ss_result r = ss_limit_masks_build(&lm, t, scheme, boundary, err);
    if (r != SS_OK) return r;
    uint32_t nv = t->num_vertices;
    uint32_t *off = calloc(3 * (size_t)lm.num_kinds, sizeof *off); /* interned offsets per kind */
    ss_stencil_builder b[3];
    ss_stencils *tab[3] = { &ls->position, &ls->tangent_u, &ls->tangent_v };
    int live = 0;
    ls->self_weight = ss_alloc_array((size_t)nv + 1, sizeof(double));
    if (!off || !ls->self_weight) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit stencils");
        goto done;
    }
    for (; live < 3; live++) {
        r = live == 0 ? ss_sb_init(&b[0], tab[0], nv, nv, 1, err) : ss_sb_init_weights_only(&b[live], tab[live], nv, nv, err);
        if (r != SS_OK) goto done;
    }
    for (uint32_t i = 0; i < lm.num_kinds; i++)
        for (int m = 0; m < 3 && lm.kind[i].valid; m++)
            if ((r = ss_sb_intern(&b[m], lm.kind[i].n, lm.kind[i].w[m], &off[3 * i + m], err)) != SS_OK) goto done;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t key = ss_limit_key(t, v, boundary);
        for (int m = 0; m < 3; m++) ss_sb_set_row(&b[m], v, lm.kind[key].n, off[3 * key + m]);
        ls->self_weight[v] = lm.kind[key].w[0][0];
    }
    for (int m = 0; m < 3; m++)
        if ((r = ss_sb_layout(&b[m], err)) != SS_OK) goto done;
    fill_ctx fc = { t, &lm, &ls->position };
    ss_parallel_for(nv, threads, 8192, fill_rows, &fc);
    for (int m = 0; m < 3; m++) ss_sb_finish(&b[m]);
    live = 0;
    /* the tangent tables share the position table's rows and indices */
    free(ls->tangent_u.row_start);
    free(ls->tangent_v.row_start);
    free(ls->tangent_u.index);
    free(ls->tangent_v.index);
    ls->tangent_u.row_start = ls->tangent_v.row_start = ls->position.row_start;
    ls->tangent_u.index = ls->tangent_v.index = ls->position.index;
    ls->tangent_u.shares_rows = ls->tangent_v.shares_rows = 1;
done:
    for (int m = 0; m < live; m++) ss_sb_abort(&b[m]);
    free(off);
    ss_limit_masks_free(&lm);
    if (r != SS_OK) ss_limit_stencils_free(ls);
    return r;
}

/* Position, tangents and normal of one vertex from its row: n entries,
 * source indices idx, weights w[0..2]. */
static int eval_vertex(const double *points, uint32_t n, const uint32_t *idx, const double *wp, const double *wu,
                       const double *wv, double *position, double *tangent_u, double *tangent_v, double *normal,
                       size_t o)
{
    /* nine scalar accumulators, so that they stay in registers (arrays
     * indexed in an inner loop went through the stack at -O2) */
    double p0 = 0, p1 = 0, p2 = 0, u0 = 0, u1 = 0, u2 = 0, v0 = 0, v1 = 0, v2 = 0;
    for (uint32_t i = 0; i < n; i++) {
        const double *q = points + 3 * (size_t)idx[i];
        double x = q[0], y = q[1], z = q[2], a = wp[i], b = wu[i], c = wv[i];
        p0 += a * x, p1 += a * y, p2 += a * z;
        u0 += b * x, u1 += b * y, u2 += b * z;
        v0 += c * x, v1 += c * y, v2 += c * z;
    }
    double p[3] = { p0, p1, p2 }, u[3] = { u0, u1, u2 }, v[3] = { v0, v1, v2 };
    if (position) memcpy(position + o, p, sizeof p);
    if (tangent_u) memcpy(tangent_u + o, u, sizeof u);
    if (tangent_v) memcpy(tangent_v + o, v, sizeof v);
    if (!normal) return 0;
    double nn[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
    double *d = normal + o;
    if (len > 0.0 && isfinite(len)) {
        d[0] = nn[0] / len;
        d[1] = nn[1] / len;
        d[2] = nn[2] / len;
        return 0;
    }
    d[0] = d[1] = d[2] = 0.0;
    return 1;
}

typedef struct eval_job {
    const ss_limit_stencils *ls; /* table evaluation, or */
    const ss_topology *t;        /* direct evaluation from the topology */
    const ss_limit_masks *lm;
    const double *points;
    double *position, *tangent_u, *tangent_v, *normal;
    uint32_t degenerate; /* summed atomically: the total is the same for any split */
    int failed;
} eval_job;

static void eval_table_range(void *ctx, uint32_t begin, uint32_t end)
{
    eval_job *j = ctx;
    const ss_stencils *sp = &j->ls->position;
    uint32_t bad = 0;
    for (uint32_t r = begin; r < end; r++) {
        uint32_t s = sp->row_start[r];
        bad += (uint32_t)eval_vertex(j->points, sp->row_start[r + 1] - s, sp->index + s, sp->weights + sp->row_weights[r],
                                     j->ls->tangent_u.weights + j->ls->tangent_u.row_weights[r],
                                     j->ls->tangent_v.weights + j->ls->tangent_v.row_weights[r], j->position,
                                     j->tangent_u, j->tangent_v, j->normal, 3 * (size_t)r);
    }
    __atomic_fetch_add(&j->degenerate, bad, __ATOMIC_RELAXED);
}

void ss_limit_evaluate(const ss_limit_stencils *ls, const double *points, double *position,
                       double *tangent_u, double *tangent_v, double *normal, uint32_t *num_degenerate,
                       int threads)
{
    eval_job j = { ls, NULL, NULL, points, position, tangent_u, tangent_v, normal, 0, 0 };
    ss_parallel_for(ls->position.num_rows, threads, 4096, eval_table_range, &j);
    if (num_degenerate) *num_degenerate = j.degenerate;
}

static void eval_direct_range(void *ctx, uint32_t begin, uint32_t end)
{
    eval_job *j = ctx;
    uint32_t *idx = malloc((2 * (size_t)j->lm->max_valence + 2) * sizeof *idx), bad = 0;
    if (!idx) {
        j->failed = 1;
        return;
    }
    for (uint32_t v = begin; v < end; v++) {
        const ss_limit_kind *k = &j->lm->kind[ss_limit_key(j->t, v, j->lm->boundary)];
        uint32_t n = ss_limit_gather(j->lm, j->t, v, k, idx);
        bad += (uint32_t)eval_vertex(j->points, n, idx, k->w[0], k->w[1], k->w[2], j->position, j->tangent_u,
                                     j->tangent_v, j->normal, 3 * (size_t)v);
    }
    free(idx);
    __atomic_fetch_add(&j->degenerate, bad, __ATOMIC_RELAXED);
}

ss_result ss_limit_evaluate_direct(const ss_topology *t, ss_scheme scheme, ss_boundary boundary, const double *points,
                                   double *position, double *tangent_u, double *tangent_v, double *normal,
                                   uint32_t *num_degenerate, int threads, ss_error *err)
{
    ss_limit_masks lm;
    ss_result r = ss_limit_masks_build(&lm, t, scheme, boundary, err);
    if (r != SS_OK) return r;
    eval_job j = { NULL, t, &lm, points, position, tangent_u, tangent_v, normal, 0, 0 };
    ss_parallel_for(t->num_vertices, threads, 4096, eval_direct_range, &j);
    ss_limit_masks_free(&lm);
    if (j.failed) return ss_error_set(err, SS_ERR_NOMEM, "out of memory evaluating the limit");
    if (num_degenerate) *num_degenerate = j.degenerate;
    return SS_OK;
}
