/* src/io/atomic.h - write a file under a temporary name in the same
 * directory and rename it into place only when complete, so that readers
 * never see a half-written file and a failed write leaves nothing behind.
 *
 * The rules (documented for users in include/subshade/io.h):
 *   - temporary name: "NAME.tmp-PID-XXXXXX" beside NAME (NAME shortened when
 *     the whole would pass the file-name limit), mode 0666 & ~umask, or the
 *     mode of the file it replaces;
 *   - a temporary of this form whose process no longer runs (a SIGKILL
 *     leftover) is removed when the same output is written again; so is one
 *     whose PID now belongs to another process: the writer holds an fcntl
 *     write lock on its temporary until it closes it, and an unlocked one
 *     last written 10 s ago or earlier is a leftover;
 *   - SIGTERM, SIGINT, SIGHUP, SIGQUIT and SIGXFSZ, when their action is the
 *     default, first remove the temporaries being written, then act as
 *     before (a handler installed on the first open);
 *   - the data is fsync'ed before the rename (and the directory after it)
 *     unless no_sync;
 *   - a symbolic link at NAME is followed: its target is replaced (or made); a
 *     device, FIFO or socket is written straight into (no temporary, no
 *     rename); a directory is refused. */
#ifndef SS_IO_ATOMIC_H
#define SS_IO_ATOMIC_H

#include "subshade/core.h"

#include <stdio.h>

typedef struct ss_atomic_file {
    FILE *f;              /* write here */
    char *tmp_path;       /* heap: the temporary, NULL when writing into a device or FIFO */
    char *path;           /* heap: final name, symbolic links resolved */
    const char *name;     /* the name given (borrowed), for messages */
    int slot;             /* signal-cleanup slot, -1 when none */
    int no_sync;          /* skip fsync */
} ss_atomic_file;

/* Refuse an output path that cannot be written, before any work: a
 * directory, a missing or unwritable directory (also where a link points).  SS_OK or
 * SS_ERR_IO naming path. */
ss_result ss_atomic_check(const char *path, ss_error *err);
/* Create the temporary file.  no_sync: skip fsync at close.  SS_ERR_IO (or
 * SS_ERR_NOMEM) naming path on failure. */
ss_result ss_atomic_open(ss_atomic_file *a, const char *path, int no_sync, ss_error *err);
/* Flush, sync, close and rename (ok != 0), or close and remove (ok == 0).
 * Returns SS_ERR_IO if writing failed at any point (then nothing is left
 * behind). */
ss_result ss_atomic_close(ss_atomic_file *a, int ok, ss_error *err);
#endif
