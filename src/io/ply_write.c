/* PLY writer: binary little endian (default) or ascii, float32 (default) or
 * float64, positions, optional normals and extra per-vertex properties. */
#include "io/atomic.h"
#include "io/out_buffer.h"
#include "io/provenance.h"
#include "io/write.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void put_le(unsigned char *q, uint64_t u, unsigned n)
{
    for (unsigned i = 0; i < n; i++) q[i] = (unsigned char)(u >> (8 * i));
}

/* double -> float without undefined behaviour: out-of-range values become
 * infinities (the conversion itself is undefined for them in C). */
static float to_float(double v)
{
    if (fabs(v) > FLT_MAX) return v > 0 ? HUGE_VALF : -HUGE_VALF;
    return (float)v;
}

/* One value: ascii %.9g (float) / %.17g (double) round-trip, or `digits` digits; binary LE. */
static void put_real(ss_out *out, double v, const ss_write_options *o, int digits, int first)
{
    if (o->ascii) {
        char *q = ss_out_room(out, 32), *q0 = q;
        if (!first) *q++ = ' ';
        if (o->double_precision) q += ss_out_real(q, v, digits);
        else if (digits == 9) q += snprintf(q, 26, "%.9g", (double)to_float(v));
        else q += ss_out_real(q, (double)to_float(v), digits);
        ss_out_commit(out, (size_t)(q - q0));
        return;
    }
    unsigned char *q = (unsigned char *)ss_out_room(out, 8);
    if (o->double_precision) {
        uint64_t u;
        memcpy(&u, &v, 8);
        put_le(q, u, 8);
        ss_out_commit(out, 8);
    } else {
        float x = to_float(v);
        uint32_t u;
        memcpy(&u, &x, 4);
        put_le(q, u, 4);
        ss_out_commit(out, 4);
    }
}

/* An unsigned int value (the split vertices' vertex_index). */
static void put_uint(ss_out *out, uint32_t v, int ascii)
{
    char *q = ss_out_room(out, 12), *q0 = q;
    if (ascii) {
        *q++ = ' ';
        q += ss_out_u32(q, v);
    } else {
        put_le((unsigned char *)q, v, 4);
        q += 4;
    }
    ss_out_commit(out, (size_t)(q - q0));
}

/* One face: its corner count, then the indices idx[corners[i]] (ascii: one line). */
static void put_face(ss_out *out, const uint32_t *idx, const uint32_t *corners, uint32_t n, unsigned count_bytes,
                     int ascii)
{
    char *q = ss_out_room(out, 11 * (size_t)n + 8), *q0 = q;
    if (ascii) {
        q += ss_out_u32(q, n);
        for (uint32_t c = 0; c < n; c++) {
            *q++ = ' ';
            q += ss_out_u32(q, idx[corners[c]]);
        }
        *q++ = '\n';
    } else {
        put_le((unsigned char *)q, n, count_bytes);
        q += count_bytes;
        for (uint32_t c = 0; c < n; c++, q += 4) put_le((unsigned char *)q, idx[corners[c]], 4);
    }
    ss_out_commit(out, (size_t)(q - q0));
}

/* The vertex element: one entry per vertex, or per split vertex (sp->num > 0). */
static void put_vertices(ss_out *out, const ss_write_mesh *m, const ss_write_split *sp, const ss_write_options *o,
                         int digits)
{
    uint32_t n = sp->corner_of ? sp->num : m->num_vertices;
    for (uint32_t i = 0; i < n && !out->failed; i++) {
        uint32_t c = sp->corner_of ? sp->corner_of[i] : SS_NONE;
        uint32_t v = sp->corner_of ? m->face_verts[c] : i;
        uint32_t nrm = m->corner_normals ? m->corner_normals[c] : v;
        for (int k = 0; k < 3; k++) put_real(out, m->positions[3 * (size_t)v + k], o, digits, k == 0);
        if (m->normals)
            for (int k = 0; k < 3; k++) put_real(out, m->normals[3 * (size_t)nrm + k], o, digits, 0);
        if (m->corner_uvs)
            for (int k = 0; k < 2; k++) put_real(out, m->uvs[2 * (size_t)m->corner_uvs[c] + k], o, digits, 0);
        for (size_t p = 0; p < m->num_properties; p++) put_real(out, ss_write_prop(&m->properties[p], v), o, digits, 0);
        for (size_t p = 0; p < m->num_normal_properties; p++)
            put_real(out, ss_write_prop(&m->normal_properties[p], nrm), o, digits, 0);
        if (sp->corner_of) put_uint(out, v, o->ascii);
        if (o->ascii) ss_out_bytes(out, "\n", 1);
    }
}

