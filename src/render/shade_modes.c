/* Shading modes: per-sample fields (shade), per-pixel band filtering, colour
 * mapping and sample averaging (resolve), and the colour bar. */
#include "render_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define ONE (1 << RS_SUBBITS)
#define NOTRI UINT32_MAX

static inline double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void norm3(double a[3])
{
    double l2 = dot3(a, a);
    if (l2 > 0) {
        double s = 1 / sqrt(l2);
        a[0] *= s; a[1] *= s; a[2] *= s;
    }
}

/* c->rot times d: world direction to camera coordinates. */
static void rot3(const rs_ctx *c, const double d[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = c->rot[3 * i] * d[0] + c->rot[3 * i + 1] * d[1] + c->rot[3 * i + 2] * d[2];
}

/* Interpolate a per-vertex 3-vector field with weights b and rotate it into
 * camera coordinates (normals are directions: rotation only). */
static void interp_dir(const rs_ctx *c, const double *field, const uint32_t *tv, const double b[3],
                       double out[3])
{
    const double *f0 = field + 3 * (size_t)tv[0], *f1 = field + 3 * (size_t)tv[1], *f2 = field + 3 * (size_t)tv[2];
    double w[3];
    for (int k = 0; k < 3; k++) w[k] = b[0] * f0[k] + b[1] * f1[k] + b[2] * f2[k];
    rot3(c, w, out);
    norm3(out);
}

/* x^48 by squaring (the Blinn-Phong exponent). */
static double pow48(double x)
{
    double x3 = x * x * x, x6 = x3 * x3, x12 = x6 * x6, x24 = x12 * x12;
    return x24 * x24;
}

/* Blinn-Phong with a key and a fill light, ambient term, white highlight. */
static void shade_phong(const rs_ctx *c, const double n[3], const double v[3], double out[3])
{
    double dk = dot3(n, c->light_key), df = dot3(n, c->light_fill);
    double diff = 0.08 + 0.80 * (dk > 0 ? dk : 0) + 0.28 * (df > 0 ? df : 0);
    double spec = 0;
    if (dk > 0) {
        double h[3] = { c->light_key[0] - v[0], c->light_key[1] - v[1], c->light_key[2] - v[2] };
        norm3(h);
        double nh = dot3(n, h);
        if (nh > 0) spec = 0.30 * (c->o.shininess == 48 ? pow48(nh) : pow(nh, c->o.shininess));
    }
    for (int k = 0; k < 3; k++) out[k] = c->mat[k] * diff + spec;
}

/* Everything a sample needs, at point (px, py) of triangle t in fixed-point
 * sample units: perspective-correct barycentrics b, the camera-space normal
 * n (flipped on back faces: two-sided lighting) and the view ray vv. */
static void eval_geom(const rs_ctx *c, uint32_t t, double px, double py, double b[3], double n[3],
                      double vv[3])
{
    const ss_scene *sc = c->sc;
    const uint32_t *tv = c->tri + 3 * (size_t)t;
    const rs_vert *v[3] = { c->verts + tv[0], c->verts + tv[1], c->verts + tv[2] };
    /* Screen-space barycentrics l_e (edge functions), then the perspective
     * correction b_i ~ l_i / d_i. */
    double l[3], sum = 0;
    for (int e = 0; e < 3; e++) {
        const rs_vert *A = v[(e + 1) % 3], *B = v[(e + 2) % 3];
        l[e] = (double)(B->x - A->x) * (py - A->y) - (double)(B->y - A->y) * (px - A->x);
    }
    double area = l[0] + l[1] + l[2], ia = 1 / area;
    for (int e = 0; e < 3; e++) { b[e] = l[e] * ia * v[e]->invw; sum += b[e]; }
    double is = 1 / sum;
    for (int e = 0; e < 3; e++) b[e] *= is;
    /* In image coordinates (rows down) a triangle wound counter-clockwise as
     * seen by the viewer has negative area. */
    int front = area < 0;
    const rs_attr *a[3] = { c->attrs + tv[0], c->attrs + tv[1], c->attrs + tv[2] };
    if (sc->normals && c->cnrm) {
        const uint32_t *ta = c->tri_attr + 3 * (size_t)t;
        const float *m0 = c->cnrm + 3 * (size_t)ta[0], *m1 = c->cnrm + 3 * (size_t)ta[1],
                    *m2 = c->cnrm + 3 * (size_t)ta[2];
        for (int k = 0; k < 3; k++) n[k] = b[0] * m0[k] + b[1] * m1[k] + b[2] * m2[k];
    } else if (sc->normals) {
        for (int k = 0; k < 3; k++) n[k] = b[0] * a[0]->n[k] + b[1] * a[1]->n[k] + b[2] * a[2]->n[k];
    } else {
        double a1[3], a2[3];
        for (int k = 0; k < 3; k++) { a1[k] = a[1]->p[k] - a[0]->p[k]; a2[k] = a[2]->p[k] - a[0]->p[k]; }
        n[0] = a1[1] * a2[2] - a1[2] * a2[1];
        n[1] = a1[2] * a2[0] - a1[0] * a2[2];
        n[2] = a1[0] * a2[1] - a1[1] * a2[0];
    }
    norm3(n);
    if (!front) { n[0] = -n[0]; n[1] = -n[1]; n[2] = -n[2]; }
    if (c->cam.ortho) {
        vv[0] = 0; vv[1] = 0; vv[2] = -1;
    } else {
        for (int k = 0; k < 3; k++) vv[k] = b[0] * a[0]->p[k] + b[1] * a[1]->p[k] + b[2] * a[2]->p[k];
        norm3(vv);
    }
}

/* The mode's value s at a sample (isophotes, reflection, weights, angle). */
static double mode_value(const rs_ctx *c, uint32_t t, const double b[3], const double n[3], const double vv[3])
{
    const ss_scene *sc = c->sc;
    /* Field entries of the triangle's corners: per corner or per vertex. */
    const uint32_t *tv = c->tri_attr ? c->tri_attr + 3 * (size_t)t : c->tri + 3 * (size_t)t;
    switch (c->o.mode) {
    case SS_RENDER_ISOPHOTES:
        /* s = N (n.l + 1) / 2: N bands over n.l in [-1, 1]. */
        return c->o.stripes * 0.5 * (dot3(n, c->light_iso) + 1);
    case SS_RENDER_REFLECTION: {
        double vn = dot3(vv, n), r[3];
        for (int k = 0; k < 3; k++) r[k] = vv[k] - 2 * vn * n[k];
        return c->o.stripes * atan2(dot3(r, c->stripe_e2), dot3(r, c->stripe_e1)) / (2 * PI);
    }
    case SS_RENDER_WEIGHTS:
        return b[0] * sc->scalars[tv[0]] + b[1] * sc->scalars[tv[1]] + b[2] * sc->scalars[tv[2]];
    case SS_RENDER_ANGLE: {
        /* Not flipped on back faces: the angle between the fields is the same. */
        double n1[3], n2[3];
        if (sc->normals) interp_dir(c, sc->normals, tv, b, n1);
        else memcpy(n1, n, sizeof n1);
        interp_dir(c, sc->normals2, tv, b, n2);
        double cr[3] = { n1[1] * n2[2] - n1[2] * n2[1], n1[2] * n2[0] - n1[0] * n2[2],
                         n1[0] * n2[1] - n1[1] * n2[0] };
        /* atan2(|n1 x n2|, n1.n2): accurate for tiny angles, where
         * acos(n1.n2) would return rounding noise. */
        return atan2(sqrt(dot3(cr, cr)), dot3(n1, n2)) * 180 / PI;
    }
    default:
        return 0;
    }
}

/* Linear colour of a smooth-mode sample (shaded, ev, weights, angle). */
static void smooth_colour(const rs_ctx *c, uint32_t t, double px, double py, double col[3])
{
    double b[3], n[3], vv[3];
    eval_geom(c, t, px, py, b, n, vv);
    if (c->o.mode == SS_RENDER_WEIGHTS || c->o.mode == SS_RENDER_ANGLE) {
        double s = mode_value(c, t, b, n, vv), span = c->range_hi - c->range_lo, m[3];
        ss_colormap_viridis(span > 0 ? (s - c->range_lo) / span : 0, m);
        /* Colour maps are lit by a headlight (towards the eye), which keeps
         * the shape readable without favouring a side. */
        double dh = -dot3(n, vv), lf = 0.55 + 0.45 * (dh > 0 ? dh : 0);
        for (int i = 0; i < 3; i++) col[i] = rs_srgb_to_linear(m[i]) * lf;
    } else {
        shade_phong(c, n, vv, col);
    }
}

static int band_mode(const rs_ctx *c)
{
    return c->o.mode == SS_RENDER_ISOPHOTES || c->o.mode == SS_RENDER_REFLECTION;
}

/* Fill sval for the samples of one band of sample rows. */
static void task_shade(void *ctx, uint32_t band)
{
    rs_ctx *c = ctx;
    uint32_t y0 = band * RS_BAND_ROWS, y1 = y0 + RS_BAND_ROWS;
    if (y1 > c->SH) y1 = c->SH;
    for (uint32_t y = y0; y < y1; y++)
        for (uint32_t x = 0; x < c->SW; x++) {
            size_t idx = (size_t)y * c->SW + x;
            uint32_t t = c->ids[idx];
            if (t == NOTRI) { c->sval[idx] = 0; continue; }
            double b[3], n[3], vv[3];
            eval_geom(c, t, (double)x * ONE + ONE / 2, (double)y * ONE + ONE / 2, b, n, vv);
            c->sval[idx] = (float)mode_value(c, t, b, n, vv);
        }
}

/* Per-sample values are needed by the band modes (their derivatives) and by
 * angle mode (its default range is the largest visible angle). */
int rs_needs_sval(const rs_ctx *c)
{
    return band_mode(c) || c->o.mode == SS_RENDER_ANGLE;
}

uint32_t ss_render_auto_stripes(double lo, double hi)
{
    double span = hi - lo;
    if (!(span > 12.0 / SS_RENDER_MAX_STRIPES)) return SS_RENDER_MAX_STRIPES;
    long n = lround(12 / span);
    return n < 1 ? 1 : (uint32_t)n;
}

static void task_scale(void *ctx, uint32_t band)
{
    rs_ctx *c = ctx;
    size_t i0 = (size_t)band * RS_BAND_ROWS * c->SW, i1 = i0 + (size_t)RS_BAND_ROWS * c->SW;
    if (i1 > (size_t)c->SW * c->SH) i1 = (size_t)c->SW * c->SH;
    for (size_t i = i0; i < i1; i++) c->sval[i] *= (float)c->o.stripes;
}

void rs_shade(rs_ctx *c)
{
    if (!rs_needs_sval(c)) return;
    if (c->o.mode != SS_RENDER_ISOPHOTES || c->o.stripes) {
        rs_parallel(c->pool, c->nbands, task_shade, c);
        return;
    }
    /* Automatic isophotes: s for one stripe is (n.l + 1) / 2; its range over
     * the visible samples sets the count, then s is scaled by it. */
    c->o.stripes = 1;
    rs_parallel(c->pool, c->nbands, task_shade, c);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < (size_t)c->SW * c->SH; i++)
        if (c->ids[i] != NOTRI) {
            if (c->sval[i] < lo) lo = c->sval[i];
            if (c->sval[i] > hi) hi = c->sval[i];
        }
    c->o.stripes = lo <= hi ? ss_render_auto_stripes(lo, hi) : 16;
    rs_parallel(c->pool, c->nbands, task_scale, c);
}

