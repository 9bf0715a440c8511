/* OFF reader (see subshade/io.h for the accepted variants). */
#include "subshade/io.h"
#include "io/builder.h"
#include "io/text.h"

#include <math.h>
#include <string.h>

/* Smallest text a vertex ("0 0 0\n") and a face ("3 0 1 2\n") can take;
 * header counts are checked against the bytes left before allocating. */
#define MIN_VERTEX_BYTES 6
#define MIN_FACE_BYTES   8

/* Move to the next line holding a word (skipping blank and comment lines);
 * 0 at the end of the buffer. */
static int next_content_line(ss_text *t)
{
    while (!ss_text_eof(t) && !ss_text_more(t)) ss_text_next_line(t);
    return ss_text_more(t);
}

/* Header keyword: [ST][C][N][4][n]OFF.  Returns 1 for the plain 3-D
 * variants, -1 for the ones not supported (4-D, n-D), 0 if not a keyword. */
static int off_keyword(const char *w, size_t n)
{
    if (n < 3 || memcmp(w + n - 3, "OFF", 3)) return 0;
    for (size_t i = 0; i + 3 < n; i++)
        if (w[i] == '4' || w[i] == 'n') return -1;
        else if (!strchr("STCN", w[i])) return 0;
    return 1;
}

static ss_result read_counts(ss_text *t, uint64_t c[3], ss_error *err)
{
    c[2] = 0;
    for (int i = 0; i < 3; i++) {
        int64_t v;
        int rc = ss_text_i64(t, &v);
        if (rc == -1 && i == 2) break; /* the edge count is optional */
        if (rc == -1)
            return ss_text_error(t, err, SS_ERR_PARSE, "expected the counts 'vertices faces [edges]'");
        if (rc == -2 || v < 0)
            return ss_text_error(t, err, SS_ERR_PARSE, "header count %d is not a non-negative integer", i + 1);
        c[i] = (uint64_t)v;
    }
    if (ss_text_more(t)) return ss_text_error(t, err, SS_ERR_PARSE, "unexpected words after the counts");
    return SS_OK;
}

static ss_result read_vertices(ss_text *t, ss_builder *b, uint64_t nv, ss_error *err)
{
    for (uint64_t i = 0; i < nv; i++) {
        ss_text_next_line(t);
        if (!next_content_line(t))
            return ss_text_error(t, err, SS_ERR_PARSE, "file ends after %llu of %llu vertices",
                                 (unsigned long long)i, (unsigned long long)nv);
        double x[3];
        for (int k = 0; k < 3; k++) {
            int rc = ss_text_double(t, &x[k]);
            if (rc) return ss_text_error(t, err, SS_ERR_PARSE, "vertex %llu: %s coordinate %d",
                                         (unsigned long long)i, rc == -1 ? "missing" : "bad", k + 1);
            if (!isfinite(x[k]) || fabs(x[k]) > SS_IO_MAX_COORD)
                return ss_text_error(t, err, SS_ERR_PARSE, "vertex %llu: coordinate %d (%g) is not finite or beyond 1e15",
                                     (unsigned long long)i, k + 1, x[k]);
        }
        /* colours, normals or texture coordinates of COFF/NOFF/STOFF follow: ignored */
        ss_result r = ss_builder_vertex(b, x[0], x[1], x[2]);
        if (r) return ss_text_error(t, err, r, "%s", ss_builder_why(r));
    }
    return SS_OK;
}

