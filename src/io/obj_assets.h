/* src/io/obj_assets.h - what an OBJ file says beside the geometry: authored normals ("vn" and
 * the vn index of "f v//vn" / "f v/vt/vn"), "usemtl", "g", "o" and "mtllib".  Collected while
 * reading, checked and moved into the mesh at the end (an index may refer to a later line). */
#ifndef SS_IO_OBJ_ASSETS_H
#define SS_IO_OBJ_ASSETS_H

#include "io/text.h"
#include "subshade/mesh.h"

enum { SS_OBJ_MATERIAL, SS_OBJ_GROUP, SS_OBJ_OBJECT, SS_OBJ_TABLES };

typedef struct ss_obj_names {   /* distinct names in order of first use, with a hash index */
    char    **names;  size_t n, cap;
    uint32_t *slot;   size_t nslot;   /* open addressing: name index + 1, 0 empty */
} ss_obj_names;

typedef struct ss_obj_assets {
    double   *nrm;  size_t nn, cap_n;   /* vn values, 3 per entry */
    uint32_t *cn;   size_t ncn, cap_cn; /* per corner: 0-based vn index or SS_NONE (NULL until the
                                           first corner with one) */
    size_t    with_normal;              /* corners that name a normal */
    ss_obj_names tab[SS_OBJ_TABLES];
    uint32_t  cur[SS_OBJ_TABLES];       /* current entry, SS_NONE before the first statement */
    uint32_t *face[SS_OBJ_TABLES];      /* per face (NULL until the first statement of its kind) */
    size_t    nf, cap_f[SS_OBJ_TABLES];
    char     *mtllib;
} ss_obj_assets;

/* Statement w[0..n) when it is one of vn usemtl g o mtllib: reads the rest of the line,
 * sets *res and returns 1; 0 for other statements. */
int ss_obj_assets_statement(ss_obj_assets *a, ss_text *t, const char *w, size_t n, ss_result *res, ss_error *err);
/* After a corner word w[0..n) was added: its vn part, if any (zero_based: the "OFF 0"
 * dialect); corners counts the corners read so far, this one included. */
ss_result ss_obj_assets_corner(ss_obj_assets *a, ss_text *t, const char *w, size_t n, int zero_based,
                               size_t corners, ss_error *err);
/* After a face was closed. */
ss_result ss_obj_assets_end_face(ss_obj_assets *a, ss_text *t, ss_error *err);
/* Check the normal indices (errors name the face's line) and move everything into m; normals
 * named by some corners only are dropped with a warning. */
ss_result ss_obj_assets_finish(ss_obj_assets *a, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err);
void ss_obj_assets_free(ss_obj_assets *a);
#endif
