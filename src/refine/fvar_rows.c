/* Stencil rows of face-varying data, appended one by one (see fvar_internal.h). */
#include "refine/fvar_internal.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

int ss_fvar_rows_init(ss_fvar_rows *r, uint32_t num)
{
    memset(r, 0, sizeof *r);
    r->num = num;
    r->start = malloc(((size_t)num + 1) * sizeof *r->start);
    if (!r->start) return -1;
    r->start[0] = 0;
    return 0;
}

void ss_fvar_rows_free(ss_fvar_rows *r)
{
    free(r->start);
    free(r->idx);
    free(r->w);
    memset(r, 0, sizeof *r);
}

void ss_fvar_rows_add(ss_fvar_rows *r, uint32_t i, double w)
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

void ss_fvar_rows_end(ss_fvar_rows *r)
{
    assert(r->n < r->num);
    r->start[++r->n] = (uint32_t)r->len;
}

ss_result ss_fvar_rows_finish(ss_fvar_rows *r, uint32_t num_src, ss_stencils **out, ss_error *err)
{
    ss_result res;
    if (r->oom || r->len > SS_MAX_INDEX)
        res = ss_error_set(err, SS_ERR_NOMEM, "out of memory for face-varying stencils (%u rows)", r->num);
    else {
        assert(r->n == r->num);
        res = ss_stencils_create(out, r->num, num_src, r->start, r->idx, r->w, err);
    }
    ss_fvar_rows_free(r);
    return res;
}

int ss_fvar_scratch_init(ss_fvar_scratch *s, uint32_t maxk)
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

void ss_fvar_scratch_free(ss_fvar_scratch *s)
{
    free(s->ew);
    free(s->sharp);
}
