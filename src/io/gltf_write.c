/* glTF 2.0 writer (see subshade/io.h): the JSON is built in memory once every
 * check has passed, then written with the binary data streamed after it (GLB)
 * or inside it as base64 (.gltf).  Layout rules from the glTF 2.0
 * specification: each bufferView starts on a 4-byte boundary, GLB chunks are
 * padded to 4 bytes (JSON with spaces, BIN with zeros), lengths are uint32. */
#include "io/atomic.h"
#include "io/corner_split.h"
#include "io/gltf_json.h"
#include "io/out_buffer.h"
#include "io/write.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum {
    GL_UNSIGNED_SHORT = 5123, GL_UNSIGNED_INT = 5125, GL_FLOAT = 5126,
    GL_ARRAY_BUFFER = 34962, GL_ELEMENT_ARRAY_BUFFER = 34963,
    GLB_MAGIC = 0x46546C67u, GLB_JSON = 0x4E4F534Au, GLB_BIN = 0x004E4942u
};

typedef enum source { SRC_POSITION, SRC_NORMAL, SRC_UV, SRC_PROP, SRC_NORMAL_PROP } source;

typedef struct attr {
    char semantic[80];
    source src;
    int comps;                        /* 1, 2 or 3 floats */
    const ss_vertex_property *p[3];   /* SRC_PROP, SRC_NORMAL_PROP: one per component */
    uint64_t offset, length;          /* its bufferView */
} attr;

typedef struct prim {
    uint32_t slot;        /* mesh material, or num_materials for faces without one */
    uint64_t triangles;
    uint32_t max_index;
    uint64_t offset, length; /* its indices' bufferView (length without padding) */
} prim;

typedef struct job {
    const ss_write_mesh *m;
    const char *path;
    int split;               /* glTF vertices come from s */
    ss_corner_split s;
    uint32_t nv;             /* glTF vertices */
    attr *attrs;
    size_t num_attrs;
    prim *prims;
    size_t num_prims;
    uint32_t *order;         /* faces grouped by slot */
    uint32_t *slot_start;    /* num_materials + 2 offsets into order */
    uint32_t *material_out;  /* per mesh material: its glTF index, or SS_NONE when unused */
    uint64_t bin_len;
    float pmin[3], pmax[3];
} job;

static uint64_t align4(uint64_t x) { return (x + 3) & ~(uint64_t)3; }

static uint32_t src_vertex(const job *j, uint32_t o) { return j->split ? j->s.vertex[o] : o; }

static uint32_t corner_vertex(const job *j, uint32_t c) { return j->split ? j->s.corner[c] : j->m->face_verts[c]; }

static float to_float(double v)
{
    if (fabs(v) > FLT_MAX) return v > 0 ? HUGE_VALF : -HUGE_VALF;
    return (float)v;
}

/* The value of attribute a at glTF vertex o. */
static void attr_value(const job *j, const attr *a, uint32_t o, float *out)
{
    const ss_write_mesh *m = j->m;
    uint32_t v = src_vertex(j, o);
    switch (a->src) {
    case SRC_POSITION:
        for (int k = 0; k < 3; k++) out[k] = to_float(m->positions[3 * (size_t)v + k]);
        break;
    case SRC_NORMAL: {
        const double *n = m->normals + 3 * (size_t)(m->corner_normals ? j->s.normal[o] : v);
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(len > 0) || !isfinite(len)) len = 1; /* zero stays zero (the file's own fault) */
        for (int k = 0; k < 3; k++) out[k] = to_float(n[k] / len);
        break;
    }
    case SRC_UV: {
        const double *t = m->uvs + 2 * (size_t)j->s.uv[o];
        out[0] = to_float(t[0]);
        out[1] = to_float(1.0 - t[1]); /* glTF's v runs downward */
        break;
    }
    case SRC_PROP:
        for (int k = 0; k < a->comps; k++) out[k] = to_float(ss_write_prop(a->p[k], v));
        break;
    case SRC_NORMAL_PROP:
        for (int k = 0; k < a->comps; k++) out[k] = to_float(ss_write_prop(a->p[k], j->s.normal[o]));
        break;
    }
}

