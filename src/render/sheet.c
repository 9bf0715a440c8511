/* Comparison sheets: labelled cells on a grid under a title row. */
#include "render_internal.h"

#include <math.h>
#include <string.h>

static ss_result centred_text(ss_image *img, int cx, int baseline, const char *text, double size,
                              const char *font, ss_error *err)
{
    static const uint8_t ink[3] = { 0, 0, 0 };
    int w = 0;
    ss_result r = ss_text_measure(text, size, font, &w, NULL, NULL, err);
    if (r != SS_OK) return r;
    return ss_text_draw(img, cx - w / 2, baseline, text, size, ink, font, err);
}

/* The sheet's layout for count cells of at most sw x sh pixels. */
typedef struct layout { uint32_t cols, rows, M, lab_h, title_h; double L, T; uint64_t W, H; } layout;

static ss_result sheet_layout(uint32_t sw, uint32_t sh, uint32_t count, const ss_sheet_options *o, layout *g,
                              ss_error *err)
{
    if (count == 0 || count > 4096) return ss_error_set(err, SS_ERR_ARG, "a sheet needs 1 .. 4096 cells, got %u", count);
    g->cols = o->columns ? o->columns : count;
    if (g->cols > count) g->cols = count;
    g->rows = (count + g->cols - 1) / g->cols;
    g->L = o->label_px > 0 ? o->label_px : fmax(14.0, sh / 24.0);
    g->T = o->title_px > 0 ? o->title_px : 1.3 * g->L;
    if (g->L > 1000 || g->T > 1000) return ss_error_set(err, SS_ERR_ARG, "label or title size above 1000 px");
    g->M = o->margin ? o->margin : (uint32_t)lround(g->L / 2);
    g->lab_h = (uint32_t)ceil(g->L * 1.6), g->title_h = o->title ? (uint32_t)ceil(g->T * 1.8) : 0;
    g->W = g->M + (uint64_t)g->cols * (sw + g->M), g->H = g->M + g->title_h + (uint64_t)g->rows * (g->lab_h + sh + g->M);
    if (g->W > SS_IMAGE_MAX_SIZE || g->H > SS_IMAGE_MAX_SIZE)
        return ss_error_set(err, SS_ERR_LIMIT, "sheet of %u x %u cells would be %llux%llu pixels, more "
                            "than %u per side", g->cols, g->rows, (unsigned long long)g->W,
                            (unsigned long long)g->H, SS_IMAGE_MAX_SIZE);
    return SS_OK;
}

ss_result ss_sheet_size(uint32_t cell_width, uint32_t cell_height, uint32_t count, const ss_sheet_options *opts,
                        uint32_t *width, uint32_t *height, ss_error *err)
{
    static const ss_sheet_options defaults;
    layout g;
    ss_result r = sheet_layout(cell_width, cell_height, count, opts ? opts : &defaults, &g, err);
    if (r != SS_OK) return r;
    if (width) *width = (uint32_t)g.W;
    if (height) *height = (uint32_t)g.H;
    return SS_OK;
}

ss_result ss_sheet_compose(const ss_image *cells, const char *const *labels, uint32_t count,
                           const ss_sheet_options *opts, ss_image *out, ss_error *err)
{
    static const ss_sheet_options defaults;
    const ss_sheet_options *o = opts ? opts : &defaults;
    if (!out) return ss_error_set(err, SS_ERR_ARG, "ss_sheet_compose: output is NULL");
    out->width = out->height = 0;
    out->rgb = NULL;
    if (!cells || count == 0 || count > 4096)
        return ss_error_set(err, SS_ERR_ARG, "a sheet needs 1 .. 4096 cells, got %u", cells ? count : 0);
    uint32_t sw = 0, sh = 0;
    for (uint32_t i = 0; i < count; i++) {
        if (!cells[i].rgb || !cells[i].width || !cells[i].height)
            return ss_error_set(err, SS_ERR_ARG, "sheet cell %u is an empty image", i);
        if (cells[i].width > sw) sw = cells[i].width;
        if (cells[i].height > sh) sh = cells[i].height;
    }
    layout g;
    ss_result r = sheet_layout(sw, sh, count, o, &g, err);
    if (r != SS_OK) return r;
    uint32_t cols = g.cols, M = g.M, lab_h = g.lab_h, title_h = g.title_h;
    double L = g.L, T = g.T;
    uint64_t W = g.W, H = g.H;
    r = ss_image_alloc(out, (uint32_t)W, (uint32_t)H, NULL, err);
    if (r != SS_OK) return r;
    if (o->title) r = centred_text(out, (int)(W / 2), (int)(M + T * 1.2), o->title, T, o->font_path, err);
    for (uint32_t i = 0; i < count && r == SS_OK; i++) {
        uint32_t cx = i % cols, cy = i / cols;
        uint32_t x0 = M + cx * (sw + M), y0 = M + title_h + cy * (lab_h + sh + M);
        const ss_image *c = &cells[i];
        uint32_t ox = x0 + (sw - c->width) / 2, oy = y0 + lab_h + (sh - c->height) / 2;
        for (uint32_t y = 0; y < c->height; y++)
            memcpy(out->rgb + 3 * ((size_t)(oy + y) * W + ox), c->rgb + 3 * (size_t)y * c->width,
                   3 * (size_t)c->width);
        if (labels && labels[i])
            r = centred_text(out, (int)(x0 + sw / 2), (int)(y0 + L * 1.15), labels[i], L, o->font_path, err);
    }
    if (r != SS_OK) ss_image_free(out);
    return r;
}
