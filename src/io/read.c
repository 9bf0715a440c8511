/* Reader dispatch by content and extension, and whole-file loading. */
#include "subshade/io.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* Case-insensitive extension test on a path ("x.OBJ" has ".obj"). */
static int has_ext(const char *name, const char *ext)
{
    if (!name) return 0;
    size_t n = strlen(name), e = strlen(ext);
    return n > e && !strcasecmp(name + n - e, ext);
}

static int starts_ply(const char *buf, size_t len)
{
    return len >= 4 && !memcmp(buf, "ply", 3) && (buf[3] == '\n' || buf[3] == '\r');
}

/* First word is an OFF keyword ([ST][C][N]OFF, possibly 4OFF / nOFF), after
 * an optional byte-order mark and comment lines are not considered. */
static int starts_off(const char *buf, size_t len)
{
    size_t i = 0;
    if (len >= 3 && !memcmp(buf, "\xEF\xBB\xBF", 3)) i = 3;
    size_t j = i;
    while (j < len && j - i < 8 && strchr("STCN4nOF", buf[j]) && buf[j]) j++;
    return j - i >= 3 && !memcmp(buf + j - 3, "OFF", 3) && (j == len || strchr(" \t\r\n", buf[j]));
}

ss_result ss_read_mesh_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                              ss_warnings *w, ss_error *err)
{
    if (starts_ply(buf, len) || has_ext(name, ".ply")) return ss_read_ply_memory(buf, len, name, out, w, err);
    if (has_ext(name, ".obj")) return ss_read_obj_memory(buf, len, name, out, w, err);
    if (has_ext(name, ".off") || starts_off(buf, len)) return ss_read_off_memory(buf, len, name, out, w, err);
    return ss_read_obj_memory(buf, len, name, out, w, err);
}

ss_result ss_read_mesh(const char *path, ss_mesh *out, ss_warnings *w, ss_error *err)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (!f && errno == ENOMEM) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory opening the file", path);
    if (!f) return ss_error_set(err, SS_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    /* Start with the size fstat reports (one allocation for a regular
     * file), but keep reading in growing chunks so that pipes and files that
     * change size while being read are handled too. */
    struct stat st;
    size_t cap = 1 << 16, len = 0;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 &&
        (uint64_t)st.st_size < (uint64_t)SIZE_MAX - 1)
        cap = (size_t)st.st_size + 1; /* +1: reaching the end needs one more fread */
    char *buf = malloc(cap);
    ss_result r = SS_OK;
    while (buf) {
        if (len == cap) {
            char *nb = cap <= SIZE_MAX / 2 ? realloc(buf, cap * 2) : NULL;
            if (!nb) { free(buf); buf = NULL; break; }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0) break;
    }
    if (!buf) r = ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory reading the file", path);
    else if (ferror(f)) r = ss_error_set(err, SS_ERR_IO, "%s: read error: %s", path, strerror(errno));
    fclose(f);
    if (!r) r = ss_read_mesh_memory(buf, len, path, out, w, err);
    free(buf);
    return r;
}
