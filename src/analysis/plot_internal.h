/* analysis/plot_internal.h - layout shared by the SVG and PNG plot writers
 * (internal). */
#ifndef SS_ANALYSIS_PLOT_INTERNAL_H
#define SS_ANALYSIS_PLOT_INTERNAL_H
#include "subshade/analysis.h"

/* Pixel geometry of one panel and its resolved axis ranges. */
typedef struct plot_frame {
    double left, top, right, bottom;   /* axes box in pixels (y grows downwards) */
    double xmin, xmax, ymin, ymax;     /* data ranges */
    double xstep, ystep;               /* tick spacing */
} plot_frame;

#define PLOT_FONT_PX 14.0
#define PLOT_TITLE_PX 16.0

/* Check the plot (panels, series, finite data) and lay it out.  *w, *h get
 * the canvas size.  Returns SS_ERR_ARG naming the offending panel/series. */
ss_result ss_plot_layout(const ss_plot *plot, plot_frame *frames, uint32_t *w, uint32_t *h,
                         ss_error *err);

static inline double plot_px(const plot_frame *f, double x)
{
    return f->left + (x - f->xmin) / (f->xmax - f->xmin) * (f->right - f->left);
}
static inline double plot_py(const plot_frame *f, double y)
{
    return f->bottom - (y - f->ymin) / (f->ymax - f->ymin) * (f->bottom - f->top);
}

/* Top-left corner of a legend box of size lw x lh in the panel's chosen corner. */
static inline void legend_box(const ss_plot_panel *pn, const plot_frame *f, double lw, double lh,
                              double *x, double *y)
{
    int right = pn->legend == 0 || pn->legend == 1, bottom = pn->legend == 1 || pn->legend == 3;
    *x = right ? f->right - lw - 8 : f->left + 8;
    *y = bottom ? f->bottom - lh - 8 : f->top + 8;
}

/* Tick values: first tick >= min, count ticks step apart (<= 64). */
int ss_plot_ticks(double min, double max, double step, double *ticks, int cap);

/* "%g"-style tick label without "-0". */
void ss_plot_tick_label(double v, double step, char *buf, size_t size);

ss_result ss_plot_write_svg(const ss_plot *plot, const char *path, ss_error *err);
ss_result ss_plot_write_png(const ss_plot *plot, const char *path, ss_warnings *w, ss_error *err);
#endif