/* Difference of the stripe coordinate between two samples; reflection's s is
 * an angle, so differences wrap modulo `stripes` (a full turn). */
static double sdiff(const rs_ctx *c, double a, double b)
{
    double d = a - b;
    if (c->o.mode == SS_RENDER_REFLECTION) {
        double N = c->o.stripes;
        d = fmod(d, N);
        if (d > N / 2) d -= N;
        if (d < -N / 2) d += N;
    }
    return d;
}

/* Screen-space derivative of s along one axis at sample (x, y): the smaller
 * of the forward and backward differences to foreground neighbours, so a
 * silhouette or an occluding contour next to the sample does not inflate it. */
static double deriv(const rs_ctx *c, uint32_t x, uint32_t y, int dx, int dy)
{
    size_t idx = (size_t)y * c->SW + x;
    double s = c->sval[idx], best = INFINITY;
    for (int sign = -1; sign <= 1; sign += 2) {
        int64_t nx = (int64_t)x + sign * dx, ny = (int64_t)y + sign * dy;
        if (nx < 0 || ny < 0 || nx >= c->SW || ny >= c->SH) continue;
        size_t j = (size_t)ny * c->SW + (size_t)nx;
        if (c->ids[j] == NOTRI) continue;
        double d = fabs(sdiff(c, c->sval[j], s));
        if (d < best) best = d;
    }
    return isfinite(best) ? best : 0;
}

