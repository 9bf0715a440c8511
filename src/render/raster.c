/* Rasterisation: projection, fan splitting, binning into bands of sample
 * rows, and a fixed-point z-buffer rasteriser.
 *
 * Watertightness: vertices are snapped to 1/256 sample and edge functions
 * are evaluated exactly in 64-bit integers, with the top-left fill rule, so a
 * sample on an edge shared by two triangles belongs to exactly one of them -
 * a closed mesh leaves no holes and no double hits. */
#include "render_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ONE   (1 << RS_SUBBITS)
#define HALF  (ONE / 2)
#define NOTRI UINT32_MAX

double rs_key_dist(const rs_ctx *c, double key) { return c->cam.ortho ? key : -1.0 / key; }

int rs_project(const rs_ctx *c, const double p[3], double *sx, double *sy, double *key)
{
    double v[3];
    rs_cam_to_view(&c->cam, p, v);
    double d = -v[2];
    if (!(d > c->cam.near_dist)) return 0;
    double inv = c->cam.ortho ? 1.0 : 1.0 / d;
    double nx = c->cam.scale * v[0] * inv, ny = c->cam.scale * v[1] * inv;
    *sx = (c->vp_cx + nx * c->vp_half) * c->k;
    *sy = (c->vp_cy - ny * c->vp_half) * c->k; /* image rows run downwards */
    *key = c->cam.ortho ? d : -inv;
    return 1;
}

/* floor(a / ONE) and ceil(a / ONE) for any sign of a (ONE is a power of
 * two: shifts of non-negative values, no division). */
static int64_t fdiv(int64_t a) { return a >= 0 ? a >> RS_SUBBITS : -((-a + ONE - 1) >> RS_SUBBITS); }
static int64_t cdiv(int64_t a) { return -fdiv(-a); }

static int64_t min3(int64_t a, int64_t b, int64_t c)
{
    int64_t m = a < b ? a : b;
    return m < c ? m : c;
}
static int64_t max3(int64_t a, int64_t b, int64_t c)
{
    int64_t m = a > b ? a : b;
    return m > c ? m : c;
}

/* Sample rows j whose centres (j + 1/2) lie in [lo, hi] (fixed point). */
static void cover_range(int64_t lo, int64_t hi, int64_t n, int64_t *a, int64_t *b)
{
    *a = cdiv(lo - HALF);
    *b = fdiv(hi - HALF);
    if (*a < 0) *a = 0;
    if (*b > n - 1) *b = n - 1;
}

typedef struct job {
    rs_ctx *c;
    uint32_t *tri_band;   /* per triangle: first band << 16 | last band, or NOTRI */
    uint32_t *counts;     /* RS_CHUNKS * nbands */
} job;

static void chunk_range(uint32_t n, uint32_t t, uint32_t *a, uint32_t *b)
{
    *a = (uint32_t)((uint64_t)n * t / RS_CHUNKS);
    *b = (uint32_t)((uint64_t)n * (t + 1) / RS_CHUNKS);
}

static void task_verts(void *ctx, uint32_t t)
{
    rs_ctx *c = ((job *)ctx)->c;
    uint32_t a, b;
    chunk_range(c->sc->num_vertices, t, &a, &b);
    for (uint32_t v = a; v < b; v++) {
        double sx, sy, key;
        rs_vert *o = &c->verts[v];
        rs_attr *at = &c->attrs[v];
        int ok = rs_project(c, c->sc->positions + 3 * (size_t)v, &sx, &sy, &key) &&
                 fabs(sx) < RS_GUARD && fabs(sy) < RS_GUARD;
        if (!ok) {
            o->x = o->y = 0; o->key = 0; o->invw = 0;
            memset(at, 0, sizeof *at);
            continue;
        }
        o->x = (int32_t)lround(sx * ONE);
        o->y = (int32_t)lround(sy * ONE);
        o->key = (float)key;
        o->invw = (float)(c->cam.ortho ? 1.0 : -key);
        /* Camera-space position and normal once per vertex, so that samples
         * only interpolate. */
        double q[3];
        rs_cam_to_view(&c->cam, c->sc->positions + 3 * (size_t)v, q);
        for (int k = 0; k < 3; k++) at->p[k] = (float)q[k];
        if (c->sc->normals && !c->sc->corner_normals) {
            rs_dir_to_view(&c->cam, c->sc->normals + 3 * (size_t)v, q);
            for (int k = 0; k < 3; k++) at->n[k] = (float)q[k];
        }
    }
}

