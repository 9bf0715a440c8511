/* plot_png.c - a plot rasterised into an RGB image: anti-aliased thick
 * lines (coverage = clamp(w/2 + 1/2 - distance to the segment), kept as the
 * maximum per pixel over one polyline so joints are not drawn twice),
 * dashes, dots, and text through the renderer's FreeType text (render.h);
 * written with the renderer's PNG writer (temporary name, then rename). */
#include "analysis/plot_internal.h"
#include "subshade/render.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct canvas {
    ss_image img;
    float *mask;              /* W*H coverage of the polyline being drawn */
    int bx0, by0, bx1, by1;   /* dirty box of mask */
    double cx0, cy0, cx1, cy1;/* clip rectangle */
    int text_ok;              /* 0 after the first text failure (no font) */
    ss_warnings *w;
} canvas;

static void mask_reset(canvas *c)
{
    c->bx0 = (int)c->img.width, c->by0 = (int)c->img.height, c->bx1 = -1, c->by1 = -1;
}

static void clip_all(canvas *c)
{
    c->cx0 = 0, c->cy0 = 0, c->cx1 = c->img.width, c->cy1 = c->img.height;
}

static void mask_segment(canvas *c, double x0, double y0, double x1, double y1, double width)
{
    double hw = 0.5 * width, pad = hw + 1.0;
    int ix0 = (int)floor(fmax(fmin(x0, x1) - pad, c->cx0)), ix1 = (int)ceil(fmin(fmax(x0, x1) + pad, c->cx1));
    int iy0 = (int)floor(fmax(fmin(y0, y1) - pad, c->cy0)), iy1 = (int)ceil(fmin(fmax(y0, y1) + pad, c->cy1));
    double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
    const int W = (int)c->img.width, H = (int)c->img.height;
    if (ix0 < 0) ix0 = 0;
    if (iy0 < 0) iy0 = 0;
    if (ix1 > W) ix1 = W;
    if (iy1 > H) iy1 = H;
    for (int y = iy0; y < iy1; y++)
        for (int x = ix0; x < ix1; x++) {
            double px = x + 0.5 - x0, py = y + 0.5 - y0;
            double t = len2 > 0 ? (px * dx + py * dy) / len2 : 0.0;
            t = t < 0 ? 0 : t > 1 ? 1 : t;
            double ex = px - t * dx, ey = py - t * dy, d = sqrt(ex * ex + ey * ey);
            double cov = hw + 0.5 - d;
            if (cov <= 0) continue;
            if (cov > 1) cov = 1;
            float *m = &c->mask[(size_t)y * W + x];
            if (cov > *m) *m = (float)cov;
        }
    if (ix0 < c->bx0) c->bx0 = ix0;
    if (iy0 < c->by0) c->by0 = iy0;
    if (ix1 - 1 > c->bx1) c->bx1 = ix1 - 1;
    if (iy1 - 1 > c->by1) c->by1 = iy1 - 1;
}

static void mask_dot(canvas *c, double x, double y, double r)
{
    mask_segment(c, x, y, x, y, 2 * r);
}

