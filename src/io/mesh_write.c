/* Writer front end: description checks and dispatch (see subshade/io.h). */
#include "io/atomic.h"
#include "io/write.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

ss_write_mesh ss_write_mesh_of(const ss_mesh *m)
{
    ss_write_mesh w;
    memset(&w, 0, sizeof w);
    w.num_vertices = m->num_vertices;
    w.positions = m->positions;
    w.num_faces = m->num_faces;
    w.face_start = m->face_start;
    w.face_verts = m->face_verts;
    if (m->corner_normals) {
        w.normals = m->normals;
        w.num_normals = m->num_normals;
        w.corner_normals = m->corner_normals;
    }
    if (m->corner_uvs) {
        w.num_uvs = m->num_uvs;
        w.uvs = m->uvs;
        w.corner_uvs = m->corner_uvs;
    }
    w.material_library = m->material_library;
    w.num_materials = m->num_materials;
    w.material_names = (const char *const *)m->material_names;
    w.face_material = m->face_material;
    w.num_groups = m->num_groups;
    w.group_names = (const char *const *)m->group_names;
    w.face_group = m->face_group;
    w.num_objects = m->num_objects;
    w.object_names = (const char *const *)m->object_names;
    w.face_object = m->face_object;
    return w;
}

static int valid_name(const char *s)
{
    static const char *const reserved[] = { "x", "y", "z", "nx", "ny", "nz", "s", "t", "vertex_index" };
    if (!s || !*s || strlen(s) > 64) return 0;
    for (const char *c = s; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
              *c == '_' || *c == '.' || *c == '-'))
            return 0;
    for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
        if (!strcmp(s, reserved[i])) return 0;
    return 1;
}

/* Every corner's entry below count (the values present when the indices are). */
static ss_result check_index(const uint32_t *idx, const void *values, uint32_t count, const ss_write_mesh *m,
                             const char *what, const char *path, ss_error *err)
{
    if (!idx) return SS_OK;
    if (!values || count > SS_MAX_INDEX) return ss_error_set(err, SS_ERR_ARG, "%s: %s indices without values", path, what);
    uint32_t nc = m->num_faces ? m->face_start[m->num_faces] : 0;
    for (uint32_t c = 0; c < nc; c++)
        if (idx[c] >= count)
            return ss_error_set(err, SS_ERR_ARG, "%s: corner %u: %s %u out of range (%u)", path, c, what, idx[c], count);
    return SS_OK;
}

/* Names go on one line of an OBJ file. */
static int one_line(const char *s)
{
    return s && !strpbrk(s, "\r\n");
}

static ss_result check_table(const uint32_t *per_face, const char *const *names, uint32_t count,
                             const ss_write_mesh *m, const char *what, const char *path, ss_error *err)
{
    if (!per_face) return SS_OK;
    if (count && !names) return ss_error_set(err, SS_ERR_ARG, "%s: %s names missing", path, what);
    for (uint32_t i = 0; i < count; i++)
        if (!one_line(names[i])) return ss_error_set(err, SS_ERR_ARG, "%s: %s %u: no name, or a line break in it", path, what, i);
    for (uint32_t f = 0; f < m->num_faces; f++)
        if (per_face[f] != SS_NONE && per_face[f] >= count)
            return ss_error_set(err, SS_ERR_ARG, "%s: face %u: %s %u out of range (%u)", path, f, what, per_face[f], count);
    return SS_OK;
}

static ss_result check_corner_data(const ss_write_mesh *m, const char *path, ss_error *err)
{
    ss_result r;
    if ((r = check_index(m->corner_normals, m->normals, m->num_normals, m, "normal", path, err)) ||
        (r = check_index(m->corner_uvs, m->uvs, m->num_uvs, m, "uv", path, err)) ||
        (r = check_table(m->face_material, m->material_names, m->num_materials, m, "material", path, err)) ||
        (r = check_table(m->face_group, m->group_names, m->num_groups, m, "group", path, err)) ||
        (r = check_table(m->face_object, m->object_names, m->num_objects, m, "object", path, err)))
        return r;
    if (m->material_library && !one_line(m->material_library))
        return ss_error_set(err, SS_ERR_ARG, "%s: material library name has a line break", path);
    return SS_OK;
}

