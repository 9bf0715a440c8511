/* Sharpness statements of OBJ files (see obj_sharp.h). */
#include "io/obj_sharp.h"
#include "io/builder.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static ss_result nomem(const ss_text *t, ss_error *err)
{
    return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
}

/* A sharpness value: finite and >= 0 (OpenSubdiv treats >= 10 as infinitely
 * sharp, so large finite values are allowed). */
static ss_result read_sharpness(ss_text *t, const char *what, float *out, ss_error *err)
{
    double v;
    int rc = ss_text_double(t, &v);
    if (rc == -1) return ss_text_error(t, err, SS_ERR_PARSE, "%s: missing sharpness value", what);
    if (rc == -2) return ss_text_error(t, err, SS_ERR_PARSE, "%s: sharpness is not a number", what);
    if (!isfinite(v) || v > 3.0e38)
        return ss_text_error(t, err, SS_ERR_PARSE, "%s: sharpness %g is not finite", what, v);
    if (v < 0) return ss_text_error(t, err, SS_ERR_PARSE, "%s: negative sharpness %g", what, v);
    *out = (float)v;
    return SS_OK;
}

ss_result ss_sharp_face_line(ss_sharp *s, ss_text *t, int is_as, ss_error *err)
{
    const char *what = is_as ? "'as'" : "'fs'";
    ss_sharp_rec rec = { t->line, 0, 1, s->nval };
    if (is_as) {
        int64_t n;
        int rc = ss_text_i64(t, &n);
        if (rc || n < 1 || n > (int64_t)SS_MAX_INDEX)
            return ss_text_error(t, err, SS_ERR_PARSE, "'as' needs a face count N >= 1 first");
        rec.repeat = (uint32_t)n;
    }
    while (ss_text_more(t)) {
        if (rec.k >= SS_MAX_FACE_SIZE)
            return ss_text_error(t, err, SS_ERR_LIMIT, "%s: more than %u values", what, SS_MAX_FACE_SIZE);
        float v;
        ss_result r = read_sharpness(t, what, &v, err);
        if (r) return r;
        if (ss_io_grow(&s->vals, &s->cap_val, s->nval + 1, sizeof *s->vals, 0)) return nomem(t, err);
        s->vals[s->nval++] = v;
        rec.k++;
    }
    if (rec.k == 0) return ss_text_error(t, err, SS_ERR_PARSE, "%s without values", what);
    if (ss_io_grow(&s->recs, &s->cap_rec, s->nrec + 1, sizeof *s->recs, 0)) return nomem(t, err);
    s->recs[s->nrec++] = rec;
    return SS_OK;
}

/* "a/b/c": the numbers of integer, float and string arguments of a tag. */
static int parse_counts(const char *w, size_t n, int64_t c[3])
{
    size_t i = 0;
    for (int k = 0; k < 3; k++) {
        size_t j = i;
        while (j < n && w[j] != '/') j++;
        if (ss_word_i64(w + i, j - i, &c[k]) || c[k] < 0) return -1;
        if (k < 2 && j >= n) return -1;
        i = j + 1;
    }
    return i == n + 1 ? 0 : -1;
}

static ss_result push_tag(ss_sharp_tag **a, size_t *n, size_t *cap, ss_sharp_tag tag,
                          const ss_text *t, ss_error *err)
{
    if (ss_io_grow(a, cap, *n + 1, sizeof **a, 0)) return nomem(t, err);
    (*a)[(*n)++] = tag;
    return SS_OK;
}

