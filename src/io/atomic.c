/* Temporary-name-then-rename output files (see atomic.h). */
#include "io/atomic.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

ss_result ss_atomic_open(ss_atomic_file *a, const char *path, ss_error *err)
{
    memset(a, 0, sizeof *a);
    a->path = path;
    size_t n = strlen(path);
    if (!(a->tmp_path = malloc(n + sizeof ".tmpXXXXXX")))
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path);
    memcpy(a->tmp_path, path, n);
    memcpy(a->tmp_path + n, ".tmpXXXXXX", sizeof ".tmpXXXXXX");
    int fd = mkstemp(a->tmp_path);
    if (fd < 0) {
        int e = errno;
        free(a->tmp_path);
        a->tmp_path = NULL;
        return ss_error_set(err, SS_ERR_IO, "%s: cannot create: %s", path, strerror(e));
    }
    /* mkstemp makes the file private; output meshes are ordinary files. */
    (void)fchmod(fd, 0644);
    if (!(a->f = fdopen(fd, "wb"))) {
        int e = errno;
        close(fd);
        unlink(a->tmp_path);
        free(a->tmp_path);
        a->tmp_path = NULL;
        return ss_error_set(err, SS_ERR_IO, "%s: cannot create: %s", path, strerror(e));
    }
    setvbuf(a->f, NULL, _IOFBF, 1 << 20); /* writers emit many small pieces */
    return SS_OK;
}

ss_result ss_atomic_close(ss_atomic_file *a, int ok, ss_error *err)
{
    ss_result r = SS_OK;
    if (!a->f) return ss_error_set(err, SS_ERR_IO, "%s: not open", a->path);
    int failed = ferror(a->f);
    int e = errno;
    if (fclose(a->f) != 0 && !failed) { failed = 1; e = errno; }
    a->f = NULL;
    if (ok && failed) r = ss_error_set(err, SS_ERR_IO, "%s: write failed: %s", a->path, strerror(e));
    if (ok && !failed && rename(a->tmp_path, a->path) != 0) {
        r = ss_error_set(err, SS_ERR_IO, "%s: cannot rename the finished file into place: %s", a->path, strerror(errno));
        failed = 1;
    }
    if (!ok || failed) unlink(a->tmp_path);
    free(a->tmp_path);
    a->tmp_path = NULL;
    return r;
}
