/* Images and sRGB conversions (see subshade/render.h). */
#include "render_internal.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

ss_result ss_image_alloc(ss_image *img, uint32_t width, uint32_t height, const uint8_t *fill,
                         ss_error *err)
{
    if (!img) return ss_error_set(err, SS_ERR_ARG, "ss_image_alloc: image is NULL");
    img->width = img->height = 0;
    img->rgb = NULL;
    if (width == 0 || height == 0 || width > SS_IMAGE_MAX_SIZE || height > SS_IMAGE_MAX_SIZE)
        return ss_error_set(err, SS_ERR_ARG, "image size %ux%u: each side must be 1 .. %u",
                            width, height, SS_IMAGE_MAX_SIZE);
    size_t n = (size_t)width * height; /* <= 2^28, no overflow */
    uint8_t *p = malloc(3 * n);
    if (!p) return ss_error_set(err, SS_ERR_NOMEM, "out of memory for a %ux%u image", width, height);
    uint8_t f[3] = { 255, 255, 255 };
    if (fill) memcpy(f, fill, 3);
    for (size_t i = 0; i < n; i++) memcpy(p + 3 * i, f, 3);
    img->width = width;
    img->height = height;
    img->rgb = p;
    return SS_OK;
}

void ss_image_free(ss_image *img)
{
    if (!img) return;
    free(img->rgb);
    img->rgb = NULL;
    img->width = img->height = 0;
}

/* IEC 61966-2-1 sRGB transfer function and its inverse. */
double rs_srgb_to_linear(double v)
{
    if (!(v > 0)) return 0;
    if (v >= 1) return 1;
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

static double linear_to_srgb(double v)
{
    if (!(v > 0)) return 0;
    if (v >= 1) return 1;
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

/* A 4096-step table of the encoding, filled once (pthread_once). */
#define LUT_N 4096
static uint8_t lut[LUT_N + 1];
static pthread_once_t lut_once = PTHREAD_ONCE_INIT;

static void lut_fill(void)
{
    for (int i = 0; i <= LUT_N; i++) {
        double v = linear_to_srgb((double)i / LUT_N);
        lut[i] = (uint8_t)lround(v * 255.0);
    }
}

uint8_t rs_linear_to_srgb8(float v)
{
    pthread_once(&lut_once, lut_fill);
    if (!(v > 0)) return 0;
    if (v >= 1) return 255;
    if (v < 0.0031308f) return (uint8_t)lround(12.92 * 255.0 * v); /* steep part: exact */
    return lut[(int)(v * LUT_N + 0.5f)];
}