ss_result ss_sharp_tag_line(ss_sharp *s, ss_text *t, ss_warnings *w, ss_error *err)
{
    const char *name, *cw;
    size_t nn = ss_text_word(t, &name);
    if (!nn) return ss_text_error(t, err, SS_ERR_PARSE, "'t' without a tag name");
    char tag[32];
    snprintf(tag, sizeof tag, "%.*s", (int)(nn < 31 ? nn : 31), name);
    size_t cn = ss_text_word(t, &cw);
    int64_t c[3];
    if (!cn || parse_counts(cw, cn, c))
        return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': expected argument counts 'ints/floats/strings'", tag);
    int is_crease = ss_word_is(name, nn, "crease"), is_corner = ss_word_is(name, nn, "corner");
    /* Integers and floats are kept only for the tags we use; the counts
     * are bounded by the words actually present on the line. */
    size_t ni = 0, nf = 0;
    for (int64_t i = 0; i < c[0]; i++) {
        int64_t v;
        int rc = ss_text_i64(t, &v);
        if (rc) return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': %s integer argument %lld", tag,
                                     rc == -1 ? "missing" : "bad", (long long)i + 1);
        if (!(is_crease || is_corner)) continue;
        if (v < 0 || v > (int64_t)SS_MAX_INDEX)
            return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': vertex %lld out of range", tag, (long long)v);
        if (ss_io_grow(&s->tmp_i, &s->cap_tmp_i, ni + 1, sizeof *s->tmp_i, 0)) return nomem(t, err);
        s->tmp_i[ni++] = v;
    }
    for (int64_t i = 0; i < c[1]; i++) {
        if (!(is_crease || is_corner)) {
            double v;
            if (ss_text_double(t, &v))
                return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': bad float argument %lld", tag, (long long)i + 1);
            continue;
        }
        float v;
        ss_result r = read_sharpness(t, is_crease ? "crease" : "corner", &v, err);
        if (r) return r;
        if (ss_io_grow(&s->tmp_f, &s->cap_tmp_f, nf + 1, sizeof *s->tmp_f, 0)) return nomem(t, err);
        s->tmp_f[nf++] = v;
    }
    for (int64_t i = 0; i < c[2]; i++) {
        const char *sw;
        if (!ss_text_word(t, &sw))
            return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': missing string argument %lld", tag, (long long)i + 1);
    }
    if (ss_text_more(t)) return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': more arguments than its counts say", tag);
    if (is_crease) {
        /* Vertex pairs (v0 v1) (v2 v3) .. as OpenSubdiv's shape files: one
         * value for all, or one per pair. */
        if (ni < 2 || ni % 2 || !(nf == 1 || nf == ni / 2) || c[2])
            return ss_text_error(t, err, SS_ERR_PARSE, "tag 'crease': expected 2K/1/0 or 2K/K/0 (K vertex pairs)");
        for (size_t i = 0; i + 1 < ni; i += 2) {
            ss_sharp_tag e = { t->line, (uint32_t)s->tmp_i[i], (uint32_t)s->tmp_i[i + 1], s->tmp_f[nf == 1 ? 0 : i / 2] };
            if (e.v0 == e.v1) return ss_text_error(t, err, SS_ERR_PARSE, "tag 'crease': edge (%u,%u) is degenerate", e.v0, e.v1);
            ss_result r = push_tag(&s->creases, &s->ncrease, &s->cap_crease, e, t, err);
            if (r) return r;
        }
    } else if (is_corner) {
        if (ni < 1 || !(nf == 1 || nf == ni) || c[2])
            return ss_text_error(t, err, SS_ERR_PARSE, "tag 'corner': expected N/1/0 or N/N/0 with N >= 1");
        for (size_t i = 0; i < ni; i++) {
            ss_sharp_tag e = { t->line, (uint32_t)s->tmp_i[i], 0, s->tmp_f[nf == 1 ? 0 : i] };
            ss_result r = push_tag(&s->corners, &s->ncorner, &s->cap_corner, e, t, err);
            if (r) return r;
        }
    } else {
        ss_warn(w, "%s:%u: tag '%s' ignored", t->name, (unsigned)t->line, tag);
    }
    return SS_OK;
}

/* Corner edges as sortable keys (smaller vertex in the high half). */
typedef struct corner_key { uint64_t key; uint32_t corner; } corner_key;

static uint64_t edge_key(uint32_t a, uint32_t b)
{
    return a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
}

static int cmp_key(const void *a, const void *b)
{
    uint64_t x = ((const corner_key *)a)->key, y = ((const corner_key *)b)->key;
    return x < y ? -1 : x > y;
}

/* First entry with key >= k. */
static size_t lower_bound(const corner_key *a, size_t n, uint64_t k)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (a[mid].key < k) lo = mid + 1; else hi = mid;
    }
    return lo;
}

