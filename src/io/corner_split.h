/* src/io/corner_split.h - output vertices for face-varying data: one per
 * distinct (vertex, normal index, uv index) among the face corners, as
 * formats with one index per corner (glTF, and PLY with split normals) need. */
#ifndef SS_IO_CORNER_SPLIT_H
#define SS_IO_CORNER_SPLIT_H

#include "subshade/core.h"

typedef struct ss_corner_split {
    uint32_t  num;    /* output vertices */
    uint32_t *vertex; /* num: the input vertex of each */
    uint32_t *normal; /* num: its normal index (NULL when corner_normals was NULL) */
    uint32_t *uv;     /* num: its uv index (NULL when corner_uvs was NULL) */
    uint32_t *corner; /* num_corners: the output vertex of each corner */
} ss_corner_split;

/* Fill *s (all heap; free with ss_corner_split_free) for num_corners
 * corners of face_verts (indices below num_vertices) with per-corner
 * indices corner_normals and corner_uvs (either may be NULL).  Output
 * vertices are ordered by (vertex, normal, uv); vertices no corner uses are
 * left out.  SS_ERR_NOMEM naming path; *s is then empty. */
ss_result ss_corner_split_build(ss_corner_split *s, uint32_t num_vertices, uint32_t num_corners,
                                const uint32_t *face_verts, const uint32_t *corner_normals,
                                const uint32_t *corner_uvs, const char *path, ss_error *err);
void ss_corner_split_free(ss_corner_split *s);
#endif
