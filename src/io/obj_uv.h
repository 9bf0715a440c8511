/* src/io/obj_uv.h - texture coordinates of an OBJ file: "vt" lines and the
 * vt index of each face corner ("f v/vt", "f v/vt/vn"), collected while the
 * OBJ reader reads and handed to the mesh (ss_mesh.uvs, corner_uvs) at the
 * end. */
#ifndef SS_IO_OBJ_UV_H
#define SS_IO_OBJ_UV_H
#include "subshade/mesh.h"
#include "io/text.h"

typedef struct ss_obj_uv {
    double   *uv;     size_t nuv, cap_uv;  /* 2 per vt line */
    uint32_t *corner; size_t nc, cap_c;    /* per corner read: 0-based vt index, or SS_NONE */
    uint64_t  max_ref;                     /* largest vt index referred to, + 1 */
    uint32_t  max_ref_line;
    uint32_t  faces_with, faces_without;   /* faces whose corners name a vt / none */
    uint32_t  first_without_line;
    uint32_t  face_first_corner;           /* first corner of the face being read */
} ss_obj_uv;

/* A "vt u [v [w]]" line (v defaults to 0, w is ignored). */
ss_result ss_obj_uv_vt(ss_obj_uv *u, ss_text *t, ss_error *err);
/* The vt part of face corner word w (n bytes; after the vertex index, up to
 * the next '/'), called once per corner in order; zero_based as the file's
 * vertex indices. */
ss_result ss_obj_uv_corner(ss_obj_uv *u, ss_text *t, const char *w, size_t n, int zero_based, ss_error *err);
/* Close the face being read (its corners all name a vt, or none does). */
ss_result ss_obj_uv_end_face(ss_obj_uv *u, ss_text *t, ss_error *err);
/* Move the coordinates into m when any face names a vt: every index is
 * checked against the vt lines; faces without vt get one extra value
 * (0, 0), with a warning naming the first. */
ss_result ss_obj_uv_apply(ss_obj_uv *u, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err);
void ss_obj_uv_free(ss_obj_uv *u);
#endif