/* ---- checks of what ss_write_check does not cover ------------------------- */

static int name_ok(const char *s)
{
    if (!s || !*s || strlen(s) > 64) return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '_' && *s != '.' && *s != '-') return 0;
    return 1;
}

static ss_result check_extra(const ss_write_mesh *m, const char *path, ss_error *err)
{
    uint32_t corners = m->num_faces ? m->face_start[m->num_faces] : 0;
    if (m->corner_normals) {
        if (!m->normals) return ss_error_set(err, SS_ERR_ARG, "%s: corner_normals without normals", path);
        for (uint32_t c = 0; c < corners; c++)
            if (m->corner_normals[c] >= m->num_normals)
                return ss_error_set(err, SS_ERR_ARG, "%s: corner %u: normal %u out of range (%u normals)", path, c,
                                    m->corner_normals[c], m->num_normals);
    }
    if (m->uvs || m->corner_uvs) {
        if (!m->uvs || !m->corner_uvs) return ss_error_set(err, SS_ERR_ARG, "%s: give both uvs and corner_uvs", path);
        for (uint32_t c = 0; c < corners; c++)
            if (m->corner_uvs[c] >= m->num_uvs)
                return ss_error_set(err, SS_ERR_ARG, "%s: corner %u: uv %u out of range (%u uvs)", path, c,
                                    m->corner_uvs[c], m->num_uvs);
    }
    if (m->num_normal_properties) {
        if (!m->normal_properties || !m->corner_normals)
            return ss_error_set(err, SS_ERR_ARG, "%s: normal_properties need corner_normals", path);
        for (size_t i = 0; i < m->num_normal_properties; i++) {
            const ss_vertex_property *p = &m->normal_properties[i];
            if (!name_ok(p->name))
                return ss_error_set(err, SS_ERR_ARG, "%s: normal property %zu: bad name '%s'", path, i,
                                    p->name ? p->name : "(null)");
            if (!p->data == !p->data_f32)
                return ss_error_set(err, SS_ERR_ARG, "%s: normal property '%s': give exactly one of data, data_f32",
                                    path, p->name);
        }
    }
    if (m->num_materials && !m->material_names)
        return ss_error_set(err, SS_ERR_ARG, "%s: material names missing", path);
    for (uint32_t i = 0; i < m->num_materials; i++)
        if (!m->material_names[i]) return ss_error_set(err, SS_ERR_ARG, "%s: material %u has no name", path, i);
    if (m->face_material)
        for (uint32_t f = 0; f < m->num_faces; f++)
            if (m->face_material[f] != SS_NONE && m->face_material[f] >= m->num_materials)
                return ss_error_set(err, SS_ERR_ARG, "%s: face %u: material %u out of range (%u materials)", path, f,
                                    m->face_material[f], m->num_materials);
    return SS_OK;
}

/* ---- attributes ------------------------------------------------------------ */

/* "_" + name in capitals, '.' and '-' as '_'; the first len bytes of name. */
static void semantic_of(char *out, const char *name, size_t len)
{
    *out++ = '_';
    for (size_t i = 0; i < len; i++) {
        char c = name[i];
        *out++ = c == '.' || c == '-' ? '_' : (char)toupper((unsigned char)c);
    }
    *out = 0;
}

/* Whether p[0..2] are NAME_x, NAME_y, NAME_z (one NAME; any case). */
static int is_xyz(const ss_vertex_property *p, size_t left)
{
    if (left < 3) return 0;
    size_t n = strlen(p[0].name);
    if (n < 3 || p[0].name[n - 2] != '_') return 0;
    for (int k = 0; k < 3; k++) {
        const char *s = p[k].name;
        if (strlen(s) != n || strncmp(s, p[0].name, n - 1) || tolower((unsigned char)s[n - 1]) != "xyz"[k])
            return 0;
    }
    return 1;
}