ss_result ss_write_check(const ss_write_mesh *m, const char *path, ss_error *err)
{
    if (!m || !path) return ss_error_set(err, SS_ERR_ARG, "write: no mesh or no path");
    if (m->num_vertices > SS_MAX_INDEX || m->num_faces > SS_MAX_INDEX)
        return ss_error_set(err, SS_ERR_ARG, "%s: too many vertices or faces", path);
    if ((m->num_vertices && !m->positions) || (m->num_faces && (!m->face_start || !m->face_verts)))
        return ss_error_set(err, SS_ERR_ARG, "%s: positions or faces missing", path);
    if (m->num_faces && m->face_start[0] != 0)
        return ss_error_set(err, SS_ERR_ARG, "%s: face_start[0] is not 0", path);
    for (uint32_t f = 0; f < m->num_faces; f++) {
        uint32_t b = m->face_start[f], e = m->face_start[f + 1];
        if (e < b || e - b > SS_MAX_FACE_SIZE)
            return ss_error_set(err, SS_ERR_ARG, "%s: face %u has a bad corner range", path, f);
        for (uint32_t c = b; c < e; c++)
            if (m->face_verts[c] >= m->num_vertices)
                return ss_error_set(err, SS_ERR_ARG, "%s: face %u: vertex %u out of range (%u vertices)", path, f,
                                    m->face_verts[c], m->num_vertices);
    }
    if (m->num_properties && !m->properties)
        return ss_error_set(err, SS_ERR_ARG, "%s: properties missing", path);
    if (m->num_normal_properties && (!m->normal_properties || !m->corner_normals))
        return ss_error_set(err, SS_ERR_ARG, "%s: normal properties need normal_properties and corner_normals", path);
    size_t np = m->num_properties, all = np + m->num_normal_properties;
    for (size_t i = 0; i < all; i++) {
        const ss_vertex_property *p = i < np ? &m->properties[i] : &m->normal_properties[i - np];
        if (!valid_name(p->name))
            return ss_error_set(err, SS_ERR_ARG, "%s: property %zu: bad name '%s'", path, i, p->name ? p->name : "(null)");
        if (!p->data == !p->data_f32)
            return ss_error_set(err, SS_ERR_ARG, "%s: property '%s': give exactly one of data, data_f32", path, p->name);
        for (size_t j = 0; j < i; j++)
            if (!strcmp((j < np ? &m->properties[j] : &m->normal_properties[j - np])->name, p->name))
                return ss_error_set(err, SS_ERR_ARG, "%s: property '%s' given twice", path, p->name);
    }
    return check_corner_data(m, path, err);
}

double ss_write_prop(const ss_vertex_property *p, uint32_t v)
{
    size_t i = (size_t)v * (p->stride ? p->stride : 1);
    return p->data ? p->data[i] : (double)p->data_f32[i];
}

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && !strcasecmp(path + n - e, ext);
}

ss_result ss_output_check(const char *path, ss_error *err)
{
    return ss_atomic_check(path, err);
}

struct ss_output { ss_atomic_file a; };

ss_result ss_output_open(ss_output **o, FILE **f, const char *path, int no_fsync, ss_error *err)
{
    *o = NULL;
    *f = NULL;
    ss_output *out = malloc(sizeof *out);
    if (!out) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path ? path : "output");
    ss_result r = ss_atomic_open(&out->a, path, no_fsync, err);
    if (r) {
        free(out);
        return r;
    }
    *o = out;
    *f = out->a.f;
    return SS_OK;
}

ss_result ss_output_close(ss_output *o, int ok, ss_error *err)
{
    if (!o) return ss_error_set(err, SS_ERR_ARG, "ss_output_close: no output");
    ss_result r = ss_atomic_close(&o->a, ok, err);
    free(o);
    return r;
}

