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
#endif
