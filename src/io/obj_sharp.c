/* Sharpness statements of OBJ files (see obj_sharp.h). */
#include "io/obj_sharp.h"
#include "io/builder.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static ss_result nomem(const ss_text *t, ss_error *err)
{
    return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
}

/* A sharpness value: finite and >= 0.  OpenSubdiv takes 10 and above as
 * infinitely sharp, so a value beyond float range means that too. */
static ss_result read_sharpness(ss_text *t, const char *what, float *out, ss_warnings *w, ss_error *err)
{
    double v;
    int rc = ss_text_double(t, &v);
    if (rc == -1) return ss_text_error(t, err, SS_ERR_PARSE, "%s: missing sharpness value", what);
    if (rc == -2) return ss_text_error(t, err, SS_ERR_PARSE, "%s: sharpness is not a number", what);
    if (isnan(v)) return ss_text_error(t, err, SS_ERR_PARSE, "%s: sharpness is not a number (nan)", what);
    /* a word beyond double range reads as inf: say that, not "inf" */
    if (isinf(v))
        return ss_text_error(t, err, SS_ERR_PARSE, "%s: sharpness %s beyond the range of a double (1.8e308)",
                             what, v > 0 ? "is" : "is negative and");
    if (v < 0) return ss_text_error(t, err, SS_ERR_PARSE, "%s: negative sharpness %g", what, v);
    if (v > FLT_MAX) {
        ss_warn(w, "%s:%u: %s: sharpness %g is beyond float range (3.4e38), taken as infinitely sharp (%g)",
                t->name, (unsigned)t->line, what, v, (double)SS_INFINITELY_SHARP);
        v = SS_INFINITELY_SHARP;
    }
    *out = (float)v;
    return SS_OK;
}

ss_result ss_sharp_face_line(ss_sharp *s, ss_text *t, int is_as, ss_warnings *w, ss_error *err)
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
        ss_result r = read_sharpness(t, what, &v, w, err);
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

/* "t creasemethod 0/0/1 chaikin|normal" (also "uniform"). */
static ss_result creasemethod_tag(ss_sharp *s, ss_text *t, const char *sw, size_t sn, const int64_t c[3],
                                  ss_error *err)
{
    if (c[0] || c[1] || c[2] != 1)
        return ss_text_error(t, err, SS_ERR_PARSE, "tag 'creasemethod': expected 0/0/1 and chaikin or normal");
    if (ss_word_is(sw, sn, "chaikin")) s->crease_method = SS_CREASE_CHAIKIN;
    else if (ss_word_is(sw, sn, "normal") || ss_word_is(sw, sn, "uniform")) s->crease_method = SS_CREASE_UNIFORM;
    else
        return ss_text_error(t, err, SS_ERR_PARSE, "tag 'creasemethod': unknown method '%.*s' (chaikin or normal)",
                             (int)(sn < 40 ? sn : 40), sw);
    return SS_OK;
}

/* "t interpolateboundary 1/0/0 N": 0 none, 1 edge and corner, 2 edge only, as
 * OpenSubdiv's regression shapes; without an argument edge and corner. */