/* Per-corner normals to camera space, once per entry. */
static void task_corner_normals(void *ctx, uint32_t t)
{
    rs_ctx *c = ((job *)ctx)->c;
    uint32_t a, b;
    chunk_range(c->sc->num_normals, t, &a, &b);
    for (uint32_t i = a; i < b; i++) {
        double q[3];
        rs_dir_to_view(&c->cam, c->sc->normals + 3 * (size_t)i, q);
        for (int k = 0; k < 3; k++) c->cnrm[3 * (size_t)i + k] = (float)q[k];
    }
}

static void task_tris(void *ctx, uint32_t t)
{
    rs_ctx *c = ((job *)ctx)->c;
    const ss_scene *sc = c->sc;
    uint32_t a, b;
    chunk_range(sc->num_faces, t, &a, &b);
    for (uint32_t f = a; f < b; f++) {
        uint32_t s = sc->face_start[f], n = sc->face_start[f + 1] - s;
        /* Face f's first triangle: every earlier face g gave size(g) - 2. */
        size_t o = (size_t)s - 2 * (size_t)f;
        const uint32_t *fv = sc->face_verts + s;
        const uint32_t *cn = sc->corner_normals ? sc->corner_normals + s : NULL;
        for (uint32_t j = 1; j + 1 < n; j++, o++) {
            c->tri[3 * o] = fv[0];
            c->tri[3 * o + 1] = fv[j];
            c->tri[3 * o + 2] = fv[j + 1];
            if (cn) {
                c->tri_attr[3 * o] = cn[0];
                c->tri_attr[3 * o + 1] = cn[j];
                c->tri_attr[3 * o + 2] = cn[j + 1];
            }
        }
    }
}

/* Band range of triangle t, or NOTRI if it covers no sample. */
static uint32_t tri_bands(const rs_ctx *c, uint32_t t)
{
    const rs_vert *p = c->verts + c->tri[3 * (size_t)t], *q = c->verts + c->tri[3 * (size_t)t + 1],
                  *r = c->verts + c->tri[3 * (size_t)t + 2];
    if (!(p->invw > 0) || !(q->invw > 0) || !(r->invw > 0)) return NOTRI;
    int64_t area = (int64_t)(q->x - p->x) * (r->y - p->y) - (int64_t)(q->y - p->y) * (r->x - p->x);
    if (area == 0) return NOTRI;
    int64_t x0 = min3(p->x, q->x, r->x), x1 = max3(p->x, q->x, r->x);
    int64_t y0 = min3(p->y, q->y, r->y), y1 = max3(p->y, q->y, r->y);
    int64_t ca, cb, ra, rb;
    cover_range(x0, x1, c->SW, &ca, &cb);
    cover_range(y0, y1, c->SH, &ra, &rb);
    if (ca > cb || ra > rb) return NOTRI;
    return (uint32_t)(ra / RS_BAND_ROWS) << 16 | (uint32_t)(rb / RS_BAND_ROWS);
}

static void task_count(void *ctx, uint32_t t)
{
    job *j = ctx;
    rs_ctx *c = j->c;
    uint32_t a, b, *cnt = j->counts + (size_t)t * c->nbands;
    chunk_range(c->ntri, t, &a, &b);
    for (uint32_t i = a; i < b; i++) {
        uint32_t r = tri_bands(c, i);
        j->tri_band[i] = r;
        if (r == NOTRI) continue;
        for (uint32_t k = r >> 16; k <= (r & 0xffffu); k++) cnt[k]++;
    }
}

