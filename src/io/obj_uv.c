/* OBJ texture coordinates (see obj_uv.h). */
#include "io/obj_uv.h"
#include "io/builder.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

ss_result ss_obj_uv_vt(ss_obj_uv *u, ss_text *t, ss_error *err)
{
    double x[2] = { 0.0, 0.0 };
    int got = 0;
    while (ss_text_more(t)) {
        double d;
        if (ss_text_double(t, &d)) return ss_text_error(t, err, SS_ERR_PARSE, "'vt': coordinate %d is not a number", got + 1);
        if (!isfinite(d) || fabs(d) > SS_IO_MAX_COORD)
            return ss_text_error(t, err, SS_ERR_PARSE, "'vt': coordinate %d (%g) is not finite or beyond 1e15", got + 1, d);
        if (got < 2) x[got] = d;
        if (++got > 3) return ss_text_error(t, err, SS_ERR_PARSE, "'vt' takes at most 3 coordinates");
    }
    if (!got) return ss_text_error(t, err, SS_ERR_PARSE, "'vt' needs a coordinate");
    if (u->nuv >= SS_MAX_INDEX) return ss_text_error(t, err, SS_ERR_LIMIT, "more than %u 'vt' lines", SS_MAX_INDEX);
    if (ss_io_grow(&u->uv, &u->cap_uv, 2 * (u->nuv + 1), sizeof *u->uv, 0))
        return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory for texture coordinates");
    u->uv[2 * u->nuv] = x[0];
    u->uv[2 * u->nuv + 1] = x[1];
    u->nuv++;
    return SS_OK;
}

ss_result ss_obj_uv_corner(ss_obj_uv *u, ss_text *t, const char *w, size_t n, int zero_based, ss_error *err)
{
    size_t i = 0, j;
    while (i < n && w[i] != '/') i++;
    uint32_t idx = SS_NONE;
    if (i < n) {
        j = ++i;
        while (j < n && w[j] != '/') j++;
        if (j > i) { /* "v/vt" or "v/vt/vn" ("v//vn" names none) */
            int64_t x;
            if (ss_word_i64(w + i, j - i, &x))
                return ss_text_error(t, err, SS_ERR_PARSE, "bad texture coordinate index in '%.*s'", (int)(n < 40 ? n : 40), w);
            if (x < 0) { /* relative to the vt lines read so far */
                if (-x > (int64_t)u->nuv)
                    return ss_text_error(t, err, SS_ERR_PARSE,
                                         "relative texture coordinate index %lld reaches before the first 'vt' (%zu read so far)",
                                         (long long)x, u->nuv);
                x += (int64_t)u->nuv;
            } else if (!zero_based) {
                if (x == 0)
                    return ss_text_error(t, err, SS_ERR_PARSE, "texture coordinate index 0 is invalid (OBJ indices start at 1)");
                x--;
            }
            if (x >= (int64_t)SS_MAX_INDEX)
                return ss_text_error(t, err, SS_ERR_LIMIT, "texture coordinate index %lld exceeds the limit", (long long)x);
            idx = (uint32_t)x;
            if ((uint64_t)x + 1 > u->max_ref) {
                u->max_ref = (uint64_t)x + 1;
                u->max_ref_line = t->line;
            }
        }
    }
    if (u->nc >= SS_MAX_INDEX) return ss_text_error(t, err, SS_ERR_LIMIT, "more than %u face corners", SS_MAX_INDEX);
    if (ss_io_grow(&u->corner, &u->cap_c, u->nc + 1, sizeof *u->corner, 0))
        return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory for texture coordinate indices");
    u->corner[u->nc++] = idx;
    return SS_OK;
}

ss_result ss_obj_uv_end_face(ss_obj_uv *u, ss_text *t, ss_error *err)
{
    size_t with = 0, k = u->nc - u->face_first_corner;
    for (size_t c = u->face_first_corner; c < u->nc; c++) with += u->corner[c] != SS_NONE;
    u->face_first_corner = (uint32_t)u->nc;
    if (with && with != k)
        return ss_text_error(t, err, SS_ERR_PARSE, "face names texture coordinates at %zu of its %zu corners", with, k);
    if (with) u->faces_with++;
    else if (k) {
        if (!u->faces_without++) u->first_without_line = t->line;
    }
    return SS_OK;
}

ss_result ss_obj_uv_apply(ss_obj_uv *u, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err)
{
    if (!u->faces_with) return SS_OK; /* no texture coordinates (vt lines alone are not used) */
    if (u->max_ref > u->nuv)
        return ss_error_set(err, SS_ERR_PARSE, "%s:%u: texture coordinate index %llu, but the file has %zu 'vt' lines",
                            name, (unsigned)u->max_ref_line, (unsigned long long)u->max_ref, u->nuv);
    uint32_t nc = m->face_start[m->num_faces];
    if (u->nc != nc) return ss_error_set(err, SS_ERR_PARSE, "%s: texture coordinates of %zu corners for %u corners", name, u->nc, nc);
    size_t nuv = u->nuv + (u->faces_without ? 1 : 0);
    if (nuv > SS_MAX_INDEX) return ss_error_set(err, SS_ERR_LIMIT, "%s: more than %u texture coordinates", name, SS_MAX_INDEX);
    if (u->faces_without) { /* as Blender's importer: corners without vt at (0, 0) */
        if (ss_io_grow(&u->uv, &u->cap_uv, 2 * nuv, sizeof *u->uv, 0))
            return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory for texture coordinates", name);
        u->uv[2 * u->nuv] = u->uv[2 * u->nuv + 1] = 0.0;
        for (size_t c = 0; c < u->nc; c++)
            if (u->corner[c] == SS_NONE) u->corner[c] = (uint32_t)u->nuv;
        ss_warn(w, "%s:%u: %u faces have no texture coordinates while %u have: their corners get (0, 0)", name,
                (unsigned)u->first_without_line, (unsigned)u->faces_without, (unsigned)u->faces_with);
    }
    if (!u->uv && !(u->uv = malloc(2 * sizeof *u->uv))) /* a mesh of faces naming vt always owns an array */
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory for texture coordinates", name);
    m->num_uvs = (uint32_t)nuv;
    m->uvs = u->uv;
    m->corner_uvs = u->corner;
    u->uv = NULL;
    u->corner = NULL;
    return SS_OK;
}

void ss_obj_uv_free(ss_obj_uv *u)
{
    free(u->uv);
    free(u->corner);
    memset(u, 0, sizeof *u);
}
