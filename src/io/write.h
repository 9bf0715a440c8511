/* src/io/write.h - checks shared by the OBJ and PLY writers. */
#ifndef SS_IO_WRITE_H
#define SS_IO_WRITE_H

#include "subshade/io.h"

/* Check a description before any byte is written: arrays present, offsets
 * increasing, indices in range, property names valid.  SS_ERR_ARG naming
 * path and the offending face or property. */
ss_result ss_write_check(const ss_write_mesh *m, const char *path, ss_error *err);
/* Value of property p at vertex v, as a double. */
double ss_write_prop(const ss_vertex_property *p, uint32_t v);

/* Faces written under ss_write_options.triangles: a face of k > 3 corners as k - 2
   triangles, the others as they are. */
uint64_t ss_write_num_triangles(const ss_write_mesh *m);
/* The triangles of face f (k > 3 corners) as 3 (k - 2) corner positions (indices into
   face_verts) at tri; returns k - 2.  A quad is cut along its shorter diagonal (the cut that
   bends it least), a larger polygon is a fan from its first corner. */
uint32_t ss_write_face_triangles(const ss_write_mesh *m, uint32_t f, uint32_t *tri);

/* The distinct (vertex, normal, uv) of the corners, for formats with one normal and uv per
   vertex: split vertex s stands for corner corner_of[s] (its vertex, normal and uv), corner c
   uses split vertex of_corner[c].  Split vertices are ordered by vertex, then normal index,
   then uv index; vertices no corner uses are left out.  Only for meshes with corner_normals
   or corner_uvs. */
typedef struct ss_write_split {
    uint32_t  num;
    uint32_t *of_corner; /* face_start[num_faces] entries */
    uint32_t *corner_of; /* num entries */
} ss_write_split;
ss_result ss_write_split_build(ss_write_split *s, const ss_write_mesh *m, const char *path, ss_error *err);
void ss_write_split_free(ss_write_split *s);
#endif
