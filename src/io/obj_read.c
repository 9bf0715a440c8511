/* OBJ reader (see subshade/io.h for what is accepted). */
#include "subshade/io.h"
#include "io/builder.h"
#include "io/obj_assets.h"
#include "io/obj_sharp.h"
#include "io/obj_uv.h"
#include "io/text.h"

#include <math.h>
#include <string.h>

typedef struct obj_reader {
    ss_text     t;
    ss_builder  b;
    ss_sharp    sharp;
    ss_obj_uv   uv;       /* vt lines and the vt of each corner */
    ss_obj_assets assets; /* vn, usemtl, g, o, mtllib */
    ss_warnings *w;
    uint64_t    unknown;  /* ignored unknown statements (warned about individually up to a cap) */
    uint64_t    statements;
    int         zero_based; /* the ssss dialect's first line "OFF 0": face indices start at 0 */
} obj_reader;

/* Warn about the first few unknown statements only: a file full of them
 * should not bury the other warnings. */
#define MAX_UNKNOWN_WARNINGS 10

static ss_result read_vertex(obj_reader *r, ss_error *err)
{
    double x[3];
    for (int i = 0; i < 3; i++) {
        int rc = ss_text_double(&r->t, &x[i]);
        if (rc == -1) return ss_text_error(&r->t, err, SS_ERR_PARSE, "'v' needs 3 coordinates, found %d", i);
        if (rc == -2) return ss_text_error(&r->t, err, SS_ERR_PARSE, "'v': coordinate %d is not a number", i + 1);
        if (!isfinite(x[i]) || fabs(x[i]) > SS_IO_MAX_COORD)
            return ss_text_error(&r->t, err, SS_ERR_PARSE, "'v': coordinate %d (%g) is not finite or beyond 1e15",
                                 i + 1, x[i]);
    }
    /* Optional w or vertex colour: must still be numbers. */
    while (ss_text_more(&r->t)) {
        double extra;
        if (ss_text_double(&r->t, &extra))
            return ss_text_error(&r->t, err, SS_ERR_PARSE, "'v': trailing word is not a number");
    }
    ss_result res = ss_builder_vertex(&r->b, x[0], x[1], x[2]);
    return res ? ss_text_error(&r->t, err, res, "%s", ss_builder_why(res)) : SS_OK;
}

/* An optional "/int" part of a face corner; advances *i. */
static int skip_ref(const char *w, size_t n, size_t *i)
{
    size_t j = *i;
    if (j < n && (w[j] == '-' || w[j] == '+')) j++;
    while (j < n && w[j] >= '0' && w[j] <= '9') j++;
    if (j < n && w[j] != '/') return -1;
    *i = j;
    return 0;
}

/* One corner "a", "a/b", "a//c" or "a/b/c": resolve a (1-based, 0-based
 * after "OFF 0", or negative = relative to the vertices read so far) to a
 * 0-based index. */
static ss_result read_corner(obj_reader *r, const char *w, size_t n, ss_error *err)
{
    size_t i = 0, parts = 1;
    while (i < n && w[i] != '/') i++;
    int64_t v;
    if (ss_word_i64(w, i, &v))
        return ss_text_error(&r->t, err, SS_ERR_PARSE, "bad face vertex '%.*s'", (int)(n < 40 ? n : 40), w);
    while (i < n) { /* at '/' */
        i++;
        if (++parts > 3 || skip_ref(w, n, &i))
            return ss_text_error(&r->t, err, SS_ERR_PARSE, "bad face vertex '%.*s'", (int)(n < 40 ? n : 40), w);
    }
    int64_t idx;
    if (r->zero_based && v >= 0) {
        if (v >= (int64_t)SS_MAX_INDEX)
            return ss_text_error(&r->t, err, SS_ERR_LIMIT, "vertex index %lld exceeds the limit", (long long)v);
        idx = v;
    } else if (v > 0) {
        if (v > (int64_t)SS_MAX_INDEX)
            return ss_text_error(&r->t, err, SS_ERR_LIMIT, "vertex index %lld exceeds the limit", (long long)v);
        idx = v - 1; /* forward references are left to ss_mesh_validate */
    } else if (v < 0) {
        if (-v > (int64_t)r->b.nv)
            return ss_text_error(&r->t, err, SS_ERR_PARSE,
                                 "relative vertex index %lld reaches before the first vertex (%zu read so far)",
                                 (long long)v, r->b.nv);
        idx = (int64_t)r->b.nv + v;
    } else {
        return ss_text_error(&r->t, err, SS_ERR_PARSE, "vertex index 0 is invalid (OBJ indices start at 1)");
    }
    ss_result res = ss_builder_corner(&r->b, (uint32_t)idx);
    if (res) return ss_text_error(&r->t, err, res, "%s", ss_builder_why(res));
    res = ss_obj_uv_corner(&r->uv, &r->t, w, n, r->zero_based, err);
    return res ? res : ss_obj_assets_corner(&r->assets, &r->t, w, n, r->zero_based, r->b.nc, err);
}

