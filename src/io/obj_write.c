/* OBJ writer: %.17g numbers so every double reads back exactly. */
#include "io/atomic.h"
#include "io/out_buffer.h"
#include "io/provenance.h"
#include "io/write.h"

#include <stdio.h>
#include <string.h>

/* One "TAG x y z" line of three %.17g numbers (each at most 24 bytes). */
static void put_vector(ss_out *out, const char *tag, const double *p)
{
    char *q = ss_out_room(out, 96), *q0 = q;
    while (*tag) *q++ = *tag++;
    for (int k = 0; k < 3; k++) {
        *q++ = ' ';
        q += ss_out_g17(q, p[k]);
    }
    *q++ = '\n';
    ss_out_commit(out, (size_t)(q - q0));
}

/* "f i j k ..." (1-based), or "f i//i j//j ..." when normals are written. */
static void put_face(ss_out *out, const uint32_t *verts, uint32_t n, int with_normals)
{
    char *q = ss_out_room(out, 24 * (size_t)n + 2), *q0 = q;
    *q++ = 'f';
    for (uint32_t c = 0; c < n; c++) {
        uint32_t idx = verts[c] + 1; /* verts[c] < SS_MAX_INDEX: no wrap */
        *q++ = ' ';
        size_t k = ss_out_u32(q, idx);
        if (with_normals) {
            q[k] = '/', q[k + 1] = '/';
            memcpy(q + k + 2, q, k);
            k = 2 * k + 2;
        }
        q += k;
    }
    *q++ = '\n';
    ss_out_commit(out, (size_t)(q - q0));
}

ss_result ss_write_obj(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err)
{
    (void)opts; /* OBJ has no binary or float32 form */
    ss_result r = ss_write_check(m, path, err);
    if (r) return r;
    ss_atomic_file a;
    if ((r = ss_atomic_open(&a, path, opts && opts->no_fsync, err))) return r;
    ss_out out;
    if ((r = ss_out_open(&out, a.f, path, err))) {
        ss_atomic_close(&a, 0, NULL);
        return r;
    }
    fprintf(a.f, "# written by subshade: %u vertices, %u faces\n", m->num_vertices, m->num_faces);
    ss_write_provenance(a.f, "#", opts);
    for (uint32_t v = 0; v < m->num_vertices && !out.failed; v++) put_vector(&out, "v", m->positions + 3 * (size_t)v);
    if (m->normals)
        for (uint32_t v = 0; v < m->num_vertices && !out.failed; v++) put_vector(&out, "vn", m->normals + 3 * (size_t)v);
    for (uint32_t i = 0; i < m->num_faces && !out.failed; i++)
        put_face(&out, m->face_verts + m->face_start[i], m->face_start[i + 1] - m->face_start[i], m->normals != NULL);
    ss_out_close(&out);
    return ss_atomic_close(&a, 1, err);
}