ss_result ss_write_mesh_file(const char *path, const ss_write_mesh *m,
                             const ss_write_options *opts, ss_error *err)
{
    if (!path) return ss_error_set(err, SS_ERR_ARG, "write: no path");
    if (has_ext(path, ".obj")) return ss_write_obj(path, m, opts, err);
    if (has_ext(path, ".ply")) return ss_write_ply(path, m, opts, err);
    if (has_ext(path, ".glb")) return ss_write_glb(path, m, opts, err);
    if (has_ext(path, ".gltf")) return ss_write_gltf(path, m, opts, err);
    return ss_error_set(err, SS_ERR_ARG, "%s: output must end in .obj, .ply, .glb or .gltf", path);
}

uint64_t ss_write_num_triangles(const ss_write_mesh *m)
{
    uint64_t n = 0;
    for (uint32_t f = 0; f < m->num_faces; f++) {
        uint32_t k = m->face_start[f + 1] - m->face_start[f];
        n += k > 3 ? k - 2 : 1;
    }
    return n;
}

static double dist2(const double *p, const double *q)
{
    double x = p[0] - q[0], y = p[1] - q[1], z = p[2] - q[2];
    return x * x + y * y + z * z;
}

uint32_t ss_write_face_triangles(const ss_write_mesh *m, uint32_t f, uint32_t *tri)
{
    uint32_t b = m->face_start[f], k = m->face_start[f + 1] - b;
    uint32_t first = 0;
    if (k == 4) {
        const double *p[4];
        for (int i = 0; i < 4; i++) p[i] = m->positions + 3 * (size_t)m->face_verts[b + (uint32_t)i];
        if (dist2(p[1], p[3]) < dist2(p[0], p[2])) first = 1;
    }
    for (uint32_t j = 0; j + 2 < k; j++) {
        tri[3 * j] = b + first;
        tri[3 * j + 1] = b + (first + j + 1) % k;
        tri[3 * j + 2] = b + (first + j + 2) % k;
    }
    return k - 2;
}

/* A corner's key for the split: its normal and uv entries, then the corner itself. */
typedef struct split_key { uint32_t n, uv, c; } split_key;

static int key_cmp(const void *a, const void *b)
{
    const split_key *x = a, *y = b;
    if (x->n != y->n) return x->n < y->n ? -1 : 1;
    if (x->uv != y->uv) return x->uv < y->uv ? -1 : 1;
    return x->c < y->c ? -1 : x->c > y->c;
}

ss_result ss_write_split_build(ss_write_split *s, const ss_write_mesh *m, const char *path, ss_error *err)
{
    memset(s, 0, sizeof *s);
    uint32_t nv = m->num_vertices, nc = m->num_faces ? m->face_start[m->num_faces] : 0;
    uint32_t *start = calloc((size_t)nv + 2, sizeof *start);
    split_key *key = malloc(((size_t)nc + 1) * sizeof *key);
    s->of_corner = malloc(((size_t)nc + 1) * sizeof *s->of_corner);
    s->corner_of = malloc(((size_t)nc + 1) * sizeof *s->corner_of);
    if (!start || !key || !s->of_corner || !s->corner_of) {
        free(start), free(key);
        ss_write_split_free(s);
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory splitting %u corners", path, nc);
    }
    /* bucket the corners by vertex (counting sort), then sort each bucket by (normal, uv) */
    for (uint32_t c = 0; c < nc; c++) start[m->face_verts[c] + 2]++;
    for (uint32_t v = 0; v < nv; v++) start[v + 2] += start[v + 1];
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = m->face_verts[c];
        key[start[v + 1]++] = (split_key){ m->corner_normals ? m->corner_normals[c] : v,
                                           m->corner_uvs ? m->corner_uvs[c] : 0, c };
    }
    uint32_t n = 0;
    for (uint32_t v = 0; v < nv; v++) {
        split_key *k = key + start[v];
        uint32_t len = start[v + 1] - start[v];
        if (len > 1) qsort(k, len, sizeof *k, key_cmp);
        for (uint32_t i = 0; i < len; i++) {
            if (i == 0 || k[i].n != k[i - 1].n || k[i].uv != k[i - 1].uv) s->corner_of[n++] = k[i].c;
            s->of_corner[k[i].c] = n - 1;
        }
    }
    s->num = n;
    free(start), free(key);
    return SS_OK;
}

void ss_write_split_free(ss_write_split *s)
{
    free(s->of_corner);
    free(s->corner_of);
    memset(s, 0, sizeof *s);
}