static size_t add_props(attr *a, size_t na, const ss_vertex_property *p, size_t np, source src)
{
    for (size_t i = 0; i < np;) {
        attr *t = &a[na++];
        memset(t, 0, sizeof *t);
        t->src = src;
        if (is_xyz(p + i, np - i)) {
            semantic_of(t->semantic, p[i].name, strlen(p[i].name) - 2);
            t->comps = 3;
            for (int k = 0; k < 3; k++) t->p[k] = &p[i + (size_t)k];
            i += 3;
        } else {
            semantic_of(t->semantic, p[i].name, strlen(p[i].name));
            t->comps = 1;
            t->p[0] = &p[i];
            i++;
        }
    }
    return na;
}

static int semantic_cmp(const void *a, const void *b)
{
    return strcmp((*(const attr *const *)a)->semantic, (*(const attr *const *)b)->semantic);
}

static ss_result build_attrs(job *j, ss_error *err)
{
    const ss_write_mesh *m = j->m;
    size_t cap = 3 + m->num_properties + m->num_normal_properties;
    j->attrs = ss_alloc_array(cap, sizeof *j->attrs);
    if (!j->attrs) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", j->path);
    static const struct { const char *name; source src; int comps; } fixed[3] = {
        { "POSITION", SRC_POSITION, 3 }, { "NORMAL", SRC_NORMAL, 3 }, { "TEXCOORD_0", SRC_UV, 2 }
    };
    size_t n = 0;
    for (int i = 0; i < 3; i++) {
        if ((i == 1 && !m->normals) || (i == 2 && !m->uvs)) continue;
        memset(&j->attrs[n], 0, sizeof j->attrs[n]);
        strcpy(j->attrs[n].semantic, fixed[i].name);
        j->attrs[n].src = fixed[i].src;
        j->attrs[n].comps = fixed[i].comps;
        n++;
    }
    n = add_props(j->attrs, n, m->properties, m->num_properties, SRC_PROP);
    n = add_props(j->attrs, n, m->normal_properties, m->num_normal_properties, SRC_NORMAL_PROP);
    j->num_attrs = n;
    /* Collisions, found in sorted order (there may be many properties). */
    const attr **sorted = ss_alloc_array(n + 1, sizeof *sorted);
    if (!sorted) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", j->path);
    for (size_t a = 0; a < n; a++) sorted[a] = &j->attrs[a];
    qsort(sorted, n, sizeof *sorted, semantic_cmp);
    ss_result r = SS_OK;
    for (size_t a = 1; a < n && !r; a++)
        if (!strcmp(sorted[a]->semantic, sorted[a - 1]->semantic))
            r = ss_error_set(err, SS_ERR_ARG, "%s: two properties both become the glTF attribute %s", j->path,
                             sorted[a]->semantic);
    free(sorted);
    return r;
}

/* Every value a finite float (glTF allows nothing else), and POSITION's bounds. */
static ss_result check_values(job *j, ss_error *err)
{
    for (int k = 0; k < 3; k++) j->pmin[k] = HUGE_VALF, j->pmax[k] = -HUGE_VALF;
    for (size_t i = 0; i < j->num_attrs; i++) {
        const attr *a = &j->attrs[i];
        for (uint32_t o = 0; o < j->nv; o++) {
            float x[3];
            attr_value(j, a, o, x);
            for (int k = 0; k < a->comps; k++) {
                if (!isfinite(x[k]))
                    return ss_error_set(err, SS_ERR_ARG, "%s: vertex %u: %s is not a finite float32", j->path,
                                        src_vertex(j, o), a->semantic);
                if (a->src == SRC_POSITION) {
                    if (x[k] < j->pmin[k]) j->pmin[k] = x[k];
                    if (x[k] > j->pmax[k]) j->pmax[k] = x[k];
                }
            }
        }
    }
    return SS_OK;
}

/* ---- primitives ------------------------------------------------------------ */

