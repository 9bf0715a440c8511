/* src/render/render_internal.h - shared state of one ss_render call.
 *
 * Pipeline (each stage split over threads, each task writing disjoint
 * memory, so the result never depends on the thread count):
 *   1. raster.c      project vertices, split polygons into triangles, bin them
 *                    into horizontal bands of sample rows, rasterise each band
 *                    into a depth buffer and a triangle-id buffer (fixed point,
 *                    top-left rule: shared edges leave no holes, no overlaps).
 *   2. shade_modes.c per sample: perspective-correct barycentrics, the
 *                    interpolated fields, the mode's value s and light factor;
 *                    per pixel: band filtering, colour map, sample average.
 *   3. wire.c        wire lines and marks over the linear pixel buffer,
 *                    depth-tested against the samples.
 *   4. render.c      sRGB encoding, colour bar and labels (text.c). */
#ifndef SS_RENDER_INTERNAL_H
#define SS_RENDER_INTERNAL_H

#include "subshade/render.h"

#include <stdint.h>

#define RS_SUBBITS 8                 /* fixed-point fraction bits of sample coordinates */
#define RS_GUARD   (1 << 21)         /* |sample coordinate| limit for fixed point (int64 safe) */
#define RS_BAND_ROWS 16u             /* sample rows per raster band */
#define RS_CHUNKS 64u                /* fixed work split of vertex/triangle loops */

typedef struct rs_vert {
    int32_t x, y;     /* sample coordinates in 1/2^RS_SUBBITS units */
    float   key;      /* depth key, affine in screen space, smaller = nearer:
                         perspective -1/d, orthographic d */
    float   invw;     /* 1/d (perspective) or 1 (orthographic): perspective-correct
                         weights; 0 marks a vertex beyond the guard band or behind the
                         near distance */
} rs_vert;            /* 16 bytes: what rasterisation reads, kept apart from rs_attr */

typedef struct rs_attr {
    float   n[3];     /* camera-space normal (scene normals given), not normalised */
    float   p[3];     /* camera-space position */
} rs_attr;

typedef struct rs_pool rs_pool; /* parallel.c */

/* Working memory, kept between calls when the caller passes it. */
enum { RB_VERTS, RB_ATTRS, RB_TRI, RB_TRIBAND, RB_COUNTS, RB_BANDSTART, RB_BANDTRIS, RB_ZBUF, RB_IDS,
       RB_SVAL, RB_PIX, RB_SEGS, RB_CNRM, RB_TRIATTR, RB_COUNT };
struct ss_render_buffers {
    void  *p[RB_COUNT];
    size_t cap[RB_COUNT];
    rs_pool *pool;          /* kept between frames too */
    uint32_t pool_threads;  /* the thread count it was made for */
};
/* Buffer `which` with at least `bytes` bytes (old contents are not kept);
 * NULL when out of memory. */
void *rs_buf(ss_render_buffers *b, int which, size_t bytes);

typedef struct rs_ctx {
    const ss_scene *sc;
    ss_render_options o;   /* resolved options (defaults filled in) */
    ss_camera cam;
    uint32_t W, H;         /* image pixels */
    uint32_t k;            /* sample grid per pixel side (samples = k * k) */
    uint32_t SW, SH;       /* sample buffer size = k W, k H */
    double vp_cx, vp_cy, vp_half; /* viewport centre and half-size in pixels */
    uint32_t threads;
    rs_pool *pool;         /* NULL: single-threaded */
    ss_render_buffers *buf;
    double rot[9];         /* world -> camera rotation (rows right, up, back) */

    double light_key[3], light_fill[3], light_iso[3];
    double stripe_d[3], stripe_e1[3], stripe_e2[3];
    double mat[3];         /* material colour, linear */
    double bg[3];          /* background, linear */

    rs_vert  *verts;       /* num_vertices */
    rs_attr  *attrs;       /* num_vertices */
    uint32_t  ntri;
    uint32_t *tri;         /* 3 * ntri vertex indices */
    float    *cnrm;        /* 3 * num_normals camera-space normals (scene corner_normals given) */
    uint32_t *tri_attr;    /* 3 * ntri field entries (corner_normals given), or NULL: tri's */
    uint32_t  nbands;
    uint32_t *band_start;  /* nbands + 1 */
    uint32_t *band_tris;   /* triangle ids per band, increasing */
    float    *zbuf;        /* SW * SH depth keys */
    uint32_t *ids;         /* SW * SH triangle ids, UINT32_MAX = background */
    float    *sval;        /* SW * SH mode values s (isophotes, reflection, angle only) */
    float    *pix;         /* 3 * W * H linear pixel colours */
    double    range_lo, range_hi; /* colour-map range in use */
} rs_ctx;

/* parallel.c: a pool of threads - 1 workers (NULL for one thread or when
 * threads cannot be had: everything then runs on the caller's thread), and
 * rs_parallel: fn(ctx, task) for task = 0 .. ntasks-1 (each task must write
 * disjoint memory), returning when all are done. */
typedef void (*rs_task_fn)(void *ctx, uint32_t task);
rs_pool *rs_pool_new(uint32_t threads);
void rs_pool_free(rs_pool *p);
void rs_parallel(rs_pool *p, uint32_t ntasks, rs_task_fn fn, void *ctx);

/* camera.c */
void rs_cam_to_view(const ss_camera *cam, const double p[3], double c[3]);
void rs_dir_to_view(const ss_camera *cam, const double d[3], double c[3]);

/* raster.c */
ss_result rs_raster(rs_ctx *c, ss_error *err);
/* Sample-space (unsnapped) projection of a world point: returns 0 if behind
 * the near distance; key as rs_vert. */
int rs_project(const rs_ctx *c, const double p[3], double *sx, double *sy, double *key);
/* Eye distance from a depth key. */
double rs_key_dist(const rs_ctx *c, double key);

/* shade_modes.c */
void rs_shade(rs_ctx *c);
int rs_needs_sval(const rs_ctx *c);
void rs_resolve(rs_ctx *c);
ss_result rs_colorbar(rs_ctx *c, ss_image *img, ss_error *err);

/* wire.c: lines and mark dots into pix; mark labels into the encoded image */
ss_result rs_wire(rs_ctx *c, ss_error *err);
ss_result rs_mark_labels(rs_ctx *c, ss_image *img, ss_error *err);

/* image.c: colour conversions */
double rs_srgb_to_linear(double v);
uint8_t rs_linear_to_srgb8(float v);

#endif
