/* Overlays: anti-aliased wire lines and mark dots, depth-tested against the
 * sample depth buffer, and the marks' text labels. */
#include "render_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NOTRI UINT32_MAX
#define WIRE_ROWS 32u /* pixel rows per overlay task */

typedef struct seg {
    float ax, ay, bx, by; /* pixel coordinates */
    float ka, kb;         /* depth keys */
    int ok;
} seg;

typedef struct wjob {
    rs_ctx *c;
    seg *segs;
    uint32_t n;
    double width, bias;
    double col[3];
    double sharp_col[3]; /* edges flagged in the scene's wire_sharp */
} wjob;

static void endpoints(const ss_scene *sc, uint32_t e, const double **a, const double **b)
{
    if (sc->wire_edges) {
        const double *base = sc->wire_vertices ? sc->wire_vertices : sc->positions;
        *a = base + 3 * (size_t)sc->wire_edges[2 * (size_t)e];
        *b = base + 3 * (size_t)sc->wire_edges[2 * (size_t)e + 1];
    } else {
        *a = sc->wire_points + 6 * (size_t)e;
        *b = *a + 3;
    }
}

static void task_project(void *ctx, uint32_t t)
{
    wjob *j = ctx;
    uint32_t a = (uint32_t)((uint64_t)j->n * t / RS_CHUNKS), b = (uint32_t)((uint64_t)j->n * (t + 1) / RS_CHUNKS);
    for (uint32_t e = a; e < b; e++) {
        const double *p, *q;
        endpoints(j->c->sc, e, &p, &q);
        double x0, y0, k0, x1, y1, k1;
        seg *s = &j->segs[e];
        s->ok = rs_project(j->c, p, &x0, &y0, &k0) && rs_project(j->c, q, &x1, &y1, &k1) &&
                fabs(x0) < RS_GUARD && fabs(y0) < RS_GUARD && fabs(x1) < RS_GUARD && fabs(y1) < RS_GUARD;
        if (!s->ok) continue;
        double k = j->c->k;
        s->ax = (float)(x0 / k); s->ay = (float)(y0 / k);
        s->bx = (float)(x1 / k); s->by = (float)(y1 / k);
        s->ka = (float)k0; s->kb = (float)k1;
    }
}

/* Fraction of pixel (x, y)'s samples that do not hide a point at eye
 * distance dist (with the depth bias). */
static double visible(const rs_ctx *c, uint32_t x, uint32_t y, double dist, double bias)
{
    uint32_t k = c->k, vis = 0;
    for (uint32_t sy = y * k; sy < (y + 1) * k; sy++)
        for (uint32_t sx = x * k; sx < (x + 1) * k; sx++) {
            size_t i = (size_t)sy * c->SW + sx;
            if (c->ids[i] == NOTRI || rs_key_dist(c, c->zbuf[i]) + bias >= dist) vis++;
        }
    return (double)vis / (k * k);
}

static void blend(float *p, const double col[3], double a)
{
    for (int i = 0; i < 3; i++) p[i] = (float)(p[i] * (1 - a) + col[i] * a);
}

/* All segments, in order, over pixel rows [task * WIRE_ROWS, ...). */
static void task_lines(void *ctx, uint32_t t)
{
    wjob *j = ctx;
    rs_ctx *c = j->c;
    double r0 = (double)t * WIRE_ROWS, r1 = r0 + WIRE_ROWS;
    if (r1 > c->H) r1 = c->H;
    double hw = 0.5 * j->width, reach = hw + 1;
    for (uint32_t e = 0; e < j->n; e++) {
        const seg *s = &j->segs[e];
        if (!s->ok) continue;
        double ylo = fmin(s->ay, s->by) - reach, yhi = fmax(s->ay, s->by) + reach;
        if (yhi < r0 || ylo > r1) continue;
        double xlo = fmin(s->ax, s->bx) - reach, xhi = fmax(s->ax, s->bx) + reach;
        int64_t X0 = (int64_t)floor(xlo), X1 = (int64_t)ceil(xhi);
        int64_t Y0 = (int64_t)floor(fmax(ylo, r0)), Y1 = (int64_t)ceil(fmin(yhi, r1));
        if (X0 < 0) X0 = 0;
        if (X1 > (int64_t)c->W - 1) X1 = (int64_t)c->W - 1;
        if (Y0 < (int64_t)r0) Y0 = (int64_t)r0;
        if (Y1 > (int64_t)r1 - 1) Y1 = (int64_t)r1 - 1;
        double dx = s->bx - s->ax, dy = s->by - s->ay, len2 = dx * dx + dy * dy;
        for (int64_t y = Y0; y <= Y1; y++)
            for (int64_t x = X0; x <= X1; x++) {
                double px = x + 0.5 - s->ax, py = y + 0.5 - s->ay;
                double u = len2 > 0 ? (px * dx + py * dy) / len2 : 0;
                if (u < 0) u = 0;
                if (u > 1) u = 1;
                double ex = px - u * dx, ey = py - u * dy, d = sqrt(ex * ex + ey * ey);
                /* Coverage of a 1-pixel box by a line of width 2 hw. */
                double a = hw + 0.5 - d;
                if (a <= 0) continue;
                if (a > 1) a = 1;
                if (j->width < 1) a *= j->width;
                /* Depth keys are affine along the projected segment. */
                double key = s->ka + u * (s->kb - s->ka);
                double vis = visible(c, (uint32_t)x, (uint32_t)y, rs_key_dist(c, key), j->bias);
                const double *col = c->sc->wire_sharp && c->sc->wire_sharp[e] ? j->sharp_col : j->col;
                if (vis > 0) blend(c->pix + 3 * ((size_t)y * c->W + (size_t)x), col, a * vis);
            }
    }
}