static ss_result build_prims(job *j, ss_error *err)
{
    const ss_write_mesh *m = j->m;
    uint32_t slots = m->num_materials + 1; /* the last: faces without a material */
    j->slot_start = ss_alloc_array((size_t)slots + 1, sizeof *j->slot_start);
    j->order = ss_alloc_array((size_t)m->num_faces + 1, sizeof *j->order);
    j->material_out = ss_alloc_array((size_t)m->num_materials + 1, sizeof *j->material_out);
    uint64_t *tris = ss_alloc_array((size_t)slots, sizeof *tris);
    uint32_t *maxi = ss_alloc_array((size_t)slots, sizeof *maxi);
    uint32_t *fill = ss_alloc_array((size_t)slots, sizeof *fill);
    j->prims = ss_alloc_array((size_t)slots, sizeof *j->prims);
    ss_result r = SS_OK;
    if (!j->slot_start || !j->order || !j->material_out || !tris || !maxi || !fill || !j->prims) {
        r = ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", j->path);
        goto done;
    }
    memset(j->slot_start, 0, ((size_t)slots + 1) * sizeof *j->slot_start);
    memset(tris, 0, (size_t)slots * sizeof *tris);
    memset(maxi, 0, (size_t)slots * sizeof *maxi);
    for (uint32_t f = 0; f < m->num_faces; f++) {
        uint32_t b = m->face_start[f], n = m->face_start[f + 1] - b;
        if (n < 3) continue;
        uint32_t s = m->face_material && m->face_material[f] != SS_NONE ? m->face_material[f] : m->num_materials;
        j->slot_start[s + 1]++;
        tris[s] += n - 2;
        for (uint32_t c = b; c < b + n; c++)
            if (corner_vertex(j, c) > maxi[s]) maxi[s] = corner_vertex(j, c);
    }
    for (uint32_t s = 0; s < slots; s++) j->slot_start[s + 1] += j->slot_start[s];
    memcpy(fill, j->slot_start, (size_t)slots * sizeof *fill);
    for (uint32_t f = 0; f < m->num_faces; f++) {
        if (m->face_start[f + 1] - m->face_start[f] < 3) continue;
        uint32_t s = m->face_material && m->face_material[f] != SS_NONE ? m->face_material[f] : m->num_materials;
        j->order[fill[s]++] = f;
    }
    uint32_t used = 0;
    for (uint32_t s = 0; s < slots; s++) {
        if (s < m->num_materials) j->material_out[s] = tris[s] ? used++ : SS_NONE;
        if (!tris[s]) continue;
        prim *p = &j->prims[j->num_prims++];
        memset(p, 0, sizeof *p);
        p->slot = s;
        p->triangles = tris[s];
        p->max_index = maxi[s];
    }
done:
    free(tris);
    free(maxi);
    free(fill);
    return r;
}

/* uint16 indices when every index of p is below 65535 (the primitive-restart value). */
static int wide(const prim *p) { return p->max_index >= 65535u; }

static ss_result layout(job *j, ss_error *err)
{
    uint64_t off = 0;
    for (size_t i = 0; i < j->num_attrs; i++) {
        j->attrs[i].offset = off;
        j->attrs[i].length = (uint64_t)j->nv * 4 * (uint64_t)j->attrs[i].comps;
        off = align4(off + j->attrs[i].length);
    }
    for (size_t i = 0; i < j->num_prims; i++) {
        prim *p = &j->prims[i];
        p->offset = off;
        p->length = p->triangles * 3 * (wide(p) ? 4 : 2);
        off = align4(off + p->length);
    }
    j->bin_len = off;
    if (off > UINT32_MAX - 64)
        return ss_error_set(err, SS_ERR_LIMIT,
                            "%s: the glTF buffer would take %llu bytes, past the 4 GiB its 32-bit lengths allow",
                            j->path, (unsigned long long)off);
    return SS_OK;
}

/* ---- JSON ------------------------------------------------------------------ */

