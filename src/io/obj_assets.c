/* Authored normals, materials, groups and objects of OBJ files (see obj_assets.h). */
#include "io/obj_assets.h"
#include "io/builder.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static uint64_t name_hash(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ull; /* FNV-1a */
    for (size_t i = 0; i < n; i++) h = (h ^ (unsigned char)s[i]) * 1099511628211ull;
    return h;
}

static int grow_slots(ss_obj_names *t)
{
    size_t ns = t->nslot ? 2 * t->nslot : 64;
    uint32_t *s = calloc(ns, sizeof *s);
    if (!s) return -1;
    for (size_t i = 0; i < t->n; i++) {
        size_t j = (size_t)name_hash(t->names[i], strlen(t->names[i])) & (ns - 1);
        while (s[j]) j = (j + 1) & (ns - 1);
        s[j] = (uint32_t)i + 1;
    }
    free(t->slot);
    t->slot = s;
    t->nslot = ns;
    return 0;
}

/* Index of name s[0..n) in t, added when new; SS_NONE when out of memory. */
static uint32_t name_index(ss_obj_names *t, const char *s, size_t n)
{
    if (2 * (t->n + 1) > t->nslot && grow_slots(t)) return SS_NONE;
    size_t j = (size_t)name_hash(s, n) & (t->nslot - 1);
    for (; t->slot[j]; j = (j + 1) & (t->nslot - 1)) {
        const char *q = t->names[t->slot[j] - 1];
        if (strlen(q) == n && !memcmp(q, s, n)) return t->slot[j] - 1;
    }
    if (ss_io_grow(&t->names, &t->cap, t->n + 1, sizeof *t->names, 0)) return SS_NONE;
    char *c = malloc(n + 1);
    if (!c) return SS_NONE;
    memcpy(c, s, n);
    c[n] = 0;
    t->names[t->n] = c;
    t->slot[j] = (uint32_t)++t->n;
    return (uint32_t)(t->n - 1);
}

/* The rest of the line, from its first word to the end of its last (comments excluded). */
static size_t rest_of_line(ss_text *t, const char **s)
{
    const char *w, *first = NULL, *last = NULL;
    size_t n;
    while ((n = ss_text_word(t, &w)) > 0) {
        if (!first) first = w;
        last = w + n;
    }
    *s = first;
    return first ? (size_t)(last - first) : 0;
}

static ss_result read_normal(ss_obj_assets *a, ss_text *t, ss_error *err)
{
    double x[3];
    for (int i = 0; i < 3; i++) {
        int rc = ss_text_double(t, &x[i]);
        if (rc) return ss_text_error(t, err, SS_ERR_PARSE, "'vn' needs 3 numbers (number %d %s)", i + 1,
                                     rc == -1 ? "missing" : "is not a number");
        if (!isfinite(x[i]) || fabs(x[i]) > SS_IO_MAX_COORD)
            return ss_text_error(t, err, SS_ERR_PARSE, "'vn': number %d (%g) is not finite or beyond 1e15", i + 1, x[i]);
    }
    if (ss_text_more(t)) return ss_text_error(t, err, SS_ERR_PARSE, "'vn': more than 3 numbers");
    if (a->nn >= SS_MAX_INDEX) return ss_text_error(t, err, SS_ERR_LIMIT, "%s", ss_builder_why(SS_ERR_LIMIT));
    if (ss_io_grow(&a->nrm, &a->cap_n, a->nn + 1, 3 * sizeof *a->nrm, 0))
        return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
    memcpy(a->nrm + 3 * a->nn++, x, sizeof x);
    return SS_OK;
}

/* Start the per-face array of table k: SS_NONE for the faces read so far. */
static int start_faces(ss_obj_assets *a, int k)
{
    if (a->face[k]) return 0;
    if (ss_io_grow(&a->face[k], &a->cap_f[k], a->nf + 1, sizeof *a->face[k], 0)) return -1;
    for (size_t f = 0; f < a->nf; f++) a->face[k][f] = SS_NONE;
    return 0;
}

int ss_obj_assets_statement(ss_obj_assets *a, ss_text *t, const char *w, size_t n, ss_result *res, ss_error *err)
{
    int k = ss_word_is(w, n, "usemtl") ? SS_OBJ_MATERIAL
          : ss_word_is(w, n, "g")      ? SS_OBJ_GROUP
          : ss_word_is(w, n, "o")      ? SS_OBJ_OBJECT
          : -1;
    if (ss_word_is(w, n, "vn")) {
        *res = read_normal(a, t, err);
        return 1;
    }
    const char *s;
    size_t len;
    *res = SS_OK;
    if (ss_word_is(w, n, "mtllib")) {
        len = rest_of_line(t, &s);
        free(a->mtllib);
        a->mtllib = NULL; /* "mtllib" alone names none */
        if (len && !(a->mtllib = malloc(len + 1))) *res = ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
        else if (len) memcpy(a->mtllib, s, len), a->mtllib[len] = 0;
        return 1;
    }
    if (k < 0) return 0;
    len = rest_of_line(t, &s);
    /* "g" alone is the default group, "usemtl" alone no material */
    uint32_t idx = len ? name_index(&a->tab[k], s, len) : SS_NONE;
    if ((len && idx == SS_NONE) || start_faces(a, k)) *res = ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
    a->cur[k] = idx;
    return 1;
}