static ss_result apply_creases(const ss_sharp *s, ss_mesh *m, const char *name, ss_error *err)
{
    size_t nc = m->face_start[m->num_faces];
    corner_key *keys = malloc((nc ? nc : 1) * sizeof *keys);
    if (!keys) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name);
    for (uint32_t f = 0; f < m->num_faces; f++) {
        uint32_t b = m->face_start[f], e = m->face_start[f + 1];
        for (uint32_t c = b; c < e; c++) {
            uint32_t d = c + 1 < e ? c + 1 : b;
            keys[c].key = edge_key(m->face_verts[c], m->face_verts[d]);
            keys[c].corner = c;
        }
    }
    qsort(keys, nc, sizeof *keys, cmp_key);
    for (size_t i = 0; i < s->ncrease; i++) {
        const ss_sharp_tag *cr = &s->creases[i];
        uint64_t k = edge_key(cr->v0, cr->v1);
        size_t j = lower_bound(keys, nc, k);
        if (j == nc || keys[j].key != k) {
            free(keys);
            return ss_error_set(err, SS_ERR_PARSE, "%s:%u: crease edge (%u,%u) is not an edge of the mesh",
                                name, (unsigned)cr->line, cr->v0, cr->v1);
        }
        for (; j < nc && keys[j].key == k; j++) {
            float *e = &m->edge_sharpness[keys[j].corner];
            if (cr->s > *e) *e = cr->s;
        }
    }
    free(keys);
    return SS_OK;
}

ss_result ss_sharp_apply(const ss_sharp *s, ss_mesh *m, const char *name, ss_error *err)
{
    size_t nc = m->face_start[m->num_faces];
    if (s->nrec || s->ncrease) {
        if (!(m->edge_sharpness = calloc(nc ? nc : 1, sizeof *m->edge_sharpness)))
            return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name);
    }
    uint64_t face = 0;
    for (size_t i = 0; i < s->nrec; i++) {
        const ss_sharp_rec *r = &s->recs[i];
        if (face + r->repeat > m->num_faces)
            return ss_error_set(err, SS_ERR_PARSE, "%s:%u: sharpness given for face %llu but the mesh has only %u faces",
                                name, (unsigned)r->line, (unsigned long long)(face + r->repeat - 1), m->num_faces);
        for (uint32_t j = 0; j < r->repeat; j++, face++) {
            uint32_t b = m->face_start[face], k = m->face_start[face + 1] - b;
            if (k != r->k) {
                char where[64] = "";
                if (m->face_line && m->face_line[face]) snprintf(where, sizeof where, " (line %u)", m->face_line[face]);
                return ss_error_set(err, SS_ERR_PARSE, "%s:%u: %u sharpness values but face %llu%s has %u corners",
                                    name, (unsigned)r->line, r->k, (unsigned long long)face, where, k);
            }
            for (uint32_t c = 0; c < k; c++) {
                float v = s->vals[r->first + c], *e = &m->edge_sharpness[b + c];
                if (v > *e) *e = v;
            }
        }
    }
    if (s->ncrease) {
        ss_result r = apply_creases(s, m, name, err);
        if (r) return r;
    }
    if (s->ncorner) {
        if (!(m->vertex_sharpness = calloc(m->num_vertices ? m->num_vertices : 1, sizeof *m->vertex_sharpness)))
            return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name);
        for (size_t i = 0; i < s->ncorner; i++) {
            const ss_sharp_tag *c = &s->corners[i];
            if (c->v0 >= m->num_vertices)
                return ss_error_set(err, SS_ERR_PARSE, "%s:%u: corner vertex %u out of range (mesh has %u vertices)",
                                    name, (unsigned)c->line, c->v0, m->num_vertices);
            if (c->s > m->vertex_sharpness[c->v0]) m->vertex_sharpness[c->v0] = c->s;
        }
    }
    return SS_OK;
}

void ss_sharp_free(ss_sharp *s)
{
    free(s->recs);
    free(s->vals);
    free(s->creases);
    free(s->corners);
    free(s->tmp_i);
    free(s->tmp_f);
    memset(s, 0, sizeof *s);
}