static ss_result read_face(obj_reader *r, ss_error *err)
{
    uint32_t line = r->t.line;
    const char *w;
    size_t n;
    while ((n = ss_text_word(&r->t, &w)) > 0) {
        ss_result res = read_corner(r, w, n, err);
        if (res) return res;
    }
    /* Faces with < 3 corners are kept so that validation names them. */
    ss_result res = ss_obj_uv_end_face(&r->uv, &r->t, err);
    if (res) return res;
    res = ss_builder_end_face(&r->b, line);
    if (!res) return ss_obj_assets_end_face(&r->assets, &r->t, err);
    return ss_text_error(&r->t, err, res, "%s", ss_builder_why(res));
}

static int is_ignored(const char *w, size_t n)
{
    static const char *const ignored[] = { "vt", "vn", "vp", "o", "g", "s", "l", "p", "usemtl", "mtllib" };
    for (size_t i = 0; i < sizeof ignored / sizeof ignored[0]; i++)
        if (ss_word_is(w, n, ignored[i])) return 1;
    return 0;
}

/* The ssss viewer's dialect starts with "OFF 0" (0-based face indices) or
 * "OFF 1" (1-based, as plain OBJ). */
static ss_result ssss_header(obj_reader *r, ss_error *err)
{
    int64_t base;
    if (ss_text_i64(&r->t, &base) || (base != 0 && base != 1) || ss_text_more(&r->t))
        return ss_text_error(&r->t, err, SS_ERR_PARSE, "'OFF' first line: expected 'OFF 0' or 'OFF 1' (index base)");
    r->zero_based = base == 0;
    return SS_OK;
}

static ss_result statement(obj_reader *r, ss_error *err)
{
    const char *w;
    size_t n = ss_text_word(&r->t, &w);
    r->statements++;
    if (ss_word_is(w, n, "v")) return read_vertex(r, err);
    if (ss_word_is(w, n, "f")) return read_face(r, err);
    if (ss_word_is(w, n, "vt")) return ss_obj_uv_vt(&r->uv, &r->t, err);
    if (ss_word_is(w, n, "fs")) return ss_sharp_face_line(&r->sharp, &r->t, 0, r->w, err);
    if (ss_word_is(w, n, "as")) return ss_sharp_face_line(&r->sharp, &r->t, 1, r->w, err);
    if (ss_word_is(w, n, "OFF") && r->statements == 1) return ssss_header(r, err);
    if (ss_word_is(w, n, "t")) return ss_sharp_tag_line(&r->sharp, &r->t, r->w, err);
    ss_result res;
    if (ss_obj_assets_statement(&r->assets, &r->t, w, n, &res, err)) return res;
    if (!is_ignored(w, n) && r->unknown++ < MAX_UNKNOWN_WARNINGS)
        ss_warn(r->w, "%s:%u: unknown statement '%.*s' ignored", r->t.name, (unsigned)r->t.line,
                (int)(n < 40 ? n : 40), w);
    return SS_OK;
}

ss_result ss_read_obj_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                             ss_warnings *w, ss_error *err)
{
    obj_reader r;
    memset(&r, 0, sizeof r);
    memset(out, 0, sizeof *out);
    ss_text_init(&r.t, buf, len, name);
    r.t.continuation = 1;
    r.w = w;
    ss_result res = SS_OK;
    while (!ss_text_eof(&r.t)) {
        if (ss_text_more(&r.t)) {
            res = statement(&r, err);
            if (res) break;
        }
        ss_text_next_line(&r.t);
    }
    if (!res && r.unknown > MAX_UNKNOWN_WARNINGS)
        ss_warn(w, "%s: %llu more unknown statements ignored", r.t.name,
                (unsigned long long)(r.unknown - MAX_UNKNOWN_WARNINGS));
    if (!res) res = ss_builder_finish(&r.b, name, out, err);
    if (!res) res = ss_sharp_apply(&r.sharp, out, r.t.name, w, err);
    if (!res) res = ss_obj_uv_apply(&r.uv, out, r.t.name, w, err);
    if (!res) res = ss_obj_assets_finish(&r.assets, out, r.t.name, w, err);
    if (res) {
        ss_builder_free(&r.b);
        ss_mesh_free(out);
    }
    ss_sharp_free(&r.sharp);
    ss_obj_uv_free(&r.uv);
    ss_obj_assets_free(&r.assets);
    return res;
}
