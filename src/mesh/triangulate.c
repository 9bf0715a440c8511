/* Fan triangulation of polygons, for Loop subdivision of meshes that are
 * not all triangles (see ss_mesh_triangulate in subshade/mesh.h). */
#include "subshade/mesh.h"

#include <stdlib.h>
#include <string.h>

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
    if (src->corner_uvs) { /* texture coordinates: the same values, corners as the vertices */
        dst->num_uvs = src->num_uvs;
        dst->uvs = malloc(2 * (size_t)src->num_uvs * sizeof(double) + 1);
        dst->corner_uvs = malloc(3 * nt * sizeof(uint32_t) + 1);
        if (dst->uvs) memcpy(dst->uvs, src->uvs, 2 * (size_t)src->num_uvs * sizeof(double));
    }
    if ((src->corner_uvs && (!dst->uvs || !dst->corner_uvs)) || (src->edge_sharpness && !dst->edge_sharpness) || (src->face_line && !dst->face_line) ||
        (src->vertex_sharpness && !dst->vertex_sharpness) || (src->source_name && !dst->source_name)) {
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
            if (dst->corner_uvs) {
                dst->corner_uvs[c] = src->corner_uvs[fs];
                dst->corner_uvs[c + 1] = src->corner_uvs[fs + j + 1];
                dst->corner_uvs[c + 2] = src->corner_uvs[fs + j + 2];
            }
        }
    }
    dst->face_start[t] = 3 * t;
    return SS_OK;
}