/* Integral of the square wave q(x) = [floor(x) is odd] from 0 to x. */
static double sq_int(double x)
{
    double h = floor(x / 2);
    double r = x - 2 * h - 1;
    return h + (r > 0 ? r : 0);
}

/* Fraction of dark band in the box [s - w/2, s + w/2]: the band pattern
 * pre-filtered over one sample's footprint. */
static double band_dark(double s, double w)
{
    if (w < 1e-6) return fmod(floor(s), 2) != 0 ? 1 : 0;
    if (w > 4) return 0.5;
    return (sq_int(s + w / 2) - sq_int(s - w / 2)) / w;
}

static void task_resolve(void *ctx, uint32_t y)
{
    rs_ctx *c = ctx;
    uint32_t k = c->k;
    double inv = 1.0 / ((double)k * k);
    int bands = band_mode(c);
    for (uint32_t x = 0; x < c->W; x++) {
        double acc[3] = { 0, 0, 0 };
        if (bands) {
            for (uint32_t sy = y * k; sy < (y + 1) * k; sy++)
                for (uint32_t sx = x * k; sx < (x + 1) * k; sx++) {
                    size_t idx = (size_t)sy * c->SW + sx;
                    double g;
                    if (c->ids[idx] == NOTRI) {
                        for (int i = 0; i < 3; i++) acc[i] += c->bg[i] * inv;
                        continue;
                    }
                    double gx = deriv(c, sx, sy, 1, 0), gy = deriv(c, sx, sy, 0, 1);
                    double dark = band_dark(c->sval[idx], sqrt(gx * gx + gy * gy));
                    g = 0.92 * (1 - dark) + 0.015 * dark;
                    for (int i = 0; i < 3; i++) acc[i] += g * inv;
                }
        } else {
            /* Smooth modes: each triangle present in the pixel is shaded
             * once, at the centroid of its samples (inside it: the triangle
             * is convex), and weighted by its sample count - as
             * multisampling does; a pixel inside one triangle costs one
             * evaluation at its centre. */
            uint32_t ids[SS_RENDER_MAX_SAMPLES], cnt[SS_RENDER_MAX_SAMPLES], nd = 0;
            double cx[SS_RENDER_MAX_SAMPLES], cy[SS_RENDER_MAX_SAMPLES];
            for (uint32_t sy = y * k; sy < (y + 1) * k; sy++)
                for (uint32_t sx = x * k; sx < (x + 1) * k; sx++) {
                    uint32_t t = c->ids[(size_t)sy * c->SW + sx], d = 0;
                    while (d < nd && ids[d] != t) d++;
                    if (d == nd) { ids[d] = t; cnt[d] = 0; cx[d] = cy[d] = 0; nd++; }
                    cnt[d]++;
                    cx[d] += sx;
                    cy[d] += sy;
                }
            for (uint32_t d = 0; d < nd; d++) {
                double col[3], w = cnt[d] * inv;
                if (ids[d] == NOTRI) memcpy(col, c->bg, sizeof col);
                else smooth_colour(c, ids[d], (cx[d] / cnt[d]) * ONE + ONE / 2, (cy[d] / cnt[d]) * ONE + ONE / 2, col);
                for (int i = 0; i < 3; i++) acc[i] += col[i] * w;
            }
        }
        float *p = c->pix + 3 * ((size_t)y * c->W + x);
        for (int i = 0; i < 3; i++) p[i] = (float)acc[i];
    }
}

