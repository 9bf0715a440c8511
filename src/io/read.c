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

static int has_at(const char *buf, size_t len, size_t at, const char *s)
{
    size_t n = strlen(s);
    return len >= at + n && !memcmp(buf + at, s, n);
}

/* A format subshade does not read, recognised by its first bytes: its
 * name, or NULL. */
static const char *other_format(const char *buf, size_t len)
{
    const unsigned char *u = (const unsigned char *)buf;
    if (len >= 2 && ((u[0] == 0xFF && u[1] == 0xFE) || (u[0] == 0xFE && u[1] == 0xFF)))
        return "UTF-16 text (save it as UTF-8)";
    /* UTF-16 without a byte-order mark: ASCII with every other byte zero */
    if (len >= 8 && ((!u[1] && !u[3] && !u[5] && !u[7] && u[0] && u[2] && u[4] && u[6]) ||
                     (!u[0] && !u[2] && !u[4] && !u[6] && u[1] && u[3] && u[5] && u[7])))
        return "UTF-16 text (save it as UTF-8)";
    if (has_at(buf, len, 0, "glTF")) return "binary glTF (GLB)";
    if (has_at(buf, len, 0, "Kaydara FBX Binary")) return "FBX";
    if (len >= 2 && u[0] == 0x1F && u[1] == 0x8B) return "gzip-compressed data (uncompress it first)";
    if (has_at(buf, len, 0, "PK\x03\x04")) return "a zip archive (extract it first)";
    if (len >= 84) { /* binary STL: 80-byte header, triangle count, 50 bytes a triangle */
        uint32_t n = (uint32_t)u[80] | (uint32_t)u[81] << 8 | (uint32_t)u[82] << 16 | (uint32_t)u[83] << 24;
        if ((uint64_t)len == 84 + 50 * (uint64_t)n) return "binary STL";
    }
    size_t i = has_at(buf, len, 0, "\xEF\xBB\xBF") ? 3 : 0;
    while (i < len && strchr(" \t\r\n", buf[i]) && buf[i]) i++;
    if (has_at(buf, len, i, "solid") && (len == i + 5 || strchr(" \t\r\n", buf[i + 5]))) {
        /* ASCII STL: "solid NAME" then "facet normal" */
        size_t scan = len < 4096 ? len : 4096;
        for (size_t k = i; k + 5 <= scan; k++)
            if (!memcmp(buf + k, "facet", 5)) return "ASCII STL";
    }
    if (i < len && buf[i] == '{') {
        size_t scan = len < 65536 ? len : 65536;
        for (size_t k = i; k + 7 <= scan; k++)
            if (!memcmp(buf + k, "\"asset\"", 7)) return "glTF (JSON)";
    }
    if (has_at(buf, len, i, "<?xml") || has_at(buf, len, i, "<COLLADA")) {
        size_t scan = len < 4096 ? len : 4096;
        for (size_t k = i; k + 7 <= scan; k++)
            if (!memcmp(buf + k, "COLLADA", 7)) return "COLLADA";
        return "XML";
    }
    return NULL;
}

ss_result ss_read_mesh_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                              ss_warnings *w, ss_error *err)
{
    const char *other = starts_ply(buf, len) ? NULL : other_format(buf, len);
    if (other) {
        memset(out, 0, sizeof *out);
        return ss_error_set(err, SS_ERR_UNSUPPORTED, "%s: this looks like %s, which subshade does not read "
                            "(it reads OBJ, PLY and OFF)", name ? name : "<memory>", other);
    }
    const char *nul = starts_ply(buf, len) ? NULL : memchr(buf, 0, len);
    if (nul) {
        unsigned long line = 1;
        for (const char *p = buf; p < nul; p++) line += *p == '\n';
        memset(out, 0, sizeof *out);
        return ss_error_set(err, SS_ERR_PARSE, "%s:%lu: a NUL byte (offset %zu): binary data where OBJ or OFF "
                            "text was expected", name ? name : "<memory>", line, (size_t)(nul - buf));
    }
    if (starts_ply(buf, len) || has_ext(name, ".ply")) return ss_read_ply_memory(buf, len, name, out, w, err);
    if (has_ext(name, ".obj")) return ss_read_obj_memory(buf, len, name, out, w, err);
    if (has_ext(name, ".off") || starts_off(buf, len)) return ss_read_off_memory(buf, len, name, out, w, err);
    return ss_read_obj_memory(buf, len, name, out, w, err);
}

ss_result ss_read_mesh(const char *path, ss_mesh *out, ss_warnings *w, ss_error *err)
{
    return ss_read_mesh_limited(path, 0, out, w, err);
}

ss_result ss_read_mesh_limited(const char *path, uint64_t max_bytes, ss_mesh *out, ss_warnings *w,
                               ss_error *err)
{
    memset(out, 0, sizeof *out);
    if (max_bytes >= SIZE_MAX / 2) max_bytes = 0; /* no memory could hold more: no limit */
    FILE *f = fopen(path, "rb");
    if (!f && errno == ENOMEM) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory opening the file", path);
    if (!f) return ss_error_set(err, SS_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    /* Start with the size fstat reports (one allocation for a regular
     * file), but keep reading in growing chunks so that pipes and files that
     * change size while being read are handled too. */
    struct stat st;
    size_t cap = 1 << 16, len = 0;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 &&
        (uint64_t)st.st_size < (uint64_t)SIZE_MAX - 1) {
        if (max_bytes && (uint64_t)st.st_size > max_bytes) {
            fclose(f);
            return ss_error_set(err, SS_ERR_LIMIT, "%s: the file's %llu bytes are above the memory budget of %llu bytes",
                                path, (unsigned long long)st.st_size, (unsigned long long)max_bytes);
        }
        cap = (size_t)st.st_size + 1; /* +1: reaching the end needs one more fread */
    }
    if (max_bytes && cap > max_bytes) cap = (size_t)max_bytes + 1;
    char *buf = malloc(cap);
    ss_result r = SS_OK;
    while (buf) {
        if (max_bytes && len > max_bytes) {
            r = ss_error_set(err, SS_ERR_LIMIT, "%s: more than the memory budget of %llu bytes arrived, and "
                             "the input goes on", path, (unsigned long long)max_bytes);
            break;
        }
        if (len == cap) {
            size_t ncap = cap <= SIZE_MAX / 2 ? cap * 2 : 0;
            if (max_bytes && ncap > max_bytes + 1) ncap = (size_t)max_bytes + 1;
            char *nb = ncap ? realloc(buf, ncap) : NULL;
            if (!nb) { free(buf); buf = NULL; break; }
            buf = nb;
            cap = ncap;
        }
        size_t got = fread(buf + len, 1, cap - len, f);
        /* text formats hold no NUL: stop at binary data (/dev/zero) and let the reader say where */
        int binary = !starts_ply(buf, len + got) && memchr(buf + len, 0, got);
        len += got;
        if (got == 0 || binary) break;
    }
    if (r) ;
    else if (!buf) r = ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory reading the file", path);
    else if (ferror(f)) r = ss_error_set(err, SS_ERR_IO, "%s: read error: %s", path, strerror(errno));
    fclose(f);
    if (!r) r = ss_read_mesh_memory(buf, len, path, out, w, err);
    free(buf);
    return r;
}
