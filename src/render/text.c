/* Text with FreeType: UTF-8 labels with a small sub/superscript markup
 * (see subshade/render.h).  The face is opened once per font path and kept;
 * a mutex serialises use, since a FreeType face is not thread-safe. */
#include "render_internal.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_MODULE_H
#include FT_SYSTEM_H

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

static pthread_mutex_t font_lock = PTHREAD_MUTEX_INITIALIZER;
static FT_Library ft_lib;
static FT_Face ft_face;
static char ft_path[1024];

/* FreeType's allocations go through these so that a failed one is known as
 * such: FreeType itself often reports it as a format error. */
static int ft_out_of_memory;
static void *ft_alloc(FT_Memory m, long n)
{
    (void)m;
    void *p = malloc(n > 0 ? (size_t)n : 1);
    if (!p) ft_out_of_memory = 1;
    return p;
}
static void ft_free(FT_Memory m, void *p)
{
    (void)m;
    free(p);
}
static void *ft_realloc(FT_Memory m, long cur, long n, void *p)
{
    (void)m, (void)cur;
    void *q = realloc(p, n > 0 ? (size_t)n : 1);
    if (!q) ft_out_of_memory = 1;
    return q;
}
static struct FT_MemoryRec_ ft_memory = { NULL, ft_alloc, ft_free, ft_realloc };

/* Called with font_lock held. */
static ss_result open_font(const char *path, ss_error *err)
{
    if (!path) path = SS_FONT_DEFAULT;
    if (ft_face && !strcmp(path, ft_path)) return SS_OK;
    if (strlen(path) >= sizeof ft_path)
        return ss_error_set(err, SS_ERR_ARG, "font path is longer than %zu bytes", sizeof ft_path - 1);
    FILE *f = fopen(path, "rb");
    if (!f && errno == ENOMEM) return ss_error_set(err, SS_ERR_NOMEM, "out of memory opening font file '%s'", path);
    if (!f) {
        int e = errno;
        return ss_error_set(err, SS_ERR_IO, "cannot open font file '%s': %s (install the Debian "
                            "package fonts-dejavu-core, or give another TrueType font)", path,
                            strerror(e));
    }
    fclose(f);
    FT_Error fe;
    ft_out_of_memory = 0;
    if (!ft_lib) {
        if ((fe = FT_New_Library(&ft_memory, &ft_lib))) {
            ft_lib = NULL;
            if (ft_out_of_memory) return ss_error_set(err, SS_ERR_NOMEM, "out of memory starting FreeType");
            return ss_error_set(err, SS_ERR_IO, "cannot initialise FreeType (error %d)", fe);
        }
        FT_Add_Default_Modules(ft_lib);
        if (ft_out_of_memory) { /* a module could not be added: start again next time */
            FT_Done_Library(ft_lib);
            ft_lib = NULL;
            return ss_error_set(err, SS_ERR_NOMEM, "out of memory starting FreeType");
        }
    }
    if (ft_face) { FT_Done_Face(ft_face); ft_face = NULL; }
    if ((fe = FT_New_Face(ft_lib, path, 0, &ft_face))) {
        ft_face = NULL;
        if (ft_out_of_memory || fe == FT_Err_Out_Of_Memory)
            return ss_error_set(err, SS_ERR_NOMEM, "out of memory loading font file '%s'", path);
        return ss_error_set(err, SS_ERR_IO, "font file '%s' is not a font FreeType can read", path);
    }
    if (ft_out_of_memory) { /* opened, but perhaps not whole */
        FT_Done_Face(ft_face);
        ft_face = NULL;
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory loading font file '%s'", path);
    }
    memcpy(ft_path, path, strlen(path) + 1);
    return SS_OK;
}

/* Decode one UTF-8 code point at *s (advancing it); invalid bytes give U+FFFD. */
static uint32_t utf8_next(const char **s)
{
    const unsigned char *p = (const unsigned char *)*s;
    uint32_t c = p[0];
    int n = c < 0x80 ? 0 : (c & 0xe0) == 0xc0 ? 1 : (c & 0xf0) == 0xe0 ? 2 : (c & 0xf8) == 0xf0 ? 3 : -1;
    if (n < 0) { (*s)++; return 0xfffd; }
    if (n > 0) c &= 0x3fu >> n;
    for (int i = 1; i <= n; i++) {
        if ((p[i] & 0xc0) != 0x80) { *s += i; return 0xfffd; }
        c = c << 6 | (p[i] & 0x3f);
    }
    *s += n + 1;
    return c;
}

typedef struct pen {
    ss_image *img;     /* NULL: measure only */
    const uint8_t *rgb;
    double x;          /* pen position */
    int y;             /* baseline */
    int xmax, asc, desc;
} pen;

