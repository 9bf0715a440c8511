/* src/io/builder.h - growable vertex/face arrays that the readers fill and
 * then hand over to an ss_mesh.  Every count is checked against the limits
 * of core.h before it is exceeded. */
#ifndef SS_IO_BUILDER_H
#define SS_IO_BUILDER_H

#include "subshade/mesh.h"

typedef struct ss_builder {
    double   *pos;    size_t nv, cap_v;   /* 3 * cap_v doubles */
    uint32_t *start;  size_t nf, cap_f;   /* cap_f + 1 offsets; start[nf] = nc */
    uint32_t *line;                       /* cap_f face lines */
    uint32_t *verts;  size_t nc, cap_c;   /* corners */
} ss_builder;

/* Reserve room (a hint; growth continues past it).  SS_OK or SS_ERR_NOMEM. */
ss_result ss_builder_reserve(ss_builder *b, size_t nv, size_t nf, size_t nc);
/* Append a vertex.  SS_ERR_LIMIT past SS_MAX_INDEX vertices, or NOMEM. */
ss_result ss_builder_vertex(ss_builder *b, double x, double y, double z);
/* Append a corner to the face being built (the one after the last
 * ss_builder_end_face).  SS_ERR_LIMIT past SS_MAX_INDEX corners or
 * SS_MAX_FACE_SIZE corners in the face. */
ss_result ss_builder_corner(ss_builder *b, uint32_t v);
/* Close the face being built, recording its source line.  SS_ERR_LIMIT past
 * SS_MAX_INDEX faces. */
ss_result ss_builder_end_face(ss_builder *b, uint32_t line);
/* Corners of the face being built so far. */
size_t ss_builder_open_size(const ss_builder *b);
/* Move the arrays into m (zero-initialised) and copy name; b is left empty. */
ss_result ss_builder_finish(ss_builder *b, const char *name, ss_mesh *m, ss_error *err);
void ss_builder_free(ss_builder *b);

/* Grow *pp (pp is the address of a T* array of *cap elements of elem bytes, plus `extra` spare
 * elements) to hold at least need elements, doubling.  0 ok, -1 no memory
 * (then *p and *cap are unchanged). */
int ss_io_grow(void *pp, size_t *cap, size_t need, size_t elem, size_t extra);

/* Message for a builder failure at the reader's current place. */
const char *ss_builder_why(ss_result r);
#endif