static void task_fill(void *ctx, uint32_t t)
{
    job *j = ctx;
    rs_ctx *c = j->c;
    uint32_t a, b, *pos = j->counts + (size_t)t * c->nbands; /* now write offsets */
    chunk_range(c->ntri, t, &a, &b);
    for (uint32_t i = a; i < b; i++) {
        uint32_t r = j->tri_band[i];
        if (r == NOTRI) continue;
        for (uint32_t k = r >> 16; k <= (r & 0xffffu); k++) c->band_tris[pos[k]++] = i;
    }
}

/* Rasterise every triangle binned into band b. */
static void task_raster(void *ctx, uint32_t b)
{
    rs_ctx *c = ((job *)ctx)->c;
    int64_t row0 = (int64_t)b * RS_BAND_ROWS, row1 = row0 + RS_BAND_ROWS;
    if (row1 > c->SH) row1 = c->SH;
    size_t base = (size_t)row0 * c->SW, n = (size_t)(row1 - row0) * c->SW;
    for (size_t i = 0; i < n; i++) { c->zbuf[base + i] = INFINITY; c->ids[base + i] = NOTRI; }

    for (uint32_t li = c->band_start[b]; li < c->band_start[b + 1]; li++) {
        uint32_t t = c->band_tris[li];
        const rs_vert *v[3] = { c->verts + c->tri[3 * (size_t)t], c->verts + c->tri[3 * (size_t)t + 1],
                                c->verts + c->tri[3 * (size_t)t + 2] };
        int64_t area = (int64_t)(v[1]->x - v[0]->x) * (v[2]->y - v[0]->y) -
                       (int64_t)(v[1]->y - v[0]->y) * (v[2]->x - v[0]->x);
        if (area < 0) { const rs_vert *s = v[1]; v[1] = v[2]; v[2] = s; area = -area; }
        /* Edge i runs from v[i+1] to v[i+2]; its function is v[i]'s weight
         * times area: E(p) = dx (p.y - a.y) - dy (p.x - a.x) >= 0 inside. */
        int64_t ex[3], ey[3], e0[3];
        int64_t x0 = min3(v[0]->x, v[1]->x, v[2]->x), x1 = max3(v[0]->x, v[1]->x, v[2]->x);
        int64_t y0 = min3(v[0]->y, v[1]->y, v[2]->y), y1 = max3(v[0]->y, v[1]->y, v[2]->y);
        int64_t ca, cb, ra, rb;
        cover_range(x0, x1, c->SW, &ca, &cb);
        cover_range(y0, y1, c->SH, &ra, &rb);
        if (ra < row0) ra = row0;
        if (rb > row1 - 1) rb = row1 - 1;
        if (ca > cb || ra > rb) continue;
        int64_t px0 = ca * ONE + HALF, py0 = ra * ONE + HALF;
        for (int e = 0; e < 3; e++) {
            const rs_vert *A = v[(e + 1) % 3], *B = v[(e + 2) % 3];
            int64_t dx = B->x - A->x, dy = B->y - A->y;
            /* Top-left rule: samples exactly on a left edge (dy < 0 here) or a
             * top edge (dy == 0, dx > 0) count; on other edges they do not.
             * A shared edge is seen with opposite (dx, dy) by its two
             * triangles, so exactly one of them takes such a sample. */
            int bias = (dy < 0 || (dy == 0 && dx > 0)) ? 0 : 1;
            ex[e] = -dy * ONE; /* step one sample to the right */
            ey[e] = dx * ONE;  /* step one sample down */
            e0[e] = dx * (py0 - A->y) - dy * (px0 - A->x) - bias;
        }
        double inv = 1.0 / (double)area;
        double k0 = v[0]->key, dk1 = (v[1]->key - k0) * inv, dk2 = (v[2]->key - k0) * inv;
        /* Depth keys are affine in screen space (1/d for a plane): start
         * each row exactly, then step by the constant x increment. */
        double dzx = (double)ex[1] * dk1 + (double)ex[2] * dk2;
        for (int64_t y = ra; y <= rb; y++) {
            int64_t r = y - ra;
            int64_t w0 = e0[0] + r * ey[0], w1 = e0[1] + r * ey[1], w2 = e0[2] + r * ey[2];
            double zk = k0 + (double)w1 * dk1 + (double)w2 * dk2;
            float *z = c->zbuf + (size_t)y * c->SW;
            uint32_t *id = c->ids + (size_t)y * c->SW;
            for (int64_t x = ca; x <= cb; x++, w0 += ex[0], w1 += ex[1], w2 += ex[2], zk += dzx) {
                if ((w0 | w1 | w2) < 0) continue;
                float key = (float)zk;
                if (key < z[x]) { z[x] = key; id[x] = t; }
            }
        }
    }
}

