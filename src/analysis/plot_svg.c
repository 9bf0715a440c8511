/* plot_svg.c - a plot as hand-written SVG text: axes, grid, ticks, labels,
 * the reference line, curves, markers and a legend. */
#include "analysis/plot_internal.h"
#include "io/atomic.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void put_text(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

static void text_at(FILE *f, double x, double y, const char *anchor, double size, const char *extra,
                    const char *s)
{
    fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"%s\" font-size=\"%.0f\"%s>", x, y, anchor,
            size, extra ? extra : "");
    put_text(f, s);
    fputs("</text>\n", f);
}

static void panel_svg(FILE *f, const ss_plot_panel *pn, const plot_frame *fr, uint32_t index,
                      uint32_t H)
{
    double ticks[64];
    char buf[64];
    fprintf(f, "<clipPath id=\"area%u\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/>"
               "</clipPath>\n", index, fr->left, fr->top, fr->right - fr->left, fr->bottom - fr->top);
    /* grid and ticks */
    int nx = ss_plot_ticks(fr->xmin, fr->xmax, fr->xstep, ticks, 64);
    for (int i = 0; i < nx; i++) {
        double x = plot_px(fr, ticks[i]);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#e4e4e4\"/>\n", x,
                fr->top, x, fr->bottom);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>\n", x,
                fr->bottom, x, fr->bottom + 5);
        ss_plot_tick_label(ticks[i], fr->xstep, buf, sizeof buf);
        text_at(f, x, fr->bottom + 20, "middle", PLOT_FONT_PX, NULL, buf);
    }
    int ny = ss_plot_ticks(fr->ymin, fr->ymax, fr->ystep, ticks, 64);
    for (int i = 0; i < ny; i++) {
        double y = plot_py(fr, ticks[i]);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#e4e4e4\"/>\n",
                fr->left, y, fr->right, y);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>\n",
                fr->left - 5, y, fr->left, y);
        ss_plot_tick_label(ticks[i], fr->ystep, buf, sizeof buf);
        text_at(f, fr->left - 8, y + 5, "end", PLOT_FONT_PX, NULL, buf);
    }
    fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" "
               "stroke=\"black\"/>\n", fr->left, fr->top, fr->right - fr->left, fr->bottom - fr->top);
    double cx = 0.5 * (fr->left + fr->right);
    if (pn->title) text_at(f, cx, 28, "middle", PLOT_TITLE_PX, " font-weight=\"bold\"", pn->title);
    if (pn->xlabel) text_at(f, cx, H - 12, "middle", PLOT_FONT_PX, NULL, pn->xlabel);
    if (pn->ylabel) {
        char rot[96];
        double x = fr->left - 52, y = 0.5 * (fr->top + fr->bottom);
        snprintf(rot, sizeof rot, " transform=\"rotate(-90 %.2f %.2f)\"", x, y);
        text_at(f, x, y, "middle", PLOT_FONT_PX, rot, pn->ylabel);
    }
    if (pn->has_hline && pn->hline >= fr->ymin && pn->hline <= fr->ymax) {
        double y = plot_py(fr, pn->hline);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#808080\" "
                   "stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>\n", fr->left, y, fr->right, y);
        if (pn->hline_label)
            text_at(f, fr->right - 6, y - 6, "end", PLOT_FONT_PX, " fill=\"#606060\"", pn->hline_label);
    }
    /* curves */
    fprintf(f, "<g clip-path=\"url(#area%u)\" fill=\"none\" stroke-linejoin=\"round\">\n", index);
    for (uint32_t s = 0; s < pn->num_series; s++) {
        const ss_plot_series *se = &pn->series[s];
        double w = se->width > 0 ? se->width : 2.0;
        fprintf(f, "<polyline stroke=\"#%06x\" stroke-width=\"%.2f\"%s points=\"", se->rgb & 0xffffffu,
                w, se->dashed ? " stroke-dasharray=\"8 5\"" : "");
        for (uint32_t i = 0; i < se->count; i++)
            fprintf(f, "%s%.2f,%.2f", i ? " " : "", plot_px(fr, se->x[i]), plot_py(fr, se->y[i]));
        fputs("\"/>\n", f);
        if (se->markers)
            for (uint32_t i = 0; i < se->count; i++)
                fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3\" fill=\"#%06x\" stroke=\"none\"/>\n",
                        plot_px(fr, se->x[i]), plot_py(fr, se->y[i]), se->rgb & 0xffffffu);
    }
    fputs("</g>\n", f);
    /* legend, top right inside the axes */
    uint32_t entries = 0;
    for (uint32_t s = 0; s < pn->num_series; s++) entries += pn->series[s].label != NULL;
    if (entries) {
        double lw = 190, lh = 10 + 20.0 * entries, lx, ly;
    legend_box(pn, fr, lw, lh, &lx, &ly);
        fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"white\" "
                   "fill-opacity=\"0.85\" stroke=\"#a0a0a0\"/>\n", lx, ly, lw, lh);
        double y = ly + 18;
        for (uint32_t s = 0; s < pn->num_series; s++) {
            const ss_plot_series *se = &pn->series[s];
            if (!se->label) continue;
            fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#%06x\" "
                       "stroke-width=\"%.2f\"%s/>\n", lx + 8, y - 5, lx + 36, y - 5,
                    se->rgb & 0xffffffu, se->width > 0 ? se->width : 2.0,
                    se->dashed ? " stroke-dasharray=\"8 5\"" : "");
            text_at(f, lx + 44, y, "start", PLOT_FONT_PX - 1, NULL, se->label);
            y += 20;
        }
    }
}

ss_result ss_plot_write_svg(const ss_plot *plot, const char *path, ss_error *err)
{
    plot_frame frames[SS_PLOT_MAX_PANELS];
    uint32_t W, H;
    ss_result r = ss_plot_layout(plot, frames, &W, &H, err);
    if (r != SS_OK) return r;
    ss_atomic_file a;
    if ((r = ss_atomic_open(&a, path, 0, err))) return r;
    FILE *f = a.f;
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%u\" height=\"%u\" "
               "viewBox=\"0 0 %u %u\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
               "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n", W, H, W, H);
    for (uint32_t p = 0; p < plot->num_panels; p++) panel_svg(f, &plot->panel[p], &frames[p], p, H);
    fputs("</svg>\n", f);
    return ss_atomic_close(&a, 1, err);
}
