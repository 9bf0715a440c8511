/* Fan triangulation of polygons, for Loop subdivision of meshes that are
 * not all triangles (see ss_mesh_triangulate in subshade/mesh.h). */
#include "subshade/mesh.h"

#include <stdlib.h>
#include <string.h>

/* A copy of n elements of size bytes (NULL stays NULL); 0, or -1 out of memory. */
static int dup(void *dst_ptr, const void *src, size_t n, size_t size)
{
    void *d = NULL;
    if (src) {
        if (!(d = malloc(n * size + 1))) return -1;
        memcpy(d, src, n * size);
    }
    memcpy(dst_ptr, &d, sizeof d);
    return 0;
}

/* Room for n indices when present is non-NULL (else NULL); 0, or -1 out of memory. */
static int room(uint32_t **dst, const void *present, uint64_t n)
{
    *dst = present ? malloc((size_t)n * sizeof **dst + 1) : NULL;
    return present && !*dst ? -1 : 0;
}

static int dup_names(char ***dst, char *const *src, uint32_t n)
{
    if (dup(dst, src, n, sizeof *src)) return -1;
    for (uint32_t i = 0; *dst && i < n; i++) (*dst)[i] = NULL;
    for (uint32_t i = 0; *dst && i < n; i++)
        if (dup(&(*dst)[i], src[i], strlen(src[i]) + 1, 1)) return -1;
    return 0;
}

/* The value arrays, name tables and room for the per-corner and per-face indices of nt
   triangles (filled by fan_assets). */
static int copy_assets(ss_mesh *dst, const ss_mesh *src, uint64_t nt)
{
    dst->num_uvs = src->num_uvs;
    dst->num_normals = src->num_normals;
    dst->num_materials = src->num_materials;
    dst->num_groups = src->num_groups;
    dst->num_objects = src->num_objects;
    return dup(&dst->uvs, src->uvs, 2 * (size_t)src->num_uvs, sizeof *src->uvs) ||
           room(&dst->corner_uvs, src->corner_uvs, 3 * nt) ||
           dup(&dst->normals, src->normals, 3 * (size_t)src->num_normals, sizeof *src->normals) ||
           room(&dst->corner_normals, src->corner_normals, 3 * nt) ||
           dup_names(&dst->material_names, src->material_names, src->num_materials) ||
           room(&dst->face_material, src->face_material, nt) ||
           dup_names(&dst->group_names, src->group_names, src->num_groups) ||
           room(&dst->face_group, src->face_group, nt) ||
           dup_names(&dst->object_names, src->object_names, src->num_objects) ||
           room(&dst->face_object, src->face_object, nt) ||
           dup(&dst->material_library, src->material_library,
               src->material_library ? strlen(src->material_library) + 1 : 0, 1);
}

/* Triangle t of polygon f, corners (first, c1, c1 + 1) with c1 = fs + j + 1: its corners keep
   their uvs and normals, the triangle its polygon's material, group and object. */
static void fan_assets(ss_mesh *dst, const ss_mesh *src, uint32_t f, uint32_t t, uint32_t fj)
{
    uint32_t first = src->face_start[f], c = 3 * t;
    const uint32_t *from[2] = { src->corner_uvs, src->corner_normals };
    uint32_t *to[2] = { dst->corner_uvs, dst->corner_normals };
    for (int k = 0; k < 2; k++)
        if (from[k]) to[k][c] = from[k][first], to[k][c + 1] = from[k][fj + 1], to[k][c + 2] = from[k][fj + 2];
    if (src->face_material) dst->face_material[t] = src->face_material[f];
    if (src->face_group) dst->face_group[t] = src->face_group[f];
    if (src->face_object) dst->face_object[t] = src->face_object[f];
}

ss_result ss_mesh_triangulate(ss_mesh *dst, const ss_mesh *src, ss_error *err)
{
    memset(dst, 0, sizeof *dst);
    uint64_t nt = 0;
    for (uint32_t f = 0; f < src->num_faces; f++) {
        uint32_t k = src->face_start[f + 1] - src->face_start[f];
        if (k < 3) return ss_error_set(err, SS_ERR_TOPOLOGY, "face %u has %u corners", f, k);
        nt += k - 2;
    }
    if (3 * nt > SS_MAX_INDEX)
        return ss_error_set(err, SS_ERR_LIMIT, "triangulating %u faces gives more than %u corners", src->num_faces,
                            SS_MAX_INDEX);
    ss_result r = ss_mesh_alloc(dst, src->num_vertices, (uint32_t)nt, (uint32_t)(3 * nt), err);
    if (r != SS_OK) return r;
    memcpy(dst->positions, src->positions, (size_t)src->num_vertices * 3 * sizeof(double));
    dst->crease_method = src->crease_method;
    dst->boundary_request = src->boundary_request;
    dst->boundary_request_line = src->boundary_request_line;
    if (src->edge_sharpness) dst->edge_sharpness = calloc(3 * nt + 1, sizeof(float));
    if (src->face_line) dst->face_line = calloc(nt + 1, sizeof(uint32_t));
    if (src->vertex_sharpness) {
        dst->vertex_sharpness = malloc((size_t)src->num_vertices * sizeof(float) + 1);
        if (dst->vertex_sharpness)
            memcpy(dst->vertex_sharpness, src->vertex_sharpness, (size_t)src->num_vertices * sizeof(float));
    }
    if (src->source_name) {
        size_t n = strlen(src->source_name) + 1;
        if ((dst->source_name = malloc(n))) memcpy(dst->source_name, src->source_name, n);
    }
    if ((src->edge_sharpness && !dst->edge_sharpness) || (src->face_line && !dst->face_line) ||
        (src->vertex_sharpness && !dst->vertex_sharpness) || (src->source_name && !dst->source_name) ||
        copy_assets(dst, src, nt)) {
        ss_mesh_free(dst);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory triangulating %u faces", src->num_faces);
    }
    uint32_t t = 0;
    for (uint32_t f = 0; f < src->num_faces; f++) {
        uint32_t fs = src->face_start[f], k = src->face_start[f + 1] - fs;
        /* triangle j = (0, j+1, j+2): its edge 1 is polygon edge j+1; edge 0 is
         * polygon edge 0 for the first triangle, edge 2 the last polygon edge
         * for the last; the other edges are new diagonals (sharpness 0) */
        for (uint32_t j = 0; j + 2 < k; j++, t++) {
            uint32_t c = 3 * t;
            dst->face_start[t] = c;
            dst->face_verts[c] = src->face_verts[fs];
            dst->face_verts[c + 1] = src->face_verts[fs + j + 1];
            dst->face_verts[c + 2] = src->face_verts[fs + j + 2];
            if (dst->edge_sharpness) {
                dst->edge_sharpness[c] = j == 0 ? src->edge_sharpness[fs] : 0.0f;
                dst->edge_sharpness[c + 1] = src->edge_sharpness[fs + j + 1];
                dst->edge_sharpness[c + 2] = j + 3 == k ? src->edge_sharpness[fs + k - 1] : 0.0f;
            }
            if (dst->face_line) dst->face_line[t] = src->face_line[f];
            fan_assets(dst, src, f, t, fs + j);
        }
    }
    dst->face_start[t] = 3 * t;
    return SS_OK;
}