static double mark_radius(const rs_ctx *c)
{
    return c->o.mark_radius > 0 ? c->o.mark_radius : fmax(2.5, c->H / 160.0);
}

/* Is mark m visible, and where: pixel centre (x, y). */
static int mark_at(const rs_ctx *c, uint32_t m, double *x, double *y)
{
    double sx, sy, key;
    if (!rs_project(c, c->sc->mark_points + 3 * (size_t)m, &sx, &sy, &key)) return 0;
    *x = sx / c->k;
    *y = sy / c->k;
    if (!(*x >= 0 && *y >= 0 && *x < c->W && *y < c->H)) return 0;
    return visible(c, (uint32_t)*x, (uint32_t)*y, rs_key_dist(c, key), 0.02 * c->cam.scene_radius) > 0.5;
}

static void dots(rs_ctx *c)
{
    static const double fill[3] = { 0.80, 0.02, 0.02 }, ring[3] = { 0.01, 0.01, 0.01 };
    double r = mark_radius(c);
    for (uint32_t m = 0; m < c->sc->num_marks; m++) {
        double cx, cy;
        if (!mark_at(c, m, &cx, &cy)) continue;
        int64_t x0 = (int64_t)floor(cx - r - 2), x1 = (int64_t)ceil(cx + r + 2);
        int64_t y0 = (int64_t)floor(cy - r - 2), y1 = (int64_t)ceil(cy + r + 2);
        for (int64_t y = y0 < 0 ? 0 : y0; y <= y1 && y < (int64_t)c->H; y++)
            for (int64_t x = x0 < 0 ? 0 : x0; x <= x1 && x < (int64_t)c->W; x++) {
                double d = hypot(x + 0.5 - cx, y + 0.5 - cy);
                float *p = c->pix + 3 * ((size_t)y * c->W + (size_t)x);
                double outer = r + 1.2 - d, inner = r - d;
                if (outer > 0) blend(p, ring, outer > 1 ? 1 : outer);
                if (inner > 0) blend(p, fill, inner > 1 ? 1 : inner);
            }
    }
}

ss_result rs_wire(rs_ctx *c, ss_error *err)
{
    const ss_scene *sc = c->sc;
    if (sc->num_wire_edges > 0) {
        wjob j = { c, NULL, sc->num_wire_edges, 0, 0, { 0, 0, 0 }, { 0, 0, 0 } };
        j.segs = rs_buf(c->buf, RB_SEGS, sizeof *j.segs * (size_t)j.n);
        if (!j.segs) return ss_error_set(err, SS_ERR_NOMEM, "out of memory for %u wire edges", j.n);
        j.width = c->o.wire_width > 0 ? c->o.wire_width : fmax(1.0, c->H / 1024.0);
        j.bias = 0.01 * c->cam.scene_radius;
        const double *wc = c->o.wire_color;
        /* band modes: a blue that stays visible on the black bands too */
        double def[3] = { 0.08, 0.08, 0.10 }, band[3] = { 0.15, 0.45, 0.95 };
        if (c->o.mode == SS_RENDER_ISOPHOTES || c->o.mode == SS_RENDER_REFLECTION) memcpy(def, band, sizeof def);
        if (!(wc[0] || wc[1] || wc[2])) wc = def;
        for (int i = 0; i < 3; i++) j.col[i] = rs_srgb_to_linear(wc[i]);
        const double *sw = c->o.wire_sharp_color, sdef[3] = { 0.9, 0.35, 0.0 };
        if (!(sw[0] || sw[1] || sw[2])) sw = sdef;
        for (int i = 0; i < 3; i++) j.sharp_col[i] = rs_srgb_to_linear(sw[i]);
        rs_parallel(c->pool, RS_CHUNKS, task_project, &j);
        rs_parallel(c->pool, (c->H + WIRE_ROWS - 1) / WIRE_ROWS, task_lines, &j);
    }
    if (sc->num_marks > 0) dots(c);
    return SS_OK;
}

ss_result rs_mark_labels(rs_ctx *c, ss_image *img, ss_error *err)
{
    if (!c->sc->mark_labels) return SS_OK;
    static const uint8_t ink[3] = { 150, 0, 0 };
    double r = mark_radius(c), fs = fmax(10.0, c->H / 42.0);
    for (uint32_t m = 0; m < c->sc->num_marks; m++) {
        const char *lab = c->sc->mark_labels[m];
        double cx, cy;
        if (!lab || !*lab || !mark_at(c, m, &cx, &cy)) continue;
        /* Draw a thin white halo first so labels read on dark bands too. */
        static const uint8_t halo[3] = { 255, 255, 255 };
        int x = (int)lround(cx + r + 2), y = (int)lround(cy - r - 1);
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                if (!dx && !dy) continue;
                ss_result res = ss_text_draw(img, x + dx, y + dy, lab, fs, halo, c->o.font_path, err);
                if (res != SS_OK) return res;
            }
        ss_result res = ss_text_draw(img, x, y, lab, fs, ink, c->o.font_path, err);
        if (res != SS_OK) return res;
    }
    return SS_OK;
}