/* Blend the mask into the image with colour rgb and clear it. */
static void mask_flush(canvas *c, uint32_t rgb)
{
    const int W = (int)c->img.width;
    double col[3] = { (rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255 };
    for (int y = c->by0; y <= c->by1; y++)
        for (int x = c->bx0; x <= c->bx1; x++) {
            float *m = &c->mask[(size_t)y * W + x];
            if (*m <= 0.0f) continue;
            uint8_t *px = c->img.rgb + 3 * ((size_t)y * W + x);
            for (int k = 0; k < 3; k++) px[k] = (uint8_t)lround(px[k] * (1.0 - *m) + col[k] * *m);
            *m = 0.0f;
        }
    mask_reset(c);
}

/* A polyline, solid or dashed (8 on, 5 off pixels, continued across joints). */
static void polyline(canvas *c, const double *xs, const double *ys, uint32_t n, double width,
                     int dashed, uint32_t rgb)
{
    double phase = 0.0; /* distance into the current 13-pixel dash period */
    for (uint32_t i = 0; i + 1 < n; i++) {
        double x0 = xs[i], y0 = ys[i], x1 = xs[i + 1], y1 = ys[i + 1];
        if (!dashed) { mask_segment(c, x0, y0, x1, y1, width); continue; }
        double len = hypot(x1 - x0, y1 - y0), s = 0.0;
        while (s < len) {
            double in = fmod(phase, 13.0), step = in < 8.0 ? 8.0 - in : 13.0 - in;
            double e = fmin(len, s + step);
            if (in < 8.0 && len > 0)
                mask_segment(c, x0 + (x1 - x0) * s / len, y0 + (y1 - y0) * s / len,
                             x0 + (x1 - x0) * e / len, y0 + (y1 - y0) * e / len, width);
            phase += e - s;
            s = e;
        }
    }
    mask_flush(c, rgb);
}

static void line(canvas *c, double x0, double y0, double x1, double y1, double width, int dashed,
                 uint32_t rgb)
{
    double xs[2] = { x0, x1 }, ys[2] = { y0, y1 };
    polyline(c, xs, ys, 2, width, dashed, rgb);
}

/* Text anchored at its start (0), middle (1) or end (2).  The renderer's
 * markup characters are escaped so labels print literally. */
static void text(canvas *c, double x, double y, int anchor, double size, uint32_t rgb, const char *s)
{
    if (!c->text_ok || !s) return;
    char buf[512];
    size_t o = 0;
    for (; *s && o + 3 < sizeof buf; s++) {
        if (*s == '^' || *s == '_') buf[o++] = '\\';
        buf[o++] = *s;
    }
    buf[o] = 0;
    ss_error e = { 0 };
    int w = 0;
    if (anchor && ss_text_measure(buf, size, NULL, &w, NULL, NULL, &e) != SS_OK) w = 0;
    const uint8_t col[3] = { (uint8_t)(rgb >> 16), (uint8_t)(rgb >> 8), (uint8_t)rgb };
    int px = (int)lround(x - (anchor == 1 ? w / 2.0 : anchor == 2 ? w : 0));
    if (ss_text_draw(&c->img, px, (int)lround(y), buf, size, col, NULL, &e) != SS_OK) {
        c->text_ok = 0;
        ss_warn(c->w, "plot: PNG without text: %s", e.message);
    }
}

static void panel_png(canvas *c, const ss_plot_panel *pn, const plot_frame *fr)
{
    double ticks[64];
    char buf[64];
    clip_all(c);
    int nx = ss_plot_ticks(fr->xmin, fr->xmax, fr->xstep, ticks, 64);
    for (int i = 0; i < nx; i++) {
        double x = floor(plot_px(fr, ticks[i])) + 0.5;
        line(c, x, fr->top, x, fr->bottom, 1.0, 0, 0xe4e4e4);
        line(c, x, fr->bottom, x, fr->bottom + 5, 1.0, 0, 0x000000);
        ss_plot_tick_label(ticks[i], fr->xstep, buf, sizeof buf);
        text(c, x, fr->bottom + 20, 1, PLOT_FONT_PX, 0x000000, buf);
    }
    int ny = ss_plot_ticks(fr->ymin, fr->ymax, fr->ystep, ticks, 64);
    for (int i = 0; i < ny; i++) {
        double y = floor(plot_py(fr, ticks[i])) + 0.5;
        line(c, fr->left, y, fr->right, y, 1.0, 0, 0xe4e4e4);
        line(c, fr->left - 5, y, fr->left, y, 1.0, 0, 0x000000);
        ss_plot_tick_label(ticks[i], fr->ystep, buf, sizeof buf);
        text(c, fr->left - 8, y + 5, 2, PLOT_FONT_PX, 0x000000, buf);
    }
    double bx[5] = { fr->left, fr->right, fr->right, fr->left, fr->left };
    double by[5] = { fr->top, fr->top, fr->bottom, fr->bottom, fr->top };
    polyline(c, bx, by, 5, 1.0, 0, 0x000000);
    double cx = 0.5 * (fr->left + fr->right);
    if (pn->title) text(c, cx, 22, 1, PLOT_TITLE_PX, 0x000000, pn->title);
    if (pn->ylabel) text(c, fr->left, fr->top - 8, 0, PLOT_FONT_PX, 0x000000, pn->ylabel);
    if (pn->xlabel) text(c, cx, c->img.height - 12.0, 1, PLOT_FONT_PX, 0x000000, pn->xlabel);
    if (pn->has_hline && pn->hline >= fr->ymin && pn->hline <= fr->ymax) {
        double y = plot_py(fr, pn->hline);
        line(c, fr->left, y, fr->right, y, 1.5, 1, 0x808080);
        if (pn->hline_label) text(c, fr->right - 6, y - 6, 2, PLOT_FONT_PX, 0x606060, pn->hline_label);
    }
    c->cx0 = fr->left, c->cy0 = fr->top, c->cx1 = fr->right, c->cy1 = fr->bottom;
    for (uint32_t s = 0; s < pn->num_series; s++) {
        const ss_plot_series *se = &pn->series[s];
        if (se->count == 0) continue;
        double *xs = malloc(se->count * sizeof *xs), *ys = malloc(se->count * sizeof *ys);
        if (xs && ys) {
            for (uint32_t i = 0; i < se->count; i++) {
                xs[i] = plot_px(fr, se->x[i]);
                ys[i] = plot_py(fr, se->y[i]);
            }
            polyline(c, xs, ys, se->count, se->width > 0 ? se->width : 2.0, se->dashed, se->rgb);
            if (se->markers) {
                for (uint32_t i = 0; i < se->count; i++) mask_dot(c, xs[i], ys[i], 3.0);
                mask_flush(c, se->rgb);
            }
        }
        free(xs);
        free(ys);
    }
    clip_all(c);
    uint32_t entries = 0;
    for (uint32_t s = 0; s < pn->num_series; s++) entries += pn->series[s].label != NULL;
    if (!entries) return;
    double lw = 190, lh = 10 + 20.0 * entries, lx, ly;
    legend_box(pn, fr, lw, lh, &lx, &ly);
    for (int y = (int)ly; y < (int)(ly + lh); y++) /* white box */
        for (int x = (int)lx; x < (int)(lx + lw); x++)
            if (x >= 0 && y >= 0 && x < (int)c->img.width && y < (int)c->img.height)
                memset(c->img.rgb + 3 * ((size_t)y * c->img.width + x), 255, 3);
    double rx[5] = { lx, lx + lw, lx + lw, lx, lx }, ry[5] = { ly, ly, ly + lh, ly + lh, ly };
    polyline(c, rx, ry, 5, 1.0, 0, 0xa0a0a0);
    double y = ly + 18;
    for (uint32_t s = 0; s < pn->num_series; s++) {
        const ss_plot_series *se = &pn->series[s];
        if (!se->label) continue;
        line(c, lx + 8, y - 5, lx + 36, y - 5, se->width > 0 ? se->width : 2.0, se->dashed, se->rgb);
        text(c, lx + 44, y, 0, PLOT_FONT_PX - 1, 0x000000, se->label);
        y += 20;
    }
}

ss_result ss_plot_write_png(const ss_plot *plot, const char *path, ss_warnings *w, ss_error *err)
{
    plot_frame frames[SS_PLOT_MAX_PANELS];
    uint32_t W, H;
    ss_result r = ss_plot_layout(plot, frames, &W, &H, err);
    if (r != SS_OK) return r;
    canvas c = { 0 };
    c.text_ok = 1;
    c.w = w;
    r = ss_image_alloc(&c.img, W, H, NULL, err);
    if (r != SS_OK) return r;
    c.mask = calloc((size_t)W * H, sizeof *c.mask);
    if (!c.mask) {
        ss_image_free(&c.img);
        return ss_error_set(err, SS_ERR_NOMEM, "plot: out of memory for a %ux%u image", W, H);
    }
    mask_reset(&c);
    for (uint32_t p = 0; p < plot->num_panels; p++) panel_png(&c, &plot->panel[p], &frames[p]);
    r = ss_png_write(&c.img, path, err);
    free(c.mask);
    ss_image_free(&c.img);
    return r;
}
