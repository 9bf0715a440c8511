/* src/limit/limit_eval.h - the limit position, tangents and normal of one
 * vertex from its gathered row (shared by the table, direct and
 * from-the-parent evaluations, so that all three give the same bits). */
#ifndef SS_LIMIT_EVAL_H
#define SS_LIMIT_EVAL_H
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "core/alloc.h"
#include "subshade/limit.h"

/* Whether vertex v carries d's data through the position mask. */
static inline int ss_limit_has_data(const ss_limit_desc *d, uint32_t v)
{
    return d->data && (!d->where || (d->where[v] & (d->where_mask ? d->where_mask : 0xffu)));
}

/* Before a pass that writes every vertex's outputs (each may be NULL), and
 * data_out (width doubles a vertex) when every vertex has data: fault the
 * fresh ones in at once (core/alloc.h). */
static inline void ss_limit_populate_outputs(uint32_t nv, double *position, double *tangent_u, double *tangent_v,
                                             double *normal, double *data_out, size_t width, int threads)
{
    size_t out3 = 3 * (size_t)nv * sizeof(double);
    ss_alloc_populate(position, out3, threads);
    ss_alloc_populate(tangent_u, out3, threads);
    ss_alloc_populate(tangent_v, out3, threads);
    ss_alloc_populate(normal, out3, threads);
    ss_alloc_populate(data_out, width * (size_t)nv * sizeof(double), threads);
}

/* Store one vertex's limit position p and tangents u, v at offset o of
 * each output that is not NULL, and the normal normalise(u x v) (0,0,0 when
 * it has no direction: returns 1, else 0). */
static inline int ss_limit_store_vertex(const double *p, const double *u, const double *v, double *position,
                                        double *tangent_u, double *tangent_v, double *normal, size_t o)
{
    /* component by component: a memcpy of the 24 bytes becomes 16-byte
     * loads of two 8-byte stores, which the processor cannot forward */
    if (position) position[o] = p[0], position[o + 1] = p[1], position[o + 2] = p[2];
    if (tangent_u) tangent_u[o] = u[0], tangent_u[o + 1] = u[1], tangent_u[o + 2] = u[2];
    if (tangent_v) tangent_v[o] = v[0], tangent_v[o + 1] = v[1], tangent_v[o + 2] = v[2];
    if (!normal) return 0;
    double nn[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
    double *d = normal + o;
    if (len > 0.0 && isfinite(len)) {
        d[0] = nn[0] / len;
        d[1] = nn[1] / len;
        d[2] = nn[2] / len;
        return 0;
    }
    d[0] = d[1] = d[2] = 0.0;
    return 1;
}

/* Position, tangents and normal of one vertex from its row: n entries,
 * source indices idx, weights w[0..2]. */
static inline int ss_limit_eval_vertex(const double *points, uint32_t n, const uint32_t *idx, const double *wp,
                                       const double *wu, const double *wv, double *position, double *tangent_u,
                                       double *tangent_v, double *normal, size_t o)
{
    /* nine scalar accumulators, so that they stay in registers (arrays
     * indexed in an inner loop went through the stack at -O2) */
    double p0 = 0, p1 = 0, p2 = 0, u0 = 0, u1 = 0, u2 = 0, v0 = 0, v1 = 0, v2 = 0;
    for (uint32_t i = 0; i < n; i++) {
        const double *q = points + 3 * (size_t)idx[i];
        double x = q[0], y = q[1], z = q[2], a = wp[i], b = wu[i], c = wv[i];
        p0 += a * x, p1 += a * y, p2 += a * z;
        u0 += b * x, u1 += b * y, u2 += b * z;
        v0 += c * x, v1 += c * y, v2 += c * z;
    }
    double p[3] = { p0, p1, p2 }, u[3] = { u0, u1, u2 }, v[3] = { v0, v1, v2 };
    return ss_limit_store_vertex(p, u, v, position, tangent_u, tangent_v, normal, o);
}

/* ss_limit_eval_vertex and ss_limit_eval_data of 4-wide data (a normal and
 * a weight) in one loop over the row, so that each entry's position and
 * data loads are in flight together; the same operations in the same order
 * per component: the same bits. */
static inline int ss_limit_eval_vertex_data4(const double *points, uint32_t n, const uint32_t *idx, const double *wp,
                                             const double *wu, const double *wv, double *position, double *normal,
                                             size_t o, const double *data, double *data_out)
{
    double p0 = 0, p1 = 0, p2 = 0, u0 = 0, u1 = 0, u2 = 0, v0 = 0, v1 = 0, v2 = 0;
    double d0 = 0, d1 = 0, d2 = 0, d3 = 0;
    for (uint32_t i = 0; i < n; i++) {
        const double *q = points + 3 * (size_t)idx[i], *e = data + 4 * (size_t)idx[i];
        double x = q[0], y = q[1], z = q[2], a = wp[i], b = wu[i], c = wv[i];
        p0 += a * x, p1 += a * y, p2 += a * z;
        u0 += b * x, u1 += b * y, u2 += b * z;
        v0 += c * x, v1 += c * y, v2 += c * z;
        d0 += a * e[0], d1 += a * e[1], d2 += a * e[2], d3 += a * e[3];
    }
    data_out[0] = d0, data_out[1] = d1, data_out[2] = d2, data_out[3] = d3;
    double p[3] = { p0, p1, p2 }, u[3] = { u0, u1, u2 }, v[3] = { v0, v1, v2 };
    return ss_limit_store_vertex(p, u, v, position, NULL, NULL, normal, o);
}


/* The position mask wp over n gathered rows of `width`-wide data, into out.
 * Row order and operations as ss_stencils_apply over a limit position
 * table, so the two give the same bits. */
static inline void ss_limit_eval_data_w(const double *data, size_t width, uint32_t n, const uint32_t *idx,
                                        const double *wp, double *out)
{
    double acc[SS_LIMIT_MAX_WIDTH];
    for (size_t k = 0; k < width; k++) acc[k] = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        const double *p = data + width * (size_t)idx[i];
        for (size_t k = 0; k < width; k++) acc[k] += wp[i] * p[k];
    }
    for (size_t k = 0; k < width; k++) out[k] = acc[k];
}
/* The same with the common widths as constants (accumulators in registers). */
static inline void ss_limit_eval_data(const double *data, size_t width, uint32_t n, const uint32_t *idx,
                                      const double *wp, double *out)
{
    switch (width) {
    case 1: ss_limit_eval_data_w(data, 1, n, idx, wp, out); break;
    case 3: ss_limit_eval_data_w(data, 3, n, idx, wp, out); break;
    case 4: ss_limit_eval_data_w(data, 4, n, idx, wp, out); break;
    case 5: ss_limit_eval_data_w(data, 5, n, idx, wp, out); break;
    case 6: ss_limit_eval_data_w(data, 6, n, idx, wp, out); break;
    default: ss_limit_eval_data_w(data, width, n, idx, wp, out); break;
    }
}

#endif
