/* PLY reader: ascii, binary_little_endian and binary_big_endian (see
 * subshade/io.h).  The header is parsed into element/property tables; the
 * body is then read element by element through one value reader per
 * format, so vertex, face and skipped elements share the same code. */
#include "subshade/io.h"
#include "io/builder.h"
#include "io/text.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 };
static const unsigned type_size[] = { 0, 1, 1, 2, 2, 4, 4, 4, 8 };
enum { FMT_ASCII, FMT_LE, FMT_BE };
enum { ROLE_SKIP, ROLE_X, ROLE_Y, ROLE_Z, ROLE_INDICES };
enum { ELEM_OTHER, ELEM_VERTEX, ELEM_FACE };
/* texture coordinates (s t, u v or texture_u texture_v) and authored normals (nx ny nz) */
enum { ROLE_U = 16, ROLE_V, ROLE_NX, ROLE_NY, ROLE_NZ };

typedef struct ply_prop { unsigned char type, count_type, role; } ply_prop; /* count_type != 0: a list */
typedef struct ply_elem {
    uint64_t count;
    uint32_t line;             /* header line, for messages */
    int      kind;
    size_t   first, nprops;    /* its properties in the shared array */
} ply_elem;

typedef struct ply_reader {
    ss_text     t;             /* header, and the body of ascii files */
    int         format;
    const unsigned char *base, *p, *end; /* binary body */
    ply_elem   *elems;  size_t nelem, cap_elem;
    ply_prop   *props;  size_t nprop, cap_prop;
    ss_builder  b;
    double     *nrm;  size_t cap_nrm; int nrm_props; /* nx ny nz per vertex, when all three are given */
    uint32_t    item_line;     /* ascii: line where the current item starts */
    int         item_kind;     /* ELEM_* of the item being read, for messages */
    uint64_t    item;          /* its index */
    double     *uv;  size_t cap_uv; int has_uv; /* per vertex (u, v) when both are given */
} ply_reader;

/* "vertex 12" / "face 3" / "element 7": the item being read, for messages.
 * Formatted only when an error is reported. */
static const char *item_name(const ply_reader *r, char *buf, size_t n)
{
    snprintf(buf, n, "%s %llu", r->item_kind == ELEM_VERTEX ? "vertex" : r->item_kind == ELEM_FACE ? "face" : "element",
             (unsigned long long)r->item);
    return buf;
}

static int type_of(const char *w, size_t n)
{
    static const char *const names[][2] = {
        { "", "" }, { "char", "int8" }, { "uchar", "uint8" }, { "short", "int16" }, { "ushort", "uint16" },
        { "int", "int32" }, { "uint", "uint32" }, { "float", "float32" }, { "double", "float64" },
    };
    for (int i = T_I8; i <= T_F64; i++)
        if (ss_word_is(w, n, names[i][0]) || ss_word_is(w, n, names[i][1])) return i;
    return T_NONE;
}

