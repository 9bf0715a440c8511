/* Limit stencils and evaluation (see subshade/limit.h).  Each vertex's row
 * lists the vertex, the far ends of its ring edges and (Catmull-Clark) the
 * vertex opposite it in each ring quad; the three masks of its kind
 * (limit_masks.h) weight that one index list. */
#include "subshade/limit.h"
#include "limit/limit_masks.h"
#include "limit/limit_eval.h"
#include "refine/stencil_builder.h"
#include "refine/stencils_internal.h"
#include "core/alloc.h"
#include "core/parallel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ss_limit_stencils_free(ss_limit_stencils *ls)
{
    if (!ls) return;
    if (ls->position) { /* the three tables are one block */
        for (int m = 0; m < 3; m++) ss_stencils_free(&ls->position[m]);
        free(ls->position);
    }
    free(ls->self_weight);
    memset(ls, 0, sizeof *ls);
}

typedef struct fill_ctx {
    const ss_limit_rows *src;
    ss_stencils *pos;
    int failed;
} fill_ctx;

static void fill_rows(void *ctx, uint32_t begin, uint32_t end)
{
    fill_ctx *c = ctx;
    const ss_limit_rows *s = c->src;
    uint32_t *scratch = malloc((2 * (size_t)s->lm->max_valence + 2) * sizeof *scratch);
    if (!scratch) {
        c->failed = 1;
        return;
    }
    for (uint32_t v = begin; v < end; v++)
        s->gather(s->ctx, v, &s->lm->kind[s->key(s->ctx, v)], c->pos->index + c->pos->row_start[v], scratch);
    free(scratch);
}

ss_result ss_limit_tables_build(ss_limit_stencils *ls, const ss_limit_rows *src, uint32_t nv, int threads,
                                ss_error *err)
{
    memset(ls, 0, sizeof *ls);
    const ss_limit_masks *lm = src->lm;
    uint32_t *off = calloc(3 * (size_t)lm->num_kinds, sizeof *off); /* interned offsets per kind */
    ss_stencil_builder b[3];
    ss_stencils *tab = calloc(3, sizeof *tab);
    int live = 0;
    ss_result r = SS_OK;
    ls->position = tab;
    if (tab) ls->tangent_u = tab + 1, ls->tangent_v = tab + 2;
    ls->self_weight = ss_alloc_array((size_t)nv + 1, sizeof(double));
    if (!off || !tab || !ls->self_weight) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit stencils");
        goto done;
    }
    for (; live < 3; live++) {
        r = live == 0 ? ss_sb_init(&b[0], &tab[0], nv, nv, 1, err) : ss_sb_init_weights_only(&b[live], &tab[live], nv, nv, err);
        if (r != SS_OK) goto done;
    }
    for (uint32_t i = 0; i < lm->num_kinds; i++)
        for (int m = 0; m < 3 && lm->kind[i].valid; m++)
            if ((r = ss_sb_intern(&b[m], lm->kind[i].n, lm->kind[i].w[m], &off[3 * i + m], err)) != SS_OK) goto done;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t key = src->key(src->ctx, v);
        for (int m = 0; m < 3; m++) ss_sb_set_row(&b[m], v, lm->kind[key].n, off[3 * key + m]);
        ls->self_weight[v] = lm->kind[key].w[0][0];
    }
    for (int m = 0; m < 3; m++)
        if ((r = ss_sb_layout(&b[m], err)) != SS_OK) goto done;
    fill_ctx fc = { src, ls->position, 0 };
    ss_parallel_for(nv, threads, 8192, fill_rows, &fc);
    for (int m = 0; m < 3; m++) ss_sb_finish(&b[m]);
    live = 0;
    if (fc.failed) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for limit stencils");
        goto done;
    }
    /* the tangent tables share the position table's rows and indices */
    for (int m = 1; m < 3; m++) {
        free(tab[m].row_start);
        free(tab[m].index);
        tab[m].row_start = tab[0].row_start;
        tab[m].index = tab[0].index;
        tab[m].shares_rows = 1;
    }
done:
    for (int m = 0; m < live; m++) ss_sb_abort(&b[m]);
    free(off);
    if (r != SS_OK) ss_limit_stencils_free(ls);
    return r;
}

/* Rows straight from a full level's rings. */
typedef struct topo_rows {
    const ss_topology *t;
    const ss_limit_masks *lm;
} topo_rows;

static uint32_t topo_key(const void *ctx, uint32_t v)
{
    const topo_rows *x = ctx;
    return ss_limit_kind_of(x->lm, x->t, v);
}

static void topo_gather(const void *ctx, uint32_t v, const ss_limit_kind *k, uint32_t *row, uint32_t *scratch)
{
    const topo_rows *x = ctx;
    (void)scratch;
    ss_limit_gather(x->lm, x->t, v, k, row);
}

