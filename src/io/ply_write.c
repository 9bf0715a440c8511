/* PLY writer: binary little endian (default) or ascii, float32 (default) or
 * float64, positions, optional normals and extra per-vertex properties. */
#include "io/atomic.h"
#include "io/out_buffer.h"
#include "io/provenance.h"
#include "io/write.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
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

/* One value: ascii %.9g (float) / %.17g (double) round-trip; binary LE. */
static void put_real(ss_out *out, double v, const ss_write_options *o, int first)
{
    if (o->ascii) {
        char *q = ss_out_room(out, 32), *q0 = q;
        if (!first) *q++ = ' ';
        if (o->double_precision) q += ss_out_g17(q, v);
        else q += snprintf(q, 26, "%.9g", (double)to_float(v));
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

/* One face: its corner count, then the indices (ascii: one line). */
static void put_face(ss_out *out, const uint32_t *verts, uint32_t n, unsigned count_bytes, int ascii)
{
    char *q = ss_out_room(out, 11 * (size_t)n + 8), *q0 = q;
    if (ascii) {
        q += ss_out_u32(q, n);
        for (uint32_t c = 0; c < n; c++) {
            *q++ = ' ';
            q += ss_out_u32(q, verts[c]);
        }
        *q++ = '\n';
    } else {
        put_le((unsigned char *)q, n, count_bytes);
        q += count_bytes;
        for (uint32_t c = 0; c < n; c++, q += 4) put_le((unsigned char *)q, verts[c], 4);
    }
    ss_out_commit(out, (size_t)(q - q0));
}

ss_result ss_write_ply(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err)
{
    ss_write_options o = { 0 };
    if (opts) o = *opts;
    ss_result r = ss_write_check(m, path, err);
    if (r) return r;
    uint32_t max_face = 0;
    for (uint32_t i = 0; i < m->num_faces; i++)
        if (m->face_start[i + 1] - m->face_start[i] > max_face) max_face = m->face_start[i + 1] - m->face_start[i];
    /* Smallest count type that holds every face size; indices as int unless
     * the vertex count needs the unsigned range. */
    unsigned count_bytes = max_face > 255 ? 2 : 1;
    int big_index = m->num_vertices > 2147483647u;
    const char *real = o.double_precision ? "double" : "float";

    ss_atomic_file a;
    if ((r = ss_atomic_open(&a, path, opts && opts->no_fsync, err))) return r;
    FILE *f = a.f;
    fprintf(f, "ply\nformat %s 1.0\ncomment written by subshade\n", o.ascii ? "ascii" : "binary_little_endian");
    ss_write_provenance(f, "comment", opts);
    fprintf(f, "element vertex %lu\n", (unsigned long)m->num_vertices);
    fprintf(f, "property %s x\nproperty %s y\nproperty %s z\n", real, real, real);
    if (m->normals) fprintf(f, "property %s nx\nproperty %s ny\nproperty %s nz\n", real, real, real);
    for (size_t i = 0; i < m->num_properties; i++) fprintf(f, "property %s %s\n", real, m->properties[i].name);
    fprintf(f, "element face %lu\nproperty list %s %s vertex_indices\nend_header\n", (unsigned long)m->num_faces,
            count_bytes == 1 ? "uchar" : "ushort", big_index ? "uint" : "int");
    ss_out out;
    if ((r = ss_out_open(&out, f, path, err))) {
        ss_atomic_close(&a, 0, NULL);
        return r;
    }
    for (uint32_t v = 0; v < m->num_vertices && !out.failed; v++) {
        for (int k = 0; k < 3; k++) put_real(&out, m->positions[3 * (size_t)v + k], &o, k == 0);
        if (m->normals)
            for (int k = 0; k < 3; k++) put_real(&out, m->normals[3 * (size_t)v + k], &o, 0);
        for (size_t i = 0; i < m->num_properties; i++) put_real(&out, ss_write_prop(&m->properties[i], v), &o, 0);
        if (o.ascii) ss_out_bytes(&out, "\n", 1);
    }
    for (uint32_t i = 0; i < m->num_faces && !out.failed; i++)
        put_face(&out, m->face_verts + m->face_start[i], m->face_start[i + 1] - m->face_start[i], count_bytes, o.ascii);
    ss_out_close(&out);
    return ss_atomic_close(&a, 1, err);
}