static void json_float(ss_jbuf *b, float x)
{
    ss_jbuf_printf(b, "%.9g", (double)x);
}

/* Everything but the buffer's uri (the caller closes the buffers array). */
static void build_json(const job *j, const ss_write_options *o, ss_jbuf *b)
{
    const ss_write_mesh *m = j->m;
    ss_jbuf_put(b, "{\"asset\":{\"version\":\"2.0\",\"generator\":");
    ss_jbuf_string(b, o && o->generator ? o->generator : "subshade " SS_VERSION_STRING);
    if (o && o->command_line) {
        ss_jbuf_put(b, ",\"extras\":{\"command\":");
        ss_jbuf_string(b, o->command_line);
        ss_jbuf_put(b, "}");
    }
    ss_jbuf_put(b, "}");
    if (!j->nv) return;
    ss_jbuf_put(b, ",\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[");
    size_t np = j->num_prims ? j->num_prims : 1;
    for (size_t i = 0; i < np; i++) {
        ss_jbuf_put(b, i ? ",{\"attributes\":{" : "{\"attributes\":{");
        for (size_t a = 0; a < j->num_attrs; a++) {
            if (a) ss_jbuf_put(b, ",");
            ss_jbuf_string(b, j->attrs[a].semantic);
            ss_jbuf_printf(b, ":%zu", a);
        }
        ss_jbuf_put(b, "}");
        if (!j->num_prims) {
            ss_jbuf_put(b, ",\"mode\":0}"); /* no triangles: the vertices as points */
            continue;
        }
        ss_jbuf_printf(b, ",\"indices\":%zu", j->num_attrs + i);
        if (j->prims[i].slot < m->num_materials) ss_jbuf_printf(b, ",\"material\":%u", j->material_out[j->prims[i].slot]);
        ss_jbuf_put(b, "}");
    }
    ss_jbuf_put(b, "]}]");
    int first = 1;
    for (uint32_t s = 0; s < m->num_materials; s++) {
        if (j->material_out[s] == SS_NONE) continue;
        ss_jbuf_put(b, first ? ",\"materials\":[{\"name\":" : ",{\"name\":");
        ss_jbuf_string(b, m->material_names[s]);
        ss_jbuf_put(b, ",\"pbrMetallicRoughness\":{\"metallicFactor\":0,\"roughnessFactor\":0.5}}");
        first = 0;
    }
    if (!first) ss_jbuf_put(b, "]");
    static const char *const types[4] = { "", "SCALAR", "VEC2", "VEC3" };
    ss_jbuf_put(b, ",\"accessors\":[");
    for (size_t a = 0; a < j->num_attrs; a++) {
        const attr *t = &j->attrs[a];
        ss_jbuf_printf(b, "%s{\"bufferView\":%zu,\"componentType\":%d,\"count\":%u,\"type\":\"%s\"", a ? "," : "", a,
                       GL_FLOAT, j->nv, types[t->comps]);
        if (t->src == SRC_POSITION) {
            for (int side = 0; side < 2; side++) {
                const float *v = side ? j->pmax : j->pmin;
                ss_jbuf_put(b, side ? ",\"max\":[" : ",\"min\":[");
                for (int k = 0; k < 3; k++) {
                    if (k) ss_jbuf_put(b, ",");
                    json_float(b, v[k]);
                }
                ss_jbuf_put(b, "]");
            }
        }
        ss_jbuf_put(b, "}");
    }
    for (size_t i = 0; i < j->num_prims; i++) {
        const prim *p = &j->prims[i];
        ss_jbuf_printf(b, ",{\"bufferView\":%zu,\"componentType\":%d,\"count\":%llu,\"type\":\"SCALAR\"}",
                       j->num_attrs + i, wide(p) ? GL_UNSIGNED_INT : GL_UNSIGNED_SHORT,
                       (unsigned long long)(p->triangles * 3));
    }
    ss_jbuf_put(b, "],\"bufferViews\":[");
    for (size_t a = 0; a < j->num_attrs; a++)
        ss_jbuf_printf(b, "%s{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,\"target\":%d}", a ? "," : "",
                       (unsigned long long)j->attrs[a].offset, (unsigned long long)j->attrs[a].length,
                       GL_ARRAY_BUFFER);
    for (size_t i = 0; i < j->num_prims; i++)
        ss_jbuf_printf(b, ",{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,\"target\":%d}",
                       (unsigned long long)j->prims[i].offset, (unsigned long long)j->prims[i].length,
                       GL_ELEMENT_ARRAY_BUFFER);
    ss_jbuf_printf(b, "],\"buffers\":[{\"byteLength\":%llu", (unsigned long long)j->bin_len);
}

