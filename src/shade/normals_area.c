/* Area-weighted vertex normals (the paper's section 4, "Initialization"):
 * each face contributes its area vector, half the sum of the cross products
 * of consecutive corners (Newell's formula), which is well defined for
 * n-gons and non-planar faces; the vertex normal is the normalised sum over
 * its incident faces, so larger faces weigh more. */
#include "shade_internal.h"

#include <stdlib.h>

typedef struct area_ctx {
    const ss_topology *t;
    const double *points;
    double *face_area;  /* 3 per face */
    double *normals;    /* 3 per vertex */
} area_ctx;

/* Area vector of face f.  Taken relative to corner 0: the same vector as
 * Newell's sum (which is translation invariant) with less cancellation far
 * from the origin. */
static void face_area(const ss_topology *t, const double *points, uint32_t f, double *out)
{
    uint32_t s = t->face_start[f], k = t->face_start[f + 1] - s;
    const double *p0 = points + 3 * (size_t)t->face_verts[s];
    double a[3] = { 0, 0, 0 };
    for (uint32_t i = 1; i + 1 < k; i++) {
        const double *p = points + 3 * (size_t)t->face_verts[s + i];
        const double *q = points + 3 * (size_t)t->face_verts[s + i + 1];
        double u[3] = { p[0] - p0[0], p[1] - p0[1], p[2] - p0[2] };
        double v[3] = { q[0] - p0[0], q[1] - p0[1], q[2] - p0[2] };
        a[0] += u[1] * v[2] - u[2] * v[1];
        a[1] += u[2] * v[0] - u[0] * v[2];
        a[2] += u[0] * v[1] - u[1] * v[0];
    }
    out[0] = 0.5 * a[0], out[1] = 0.5 * a[1], out[2] = 0.5 * a[2];
}

static void face_range(void *vctx, uint32_t begin, uint32_t end)
{
    area_ctx *c = vctx;
    for (uint32_t f = begin; f < end; f++) face_area(c->t, c->points, f, c->face_area + 3 * (size_t)f);
}

static void vertex_range(void *vctx, uint32_t begin, uint32_t end)
{
    area_ctx *c = vctx;
    const ss_topology *t = c->t;
    for (uint32_t v = begin; v < end; v++) {
        double n[3] = { 0, 0, 0 };
        for (uint32_t j = t->vert_start[v]; j < t->vert_start[v + 1]; j++) {
            uint32_t f = t->vert_faces[j];
            if (f == SS_NONE) continue;
            const double *a = c->face_area + 3 * (size_t)f;
            n[0] += a[0], n[1] += a[1], n[2] += a[2];
        }
        ss_shade_normalize3(n);
        double *out = c->normals + 3 * (size_t)v;
        out[0] = n[0], out[1] = n[1], out[2] = n[2];
    }
}

uint32_t ss_shade_area_normals_mt(const ss_topology *t, const double *points, double *normals,
                                  int threads)
{
    area_ctx c = { t, points, NULL, normals };
    c.face_area = ss_alloc_array(((size_t)t->num_faces + 1) * 3, sizeof *c.face_area);
    if (!c.face_area) return UINT32_MAX;
    ss_parallel_for(t->num_faces, threads, 4096, face_range, &c);
    ss_parallel_for(t->num_vertices, threads, 4096, vertex_range, &c);
    free(c.face_area);
    uint32_t zero = 0;
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        const double *n = normals + 3 * (size_t)v;
        if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) zero++;
    }
    return zero;
}

uint32_t ss_area_normals(const ss_topology *t, const double *points, double *normals)
{
    uint32_t r = ss_shade_area_normals_mt(t, points, normals, 1);
    if (r != UINT32_MAX) return r;
    /* No scratch memory: recompute each face per vertex instead (slower). */
    uint32_t zero = 0;
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        double n[3] = { 0, 0, 0 }, a[3];
        for (uint32_t j = t->vert_start[v]; j < t->vert_start[v + 1]; j++) {
            uint32_t f = t->vert_faces[j];
            if (f == SS_NONE) continue;
            face_area(t, points, f, a);
            n[0] += a[0], n[1] += a[1], n[2] += a[2];
        }
        if (!ss_shade_normalize3(n)) zero++;
        double *out = normals + 3 * (size_t)v;
        out[0] = n[0], out[1] = n[1], out[2] = n[2];
    }
    return zero;
}
