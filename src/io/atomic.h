/* src/io/atomic.h - write a file under a temporary name in the same
 * directory and rename it into place only when complete, so that readers
 * never see a half-written file and a failed write leaves nothing behind. */
#ifndef SS_IO_ATOMIC_H
#define SS_IO_ATOMIC_H

#include "subshade/core.h"

#include <stdio.h>

typedef struct ss_atomic_file {
    FILE *f;              /* write here */
    char *tmp_path;       /* heap: "PATH.tmpXXXXXX" */
    const char *path;     /* final name (borrowed) */
} ss_atomic_file;

/* Create the temporary file.  SS_ERR_IO naming path on failure. */
ss_result ss_atomic_open(ss_atomic_file *a, const char *path, ss_error *err);
/* Flush, close and rename (ok != 0), or close and remove (ok == 0).  Returns
 * SS_ERR_IO if writing failed at any point (then nothing is left behind). */
ss_result ss_atomic_close(ss_atomic_file *a, int ok, ss_error *err);
#endif
