/* OBJ writer: %.17g numbers (by default) so every double reads back exactly;
 * per-corner normals and UVs as "f v/vt/vn"; mtllib, o, g and usemtl where
 * the face sequence changes. */
#include "io/atomic.h"
#include "io/out_buffer.h"
#include "io/provenance.h"
#include "io/write.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One "TAG x y .." line of n numbers (each at most 24 bytes). */
static void put_vector(ss_out *out, const char *tag, const double *p, int n, int digits)
{
    char *q = ss_out_room(out, 96), *q0 = q;
    while (*tag) *q++ = *tag++;
    for (int k = 0; k < n; k++) {
        *q++ = ' ';
        q += ss_out_real(q, p[k], digits);
    }
    *q++ = '\n';
    ss_out_commit(out, (size_t)(q - q0));
}

/* What a corner refers to besides its vertex. */
typedef struct corner_refs {
    const uint32_t *uv;     /* per corner, or NULL */
    const uint32_t *normal; /* per corner, or NULL */
    int vertex_normals;     /* normals are per vertex: vn index = v index */
} corner_refs;

/* "f a b c ..." (1-based), each corner v, v/vt, v//vn or v/vt/vn; corners[i] are positions in
   face_verts. */
static void put_face(ss_out *out, const uint32_t *fv, const uint32_t *corners, uint32_t n, const corner_refs *cr)
{
    char *q = ss_out_room(out, 34 * (size_t)n + 2), *q0 = q;
    *q++ = 'f';
    for (uint32_t i = 0; i < n; i++) {
        uint32_t c = corners[i], v = fv[c]; /* indices < SS_MAX_INDEX: + 1 does not wrap */
        *q++ = ' ';
        q += ss_out_u32(q, v + 1);
        if (cr->uv || cr->normal || cr->vertex_normals) {
            *q++ = '/';
            if (cr->uv) q += ss_out_u32(q, cr->uv[c] + 1);
            if (cr->normal || cr->vertex_normals) {
                *q++ = '/';
                q += ss_out_u32(q, (cr->normal ? cr->normal[c] : v) + 1);
            }
        }
    }
    *q++ = '\n';
    ss_out_commit(out, (size_t)(q - q0));
}

/* "TAG NAME" when face f starts a run with another entry of the table than the face before
   (an SS_NONE entry after a named one: the statement without a name). */
static void put_change(ss_out *out, const char *tag, const uint32_t *per_face, const char *const *names, uint32_t f)
{
    if (!per_face) return;
    uint32_t cur = per_face[f];
    if (f == 0 ? cur == SS_NONE : cur == per_face[f - 1]) return;
    ss_out_bytes(out, tag, strlen(tag));
    if (cur != SS_NONE) {
        ss_out_bytes(out, " ", 1);
        ss_out_bytes(out, names[cur], strlen(names[cur]));
    }
    ss_out_bytes(out, "\n", 1);
}

ss_result ss_write_obj(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err)
{
    ss_result r = ss_write_check(m, path, err);
    if (r) return r;
    int digits = opts && opts->precision ? opts->precision : 17;
    int triangles = opts && opts->triangles;
    /* corner positions of the face (or its triangles) being written */
    uint32_t *tri = malloc(3 * (size_t)SS_MAX_FACE_SIZE * sizeof *tri);
    if (!tri) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path);
    ss_atomic_file a;
    if ((r = ss_atomic_open(&a, path, opts && opts->no_fsync, err))) {
        free(tri);
        return r;
    }
    ss_out out;
    if ((r = ss_out_open(&out, a.f, path, err))) {
        free(tri);
        ss_atomic_close(&a, 0, NULL);
        return r;
    }
    uint64_t nf_out = triangles ? ss_write_num_triangles(m) : m->num_faces;
    fprintf(a.f, "# written by subshade: %u vertices, %llu faces\n", m->num_vertices, (unsigned long long)nf_out);
    ss_write_provenance(a.f, "#", opts);
    if (m->material_library) {
        ss_out_bytes(&out, "mtllib ", 7);
        ss_out_bytes(&out, m->material_library, strlen(m->material_library));
        ss_out_bytes(&out, "\n", 1);
    }
    for (uint32_t v = 0; v < m->num_vertices && !out.failed; v++)
        put_vector(&out, "v", m->positions + 3 * (size_t)v, 3, digits);
    if (m->corner_uvs)
        for (uint32_t i = 0; i < m->num_uvs && !out.failed; i++) put_vector(&out, "vt", m->uvs + 2 * (size_t)i, 2, digits);
    uint32_t nn = m->corner_normals ? m->num_normals : m->normals ? m->num_vertices : 0;
    for (uint32_t i = 0; i < nn && !out.failed; i++) put_vector(&out, "vn", m->normals + 3 * (size_t)i, 3, digits);
    /* Smooth shading: without it Blender imports every face flat. */
    ss_out_bytes(&out, "s 1\n", 4);
    corner_refs cr = { m->corner_uvs, m->corner_normals, m->normals && !m->corner_normals };
    for (uint32_t f = 0; f < m->num_faces && !out.failed; f++) {
        put_change(&out, "o", m->face_object, m->object_names, f);
        put_change(&out, "g", m->face_group, m->group_names, f);
        put_change(&out, "usemtl", m->face_material, m->material_names, f);
        uint32_t b = m->face_start[f], k = m->face_start[f + 1] - b;
        if (triangles && k > 3) {
            uint32_t nt = ss_write_face_triangles(m, f, tri);
            for (uint32_t t = 0; t < nt; t++) put_face(&out, m->face_verts, tri + 3 * t, 3, &cr);
        } else {
            for (uint32_t i = 0; i < k; i++) tri[i] = b + i;
            put_face(&out, m->face_verts, tri, k, &cr);
        }
    }
    ss_out_close(&out);
    free(tri);
    return ss_atomic_close(&a, 1, err);
}