/* Lay out (and draw when p->img) one glyph at scale sc, raised by rise px. */
static ss_result glyph(pen *p, uint32_t cp, double size, double sc, double rise, ss_error *err)
{
    ft_out_of_memory = 0;
    FT_Error fe = FT_Set_Char_Size(ft_face, 0, (FT_F26Dot6)lround(size * sc * 64), 72, 72);
    /* No hinting: FreeType 2.12 crashes when the bytecode interpreter's context cannot be allocated. */
    const FT_Int32 load = FT_LOAD_RENDER | FT_LOAD_NO_HINTING;
    if (!fe && !ft_out_of_memory && FT_Load_Char(ft_face, cp, load) && !ft_out_of_memory)
        fe = FT_Load_Char(ft_face, '?', load);
    if (ft_out_of_memory) {
        /* FreeType may report success after a failed allocation and crash
         * on the next call: the face is dropped and opened afresh next time */
        FT_Done_Face(ft_face);
        ft_face = NULL;
        ft_path[0] = 0;
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory rendering text");
    }
    if (fe) return ss_error_set(err, SS_ERR_IO, "cannot render character U+%04X at %g px", (unsigned)cp, size * sc);
    FT_GlyphSlot g = ft_face->glyph;
    int gx = (int)lround(p->x) + g->bitmap_left, top = g->bitmap_top + (int)lround(rise);
    int rows = (int)g->bitmap.rows, cols = (int)g->bitmap.width;
    if (top > p->asc) p->asc = top;
    if (rows - top > p->desc) p->desc = rows - top;
    if (p->img && g->bitmap.pixel_mode == FT_PIXEL_MODE_GRAY) {
        for (int r = 0; r < rows; r++) {
            int Y = p->y - top + r;
            if (Y < 0 || Y >= (int)p->img->height) continue;
            const unsigned char *src = g->bitmap.buffer + (ptrdiff_t)r * g->bitmap.pitch;
            for (int q = 0; q < cols; q++) {
                int X = gx + q;
                if (X < 0 || X >= (int)p->img->width || !src[q]) continue;
                uint8_t *d = p->img->rgb + 3 * ((size_t)Y * p->img->width + (size_t)X);
                unsigned a = src[q];
                for (int i = 0; i < 3; i++) d[i] = (uint8_t)((d[i] * (255 - a) + p->rgb[i] * a + 127) / 255);
            }
        }
    }
    p->x += g->advance.x / 64.0;
    if ((int)ceil(p->x) > p->xmax) p->xmax = (int)ceil(p->x);
    return SS_OK;
}

/* Walk the markup: '_' and '^' start a sub/superscript of one character or a
 * {braced group}; a backslash makes the next character literal. */
static ss_result run(pen *p, const char *text, double size, ss_error *err)
{
    if (!text) text = "";
    if (!(size >= 1 && size <= 1000))
        return ss_error_set(err, SS_ERR_ARG, "text size %g px must be in 1 .. 1000", size);
    const char *s = text;
    int mode = 0, group = 0, single = 0; /* mode: 0 normal, 1 sub, 2 sup */
    while (*s) {
        if (*s == '\\' && s[1]) { s++; }
        else if ((*s == '_' || *s == '^') && s[1]) {
            mode = *s == '_' ? 1 : 2;
            s++;
            if (*s == '{') { group = 1; s++; } else single = 1;
            continue;
        } else if (group && *s == '}') { group = 0; mode = 0; s++; continue; }
        uint32_t cp = utf8_next(&s);
        /* Subscripts drop 0.2 em, superscripts rise 0.4 em, both at 70 %. */
        double sc = mode ? 0.7 : 1.0, rise = mode == 1 ? -0.2 * size : mode == 2 ? 0.4 * size : 0;
        ss_result r = glyph(p, cp, size, sc, rise, err);
        if (r != SS_OK) return r;
        if (single) { single = 0; mode = 0; }
    }
    return SS_OK;
}

ss_result ss_text_measure(const char *text, double size_px, const char *font_path,
                          int *width, int *ascent, int *descent, ss_error *err)
{
    pthread_mutex_lock(&font_lock);
    pen p = { NULL, NULL, 0, 0, 0, 0, 0 };
    ss_result r = open_font(font_path, err);
    if (r == SS_OK) r = run(&p, text, size_px, err);
    pthread_mutex_unlock(&font_lock);
    if (width) *width = r == SS_OK ? p.xmax : 0;
    if (ascent) *ascent = r == SS_OK ? p.asc : 0;
    if (descent) *descent = r == SS_OK ? p.desc : 0;
    return r;
}

ss_result ss_text_draw(ss_image *img, int x, int y, const char *text, double size_px,
                       const uint8_t rgb[3], const char *font_path, ss_error *err)
{
    if (!img || !img->rgb || !rgb) return ss_error_set(err, SS_ERR_ARG, "ss_text_draw: image or colour is NULL");
    pthread_mutex_lock(&font_lock);
    pen p = { img, rgb, x, y, 0, 0, 0 };
    ss_result r = open_font(font_path, err);
    if (r == SS_OK) r = run(&p, text, size_px, err);
    pthread_mutex_unlock(&font_lock);
    return r;
}
