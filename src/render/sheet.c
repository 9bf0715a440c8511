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
    uint32_t cols = o->columns ? o->columns : count;
    if (cols > count) cols = count;
    uint32_t rows = (count + cols - 1) / cols;
    double L = o->label_px > 0 ? o->label_px : fmax(14.0, sh / 24.0);
    double T = o->title_px > 0 ? o->title_px : 1.3 * L;
    if (L > 1000 || T > 1000) return ss_error_set(err, SS_ERR_ARG, "label or title size above 1000 px");
    uint32_t M = o->margin ? o->margin : (uint32_t)lround(L / 2);
    uint32_t lab_h = (uint32_t)ceil(L * 1.6), title_h = o->title ? (uint32_t)ceil(T * 1.8) : 0;
    uint64_t W = M + (uint64_t)cols * (sw + M), H = M + title_h + (uint64_t)rows * (lab_h + sh + M);
    if (W > SS_IMAGE_MAX_SIZE || H > SS_IMAGE_MAX_SIZE)
        return ss_error_set(err, SS_ERR_LIMIT, "sheet of %u x %u cells would be %llux%llu pixels, more "
                            "than %u per side", cols, rows, (unsigned long long)W,
                            (unsigned long long)H, SS_IMAGE_MAX_SIZE);
    ss_result r = ss_image_alloc(out, (uint32_t)W, (uint32_t)H, NULL, err);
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