void rs_resolve(rs_ctx *c)
{
    rs_parallel(c->pool, c->H, task_resolve, c);
}

/* A round-number tick label. */
static void fmt_tick(char *buf, size_t n, double v)
{
    if (fabs(v) < 1e-12) v = 0;
    snprintf(buf, n, "%.3g", v);
}

/* Vertical colour bar in the strip right of the viewport: the map from
 * range_lo (bottom) to range_hi (top), a frame, five ticks and a title. */
ss_result rs_colorbar(rs_ctx *c, ss_image *img, ss_error *err)
{
    const char *title = c->o.colorbar_title;
    if (!title) title = c->o.mode == SS_RENDER_WEIGHTS ? "b^p" : "angle (\xc2\xb0)";
    double fs = c->H / 40.0;
    if (fs < 10) fs = 10;
    ss_result r;
    /* Widest tick label, so the bar can sit where every label fits. */
    int lw = 0;
    for (int i = 0; i <= 4; i++) {
        char buf[32];
        int w = 0;
        fmt_tick(buf, sizeof buf, c->range_lo + (c->range_hi - c->range_lo) * i / 4.0);
        if ((r = ss_text_measure(buf, fs, c->o.font_path, &w, NULL, NULL, err)) != SS_OK) return r;
        if (w > lw) lw = w;
    }
    int strip_x = (int)(c->vp_cx + c->vp_half);
    int avail = (int)c->W - strip_x;
    int bw = (int)(fs * 1.1), bh = (int)(c->H * 0.5);
    int bx = strip_x + (int)(avail * 0.12), by = (int)((c->H - bh) / 2);
    int right = bx + bw + bw / 3 + (int)(fs * 0.3) + lw + 2;
    if (right > (int)c->W) bx -= right - (int)c->W;
    if (bx < 0) bx = 0;
    for (int yy = 0; yy < bh; yy++) {
        double m[3];
        ss_colormap_viridis(1.0 - (double)yy / (bh - 1), m);
        for (int xx = 0; xx < bw; xx++) {
            int X = bx + xx, Y = by + yy;
            if (X < 0 || Y < 0 || X >= (int)c->W || Y >= (int)c->H) continue;
            uint8_t *p = img->rgb + 3 * ((size_t)Y * c->W + X);
            for (int i = 0; i < 3; i++) p[i] = (uint8_t)lround(m[i] * 255);
        }
    }
    static const uint8_t ink[3] = { 20, 20, 20 };
    /* frame */
    for (int xx = -1; xx <= bw; xx++)
        for (int side = 0; side < 2; side++) {
            int X = bx + xx, Y = side ? by + bh : by - 1;
            if (X >= 0 && Y >= 0 && X < (int)c->W && Y < (int)c->H)
                memcpy(img->rgb + 3 * ((size_t)Y * c->W + X), ink, 3);
        }
    for (int yy = -1; yy <= bh; yy++)
        for (int side = 0; side < 2; side++) {
            int X = side ? bx + bw : bx - 1, Y = by + yy;
            if (X >= 0 && Y >= 0 && X < (int)c->W && Y < (int)c->H)
                memcpy(img->rgb + 3 * ((size_t)Y * c->W + X), ink, 3);
        }
    for (int i = 0; i <= 4; i++) {
        double v = c->range_lo + (c->range_hi - c->range_lo) * i / 4.0;
        char buf[32];
        fmt_tick(buf, sizeof buf, v);
        int Y = by + bh - (int)lround((double)bh * i / 4.0);
        for (int xx = 0; xx < bw / 3; xx++) {
            int X = bx + bw + xx;
            if (X < (int)c->W && Y >= 0 && Y < (int)c->H)
                memcpy(img->rgb + 3 * ((size_t)Y * c->W + X), ink, 3);
        }
        int asc = 0;
        r = ss_text_measure(buf, fs, c->o.font_path, NULL, &asc, NULL, err);
        if (r != SS_OK) return r;
        r = ss_text_draw(img, bx + bw + bw / 3 + (int)(fs * 0.3), Y + asc / 2, buf, fs, ink,
                         c->o.font_path, err);
        if (r != SS_OK) return r;
    }
    int tw = 0;
    r = ss_text_measure(title, fs * 1.1, c->o.font_path, &tw, NULL, NULL, err);
    if (r != SS_OK) return r;
    int tx = bx + bw / 2 - tw / 2;
    if (tx + tw > (int)c->W - 2) tx = (int)c->W - 2 - tw;
    return ss_text_draw(img, tx, by - (int)(fs * 0.8), title, fs * 1.1, ink, c->o.font_path, err);
}
