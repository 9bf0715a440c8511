/* ss_mesh allocation, release and copying (see subshade/mesh.h). */
#include "subshade/mesh.h"

#include <stdlib.h>
#include <string.h>

/* calloc that never returns NULL for a zero count (so "allocated" and
 * "absent" stay distinguishable) and checks n * size for overflow. */
static void *alloc_zero(size_t n, size_t size)
{
    if (n && size > SIZE_MAX / n) return NULL;
    return calloc(n ? n : 1, size);
}

ss_result ss_mesh_alloc(ss_mesh *m, uint32_t nv, uint32_t nf, uint32_t nc, ss_error *err)
{
    memset(m, 0, sizeof *m);
    if (nv > SS_MAX_INDEX || nf > SS_MAX_INDEX || nc > SS_MAX_INDEX)
        return ss_error_set(err, SS_ERR_LIMIT, "mesh of %u vertices, %u faces, %u corners exceeds the limit %u",
                            nv, nf, nc, SS_MAX_INDEX);
    m->positions = alloc_zero(3 * (size_t)nv, sizeof *m->positions);
    m->face_start = alloc_zero((size_t)nf + 1, sizeof *m->face_start);
    m->face_verts = alloc_zero(nc, sizeof *m->face_verts);
    if (!m->positions || !m->face_start || !m->face_verts) {
        ss_mesh_free(m);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for a mesh of %u vertices and %u faces", nv, nf);
    }
    m->num_vertices = nv;
    m->num_faces = nf;
    m->face_start[nf] = nc;
    return SS_OK;
}

static void free_names(char **names, uint32_t n)
{
    if (!names) return;
    for (uint32_t i = 0; i < n; i++) free(names[i]);
    free(names);
}

void ss_mesh_free(ss_mesh *m)
{
    if (!m) return;
    free(m->positions);
    free(m->face_start);
    free(m->face_verts);
    free(m->edge_sharpness);
    free(m->vertex_sharpness);
    free(m->face_line);
    free(m->source_name);
    free(m->uvs);
    free(m->corner_uvs);
    free(m->normals);
    free(m->corner_normals);
    free_names(m->material_names, m->num_materials);
    free(m->face_material);
    free_names(m->group_names, m->num_groups);
    free(m->face_group);
    free_names(m->object_names, m->num_objects);
    free(m->face_object);
    free(m->material_library);
    memset(m, 0, sizeof *m);
}

/* Copy n elements of size bytes from src (NULL stays NULL); 0 on success. */
static int dup_array(void *dst_ptr, const void *src, size_t n, size_t size)
{
    void *d = NULL;
    if (src) {
        if (!(d = alloc_zero(n, size))) return -1;
        if (n) memcpy(d, src, n * size);
    }
    memcpy(dst_ptr, &d, sizeof d);
    return 0;
}

static int dup_string(char **dst, const char *src)
{
    return dup_array(dst, src, src ? strlen(src) + 1 : 0, 1);
}

/* Copy a table of n strings (NULL stays NULL); 0 on success, partial copies are freed. */
static int dup_names(char ***dst, char *const *src, uint32_t n)
{
    *dst = NULL;
    if (!src) return 0;
    char **d = alloc_zero(n ? n : 1, sizeof *d);
    if (!d) return -1;
    for (uint32_t i = 0; i < n; i++)
        if (dup_string(&d[i], src[i])) {
            free_names(d, i);
            return -1;
        }
    *dst = d;
    return 0;
}

ss_result ss_mesh_copy(ss_mesh *dst, const ss_mesh *src, ss_error *err)
{
    memset(dst, 0, sizeof *dst);
    size_t nv = src->num_vertices, nf = src->num_faces;
    size_t nc = src->face_start ? src->face_start[nf] : 0;
    dst->num_vertices = src->num_vertices;
    dst->num_faces = src->num_faces;
    dst->crease_method = src->crease_method;
    dst->boundary_request = src->boundary_request;
    dst->boundary_request_line = src->boundary_request_line;
    dst->num_uvs = src->num_uvs;
    dst->num_normals = src->num_normals;
    dst->num_materials = src->num_materials;
    dst->num_groups = src->num_groups;
    dst->num_objects = src->num_objects;
    if (dup_array(&dst->positions, src->positions, 3 * nv, sizeof *src->positions) ||
        dup_array(&dst->face_start, src->face_start, nf + 1, sizeof *src->face_start) ||
        dup_array(&dst->face_verts, src->face_verts, nc, sizeof *src->face_verts) ||
        dup_array(&dst->edge_sharpness, src->edge_sharpness, nc, sizeof *src->edge_sharpness) ||
        dup_array(&dst->vertex_sharpness, src->vertex_sharpness, nv, sizeof *src->vertex_sharpness) ||
        dup_array(&dst->face_line, src->face_line, nf, sizeof *src->face_line) ||
        dup_string(&dst->source_name, src->source_name) ||
        dup_array(&dst->uvs, src->uvs, 2 * (size_t)src->num_uvs, sizeof *src->uvs) ||
        dup_array(&dst->corner_uvs, src->corner_uvs, nc, sizeof *src->corner_uvs) ||
        dup_array(&dst->normals, src->normals, 3 * (size_t)src->num_normals, sizeof *src->normals) ||
        dup_array(&dst->corner_normals, src->corner_normals, nc, sizeof *src->corner_normals) ||
        dup_names(&dst->material_names, src->material_names, src->num_materials) ||
        dup_array(&dst->face_material, src->face_material, nf, sizeof *src->face_material) ||
        dup_names(&dst->group_names, src->group_names, src->num_groups) ||
        dup_array(&dst->face_group, src->face_group, nf, sizeof *src->face_group) ||
        dup_names(&dst->object_names, src->object_names, src->num_objects) ||
        dup_array(&dst->face_object, src->face_object, nf, sizeof *src->face_object) ||
        dup_string(&dst->material_library, src->material_library)) {
        ss_mesh_free(dst);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory copying a mesh of %u vertices and %u faces",
                            src->num_vertices, src->num_faces);
    }
    return SS_OK;
}
