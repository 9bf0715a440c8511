/* Building stencil tables with interned weight runs (see stencil_builder.h). */
#include "stencil_builder.h"
#include "core/alloc.h"

#include <stdlib.h>
#include <string.h>

static uint64_t hash_run(uint32_t n, const double *w)
{
    uint64_t h = 1469598103934665603ull ^ n;
    for (uint32_t i = 0; i < n; i++) {
        uint64_t bits;
        memcpy(&bits, &w[i], sizeof bits);
        h ^= bits;
        h *= 1099511628211ull;
        h ^= h >> 29;
    }
    return h;
}

/* rows: allocate row_start and row_weights; entries_hint 0: no index array */
static ss_result init_table(ss_stencil_builder *b, ss_stencils *out, uint32_t num_rows, uint32_t num_src,
                            int rows, size_t entries_hint, ss_error *err)
{
    memset(b, 0, sizeof *b);
    memset(out, 0, sizeof *out);
    b->s = out;
    out->num_rows = num_rows;
    out->num_src = num_src;
    int bad = 0;
    if (rows) {
        out->row_start = ss_alloc_array((size_t)num_rows + 1, sizeof(uint32_t));
        out->row_weights = ss_alloc_array((size_t)num_rows + 1, sizeof(uint32_t));
        bad = !out->row_start || !out->row_weights;
    }
    if (entries_hint) {
        b->cap_index = entries_hint;
        bad |= !(out->index = malloc(b->cap_index * sizeof(uint32_t)));
    }
    b->cap_weights = 256;
    out->weights = malloc(b->cap_weights * sizeof(double));
    b->num_slots = 256;
    b->slots = calloc(b->num_slots, sizeof(uint32_t));
    b->slot_len = calloc(b->num_slots, sizeof(uint32_t));
    if (bad || !out->weights || !b->slots || !b->slot_len) {
        ss_sb_abort(b);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for a stencil table of %u rows", num_rows);
    }
    if (rows) out->row_start[0] = 0;
    return SS_OK;
}

ss_result ss_sb_init(ss_stencil_builder *b, ss_stencils *out, uint32_t num_rows, uint32_t num_src,
                     size_t entries_hint, ss_error *err)
{
    return init_table(b, out, num_rows, num_src, 1, entries_hint ? entries_hint : 16, err);
}

ss_result ss_sb_init_generated(ss_stencil_builder *b, ss_stencils *out, uint32_t num_rows, uint32_t num_src,
                               ss_error *err)
{
    ss_result r = init_table(b, out, num_rows, num_src, 0, 0, err);
    b->weights_only = 1;
    return r;
}

static int grow_slots(ss_stencil_builder *b)
{
    size_t n = b->num_slots * 2;
    uint32_t *slots = calloc(n, sizeof *slots), *lens = calloc(n, sizeof *lens);
    if (!slots || !lens) { free(slots); free(lens); return -1; }
    for (size_t i = 0; i < b->num_slots; i++) {
        if (!b->slots[i]) continue;
        uint32_t off = b->slots[i] - 1, len = b->slot_len[i];
        size_t j = hash_run(len, b->s->weights + off) & (n - 1);
        while (slots[j]) j = (j + 1) & (n - 1);
        slots[j] = b->slots[i];
        lens[j] = len;
    }
    free(b->slots);
    free(b->slot_len);
    b->slots = slots;
    b->slot_len = lens;
    b->num_slots = n;
    return 0;
}

/* Offset of the run (n, w) in the weights array, adding it when new. */
static int intern(ss_stencil_builder *b, uint32_t n, const double *w, uint32_t *offset)
{
    ss_stencils *s = b->s;
    size_t j = hash_run(n, w) & (b->num_slots - 1);
    while (b->slots[j]) {
        if (b->slot_len[j] == n && !memcmp(s->weights + b->slots[j] - 1, w, n * sizeof *w)) {
            *offset = b->slots[j] - 1;
            return 0;
        }
        j = (j + 1) & (b->num_slots - 1);
    }
    if ((size_t)s->num_weights + n >= SS_MAX_INDEX) return -1;
    if (s->num_weights + n > b->cap_weights) {
        size_t cap = b->cap_weights * 2 + n;
        double *nw = realloc(s->weights, cap * sizeof *nw);
        if (!nw) return -1;
        s->weights = nw;
        b->cap_weights = cap;
    }
    memcpy(s->weights + s->num_weights, w, n * sizeof *w);
    *offset = s->num_weights;
    b->slots[j] = s->num_weights + 1;
    b->slot_len[j] = n;
    s->num_weights += n;
    if (++b->used_slots * 2 > b->num_slots && grow_slots(b)) return -1;
    return 0;
}