ss_result rs_raster(rs_ctx *c, ss_error *err)
{
    const ss_scene *sc = c->sc;
    job j = { c, NULL, NULL };
    c->nbands = (c->SH + RS_BAND_ROWS - 1) / RS_BAND_ROWS;
    c->verts = rs_buf(c->buf, RB_VERTS, sizeof *c->verts * (size_t)sc->num_vertices);
    c->attrs = rs_buf(c->buf, RB_ATTRS, sizeof *c->attrs * (size_t)sc->num_vertices);
    c->tri = rs_buf(c->buf, RB_TRI, sizeof *c->tri * 3 * (size_t)c->ntri);
    j.tri_band = rs_buf(c->buf, RB_TRIBAND, sizeof *j.tri_band * (size_t)c->ntri);
    j.counts = rs_buf(c->buf, RB_COUNTS, sizeof *j.counts * (size_t)RS_CHUNKS * c->nbands);
    c->band_start = rs_buf(c->buf, RB_BANDSTART, sizeof *c->band_start * ((size_t)c->nbands + 1));
    if (!c->verts || !c->attrs || !c->tri || !j.tri_band || !j.counts || !c->band_start)
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for %u triangles", c->ntri);
    c->cnrm = NULL;
    c->tri_attr = NULL;
    if (sc->corner_normals) {
        c->tri_attr = rs_buf(c->buf, RB_TRIATTR, sizeof *c->tri_attr * 3 * (size_t)c->ntri);
        if (sc->normals) c->cnrm = rs_buf(c->buf, RB_CNRM, sizeof *c->cnrm * 3 * (size_t)sc->num_normals);
        if (!c->tri_attr || (sc->normals && !c->cnrm))
            return ss_error_set(err, SS_ERR_NOMEM, "out of memory for %u per-corner normals", sc->num_normals);
    }
    memset(j.counts, 0, sizeof *j.counts * (size_t)RS_CHUNKS * c->nbands);
    rs_parallel(c->pool, RS_CHUNKS, task_verts, &j);
    if (c->cnrm) rs_parallel(c->pool, RS_CHUNKS, task_corner_normals, &j);
    rs_parallel(c->pool, RS_CHUNKS, task_tris, &j);
    rs_parallel(c->pool, RS_CHUNKS, task_count, &j);

    /* Offsets: band b lists chunk 0's triangles, then chunk 1's, ... so each
     * band's list is in increasing triangle order whatever the threads did. */
    uint64_t total = 0;
    for (uint32_t b = 0; b < c->nbands; b++) {
        c->band_start[b] = (uint32_t)total;
        for (uint32_t t = 0; t < RS_CHUNKS; t++) {
            uint32_t n = j.counts[(size_t)t * c->nbands + b];
            j.counts[(size_t)t * c->nbands + b] = (uint32_t)total;
            total += n;
        }
        if (total > (uint64_t)UINT32_MAX - 1) {
            return ss_error_set(err, SS_ERR_LIMIT, "too many triangle-band pairs (%u triangles on "
                                "%u bands); use a smaller image", c->ntri, c->nbands);
        }
    }
    c->band_start[c->nbands] = (uint32_t)total;
    c->band_tris = rs_buf(c->buf, RB_BANDTRIS, sizeof *c->band_tris * (size_t)total);
    if (!c->band_tris) return ss_error_set(err, SS_ERR_NOMEM, "out of memory for binning");
    rs_parallel(c->pool, RS_CHUNKS, task_fill, &j);
    rs_parallel(c->pool, c->nbands, task_raster, &j);
    return SS_OK;
}