/* Error at the current body position: line for ascii, byte for binary. */
static ss_result body_error(const ply_reader *r, ss_error *err, ss_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static ss_result body_error(const ply_reader *r, ss_error *err, ss_result code, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (r->format == FMT_ASCII)
        return ss_error_set(err, code, "%s:%u: %s", r->t.name, (unsigned)r->item_line, msg);
    return ss_error_set(err, code, "%s: byte %llu: %s", r->t.name,
                        (unsigned long long)(r->p - r->base), msg);
}

/* ---- header -------------------------------------------------------------- */

static int uv_role(const char *w, size_t n)
{
    if (ss_word_is(w, n, "s") || ss_word_is(w, n, "u") || ss_word_is(w, n, "texture_u")) return ROLE_U;
    if (ss_word_is(w, n, "t") || ss_word_is(w, n, "v") || ss_word_is(w, n, "texture_v")) return ROLE_V;
    return ROLE_SKIP;
}

static ss_result header_property(ply_reader *r, ss_error *err)
{
    ss_text *t = &r->t;
    if (!r->nelem) return ss_text_error(t, err, SS_ERR_PARSE, "property before any element");
    ply_elem *e = &r->elems[r->nelem - 1];
    ply_prop p = { T_NONE, T_NONE, ROLE_SKIP };
    const char *w;
    size_t n = ss_text_word(t, &w);
    if (ss_word_is(w, n, "list")) {
        n = ss_text_word(t, &w);
        p.count_type = (unsigned char)type_of(w, n);
        if (p.count_type == T_NONE || p.count_type >= T_F32)
            return ss_text_error(t, err, SS_ERR_PARSE, "list count type must be an integer type");
        n = ss_text_word(t, &w);
    }
    p.type = (unsigned char)type_of(w, n);
    if (p.type == T_NONE) return ss_text_error(t, err, SS_ERR_PARSE, "unknown property type '%.*s'", (int)(n < 20 ? n : 20), w);
    n = ss_text_word(t, &w);
    if (!n || ss_text_more(t)) return ss_text_error(t, err, SS_ERR_PARSE, "expected 'property TYPE NAME'");
    if (e->kind == ELEM_VERTEX) {
        int role = ss_word_is(w, n, "x") ? ROLE_X : ss_word_is(w, n, "y") ? ROLE_Y : ss_word_is(w, n, "z") ? ROLE_Z : ROLE_SKIP;
        if (!p.count_type && role == ROLE_SKIP && n == 2 && w[0] == 'n' && w[1] >= 'x' && w[1] <= 'z')
            role = ROLE_NX + (w[1] - 'x'), r->nrm_props++;
        if (role != ROLE_SKIP && p.count_type) return ss_text_error(t, err, SS_ERR_PARSE, "vertex coordinate is a list");
        p.role = (unsigned char)role;
    } else if (e->kind == ELEM_FACE && (ss_word_is(w, n, "vertex_indices") || ss_word_is(w, n, "vertex_index"))) {
        if (!p.count_type) return ss_text_error(t, err, SS_ERR_PARSE, "face vertex indices must be a list");
        if (p.type >= T_F32) return ss_text_error(t, err, SS_ERR_PARSE, "face vertex indices must have an integer type");
        p.role = ROLE_INDICES;
    }
    if (e->kind == ELEM_VERTEX && p.role == ROLE_SKIP && !p.count_type) p.role = (unsigned char)uv_role(w, n);
    for (size_t i = e->first; p.role != ROLE_SKIP && i < e->first + e->nprops; i++)
        if (r->props[i].role == p.role)
            return ss_text_error(t, err, SS_ERR_PARSE, "property '%.*s' given twice", (int)(n < 20 ? n : 20), w);
    if (ss_io_grow(&r->props, &r->cap_prop, r->nprop + 1, sizeof *r->props, 0))
        return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
    r->props[r->nprop++] = p;
    e->nprops++;
    return SS_OK;
}

static ss_result header_element(ply_reader *r, ss_error *err)
{
    ss_text *t = &r->t;
    const char *w;
    size_t n = ss_text_word(t, &w);
    int64_t count;
    ply_elem e = { 0, t->line, ELEM_OTHER, r->nprop, 0 };
    if (ss_word_is(w, n, "vertex")) e.kind = ELEM_VERTEX;
    else if (ss_word_is(w, n, "face")) e.kind = ELEM_FACE;
    for (size_t i = 0; i < r->nelem; i++)
        if (e.kind != ELEM_OTHER && r->elems[i].kind == e.kind)
            return ss_text_error(t, err, SS_ERR_PARSE, "second '%s' element", e.kind == ELEM_VERTEX ? "vertex" : "face");
    if (!n || ss_text_i64(t, &count) || count < 0 || ss_text_more(t))
        return ss_text_error(t, err, SS_ERR_PARSE, "expected 'element NAME COUNT'");
    if (e.kind != ELEM_OTHER && count > (int64_t)SS_MAX_INDEX)
        return ss_text_error(t, err, SS_ERR_LIMIT, "%lld %s elements exceed the limit %u", (long long)count,
                             e.kind == ELEM_VERTEX ? "vertex" : "face", SS_MAX_INDEX);
    e.count = (uint64_t)count;
    if (ss_io_grow(&r->elems, &r->cap_elem, r->nelem + 1, sizeof *r->elems, 0))
        return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
    r->elems[r->nelem++] = e;
    return SS_OK;
}

static ss_result header(ply_reader *r, ss_error *err)
{
    ss_text *t = &r->t;
    const char *w;
    size_t n = ss_text_word(t, &w);
    if (!ss_word_is(w, n, "ply") || ss_text_more(t)) return ss_text_error(t, err, SS_ERR_PARSE, "not a PLY file (no 'ply' line)");
    int have_format = 0;
    for (;;) {
        ss_text_next_line(t);
        if (ss_text_eof(t)) return ss_text_error(t, err, SS_ERR_PARSE, "file ends inside the header (no end_header)");
        n = ss_text_word(t, &w);
        if (!n || ss_word_is(w, n, "comment") || ss_word_is(w, n, "obj_info")) continue;
        ss_result res = SS_OK;
        if (ss_word_is(w, n, "format")) {
            n = ss_text_word(t, &w);
            if (ss_word_is(w, n, "ascii")) r->format = FMT_ASCII;
            else if (ss_word_is(w, n, "binary_little_endian")) r->format = FMT_LE;
            else if (ss_word_is(w, n, "binary_big_endian")) r->format = FMT_BE;
            else return ss_text_error(t, err, SS_ERR_PARSE, "unknown format '%.*s'", (int)(n < 30 ? n : 30), w);
            have_format = 1;
        } else if (ss_word_is(w, n, "element")) {
            res = header_element(r, err);
        } else if (ss_word_is(w, n, "property")) {
            res = header_property(r, err);
        } else if (ss_word_is(w, n, "end_header")) {
            break;
        } else {
            return ss_text_error(t, err, SS_ERR_PARSE, "unknown header line '%.*s'", (int)(n < 30 ? n : 30), w);
        }
        if (res) return res;
    }
    if (!have_format) return ss_text_error(t, err, SS_ERR_PARSE, "header has no format line");
    ss_text_next_line(t); /* the body starts after end_header's newline */
    return SS_OK;
}

/* Every element needs at least a few bytes; reject counts the rest of the
 * file cannot hold before allocating anything for them. */
static ss_result check_sizes(ply_reader *r, ss_error *err)
{
    /* ascii: the last value needs no separator, hence one byte of slack */
    uint64_t body = (uint64_t)(r->t.end - r->t.p) + (r->format == FMT_ASCII), total = 0;
    for (size_t i = 0; i < r->nelem; i++) {
        const ply_elem *e = &r->elems[i];
        uint64_t min = 0;
        for (size_t j = e->first; j < e->first + e->nprops; j++) {
            const ply_prop *p = &r->props[j];
            min += r->format == FMT_ASCII ? 2 : type_size[p->count_type ? p->count_type : p->type];
        }
        int bad = min && (e->count > body / min || (total += e->count * min) > body);
        if (bad) {
            ss_error_set(err, SS_ERR_PARSE, "%s:%u: element of %llu items cannot fit in the %llu bytes of the file body (truncated file?)",
                         r->t.name, (unsigned)e->line, (unsigned long long)e->count, (unsigned long long)(r->t.end - r->t.p));
            return SS_ERR_PARSE;
        }
    }
    return SS_OK;
}

/* ---- body ---------------------------------------------------------------- */

/* Decode one binary value of the given type. */
static double decode(const unsigned char *q, int type, int big)
{
    unsigned sz = type_size[type];
    uint64_t u = 0;
    for (unsigned i = 0; i < sz; i++) u |= (uint64_t)q[big ? i : sz - 1 - i] << (8 * (sz - 1 - i));
    switch (type) {
    case T_I8:  return (double)(int8_t)(uint8_t)u;
    case T_U8:  return (double)(uint8_t)u;
    case T_I16: return (double)(int16_t)(uint16_t)u;
    case T_U16: return (double)(uint16_t)u;
    case T_I32: return (double)(int32_t)(uint32_t)u;
    case T_U32: return (double)(uint32_t)u;
    case T_F32: { uint32_t b32 = (uint32_t)u; float f; memcpy(&f, &b32, 4); return f; }
    default:    { double d; memcpy(&d, &u, 8); return d; }
    }
}

/* Range of each integer type, for checking ascii values. */
static int fits(double v, int type)
{
    static const double lo[] = { 0, -128, 0, -32768, 0, -2147483648.0, 0 };
    static const double hi[] = { 0, 127, 255, 32767, 65535, 2147483647.0, 4294967295.0 };
    if (type >= T_F32) return 1;
    return v == floor(v) && v >= lo[type] && v <= hi[type];
}

/* Read one value: 0 ok, else an error was set. */
static ss_result value(ply_reader *r, int type, double *out, ss_error *err)
{
    char what[64];
    if (r->format == FMT_ASCII) {
        if (!ss_text_more_any(&r->t))
            return body_error(r, err, SS_ERR_PARSE, "file ends in %s", item_name(r, what, sizeof what));
        int rc = ss_text_double(&r->t, out);
        if (rc || !fits(*out, type))
            return body_error(r, err, SS_ERR_PARSE, "bad value in %s", item_name(r, what, sizeof what));
        /* a float property holds the nearest float (out-of-range values become infinite) */
        if (type == T_F32) *out = fabs(*out) <= FLT_MAX ? (double)(float)*out : *out * (double)FLT_MAX;
        return SS_OK;
    }
    unsigned sz = type_size[type];
    if ((size_t)(r->end - r->p) < sz)
        return body_error(r, err, SS_ERR_PARSE, "file ends in %s", item_name(r, what, sizeof what));
    *out = decode(r->p, type, r->format == FMT_BE);
    r->p += sz;
    return SS_OK;
}

static ss_result element_item(ply_reader *r, const ply_elem *e, uint64_t item, ss_error *err)
{
    char what[64];
    r->item_kind = e->kind;
    r->item = item;
    double xyz[3] = { 0, 0, 0 }, uv[2] = { 0, 0 }, nxyz[3] = { 0, 0, 0 };
    if (r->format == FMT_ASCII) ss_text_more_any(&r->t); /* so that line is the item's own */
    uint32_t line = r->item_line = r->t.line;
    for (size_t j = e->first; j < e->first + e->nprops; j++) {
        const ply_prop *p = &r->props[j];
        double v;
        ss_result res;
        if (!p->count_type) {
            if ((res = value(r, p->type, &v, err))) return res;
            if (p->role >= ROLE_X && p->role <= ROLE_Z) {
                if (!isfinite(v) || fabs(v) > SS_IO_MAX_COORD)
                    return body_error(r, err, SS_ERR_PARSE, "%s: coordinate %g is not finite or beyond 1e15", item_name(r, what, sizeof what), v);
                xyz[p->role - ROLE_X] = v;
            } else if (p->role == ROLE_U || p->role == ROLE_V) {
                if (!isfinite(v) || fabs(v) > SS_IO_MAX_COORD)
                    return body_error(r, err, SS_ERR_PARSE, "%s: texture coordinate %g is not finite or beyond 1e15", item_name(r, what, sizeof what), v);
                uv[p->role - ROLE_U] = v;
            }
            if (p->role >= ROLE_NX && p->role <= ROLE_NZ) {
                if (!isfinite(v) || fabs(v) > SS_IO_MAX_COORD)
                    return body_error(r, err, SS_ERR_PARSE, "%s: normal %g is not finite or beyond 1e15", item_name(r, what, sizeof what), v);
                nxyz[p->role - ROLE_NX] = v;
            }
            continue;
        }
        if ((res = value(r, p->count_type, &v, err))) return res;
        if (v < 0) return body_error(r, err, SS_ERR_PARSE, "%s: negative list length", item_name(r, what, sizeof what));
        if (p->role == ROLE_INDICES && v > SS_MAX_FACE_SIZE)
            return body_error(r, err, SS_ERR_LIMIT, "%s has %.0f corners (limit %u)", item_name(r, what, sizeof what), v, SS_MAX_FACE_SIZE);
        uint64_t k = (uint64_t)v;
        if (r->format != FMT_ASCII && k > (uint64_t)(r->end - r->p) / type_size[p->type])
            return body_error(r, err, SS_ERR_PARSE, "%s: list of %llu runs past the end of the file", item_name(r, what, sizeof what),
                              (unsigned long long)k);
        for (uint64_t i = 0; i < k; i++) {
            if ((res = value(r, p->type, &v, err))) return res;
            if (p->role != ROLE_INDICES) continue;
            if (v < 0 || v > SS_MAX_INDEX || v != floor(v))
                return body_error(r, err, SS_ERR_PARSE, "%s: bad vertex index %g", item_name(r, what, sizeof what), v);
            if ((res = ss_builder_corner(&r->b, (uint32_t)v))) return body_error(r, err, res, "%s", ss_builder_why(res));
        }
    }
    ss_result res = SS_OK;
    if (e->kind == ELEM_VERTEX && r->nrm_props == 3) {
        size_t cap = r->cap_nrm;
        if (ss_io_grow(&r->nrm, &cap, r->b.nv + 1, 3 * sizeof *r->nrm, 0)) return body_error(r, err, SS_ERR_NOMEM, "out of memory");
        r->cap_nrm = cap;
        memcpy(r->nrm + 3 * r->b.nv, nxyz, sizeof nxyz);
    }
    if (e->kind == ELEM_VERTEX) res = ss_builder_vertex(&r->b, xyz[0], xyz[1], xyz[2]);
    if (!res && e->kind == ELEM_VERTEX && r->has_uv) {
        if (ss_io_grow(&r->uv, &r->cap_uv, 2 * r->b.nv, sizeof *r->uv, 0)) res = SS_ERR_NOMEM;
        else memcpy(r->uv + 2 * (r->b.nv - 1), uv, sizeof uv);
    }
    if (e->kind == ELEM_FACE) res = ss_builder_end_face(&r->b, r->format == FMT_ASCII ? line : 0);
    return res ? body_error(r, err, res, "%s", ss_builder_why(res)) : SS_OK;
}

static ss_result body(ply_reader *r, ss_error *err)
{
    r->base = r->p = (const unsigned char *)r->t.p;
    r->end = (const unsigned char *)r->t.end;
    for (size_t i = 0; i < r->nelem; i++) {
        const ply_elem *e = &r->elems[i];
        int fixed = r->format != FMT_ASCII && e->kind == ELEM_OTHER;
        uint64_t size = 0;
        for (size_t j = e->first; j < e->first + e->nprops; j++) {
            fixed &= !r->props[j].count_type;
            size += type_size[r->props[j].type];
        }
        if (fixed) { /* skip a binary element of fixed size in one step */
            /* check_sizes bounds count * size by the body, but earlier
             * elements with lists may have used more than their minimum */
            if (e->count * size > (uint64_t)(r->end - r->p)) {
                r->item_kind = ELEM_OTHER;
                r->item = (uint64_t)(r->end - r->p) / (size ? size : 1);
                char what[64];
                return body_error(r, err, SS_ERR_PARSE, "file ends in %s", item_name(r, what, sizeof what));
            }
            r->p += e->count * size;
            continue;
        }
        if (!e->nprops) continue;
        if (e->kind == ELEM_VERTEX && ss_builder_reserve(&r->b, e->count, 0, 0))
            return body_error(r, err, SS_ERR_NOMEM, "out of memory");
        if (e->kind == ELEM_FACE && ss_builder_reserve(&r->b, 0, e->count, 3 * e->count))
            return body_error(r, err, SS_ERR_NOMEM, "out of memory");
        for (uint64_t k = 0; k < e->count; k++) {
            ss_result res = element_item(r, e, k, err);
            if (res) return res;
        }
    }
    return SS_OK;
}

static ss_result parse(ply_reader *r, ss_error *err)
{
    ss_result res = header(r, err);
    if (res) return res;
    int have_xyz = 0, have_faces = 0;
    for (size_t i = 0; i < r->nelem; i++) {
        const ply_elem *e = &r->elems[i];
        for (size_t j = e->first; j < e->first + e->nprops; j++) {
            r->has_uv += r->props[j].role == ROLE_U || r->props[j].role == ROLE_V;
            if (r->props[j].role >= ROLE_X && r->props[j].role <= ROLE_Z) have_xyz++;
            if (r->props[j].role == ROLE_INDICES) have_faces = 1;
        }
        if (e->kind == ELEM_VERTEX && have_xyz != 3)
            return ss_error_set(err, SS_ERR_PARSE, "%s:%u: element 'vertex' needs properties x, y and z",
                                r->t.name, (unsigned)e->line);
        if (e->kind == ELEM_FACE && !have_faces)
            return ss_error_set(err, SS_ERR_PARSE, "%s:%u: element 'face' has no list 'vertex_indices'",
                                r->t.name, (unsigned)e->line);
    }
    r->has_uv = r->has_uv == 2; /* u and v: one alone is not a texture coordinate */
    if ((res = check_sizes(r, err))) return res;
    return body(r, err);
}

/* Per-vertex texture coordinates as face-varying data: corner c uses value face_verts[c]. */
static ss_result attach_uvs(ply_reader *r, ss_mesh *m, ss_error *err)
{
    uint32_t nc = m->face_start[m->num_faces];
    m->corner_uvs = malloc(((size_t)nc + 1) * sizeof *m->corner_uvs);
    if (!m->corner_uvs || (!r->uv && !(r->uv = malloc(2 * sizeof *r->uv))))
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory for texture coordinates", r->t.name);
    memcpy(m->corner_uvs, m->face_verts, (size_t)nc * sizeof *m->corner_uvs);
    m->num_uvs = m->num_vertices;
    m->uvs = r->uv;
    r->uv = NULL;
    return SS_OK;
}

/* Per-vertex normals as the mesh's authored normals: corner c uses normal face_verts[c]. */
static ss_result take_normals(ply_reader *r, ss_mesh *m, ss_error *err)
{
    if (r->nrm_props != 3 || !m->num_vertices) return SS_OK;
    size_t nc = m->face_start[m->num_faces];
    if (!(m->corner_normals = malloc((nc + 1) * sizeof *m->corner_normals)))
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", r->t.name);
    memcpy(m->corner_normals, m->face_verts, nc * sizeof *m->face_verts);
    m->num_normals = m->num_vertices;
    m->normals = r->nrm;
    r->nrm = NULL;
    return SS_OK;
}

ss_result ss_read_ply_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                             ss_warnings *w, ss_error *err)
{
    (void)w;
    ply_reader r;
    memset(&r, 0, sizeof r);
    memset(out, 0, sizeof *out);
    ss_text_init(&r.t, buf, len, name);
    ss_result res = parse(&r, err);
    if (!res) res = ss_builder_finish(&r.b, name, out, err);
    if (!res && r.has_uv) res = attach_uvs(&r, out, err);
    if (!res) res = take_normals(&r, out, err);
    if (res) {
        ss_builder_free(&r.b);
        ss_mesh_free(out);
    }
    free(r.uv);
    free(r.nrm);
    free(r.elems);
    free(r.props);
    return res;
}