ss_result ss_limit_stencils_build(ss_limit_stencils *ls, const ss_topology *t, ss_scheme scheme,
                                  ss_boundary boundary, int threads, ss_error *err)
{
    memset(ls, 0, sizeof *ls);
    ss_limit_masks lm;
    ss_result r = ss_limit_masks_build(&lm, t, scheme, boundary, err);
    if (r != SS_OK) return r;
    topo_rows x = { t, &lm };
    ss_limit_rows src = { topo_key, topo_gather, &x, &lm };
    r = ss_limit_tables_build(ls, &src, t->num_vertices, threads, err);
    ss_limit_masks_free(&lm);
    return r;
}

typedef struct eval_job {
    const ss_limit_desc *d;
    const ss_limit_stencils *ls; /* table evaluation, or */
    const ss_topology *t;        /* evaluation from a full level's rings */
    const ss_limit_masks *lm;
    uint32_t degenerate;         /* summed atomically: the total is the same for any split */
    int failed;
} eval_job;

static void eval_table_range(void *ctx, uint32_t begin, uint32_t end)
{
    eval_job *j = ctx;
    const ss_limit_desc *d = j->d;
    const ss_stencils *sp = j->ls->position;
    uint32_t bad = 0;
    for (uint32_t r = begin; r < end; r++) {
        uint32_t s = sp->row_start[r], n = sp->row_start[r + 1] - s;
        const double *wp = sp->weights + sp->row_weights[r];
        bad += (uint32_t)ss_limit_eval_vertex(d->points, n, sp->index + s, wp,
                                              j->ls->tangent_u->weights + j->ls->tangent_u->row_weights[r],
                                              j->ls->tangent_v->weights + j->ls->tangent_v->row_weights[r], d->position,
                                              d->tangent_u, d->tangent_v, d->normal, 3 * (size_t)r);
        if (ss_limit_has_data(d, r))
            ss_limit_eval_data(d->data, d->width, n, sp->index + s, wp, d->data_out + d->width * (size_t)r);
    }
    __atomic_fetch_add(&j->degenerate, bad, __ATOMIC_RELAXED);
}

static void eval_direct_range(void *ctx, uint32_t begin, uint32_t end)
{
    eval_job *j = ctx;
    const ss_limit_desc *d = j->d;
    uint32_t *idx = malloc((2 * (size_t)j->lm->max_valence + 2) * sizeof *idx), bad = 0;
    if (!idx) {
        j->failed = 1;
        return;
    }
    for (uint32_t v = begin; v < end; v++) {
        const ss_limit_kind *k = &j->lm->kind[ss_limit_kind_of(j->lm, j->t, v)];
        uint32_t n = ss_limit_gather(j->lm, j->t, v, k, idx);
        bad += (uint32_t)ss_limit_eval_vertex(d->points, n, idx, k->w[0], k->w[1], k->w[2], d->position, d->tangent_u,
                                              d->tangent_v, d->normal, 3 * (size_t)v);
        if (ss_limit_has_data(d, v)) ss_limit_eval_data(d->data, d->width, n, idx, k->w[0], d->data_out + d->width * (size_t)v);
    }
    free(idx);
    __atomic_fetch_add(&j->degenerate, bad, __ATOMIC_RELAXED);
}

ss_result ss_limit_eval(const ss_refiner *r, const ss_limit_desc *d, ss_error *err)
{
    if (!d || !d->points || (!r && !d->stencils))
        return ss_error_set(err, SS_ERR_ARG, "limit: no points, or neither a refiner nor tables to evaluate");
    if (d->data && (d->width < 1 || d->width > SS_LIMIT_MAX_WIDTH || !d->data_out))
        return ss_error_set(err, SS_ERR_ARG, "limit data must be 1 to %d doubles wide, with an output",
                            SS_LIMIT_MAX_WIDTH);
    const ss_topology *last = r ? &r->level[r->levels] : NULL;
    uint32_t nv = d->stencils ? d->stencils->position->num_rows : last->num_vertices;
    /* data_out is written only where asked when there is a `where` */
    ss_limit_populate_outputs(nv, d->position, d->tangent_u, d->tangent_v, d->normal,
                              d->data && !d->where ? d->data_out : NULL, d->width, d->threads);
    eval_job j = { d, d->stencils, last, NULL, 0, 0 };
    if (d->stencils) {
        ss_parallel_for(nv, d->threads, 4096, eval_table_range, &j);
    } else if (!last->vert_start) { /* a faces-only last level: rings off the parent */
        return ss_limit_eval_from_parent(r, d, err);
    } else {
        ss_limit_masks lm;
        ss_result res = ss_limit_masks_build(&lm, last, r->opts.scheme, r->opts.boundary, err);
        if (res != SS_OK) return res;
        j.lm = &lm;
        ss_parallel_for(nv, d->threads, 4096, eval_direct_range, &j);
        ss_limit_masks_free(&lm);
    }
    if (j.failed) return ss_error_set(err, SS_ERR_NOMEM, "out of memory evaluating the limit");
    if (d->num_degenerate) *d->num_degenerate = j.degenerate;
    return SS_OK;
}
