/* PLY writer: binary little endian (default) or ascii, float32 (default) or
 * float64, positions, optional normals and extra per-vertex properties. */
#include "io/atomic.h"
#include "io/write.h"

#include <float.h>
#include <math.h>
#include <string.h>

static void put_le(unsigned char *q, uint64_t u, unsigned n)
{
    for (unsigned i = 0; i < n; i++) q[i] = (unsigned char)(u >> (8 * i));
}

/* One value: ascii %.9g (float) / %.17g (double) round-trip; binary LE. */
/* double -> float without undefined behaviour: out-of-range values become
 * infinities (the conversion itself is undefined for them in C). */
static float to_float(double v)
{
    if (fabs(v) > FLT_MAX) return v > 0 ? HUGE_VALF : -HUGE_VALF;
    return (float)v;
}

static void put_real(FILE *f, double v, const ss_write_options *o, int first)
{
    if (o->ascii) {
        fprintf(f, o->double_precision ? "%s%.17g" : "%s%.9g", first ? "" : " ", o->double_precision ? v : (double)to_float(v));
        return;
    }
    unsigned char b[8];
    if (o->double_precision) {
        uint64_t u;
        memcpy(&u, &v, 8);
        put_le(b, u, 8);
        fwrite(b, 1, 8, f);
    } else {
        float x = to_float(v);
        uint32_t u;
        memcpy(&u, &x, 4);
        put_le(b, u, 4);
        fwrite(b, 1, 4, f);
    }
}

static void put_int(FILE *f, uint32_t v, unsigned bytes, const ss_write_options *o)
{
    if (o->ascii) { fprintf(f, " %lu", (unsigned long)v); return; }
    unsigned char b[4];
    put_le(b, v, bytes);
    fwrite(b, 1, bytes, f);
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
    fprintf(f, "element vertex %lu\n", (unsigned long)m->num_vertices);
    fprintf(f, "property %s x\nproperty %s y\nproperty %s z\n", real, real, real);
    if (m->normals) fprintf(f, "property %s nx\nproperty %s ny\nproperty %s nz\n", real, real, real);
    for (size_t i = 0; i < m->num_properties; i++) fprintf(f, "property %s %s\n", real, m->properties[i].name);
    fprintf(f, "element face %lu\nproperty list %s %s vertex_indices\nend_header\n", (unsigned long)m->num_faces,
            count_bytes == 1 ? "uchar" : "ushort", big_index ? "uint" : "int");
    for (uint32_t v = 0; v < m->num_vertices && !ferror(f); v++) {
        for (int k = 0; k < 3; k++) put_real(f, m->positions[3 * (size_t)v + k], &o, k == 0);
        if (m->normals)
            for (int k = 0; k < 3; k++) put_real(f, m->normals[3 * (size_t)v + k], &o, 0);
        for (size_t i = 0; i < m->num_properties; i++) put_real(f, ss_write_prop(&m->properties[i], v), &o, 0);
        if (o.ascii) fputc('\n', f);
    }
    for (uint32_t i = 0; i < m->num_faces && !ferror(f); i++) {
        uint32_t b = m->face_start[i], e = m->face_start[i + 1];
        if (o.ascii) fprintf(f, "%lu", (unsigned long)(e - b));
        else put_int(f, e - b, count_bytes, &o);
        for (uint32_t c = b; c < e; c++) put_int(f, m->face_verts[c], 4, &o);
        if (o.ascii) fputc('\n', f);
    }
    return ss_atomic_close(&a, 1, err);
}
