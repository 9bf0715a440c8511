/* One sector's one-sided limit (see subshade/limit.h, "Sectors"). */
#include "subshade/limit.h"
#include "rules/sector.h"

#include <math.h>

uint32_t ss_limit_sector_masks(const ss_topology *t, ss_scheme scheme, const ss_limit_sector *s, uint32_t *idx,
                               double *w_pos, double *w_tu, double *w_tv, double *scratch)
{
    const int cc = scheme == SS_SCHEME_CATMARK, n = (int)s->num_faces;
    const uint32_t v = s->vertex, rs = t->vert_start[v], k = ss_valence(t, v);
    const size_t m = (size_t)n + 1;
    ss_mask ms[3] = { { 0, scratch, scratch + m, 0, 0 },
                      { 0, scratch + 2 * m, scratch + 3 * m, 0, 0 },
                      { 0, scratch + 4 * m, scratch + 5 * m, 0, 0 } };
    ss_sector_limit_masks(cc, s->corner, n, &ms[0], &ms[1], &ms[2]);
    double *out[3] = { w_pos, w_tu, w_tv };
    uint32_t e = 0;
    idx[e] = v;
    for (int q = 0; q < 3; q++)
        if (out[q]) out[q][e] = ms[q].vertex;
    e++;
    for (int i = 0; i <= n; i++, e++) {
        idx[e] = ss_edge_other(t, t->vert_edges[rs + (s->first + (uint32_t)i) % k], v);
        for (int q = 0; q < 3; q++)
            if (out[q]) out[q][e] = i < ms[q].num_edges ? ms[q].edge[i] : 0.0;
    }
    for (int i = 0; cc && i < n; i++, e++) { /* the vertex opposite v in each quad */
        uint32_t j = rs + (s->first + (uint32_t)i) % k, f = t->vert_faces[j];
        idx[e] = t->face_verts[t->face_start[f] + ((t->vert_in_face[j] + 2u) & 3u)];
        for (int q = 0; q < 3; q++)
            if (out[q]) out[q][e] = i < ms[q].num_faces ? ms[q].face[i] : 0.0;
    }
    return e;
}

int ss_limit_sector_eval(const ss_topology *t, ss_scheme scheme, const ss_limit_sector *s, const double *points,
                         double position[3], double tangent_u[3], double tangent_v[3], double normal[3],
                         uint32_t *idx, double *w, double *scratch)
{
    const size_t room = SS_LIMIT_SECTOR_ROOM(s->num_faces);
    uint32_t n = ss_limit_sector_masks(t, scheme, s, idx, w, w + room, w + 2 * room, scratch);
    double p[3] = { 0, 0, 0 }, u[3] = { 0, 0, 0 }, v[3] = { 0, 0, 0 };
    for (uint32_t i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) {
            double x = points[3 * (size_t)idx[i] + d];
            p[d] += w[i] * x, u[d] += w[room + i] * x, v[d] += w[2 * room + i] * x;
        }
    for (int d = 0; d < 3; d++) {
        if (position) position[d] = p[d];
        if (tangent_u) tangent_u[d] = u[d];
        if (tangent_v) tangent_v[d] = v[d];
    }
    if (!normal) return 0;
    double nn[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    if (s->corner && s->num_faces > 1) {
        /* A wedge of several faces has no tangent plane of its own (a third
         * eigenvalue 1/2: shade.h) and its two edges may be collinear: the
         * fan of its ring edges, t_0 x t_1 + ... + t_{n-1} x t_n. */
        const double *c = points + 3 * (size_t)s->vertex;
        nn[0] = nn[1] = nn[2] = 0.0;
        for (uint32_t i = 1; i <= s->num_faces; i++) {
            const double *a = points + 3 * (size_t)idx[i], *b = points + 3 * (size_t)idx[i + 1];
            double ta[3] = { a[0] - c[0], a[1] - c[1], a[2] - c[2] }, tb[3] = { b[0] - c[0], b[1] - c[1], b[2] - c[2] };
            nn[0] += ta[1] * tb[2] - ta[2] * tb[1];
            nn[1] += ta[2] * tb[0] - ta[0] * tb[2];
            nn[2] += ta[0] * tb[1] - ta[1] * tb[0];
        }
    }
    /* the side of the sector's own faces: the sum of their Newell area vectors */
    const uint32_t rs = t->vert_start[s->vertex], k = ss_valence(t, s->vertex);
    double area[3] = { 0, 0, 0 };
    for (uint32_t i = 0; i < s->num_faces; i++) {
        uint32_t f = t->vert_faces[rs + (s->first + i) % k], b = t->face_start[f], c = t->face_start[f + 1] - b;
        for (uint32_t j = 0; j < c; j++) {
            const double *a0 = points + 3 * (size_t)t->face_verts[b + j];
            const double *a1 = points + 3 * (size_t)t->face_verts[b + (j + 1) % c];
            area[0] += a0[1] * a1[2] - a0[2] * a1[1];
            area[1] += a0[2] * a1[0] - a0[0] * a1[2];
            area[2] += a0[0] * a1[1] - a0[1] * a1[0];
        }
    }
    double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
    if (!(len > 0.0) || !isfinite(len)) {
        normal[0] = normal[1] = normal[2] = 0.0;
        return 1;
    }
    if (nn[0] * area[0] + nn[1] * area[1] + nn[2] * area[2] < 0.0) len = -len;
    for (int d = 0; d < 3; d++) normal[d] = nn[d] / len;
    return 0;
}
