/* Growable arrays the readers fill (see builder.h). */
#include "io/builder.h"

#include <stdlib.h>
#include <string.h>

/* Doubling keeps appends amortised O(1). */
int ss_io_grow(void *pp, size_t *cap, size_t need, size_t elem, size_t extra)
{
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap : 64;
    while (c < need) c = c > SIZE_MAX / 2 ? need : c * 2;
    if (c > (SIZE_MAX - extra) / elem - 1) return -1;
    void *p;
    memcpy(&p, pp, sizeof p); /* pp is the address of some T*: no aliasing through void ** */
    void *q = realloc(p, (c + extra) * elem);
    if (!q) return -1;
    memcpy(pp, &q, sizeof q);
    *cap = c;
    return 0;
}

static ss_result grow_faces(ss_builder *b, size_t need)
{
    size_t cap = b->cap_f;
    if (ss_io_grow(&b->start, &cap, need, sizeof *b->start, 1)) return SS_ERR_NOMEM;
    if (cap != b->cap_f || !b->line) {
        uint32_t *l = realloc(b->line, cap * sizeof *l);
        if (!l) return SS_ERR_NOMEM;
        b->line = l;
    }
    if (b->cap_f == 0) b->start[0] = 0;
    b->cap_f = cap;
    return SS_OK;
}

ss_result ss_builder_reserve(ss_builder *b, size_t nv, size_t nf, size_t nc)
{
    if (ss_io_grow(&b->pos, &b->cap_v, nv, 3 * sizeof *b->pos, 0)) return SS_ERR_NOMEM;
    if (grow_faces(b, nf ? nf : 1)) return SS_ERR_NOMEM;
    if (ss_io_grow(&b->verts, &b->cap_c, nc, sizeof *b->verts, 0)) return SS_ERR_NOMEM;
    return SS_OK;
}

ss_result ss_builder_vertex(ss_builder *b, double x, double y, double z)
{
    if (b->nv >= SS_MAX_INDEX) return SS_ERR_LIMIT;
    if (ss_io_grow(&b->pos, &b->cap_v, b->nv + 1, 3 * sizeof *b->pos, 0)) return SS_ERR_NOMEM;
    double *q = b->pos + 3 * b->nv++;
    q[0] = x; q[1] = y; q[2] = z;
    return SS_OK;
}

ss_result ss_builder_corner(ss_builder *b, uint32_t v)
{
    if (b->nc >= SS_MAX_INDEX) return SS_ERR_LIMIT;
    if (ss_builder_open_size(b) >= SS_MAX_FACE_SIZE) return SS_ERR_LIMIT;
    if (ss_io_grow(&b->verts, &b->cap_c, b->nc + 1, sizeof *b->verts, 0)) return SS_ERR_NOMEM;
    b->verts[b->nc++] = v;
    return SS_OK;
}

size_t ss_builder_open_size(const ss_builder *b)
{
    return b->nc - (b->start ? b->start[b->nf] : 0);
}

ss_result ss_builder_end_face(ss_builder *b, uint32_t line)
{
    if (b->nf >= SS_MAX_INDEX) return SS_ERR_LIMIT;
    ss_result r = grow_faces(b, b->nf + 1);
    if (r) return r;
    b->line[b->nf] = line;
    b->start[++b->nf] = (uint32_t)b->nc;
    return SS_OK;
}

ss_result ss_builder_finish(ss_builder *b, const char *name, ss_mesh *m, ss_error *err)
{
    memset(m, 0, sizeof *m);
    if (!b->start && grow_faces(b, 1)) goto nomem;
    if (!b->pos && !(b->pos = malloc(3 * sizeof *b->pos))) goto nomem;
    if (!b->verts && !(b->verts = malloc(sizeof *b->verts))) goto nomem;
    if (name) {
        size_t n = strlen(name) + 1;
        if (!(m->source_name = malloc(n))) goto nomem;
        memcpy(m->source_name, name, n);
    }
    m->num_vertices = (uint32_t)b->nv;
    m->num_faces = (uint32_t)b->nf;
    m->positions = b->pos;
    m->face_start = b->start;
    m->face_verts = b->verts;
    m->face_line = b->line;
    memset(b, 0, sizeof *b);
    return SS_OK;
nomem:
    ss_builder_free(b);
    return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", name ? name : "<memory>");
}

void ss_builder_free(ss_builder *b)
{
    free(b->pos);
    free(b->start);
    free(b->line);
    free(b->verts);
    memset(b, 0, sizeof *b);
}

const char *ss_builder_why(ss_result r)
{
    return r == SS_ERR_NOMEM ? "out of memory"
         : "too many vertices, faces or corners (limit 4294967294, faces at most 65535 corners)";
}