ss_result ss_sb_init_weights_only(ss_stencil_builder *b, ss_stencils *out, uint32_t num_rows,
                                  uint32_t num_src, ss_error *err)
{
    ss_result r = ss_sb_init(b, out, num_rows, num_src, 1, err);
    b->weights_only = 1;
    return r;
}

/* Reserve the row's entries and copy its indices. */
static ss_result push_indices(ss_stencil_builder *b, uint32_t n, const uint32_t *idx, ss_error *err)
{
    ss_stencils *s = b->s;
    uint32_t r = b->rows_added;
    uint64_t end = (uint64_t)s->row_start[r] + n;
    if (end > SS_MAX_INDEX) return ss_error_set(err, SS_ERR_LIMIT, "stencil table exceeds %u entries", SS_MAX_INDEX);
    s->row_start[r + 1] = (uint32_t)end;
    if (b->weights_only) return SS_OK;
    if (end > b->cap_index) {
        size_t cap = b->cap_index + b->cap_index / 2 + n;
        if (cap > SS_MAX_INDEX) cap = SS_MAX_INDEX;
        uint32_t *ni = realloc(s->index, cap * sizeof *ni);
        if (!ni) return ss_error_set(err, SS_ERR_NOMEM, "out of memory growing a stencil table");
        s->index = ni;
        b->cap_index = cap;
    }
    memcpy(s->index + s->row_start[r], idx, n * sizeof *idx);
    return SS_OK;
}

ss_result ss_sb_add_row(ss_stencil_builder *b, uint32_t n, const uint32_t *idx, const double *w,
                        ss_error *err)
{
    ss_result r = push_indices(b, n, idx, err);
    if (r != SS_OK) return r;
    if (intern(b, n, w, &b->s->row_weights[b->rows_added]))
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory interning stencil weights");
    b->rows_added++;
    return SS_OK;
}

ss_result ss_sb_add_row_at(ss_stencil_builder *b, uint32_t n, const uint32_t *idx, uint32_t offset,
                           ss_error *err)
{
    ss_result r = push_indices(b, n, idx, err);
    if (r != SS_OK) return r;
    b->s->row_weights[b->rows_added++] = offset;
    return SS_OK;
}

ss_result ss_sb_intern(ss_stencil_builder *b, uint32_t n, const double *w, uint32_t *offset, ss_error *err)
{
    if (intern(b, n, w, offset)) return ss_error_set(err, SS_ERR_NOMEM, "out of memory interning stencil weights");
    return SS_OK;
}

ss_result ss_sb_layout(ss_stencil_builder *b, ss_error *err)
{
    ss_stencils *s = b->s;
    uint64_t total = 0;
    s->row_start[0] = 0;
    for (uint32_t r = 0; r < s->num_rows; r++) {
        total += s->row_start[r + 1];
        if (total > SS_MAX_INDEX) return ss_error_set(err, SS_ERR_LIMIT, "stencil table exceeds %u entries", SS_MAX_INDEX);
        s->row_start[r + 1] = (uint32_t)total;
    }
    b->rows_added = s->num_rows;
    if (b->weights_only) return SS_OK;
    free(s->index);
    s->index = ss_alloc_array((size_t)total + 1, sizeof *s->index);
    b->cap_index = (size_t)total;
    if (!s->index) return ss_error_set(err, SS_ERR_NOMEM, "out of memory for %llu stencil entries", (unsigned long long)total);
    return SS_OK;
}

void ss_sb_finish(ss_stencil_builder *b)
{
    free(b->slots);
    free(b->slot_len);
    b->slots = b->slot_len = NULL;
    /* give back unused capacity of the index array */
    ss_stencils *s = b->s;
    if (b->weights_only) return;
    size_t n = s->row_start[s->num_rows];
    if (n == b->cap_index) return;
    uint32_t *shrunk = realloc(s->index, (n ? n : 1) * sizeof *shrunk);
    if (shrunk) s->index = shrunk;
}

void ss_sb_abort(ss_stencil_builder *b)
{
    free(b->slots);
    free(b->slot_len);
    b->slots = b->slot_len = NULL;
    if (b->s) ss_stencils_free(b->s);
}
