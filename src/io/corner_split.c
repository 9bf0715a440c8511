/* Splitting vertices by their corners' normal and uv indices (see corner_split.h):
 * corners bucketed by vertex (counting sort), each bucket sorted by (normal, uv). */
#include "io/corner_split.h"

#include <stdlib.h>
#include <string.h>

typedef struct key {
    uint32_t n, t, c; /* normal index, uv index, corner */
} key;

static int key_cmp(const void *pa, const void *pb)
{
    const key *a = pa, *b = pb;
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    if (a->t != b->t) return a->t < b->t ? -1 : 1;
    return a->c < b->c ? -1 : a->c > b->c;
}

void ss_corner_split_free(ss_corner_split *s)
{
    free(s->vertex);
    free(s->normal);
    free(s->uv);
    free(s->corner);
    memset(s, 0, sizeof *s);
}

ss_result ss_corner_split_build(ss_corner_split *s, uint32_t num_vertices, uint32_t num_corners,
                                const uint32_t *face_verts, const uint32_t *corner_normals,
                                const uint32_t *corner_uvs, const char *path, ss_error *err)
{
    memset(s, 0, sizeof *s);
    uint32_t *start = ss_alloc_array((size_t)num_vertices + 1, sizeof *start);
    key *keys = ss_alloc_array((size_t)num_corners + 1, sizeof *keys);
    s->corner = ss_alloc_array((size_t)num_corners + 1, sizeof *s->corner);
    if (!start || !keys || !s->corner) goto nomem;
    memset(start, 0, ((size_t)num_vertices + 1) * sizeof *start);
    for (uint32_t c = 0; c < num_corners; c++) start[face_verts[c] + 1]++;
    for (uint32_t v = 0; v < num_vertices; v++) start[v + 1] += start[v];
    for (uint32_t c = 0; c < num_corners; c++) {
        /* start[v] walks its bucket forward; shifted back below */
        key *k = &keys[start[face_verts[c]]++];
        k->n = corner_normals ? corner_normals[c] : 0;
        k->t = corner_uvs ? corner_uvs[c] : 0;
        k->c = c;
    }
    for (uint32_t v = num_vertices; v > 0; v--) start[v] = start[v - 1];
    start[0] = 0;
    /* Count the distinct keys first, so the outputs are allocated once. */
    uint32_t num = 0;
    for (uint32_t v = 0; v < num_vertices; v++) {
        uint32_t b = start[v], e = start[v + 1];
        if (e - b > 1) qsort(keys + b, e - b, sizeof *keys, key_cmp);
        for (uint32_t i = b; i < e; i++)
            if (i == b || keys[i].n != keys[i - 1].n || keys[i].t != keys[i - 1].t) num++;
    }
    s->vertex = ss_alloc_array((size_t)num + 1, sizeof *s->vertex);
    if (corner_normals) s->normal = ss_alloc_array((size_t)num + 1, sizeof *s->normal);
    if (corner_uvs) s->uv = ss_alloc_array((size_t)num + 1, sizeof *s->uv);
    if (!s->vertex || (corner_normals && !s->normal) || (corner_uvs && !s->uv)) goto nomem;
    uint32_t o = 0;
    for (uint32_t v = 0; v < num_vertices; v++) {
        uint32_t b = start[v], e = start[v + 1];
        for (uint32_t i = b; i < e; i++) {
            if (i == b || keys[i].n != keys[i - 1].n || keys[i].t != keys[i - 1].t) {
                s->vertex[o] = v;
                if (s->normal) s->normal[o] = keys[i].n;
                if (s->uv) s->uv[o] = keys[i].t;
                o++;
            }
            s->corner[keys[i].c] = o - 1;
        }
    }
    s->num = num;
    free(start);
    free(keys);
    return SS_OK;
nomem:
    free(start);
    free(keys);
    ss_corner_split_free(s);
    return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory splitting vertices at their corners", path);
}