/* ---- binary data ----------------------------------------------------------- */

/* Bytes on their way out, raw or as base64; blocks of a multiple of 3 bytes
 * so that only the last one needs base64 padding. */
typedef struct sink {
    ss_out out;
    int base64;
    unsigned char blk[3 * 1024];
    size_t n;
} sink;

static void sink_flush(sink *s)
{
    if (!s->base64) {
        ss_out_bytes(&s->out, s->blk, s->n);
    } else {
        static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        char *q = ss_out_room(&s->out, 4 * sizeof s->blk / 3 + 4), *q0 = q;
        for (size_t i = 0; i < s->n; i += 3) {
            size_t left = s->n - i;
            uint32_t w = (uint32_t)s->blk[i] << 16 | (left > 1 ? (uint32_t)s->blk[i + 1] << 8 : 0) |
                         (left > 2 ? s->blk[i + 2] : 0);
            *q++ = digits[w >> 18 & 63];
            *q++ = digits[w >> 12 & 63];
            *q++ = left > 1 ? digits[w >> 6 & 63] : '=';
            *q++ = left > 2 ? digits[w & 63] : '=';
        }
        ss_out_commit(&s->out, (size_t)(q - q0));
    }
    s->n = 0;
}

static void sink_u32(sink *s, uint32_t u, unsigned bytes)
{
    if (s->n + bytes > sizeof s->blk) sink_flush(s);
    for (unsigned i = 0; i < bytes; i++) s->blk[s->n++] = (unsigned char)(u >> (8 * i));
}

static void sink_pad(sink *s, uint64_t len)
{
    for (uint64_t i = len; i % 4; i++) sink_u32(s, 0, 1);
}

static void write_data(const job *j, sink *s)
{
    const ss_write_mesh *m = j->m;
    for (size_t i = 0; i < j->num_attrs && !s->out.failed; i++) {
        const attr *a = &j->attrs[i];
        for (uint32_t o = 0; o < j->nv; o++) {
            float x[3];
            attr_value(j, a, o, x);
            for (int k = 0; k < a->comps; k++) {
                uint32_t u;
                memcpy(&u, &x[k], 4);
                sink_u32(s, u, 4);
            }
        }
    }
    for (size_t i = 0; i < j->num_prims && !s->out.failed; i++) {
        const prim *p = &j->prims[i];
        unsigned bytes = wide(p) ? 4 : 2;
        for (uint32_t k = j->slot_start[p->slot]; k < j->slot_start[p->slot + 1]; k++) {
            uint32_t f = j->order[k], b = m->face_start[f], n = m->face_start[f + 1] - b;
            for (uint32_t t = 1; t + 1 < n; t++) { /* a fan around the face's first corner */
                sink_u32(s, corner_vertex(j, b), bytes);
                sink_u32(s, corner_vertex(j, b + t), bytes);
                sink_u32(s, corner_vertex(j, b + t + 1), bytes);
            }
        }
        sink_pad(s, p->length);
    }
    sink_flush(s);
}

/* ---- the file -------------------------------------------------------------- */

static void job_free(job *j)
{
    ss_corner_split_free(&j->s);
    free(j->attrs);
    free(j->prims);
    free(j->order);
    free(j->slot_start);
    free(j->material_out);
}