ss_result ss_obj_assets_corner(ss_obj_assets *a, ss_text *t, const char *w, size_t n, int zero_based,
                               size_t corners, ss_error *err)
{
    const char *s1 = memchr(w, '/', n), *s2 = s1 ? memchr(s1 + 1, '/', (size_t)(w + n - s1 - 1)) : NULL;
    size_t len = s2 ? (size_t)(w + n - s2 - 1) : 0;
    uint32_t idx = SS_NONE;
    if (len) {
        int64_t v;
        if (ss_word_i64(s2 + 1, len, &v))
            return ss_text_error(t, err, SS_ERR_PARSE, "bad normal index in '%.*s'", (int)(n < 40 ? n : 40), w);
        if (v < 0) {
            if (-v > (int64_t)a->nn)
                return ss_text_error(t, err, SS_ERR_PARSE, "relative normal index %lld reaches before the first 'vn' (%zu read so far)",
                                     (long long)v, a->nn);
            v += (int64_t)a->nn;
        } else if (!zero_based) {
            if (v == 0) return ss_text_error(t, err, SS_ERR_PARSE, "normal index 0 is invalid (OBJ indices start at 1)");
            v--;
        }
        if (v >= (int64_t)SS_MAX_INDEX)
            return ss_text_error(t, err, SS_ERR_LIMIT, "normal index %lld exceeds the limit", (long long)v);
        idx = (uint32_t)v;
        a->with_normal++;
    }
    if (!a->cn && idx == SS_NONE) return SS_OK;
    if (ss_io_grow(&a->cn, &a->cap_cn, corners, sizeof *a->cn, 0))
        return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
    while (a->ncn + 1 < corners) a->cn[a->ncn++] = SS_NONE;
    a->cn[a->ncn++] = idx;
    return SS_OK;
}

ss_result ss_obj_assets_end_face(ss_obj_assets *a, ss_text *t, ss_error *err)
{
    for (int k = 0; k < SS_OBJ_TABLES; k++) {
        if (!a->face[k]) continue;
        if (ss_io_grow(&a->face[k], &a->cap_f[k], a->nf + 1, sizeof *a->face[k], 0))
            return ss_text_error(t, err, SS_ERR_NOMEM, "out of memory");
        a->face[k][a->nf] = a->cur[k];
    }
    a->nf++;
    return SS_OK;
}

static ss_result finish_normals(ss_obj_assets *a, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err)
{
    size_t nc = m->face_start[m->num_faces];
    if (!a->cn) return SS_OK;
    if (a->with_normal < nc) {
        ss_warn(w, "%s: %zu of %zu face corners name no normal: the file's normals are ignored", name,
                nc - a->with_normal, nc);
        return SS_OK;
    }
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++)
            if (a->cn[c] >= a->nn)
                return ss_error_set(err, SS_ERR_PARSE, "%s:%u: normal index %llu is past the %zu 'vn' lines", name,
                                    m->face_line ? m->face_line[f] : 0, (unsigned long long)a->cn[c] + 1, a->nn);
    if (!a->nrm && !(a->nrm = malloc(3 * sizeof *a->nrm)))
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name);
    m->num_normals = (uint32_t)a->nn;
    m->normals = a->nrm;
    m->corner_normals = a->cn;
    a->nrm = NULL, a->cn = NULL;
    return SS_OK;
}

ss_result ss_obj_assets_finish(ss_obj_assets *a, ss_mesh *m, const char *name, ss_warnings *w, ss_error *err)
{
    if (!name) name = "<memory>";
    ss_result r = finish_normals(a, m, name, w, err);
    if (r) return r;
    uint32_t *num[SS_OBJ_TABLES] = { &m->num_materials, &m->num_groups, &m->num_objects };
    char ***names[SS_OBJ_TABLES] = { &m->material_names, &m->group_names, &m->object_names };
    uint32_t **face[SS_OBJ_TABLES] = { &m->face_material, &m->face_group, &m->face_object };
    for (int k = 0; k < SS_OBJ_TABLES; k++) {
        if (!a->face[k]) continue;
        if (!a->tab[k].names && !(a->tab[k].names = malloc(sizeof(char *))))
            return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name);
        *num[k] = (uint32_t)a->tab[k].n;
        *names[k] = a->tab[k].names;
        *face[k] = a->face[k];
        a->tab[k].names = NULL, a->tab[k].n = 0, a->face[k] = NULL;
    }
    m->material_library = a->mtllib;
    a->mtllib = NULL;
    return SS_OK;
}

void ss_obj_assets_free(ss_obj_assets *a)
{
    free(a->nrm);
    free(a->cn);
    for (int k = 0; k < SS_OBJ_TABLES; k++) {
        for (size_t i = 0; i < a->tab[k].n; i++) free(a->tab[k].names[i]);
        free(a->tab[k].names);
        free(a->tab[k].slot);
        free(a->face[k]);
    }
    free(a->mtllib);
    memset(a, 0, sizeof *a);
}
