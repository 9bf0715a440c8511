/* OBJ writer: %.17g numbers so every double reads back exactly. */
#include "io/atomic.h"
#include "io/write.h"

ss_result ss_write_obj(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err)
{
    (void)opts; /* OBJ has no binary or float32 form */
    ss_result r = ss_write_check(m, path, err);
    if (r) return r;
    ss_atomic_file a;
    if ((r = ss_atomic_open(&a, path, opts && opts->no_fsync, err))) return r;
    FILE *f = a.f;
    fprintf(f, "# written by subshade: %u vertices, %u faces\n", m->num_vertices, m->num_faces);
    for (uint32_t v = 0; v < m->num_vertices; v++) {
        const double *p = m->positions + 3 * (size_t)v;
        fprintf(f, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    }
    if (m->normals)
        for (uint32_t v = 0; v < m->num_vertices; v++) {
            const double *n = m->normals + 3 * (size_t)v;
            fprintf(f, "vn %.17g %.17g %.17g\n", n[0], n[1], n[2]);
        }
    for (uint32_t i = 0; i < m->num_faces && !ferror(f); i++) {
        fputc('f', f);
        for (uint32_t c = m->face_start[i]; c < m->face_start[i + 1]; c++) {
            unsigned long idx = (unsigned long)m->face_verts[c] + 1;
            if (m->normals) fprintf(f, " %lu//%lu", idx, idx);
            else fprintf(f, " %lu", idx);
        }
        fputc('\n', f);
    }
    return ss_atomic_close(&a, 1, err);
}
