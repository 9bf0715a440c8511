/* plot.c - plot layout (axis ranges, "nice" ticks, panel boxes) and the
 * format dispatch of ss_plot_write.  The writers are plot_svg.c and
 * plot_png.c. */
#include "analysis/plot_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Step of the form {1, 2, 5} x 10^k giving about `want` intervals. */
static double nice_step(double span, int want)
{
    double raw = span / want, mag = pow(10.0, floor(log10(raw))), r = raw / mag;
    double m = r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0;
    return m * mag;
}

int ss_plot_ticks(double min, double max, double step, double *ticks, int cap)
{
    int n = 0;
    double first = ceil(min / step - 1e-9) * step;
    for (double t = first; t <= max + 1e-9 * step && n < cap; t = first + n * step) ticks[n++] = t;
    return n;
}

void ss_plot_tick_label(double v, double step, char *buf, size_t size)
{
    if (fabs(v) < 1e-9 * step) v = 0.0; /* no "-0" or 1e-17 */
    int dec = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (dec > 6) dec = 6;
    snprintf(buf, size, "%.*f", dec, v);
}

ss_result ss_plot_layout(const ss_plot *plot, plot_frame *frames, uint32_t *w, uint32_t *h,
                         ss_error *err)
{
    if (plot->num_panels < 1 || plot->num_panels > SS_PLOT_MAX_PANELS)
        return ss_error_set(err, SS_ERR_ARG, "plot: %u panels (allowed 1..%u)", plot->num_panels,
                            SS_PLOT_MAX_PANELS);
    uint32_t W = plot->width ? plot->width : 1000, H = plot->height ? plot->height : 450;
    if (W < 200 || H < 150 || W > 8000 || H > 8000)
        return ss_error_set(err, SS_ERR_ARG, "plot: size %ux%u outside 200x150 .. 8000x8000", W, H);
    *w = W;
    *h = H;
    double pw = (double)W / plot->num_panels;
    for (uint32_t p = 0; p < plot->num_panels; p++) {
        const ss_plot_panel *pn = &plot->panel[p];
        plot_frame *f = &frames[p];
        if (pn->num_series > SS_PLOT_MAX_SERIES)
            return ss_error_set(err, SS_ERR_ARG, "plot: panel %u has %u series (at most %u)", p,
                                pn->num_series, SS_PLOT_MAX_SERIES);
        double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
        for (uint32_t s = 0; s < pn->num_series; s++) {
            const ss_plot_series *se = &pn->series[s];
            if (se->count && (!se->x || !se->y))
                return ss_error_set(err, SS_ERR_ARG, "plot: panel %u series %u has no data", p, s);
            for (uint32_t i = 0; i < se->count; i++) {
                if (!isfinite(se->x[i]) || !isfinite(se->y[i]))
                    return ss_error_set(err, SS_ERR_ARG,
                                        "plot: panel %u series %u point %u is not finite", p, s, i);
                xmin = fmin(xmin, se->x[i]);
                xmax = fmax(xmax, se->x[i]);
                ymin = fmin(ymin, se->y[i]);
                ymax = fmax(ymax, se->y[i]);
            }
        }
        if (pn->has_hline) {
            ymin = fmin(ymin, pn->hline);
            ymax = fmax(ymax, pn->hline);
        }
        if (!(xmin <= xmax)) xmin = 0.0, xmax = 1.0;
        if (!(ymin <= ymax)) ymin = 0.0, ymax = 1.0;
        if (pn->xmin < pn->xmax) {
            xmin = pn->xmin;
            xmax = pn->xmax;
        }
        if (pn->ymin < pn->ymax) {
            ymin = pn->ymin;
            ymax = pn->ymax;
        } else {
            double pad = 0.05 * (ymax - ymin);
            if (ymin >= 0.0 && ymin - pad < 0.0) pad = ymin; /* keep a zero baseline */
            ymin -= pad;
            ymax += 0.05 * (ymax - ymin);
        }
        if (xmax - xmin < 1e-12) xmin -= 0.5, xmax += 0.5;
        if (ymax - ymin < 1e-12) ymin -= 0.5, ymax += 0.5;
        f->xmin = xmin, f->xmax = xmax, f->ymin = ymin, f->ymax = ymax;
        f->left = p * pw + 70.0;
        f->right = (p + 1) * pw - 20.0;
        f->top = 48.0;
        f->bottom = H - 52.0;
        f->xstep = nice_step(xmax - xmin, (int)fmax(2.0, (f->right - f->left) / 70.0));
        f->ystep = nice_step(ymax - ymin, (int)fmax(2.0, (f->bottom - f->top) / 50.0));
    }
    return SS_OK;
}

ss_result ss_plot_write(const ss_plot *plot, const char *path, ss_warnings *w, ss_error *err)
{
    if (!plot || !path)
        return ss_error_set(err, SS_ERR_ARG, "plot: no plot or no path");
    size_t n = strlen(path);
    char ext[5] = { 0 };
    if (n >= 4)
        for (int i = 0; i < 4; i++) ext[i] = (char)tolower((unsigned char)path[n - 4 + i]);
    if (!strcmp(ext, ".svg")) return ss_plot_write_svg(plot, path, err);
    if (!strcmp(ext, ".png")) return ss_plot_write_png(plot, path, w, err);
    return ss_error_set(err, SS_ERR_ARG, "plot: '%s' ends neither in .svg nor in .png", path);
}