static void put_u32(ss_out *o, uint32_t u)
{
    unsigned char b[4] = { (unsigned char)u, (unsigned char)(u >> 8), (unsigned char)(u >> 16),
                           (unsigned char)(u >> 24) };
    ss_out_bytes(o, b, 4);
}

static ss_result write_gltf(const char *path, const ss_write_mesh *m, const ss_write_options *opts, int binary,
                            ss_error *err)
{
    ss_result r = ss_write_check(m, path, err);
    if (r) return r;
    if ((r = check_extra(m, path, err))) return r;
    job j;
    memset(&j, 0, sizeof j);
    j.m = m;
    j.path = path;
    ss_jbuf json = { 0 };
    sink *s = NULL;
    ss_atomic_file a;
    int opened = 0;
    if (m->corner_normals || m->corner_uvs) {
        uint32_t corners = m->num_faces ? m->face_start[m->num_faces] : 0;
        if ((r = ss_corner_split_build(&j.s, m->num_vertices, corners, m->face_verts, m->corner_normals,
                                       m->corner_uvs, path, err)))
            goto done;
        j.split = 1;
        j.nv = j.s.num;
    } else {
        j.nv = m->num_vertices;
    }
    if ((r = build_attrs(&j, err)) || (r = build_prims(&j, err)) || (r = layout(&j, err)) ||
        (r = check_values(&j, err)))
        goto done;
    build_json(&j, opts, &json);
    if (!j.nv) ss_jbuf_put(&json, "}");
    else if (binary) ss_jbuf_put(&json, "}]}");
    else ss_jbuf_put(&json, ",\"uri\":\"data:application/octet-stream;base64,");
    if (json.failed) {
        r = ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory for the glTF JSON", path);
        goto done;
    }
    uint64_t json_len = binary ? align4(json.len) : json.len;
    uint64_t total = 12 + 8 + json_len + (j.nv ? 8 + j.bin_len : 0);
    if (binary && total > UINT32_MAX) {
        r = ss_error_set(err, SS_ERR_LIMIT, "%s: the GLB file would take %llu bytes, past its 32-bit length",
                         path, (unsigned long long)total);
        goto done;
    }
    if (!(s = malloc(sizeof *s))) {
        r = ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    s->base64 = !binary;
    s->n = 0;
    if ((r = ss_atomic_open(&a, path, opts && opts->no_fsync, err))) goto done;
    opened = 1;
    if ((r = ss_out_open(&s->out, a.f, path, err))) goto done;
    if (binary) {
        put_u32(&s->out, GLB_MAGIC);
        put_u32(&s->out, 2);
        put_u32(&s->out, (uint32_t)total);
        put_u32(&s->out, (uint32_t)json_len);
        put_u32(&s->out, GLB_JSON);
    }
    ss_out_bytes(&s->out, json.s, json.len);
    if (binary) {
        ss_out_bytes(&s->out, "   ", (size_t)(json_len - json.len)); /* the JSON chunk is padded with spaces */
        if (j.nv) {
            put_u32(&s->out, (uint32_t)j.bin_len);
            put_u32(&s->out, GLB_BIN);
        }
    }
    if (j.nv) write_data(&j, s);
    if (!binary && j.nv) ss_out_bytes(&s->out, "\"}]}", 4);
    ss_out_close(&s->out);
    opened = 0;
    r = ss_atomic_close(&a, 1, err);
done:
    if (opened) ss_atomic_close(&a, 0, NULL);
    free(s);
    ss_jbuf_free(&json);
    job_free(&j);
    return r;
}

ss_result ss_write_glb(const char *path, const ss_write_mesh *m, const ss_write_options *opts, ss_error *err)
{
    return write_gltf(path, m, opts, 1, err);
}

ss_result ss_write_gltf(const char *path, const ss_write_mesh *m, const ss_write_options *opts, ss_error *err)
{
    return write_gltf(path, m, opts, 0, err);
}
