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
    return w;
}

static int valid_name(const char *s)
{
    static const char *const reserved[] = { "x", "y", "z", "nx", "ny", "nz" };
    if (!s || !*s || strlen(s) > 64) return 0;
    for (const char *c = s; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
              *c == '_' || *c == '.' || *c == '-'))
            return 0;
    for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
        if (!strcmp(s, reserved[i])) return 0;
    return 1;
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
    for (size_t i = 0; i < m->num_properties; i++) {
        const ss_vertex_property *p = &m->properties[i];
        if (!valid_name(p->name))
            return ss_error_set(err, SS_ERR_ARG, "%s: property %zu: bad name '%s'", path, i, p->name ? p->name : "(null)");
        if (!p->data == !p->data_f32)
            return ss_error_set(err, SS_ERR_ARG, "%s: property '%s': give exactly one of data, data_f32", path, p->name);
        for (size_t j = 0; j < i; j++)
            if (!strcmp(m->properties[j].name, p->name))
                return ss_error_set(err, SS_ERR_ARG, "%s: property '%s' given twice", path, p->name);
    }
    return SS_OK;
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