ss_result ss_write_ply(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err)
{
    ss_write_options o = { 0 };
    if (opts) o = *opts;
    ss_result r = ss_write_check(m, path, err);
    if (r) return r;
    int digits = o.precision ? o.precision : o.double_precision ? 17 : 9;
    uint32_t max_face = 0;
    for (uint32_t i = 0; i < m->num_faces; i++)
        if (m->face_start[i + 1] - m->face_start[i] > max_face) max_face = m->face_start[i + 1] - m->face_start[i];
    if (o.triangles && max_face > 3) max_face = 3;
    uint64_t nf_out = o.triangles ? ss_write_num_triangles(m) : m->num_faces;
    ss_write_split sp = { 0 };
    if ((m->corner_normals || m->corner_uvs) && (r = ss_write_split_build(&sp, m, path, err))) return r;
    uint32_t nv_out = sp.corner_of ? sp.num : m->num_vertices;
    /* Smallest count type that holds every face size; indices as int unless
     * the vertex count needs the unsigned range. */
    unsigned count_bytes = max_face > 255 ? 2 : 1;
    int big_index = nv_out > 2147483647u;
    const char *real = o.double_precision ? "double" : "float";
    uint32_t *tri = malloc(3 * (size_t)SS_MAX_FACE_SIZE * sizeof *tri); /* corners of a face or its triangles */
    if (!tri) {
        ss_write_split_free(&sp);
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path);
    }

    ss_atomic_file a;
    if ((r = ss_atomic_open(&a, path, opts && opts->no_fsync, err))) {
        ss_write_split_free(&sp);
        free(tri);
        return r;
    }
    FILE *f = a.f;
    fprintf(f, "ply\nformat %s 1.0\ncomment written by subshade\n", o.ascii ? "ascii" : "binary_little_endian");
    ss_write_provenance(f, "comment", opts);
    fprintf(f, "element vertex %lu\n", (unsigned long)nv_out);
    fprintf(f, "property %s x\nproperty %s y\nproperty %s z\n", real, real, real);
    if (m->normals) fprintf(f, "property %s nx\nproperty %s ny\nproperty %s nz\n", real, real, real);
    if (m->corner_uvs) fprintf(f, "property %s s\nproperty %s t\n", real, real);
    for (size_t i = 0; i < m->num_properties; i++) fprintf(f, "property %s %s\n", real, m->properties[i].name);
    for (size_t i = 0; i < m->num_normal_properties; i++) fprintf(f, "property %s %s\n", real, m->normal_properties[i].name);
    if (sp.corner_of) fprintf(f, "property uint vertex_index\n");
    fprintf(f, "element face %llu\nproperty list %s %s vertex_indices\nend_header\n", (unsigned long long)nf_out,
            count_bytes == 1 ? "uchar" : "ushort", big_index ? "uint" : "int");
    ss_out out;
    if ((r = ss_out_open(&out, f, path, err))) {
        ss_write_split_free(&sp);
        free(tri);
        ss_atomic_close(&a, 0, NULL);
        return r;
    }
    put_vertices(&out, m, &sp, &o, digits);
    const uint32_t *idx = sp.corner_of ? sp.of_corner : m->face_verts;
    for (uint32_t i = 0; i < m->num_faces && !out.failed; i++) {
        uint32_t b = m->face_start[i], k = m->face_start[i + 1] - b;
        if (o.triangles && k > 3) {
            uint32_t nt = ss_write_face_triangles(m, i, tri);
            for (uint32_t t = 0; t < nt; t++) put_face(&out, idx, tri + 3 * t, 3, count_bytes, o.ascii);
        } else {
            for (uint32_t c = 0; c < k; c++) tri[c] = b + c;
            put_face(&out, idx, tri, k, count_bytes, o.ascii);
        }
    }
    ss_out_close(&out);
    ss_write_split_free(&sp);
    free(tri);
    return ss_atomic_close(&a, 1, err);
}
