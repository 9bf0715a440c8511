/* src/io/provenance.h - the provenance lines of the text headers (OBJ
 * comments, PLY header comments) from ss_write_options. */
#ifndef SS_IO_PROVENANCE_H
#define SS_IO_PROVENANCE_H

#include "subshade/io.h"

#include <stdio.h>

/* "PREFIX generator: G" and "PREFIX command: C" lines, each only when its
 * field is set; control characters become spaces (one line each).  o may
 * be NULL (nothing written). */
void ss_write_provenance(FILE *f, const char *prefix, const ss_write_options *o);
#endif
