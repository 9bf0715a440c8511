/* src/io/obj_sharp.h - sharpness statements of OBJ files: OpenSubdiv's
 * "t crease" / "t corner" / "t creasemethod" / "t interpolateboundary" tags
 * and the ssss viewer's "fs" / "as" face lines.  They are collected while
 * reading and applied to the finished mesh, because they may refer to faces
 * and vertices that come later in the file. */
#ifndef SS_IO_OBJ_SHARP_H
#define SS_IO_OBJ_SHARP_H

#include "io/text.h"
#include "subshade/mesh.h"

typedef struct ss_sharp_rec {   /* one fs / as line */
    uint32_t line, k;           /* source line; values per face */
    uint32_t repeat;            /* faces covered (1 for fs) */
    size_t   first;             /* index of its first value in vals */
} ss_sharp_rec;

typedef struct ss_sharp_tag {   /* one crease edge or corner vertex */
    uint32_t line, v0, v1;      /* v1 unused for corners */
    float    s;
} ss_sharp_tag;

typedef struct ss_sharp {
    ss_sharp_rec *recs;     size_t nrec, cap_rec;
    float        *vals;     size_t nval, cap_val;
    ss_sharp_tag *creases;  size_t ncrease, cap_crease;
    ss_sharp_tag *corners;  size_t ncorner, cap_corner;
    int64_t      *tmp_i;    size_t cap_tmp_i;   /* a tag's integers while parsing */
    float        *tmp_f;    size_t cap_tmp_f;   /* a tag's floats */
    ss_crease_method    crease_method;          /* "t creasemethod" */
    ss_boundary_request boundary;               /* "t interpolateboundary" */
    uint32_t            boundary_line;
} ss_sharp;

/* The rest of an "fs" (is_as = 0) or "as" line, cursor after the keyword. */
ss_result ss_sharp_face_line(ss_sharp *s, ss_text *t, int is_as, ss_warnings *w, ss_error *err);
/* The rest of a "t" line. Unknown tags are ignored with a warning naming them. */
ss_result ss_sharp_tag_line(ss_sharp *s, ss_text *t, ss_warnings *w, ss_error *err);
/* Fill m->edge_sharpness / vertex_sharpness (allocated only when some
 * statement was read) and the mesh's crease method and boundary request;
 * name is the file name for messages. */
ss_result ss_sharp_apply(const ss_sharp *s, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err);
void ss_sharp_free(ss_sharp *s);
#endif
