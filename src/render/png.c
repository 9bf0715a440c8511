/* PNG writing (temporary file + rename) and reading, with libpng. */
#include "render_internal.h"
#include "io/atomic.h"

#include <png.h>

#include <errno.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct png_err { char msg[256]; } png_err;

static void on_error(png_structp png, png_const_charp msg)
{
    png_err *e = png_get_error_ptr(png);
    snprintf(e->msg, sizeof e->msg, "%s", msg);
    png_longjmp(png, 1);
}
static void on_warning(png_structp png, png_const_charp msg) { (void)png; (void)msg; }

/* Encode img into an open stream; 0 on success, else pe->msg says why. */
static int encode(FILE *f, const ss_image *img, png_err *pe)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, pe, on_error, on_warning);
    if (!png) { snprintf(pe->msg, sizeof pe->msg, "out of memory"); return -1; }
    png_infop info = png_create_info_struct(png);
    if (!info) { png_destroy_write_struct(&png, NULL); snprintf(pe->msg, sizeof pe->msg, "out of memory"); return -1; }
    if (setjmp(png_jmpbuf(png))) { png_destroy_write_struct(&png, &info); return -1; }
    png_init_io(png, f);
    png_set_IHDR(png, info, img->width, img->height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (uint32_t y = 0; y < img->height; y++)
        png_write_row(png, img->rgb + 3 * (size_t)img->width * y);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return 0;
}

ss_result ss_png_write(const ss_image *img, const char *path, ss_error *err)
{
    if (!img || !img->rgb || !img->width || !img->height)
        return ss_error_set(err, SS_ERR_ARG, "ss_png_write: empty image");
    if (!path || !*path) return ss_error_set(err, SS_ERR_ARG, "ss_png_write: no output path");
    ss_atomic_file a;
    ss_result r = ss_atomic_open(&a, path, 0, err);
    if (r) return r;
    png_err pe = { "" };
    int bad = encode(a.f, img, &pe);
    if (bad) {
        ss_atomic_close(&a, 0, NULL);
        /* libpng says "Out of memory" or "Insufficient memory" */
        if (strstr(pe.msg, "emory")) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory encoding the PNG", path);
        return ss_error_set(err, SS_ERR_IO, "%s: cannot write: %s", path, pe.msg);
    }
    return ss_atomic_close(&a, 1, err);
}

ss_result ss_png_read(ss_image *img, const char *path, ss_error *err)
{
    if (!img || !path) return ss_error_set(err, SS_ERR_ARG, "ss_png_read: image or path is NULL");
    img->width = img->height = 0;
    img->rgb = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return ss_error_set(err, SS_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
    unsigned char sig[8];
    if (fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8)) {
        fclose(f);
        return ss_error_set(err, SS_ERR_PARSE, "'%s' is not a PNG file", path);
    }
    png_err pe = { "" };
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &pe, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_read_struct(&png, NULL, NULL);
        fclose(f);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory reading '%s'", path);
    }
    /* volatile: modified between setjmp and a possible longjmp */
    uint8_t *volatile pixels = NULL;
    png_bytep *volatile rows = NULL;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(f);
        free(pixels);
        free(rows);
        return ss_error_set(err, SS_ERR_PARSE, "'%s': %s", path, pe.msg);
    }
    png_init_io(png, f);
    png_set_sig_bytes(png, 8);
    png_set_user_limits(png, SS_IMAGE_MAX_SIZE, SS_IMAGE_MAX_SIZE);
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    int type = png_get_color_type(png, info);
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_strip_alpha(png);
    if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_rowbytes(png, info) != 3 * (size_t)w) png_error(png, "unexpected row layout");
    pixels = malloc(3 * (size_t)w * h);
    if (!pixels) png_error(png, "out of memory");
    rows = malloc(sizeof *rows * h);
    if (!rows) png_error(png, "out of memory");
    for (png_uint_32 y = 0; y < h; y++) rows[y] = pixels + 3 * (size_t)w * y;
    png_read_image(png, rows);
    free(rows);
    rows = NULL;
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    img->width = w;
    img->height = h;
    img->rgb = pixels;
    return SS_OK;
}