static ss_result boundary_tag(ss_sharp *s, ss_text *t, const int64_t *iv, const int64_t c[3], ss_error *err)
{
    if (c[0] > 1 || c[1] || c[2] || (c[0] == 1 && (iv[0] < 0 || iv[0] > 2)))
        return ss_text_error(t, err, SS_ERR_PARSE, "tag 'interpolateboundary': expected 1/0/0 and 0, 1 or 2");
    static const ss_boundary_request req[3] = { SS_BOUNDARY_REQUEST_NONE, SS_BOUNDARY_REQUEST_EDGE_AND_CORNER,
                                                SS_BOUNDARY_REQUEST_EDGE_ONLY };
    s->boundary = c[0] ? req[iv[0]] : SS_BOUNDARY_REQUEST_EDGE_AND_CORNER;
    s->boundary_line = t->line;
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
    int is_method = ss_word_is(name, nn, "creasemethod"), is_bnd = ss_word_is(name, nn, "interpolateboundary");
    int known = is_crease || is_corner || is_method || is_bnd;
    /* Integers and floats are kept only for the tags we use; the counts
     * are bounded by the words actually present on the line. */
    size_t ni = 0, nf = 0;
    for (int64_t i = 0; i < c[0]; i++) {
        int64_t v;
        int rc = ss_text_i64(t, &v);
        if (rc) return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': %s integer argument %lld", tag,
                                     rc == -1 ? "missing" : "bad", (long long)i + 1);
        if (!known) continue;
        if ((is_crease || is_corner) && (v < 0 || v > (int64_t)SS_MAX_INDEX))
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
        ss_result r = read_sharpness(t, is_crease ? "crease" : "corner", &v, w, err);
        if (r) return r;
        if (ss_io_grow(&s->tmp_f, &s->cap_tmp_f, nf + 1, sizeof *s->tmp_f, 0)) return nomem(t, err);
        s->tmp_f[nf++] = v;
    }
    const char *first_str = "";
    size_t sn = 0;
    for (int64_t i = 0; i < c[2]; i++) {
        const char *sw;
        size_t n = ss_text_word(t, &sw);
        if (!n) return ss_text_error(t, err, SS_ERR_PARSE, "tag '%s': missing string argument %lld", tag, (long long)i + 1);
        if (i == 0) first_str = sw, sn = n;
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
    } else if (is_method) {
        return creasemethod_tag(s, t, first_str, sn, c, err);
    } else if (is_bnd) {
        return boundary_tag(s, t, s->tmp_i, c, err);
    } else {
        ss_warn(w, "%s:%u: tag '%s' not supported, ignored", t->name, (unsigned)t->line, tag);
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

/* The face corners as edge keys, sorted: the corners of one edge are adjacent. */
static corner_key *sorted_corner_keys(const ss_mesh *m)
{
    size_t nc = m->face_start[m->num_faces];
    corner_key *keys = malloc((nc ? nc : 1) * sizeof *keys);
    if (!keys) return NULL;
    for (uint32_t f = 0; f < m->num_faces; f++) {
        uint32_t b = m->face_start[f], e = m->face_start[f + 1];
        for (uint32_t c = b; c < e; c++) {
            uint32_t d = c + 1 < e ? c + 1 : b;
            keys[c].key = edge_key(m->face_verts[c], m->face_verts[d]);
            keys[c].corner = c;
        }
    }
    qsort(keys, nc, sizeof *keys, cmp_key);
    return keys;
}

static ss_result apply_creases(const ss_sharp *s, ss_mesh *m, const corner_key *keys, const char *name,
                               ss_error *err)
{
    size_t nc = m->face_start[m->num_faces];
    for (size_t i = 0; i < s->ncrease; i++) {
        const ss_sharp_tag *cr = &s->creases[i];
        uint64_t k = edge_key(cr->v0, cr->v1);
        size_t j = lower_bound(keys, nc, k);
        if (j == nc || keys[j].key != k)
            return ss_error_set(err, SS_ERR_PARSE, "%s:%u: crease edge (%u,%u) is not an edge of the mesh",
                                name, (unsigned)cr->line, cr->v0, cr->v1);
        for (; j < nc && keys[j].key == k; j++) {
            float *e = &m->edge_sharpness[keys[j].corner];
            if (cr->s > *e) *e = cr->s;
        }
    }
    return SS_OK;
}

/* An edge given two values (by its two faces) takes the larger on both corners. */
static void unify_edges(ss_mesh *m, const corner_key *keys)
{
    size_t nc = m->face_start[m->num_faces];
    for (size_t i = 0; i < nc;) {
        size_t j = i;
        float v = 0.0f;
        for (; j < nc && keys[j].key == keys[i].key; j++)
            if (m->edge_sharpness[keys[j].corner] > v) v = m->edge_sharpness[keys[j].corner];
        for (; i < j; i++) m->edge_sharpness[keys[i].corner] = v;
    }
}

/* Where a face line's values go, as the ssss viewer reads them: its walk
 * starts at the face's last half-edge, so value j belongs to the edge
 * (v[j-2], v[j-1]) (indices mod k), which starts at corner j - 2.  Too few
 * values leave the other edges as they are, extra values wrap round. */
static void face_values(const ss_sharp *s, const ss_sharp_rec *r, ss_mesh *m, uint32_t face)
{
    uint32_t b = m->face_start[face], k = m->face_start[face + 1] - b;
    for (uint32_t j = 0; j < r->k; j++) {
        float v = s->vals[r->first + j], *e = &m->edge_sharpness[b + (j + 2u * k - 2u) % k];
        if (v > *e) *e = v;
    }
}

static ss_result apply_face_lines(const ss_sharp *s, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err)
{
    uint64_t face = 0;
    for (size_t i = 0; i < s->nrec; i++) {
        const ss_sharp_rec *r = &s->recs[i];
        if (face + r->repeat > m->num_faces)
            return ss_error_set(err, SS_ERR_PARSE, "%s:%u: sharpness given for face %llu but the mesh has only %u faces",
                                name, (unsigned)r->line, (unsigned long long)(face + r->repeat - 1), m->num_faces);
        int warned = 0;
        for (uint32_t j = 0; j < r->repeat; j++, face++) {
            uint32_t k = m->face_start[face + 1] - m->face_start[face];
            if (k != r->k && !warned && k >= 3) {
                char where[64] = "";
                if (m->face_line && m->face_line[face]) snprintf(where, sizeof where, " (line %u)", m->face_line[face]);
                ss_warn(w, "%s:%u: %u sharpness values for face %llu%s with %u corners: %s", name, (unsigned)r->line,
                        r->k, (unsigned long long)face, where, k,
                        r->k < k ? "its other edges stay smooth" : "the extra values wrap round (the larger wins)");
                warned = 1;
            }
            if (k >= 3) face_values(s, r, m, (uint32_t)face);
        }
    }
    return SS_OK;
}

ss_result ss_sharp_apply(const ss_sharp *s, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err)
{
    size_t nc = m->face_start[m->num_faces];
    m->crease_method = s->crease_method;
    m->boundary_request = s->boundary;
    m->boundary_request_line = s->boundary_line;
    if (s->nrec || s->ncrease) {
        if (!(m->edge_sharpness = calloc(nc ? nc : 1, sizeof *m->edge_sharpness)))
            return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name);
    }
    ss_result res = apply_face_lines(s, m, name, w, err);
    if (res) return res;
    if (m->edge_sharpness) {
        corner_key *keys = sorted_corner_keys(m);
        if (!keys) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name);
        res = apply_creases(s, m, keys, name, err);
        if (!res) unify_edges(m, keys);
        free(keys);
        if (res) return res;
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