static ss_result read_faces(ss_text *t, ss_builder *b, uint64_t nf, ss_error *err)
{
    for (uint64_t i = 0; i < nf; i++) {
        ss_text_next_line(t);
        if (!next_content_line(t))
            return ss_text_error(t, err, SS_ERR_PARSE, "file ends after %llu of %llu faces",
                                 (unsigned long long)i, (unsigned long long)nf);
        int64_t k;
        if (ss_text_i64(t, &k) || k < 0)
            return ss_text_error(t, err, SS_ERR_PARSE, "face %llu: bad corner count", (unsigned long long)i);
        if (k > (int64_t)SS_MAX_FACE_SIZE)
            return ss_text_error(t, err, SS_ERR_LIMIT, "face %llu has %lld corners (limit %u)",
                                 (unsigned long long)i, (long long)k, SS_MAX_FACE_SIZE);
        for (int64_t j = 0; j < k; j++) {
            int64_t v;
            int rc = ss_text_i64(t, &v);
            if (rc == -1)
                return ss_text_error(t, err, SS_ERR_PARSE, "face %llu: %lld corners announced, %lld given",
                                     (unsigned long long)i, (long long)k, (long long)j);
            if (rc == -2 || v < 0 || v > (int64_t)SS_MAX_INDEX)
                return ss_text_error(t, err, SS_ERR_PARSE, "face %llu: bad vertex index", (unsigned long long)i);
            ss_result r = ss_builder_corner(b, (uint32_t)v);
            if (r) return ss_text_error(t, err, r, "%s", ss_builder_why(r));
        }
        /* an optional colour follows: ignored */
        ss_result r = ss_builder_end_face(b, t->line);
        if (r) return ss_text_error(t, err, r, "%s", ss_builder_why(r));
    }
    return SS_OK;
}

static ss_result parse(ss_text *t, ss_builder *b, ss_error *err)
{
    if (!next_content_line(t)) return ss_text_error(t, err, SS_ERR_PARSE, "empty file (no OFF header)");
    const char *w;
    const char *save = t->p;
    size_t n = ss_text_word(t, &w);
    int kw = off_keyword(w, n);
    if (kw < 0)
        return ss_text_error(t, err, SS_ERR_UNSUPPORTED, "'%.*s': only 3-D OFF is supported", (int)(n < 20 ? n : 20), w);
    int64_t dummy;
    if (!kw && ss_word_i64(w, n, &dummy))
        return ss_text_error(t, err, SS_ERR_PARSE, "not an OFF file (no OFF keyword or counts)");
    if (kw && ss_text_more(t)) {
        const char *w2;
        size_t n2 = ss_text_word(t, &w2);
        if (ss_word_is(w2, n2, "BINARY"))
            return ss_text_error(t, err, SS_ERR_UNSUPPORTED, "binary OFF is not supported");
        t->p = w2; /* the counts share the header line */
    } else if (kw) {
        ss_text_next_line(t);
        if (!next_content_line(t)) return ss_text_error(t, err, SS_ERR_PARSE, "file ends before the counts line");
    } else {
        t->p = save; /* no keyword: the first line holds the counts */
    }
    uint64_t c[3];
    ss_result r = read_counts(t, c, err);
    if (r) return r;
    if (c[0] > SS_MAX_INDEX || c[1] > SS_MAX_INDEX)
        return ss_text_error(t, err, SS_ERR_LIMIT, "counts %llu vertices, %llu faces exceed the limit %u",
                             (unsigned long long)c[0], (unsigned long long)c[1], SS_MAX_INDEX);
    uint64_t left = (uint64_t)(t->end - t->p);
    if (c[0] * MIN_VERTEX_BYTES + c[1] * MIN_FACE_BYTES > left + MIN_FACE_BYTES)
        return ss_text_error(t, err, SS_ERR_PARSE,
                             "header announces %llu vertices and %llu faces but only %llu bytes follow (truncated file?)",
                             (unsigned long long)c[0], (unsigned long long)c[1], (unsigned long long)left);
    if (ss_builder_reserve(b, c[0], c[1], 3 * c[1]))
        return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
    if ((r = read_vertices(t, b, c[0], err))) return r;
    return read_faces(t, b, c[1], err);
}

ss_result ss_read_off_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                             ss_warnings *w, ss_error *err)
{
    (void)w;
    ss_text t;
    ss_builder b;
    memset(&b, 0, sizeof b);
    memset(out, 0, sizeof *out);
    ss_text_init(&t, buf, len, name);
    ss_result r = parse(&t, &b, err);
    if (!r) r = ss_builder_finish(&b, name, out, err);
    if (r) ss_builder_free(&b);
    return r;
}
