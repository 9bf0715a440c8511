/* ss_render: option checks, buffer set-up, the pipeline of
 * render_internal.h, and sRGB encoding. */
#include "render_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const mode_names[SS_RENDER_MODE_COUNT] = {
    "shaded", "isophotes", "reflection", "weights", "angle", "ev",
};

const char *ss_render_mode_name(ss_render_mode m)
{
    return (unsigned)m < SS_RENDER_MODE_COUNT ? mode_names[m] : NULL;
}

ss_result ss_render_mode_parse(const char *name, ss_render_mode *out, ss_error *err)
{
    for (int i = 0; i < SS_RENDER_MODE_COUNT; i++)
        if (name && !strcmp(name, mode_names[i])) { *out = (ss_render_mode)i; return SS_OK; }
    return ss_error_set(err, SS_ERR_ARG, "unknown render mode '%s' (choose shaded, isophotes, "
                        "reflection, weights, angle or ev)", name ? name : "(null)");
}

static int is_zero3(const double v[3]) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

/* Unit vector of v, or def when v is all zero; -1 if v is not usable. */
static int unit_or(const double v[3], double x, double y, double z, double out[3])
{
    double d[3] = { x, y, z };
    const double *s = is_zero3(v) ? d : v;
    double l = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    if (!isfinite(l) || l < 1e-12) return -1;
    for (int i = 0; i < 3; i++) out[i] = s[i] / l;
    return 0;
}

static ss_result check_colour(const double c[3], const char *what, ss_error *err)
{
    for (int i = 0; i < 3; i++)
        if (!(c[i] >= 0 && c[i] <= 1))
            return ss_error_set(err, SS_ERR_ARG, "%s %g,%g,%g: components must be in 0 .. 1", what,
                                c[0], c[1], c[2]);
    return SS_OK;
}

/* Fill c->o's defaults and check every option. */
static ss_result resolve_options(rs_ctx *c, const ss_render_options *opts, ss_error *err)
{
    static const ss_render_options defaults;
    c->o = opts ? *opts : defaults;
    ss_render_options *o = &c->o;
    if (!o->width) o->width = 1024;
    if (!o->height) o->height = 1024;
    if (o->width > SS_IMAGE_MAX_SIZE || o->height > SS_IMAGE_MAX_SIZE)
        return ss_error_set(err, SS_ERR_ARG, "image size %ux%u: each side must be 1 .. %u", o->width,
                            o->height, SS_IMAGE_MAX_SIZE);
    if (!o->samples) o->samples = 4;
    uint32_t k = 1;
    while (k * k < o->samples && k < 64) k++;
    if (k * k != o->samples || o->samples > SS_RENDER_MAX_SAMPLES)
        return ss_error_set(err, SS_ERR_ARG, "samples %u must be a square number 1, 4, 9, ... %u",
                            o->samples, SS_RENDER_MAX_SAMPLES);
    if ((uint64_t)o->width * o->height * o->samples > SS_RENDER_MAX_TOTAL_SAMPLES)
        return ss_error_set(err, SS_ERR_LIMIT, "%ux%u pixels with %u samples each exceed %u samples "
                            "in total", o->width, o->height, o->samples, SS_RENDER_MAX_TOTAL_SAMPLES);
    if ((unsigned)o->mode >= SS_RENDER_MODE_COUNT)
        return ss_error_set(err, SS_ERR_ARG, "unknown render mode %d", (int)o->mode);
    if (!o->stripes && o->mode != SS_RENDER_ISOPHOTES) o->stripes = 16; /* isophotes: rs_shade */
    if (o->shininess == 0) o->shininess = 48;
    if (!(o->shininess >= 1 && o->shininess <= 10000))
        return ss_error_set(err, SS_ERR_ARG, "shininess %g must be 1 .. 10000", o->shininess);
    if (o->stripes > SS_RENDER_MAX_STRIPES)
        return ss_error_set(err, SS_ERR_ARG, "stripes %u must be 1 .. %u", o->stripes, SS_RENDER_MAX_STRIPES);
    if (o->threads > SS_RENDER_MAX_THREADS)
        return ss_error_set(err, SS_ERR_ARG, "threads %u must be at most %u", o->threads, SS_RENDER_MAX_THREADS);
    c->threads = o->threads;
    if (!c->threads) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        c->threads = n < 1 ? 1 : n > (long)SS_RENDER_MAX_THREADS ? SS_RENDER_MAX_THREADS : (uint32_t)n;
    }
    if (unit_or(o->light_dir, 0.3, 0.45, 1, c->light_iso))
        return ss_error_set(err, SS_ERR_ARG, "light direction must be a finite non-zero vector");
    if (unit_or(o->stripe_dir, 0, 1, 0, c->stripe_d))
        return ss_error_set(err, SS_ERR_ARG, "stripe direction must be a finite non-zero vector");
    ss_result r = check_colour(o->color, "colour", err);
    if (r == SS_OK) r = check_colour(o->background, "background", err);
    if (r == SS_OK) r = check_colour(o->wire_color, "wire colour", err);
    if (r == SS_OK) r = check_colour(o->wire_sharp_color, "sharp wire colour", err);
    if (r != SS_OK) return r;
    if (!(o->scalar_min <= o->scalar_max) || !isfinite(o->scalar_min) || !isfinite(o->scalar_max))
        return ss_error_set(err, SS_ERR_ARG, "colour-map range %g .. %g is empty or not finite",
                            o->scalar_min, o->scalar_max);
    if (!(o->wire_width >= 0 && o->wire_width <= 100) || !(o->mark_radius >= 0 && o->mark_radius <= 1000))
        return ss_error_set(err, SS_ERR_ARG, "wire width must be 0 .. 100 and mark radius 0 .. 1000 px");

    /* Lights in camera coordinates: key from the upper left front, fill from
     * the right, lower and weaker. */
    static const double zero[3] = { 0, 0, 0 };
    unit_or(zero, -0.45, 0.55, 0.70, c->light_key);
    unit_or(zero, 0.70, -0.15, 0.45, c->light_fill);
    /* Reflection lines: e1, e2 complete d to an orthonormal frame; e1 is the
     * axis (of x, z) least parallel to d, made perpendicular to it. */
    double a[3] = { 0, 0, 1 };
    if (fabs(c->stripe_d[2]) > 0.9) { a[0] = 1; a[2] = 0; }
    double ad = a[0] * c->stripe_d[0] + a[1] * c->stripe_d[1] + a[2] * c->stripe_d[2];
    for (int i = 0; i < 3; i++) c->stripe_e1[i] = a[i] - ad * c->stripe_d[i];
    unit_or(c->stripe_e1, 0, 0, 1, c->stripe_e1);
    const double *d = c->stripe_d, *e = c->stripe_e1;
    c->stripe_e2[0] = d[1] * e[2] - d[2] * e[1];
    c->stripe_e2[1] = d[2] * e[0] - d[0] * e[2];
    c->stripe_e2[2] = d[0] * e[1] - d[1] * e[0];
    double mat[3] = { 0.78, 0.78, 0.76 }, bg[3] = { 1, 1, 1 };
    for (int i = 0; i < 3; i++) {
        c->mat[i] = rs_srgb_to_linear(is_zero3(o->color) ? mat[i] : o->color[i]);
        c->bg[i] = rs_srgb_to_linear(is_zero3(o->background) ? bg[i] : o->background[i]);
    }
    return SS_OK;
}

/* Scene checks: sizes, indices, finite values, required fields. */
static ss_result check_scene(rs_ctx *c, ss_error *err)
{
    const ss_scene *sc = c->sc;
    if (!sc->positions || !sc->num_vertices)
        return ss_error_set(err, SS_ERR_ARG, "scene has no vertex positions");
    if (sc->num_faces && (!sc->face_start || !sc->face_verts))
        return ss_error_set(err, SS_ERR_ARG, "scene has faces but no face_start / face_verts");
    if (sc->num_faces && sc->face_start[0] != 0)
        return ss_error_set(err, SS_ERR_ARG, "scene face_start[0] must be 0");
    uint64_t ntri = 0;
    for (uint32_t f = 0; f < sc->num_faces; f++) {
        uint32_t s = sc->face_start[f], e = sc->face_start[f + 1];
        if (e < s || e - s < 3)
            return ss_error_set(err, SS_ERR_ARG, "scene face %u has %d corners; faces need 3 or more",
                                f, e < s ? -1 : (int)(e - s));
        for (uint32_t i = s; i < e; i++)
            if (sc->face_verts[i] >= sc->num_vertices)
                return ss_error_set(err, SS_ERR_ARG, "scene face %u corner %u: vertex %u out of range "
                                    "(%u vertices)", f, i - s, sc->face_verts[i], sc->num_vertices);
        ntri += e - s - 2;
    }
    if (ntri > SS_RENDER_MAX_TRIANGLES)
        return ss_error_set(err, SS_ERR_LIMIT, "scene has %llu triangles, more than %u",
                            (unsigned long long)ntri, SS_RENDER_MAX_TRIANGLES);
    c->ntri = (uint32_t)ntri;
    /* Normal fields and scalars are per vertex, or per corner entry when corner_normals is given. */
    int per_corner = sc->corner_normals != NULL;
    uint32_t nent = per_corner ? sc->num_normals : sc->num_vertices;
    const char *ent = per_corner ? "normal entry" : "vertex";
    if (per_corner) {
        if (!sc->num_normals && sc->num_faces)
            return ss_error_set(err, SS_ERR_ARG, "scene corner_normals given with num_normals 0");
        for (uint32_t f = 0; f < sc->num_faces; f++)
            for (uint32_t i = sc->face_start[f]; i < sc->face_start[f + 1]; i++)
                if (sc->corner_normals[i] >= sc->num_normals)
                    return ss_error_set(err, SS_ERR_ARG, "scene face %u corner %u: normal entry %u out of "
                                        "range (%u entries)", f, i - sc->face_start[f], sc->corner_normals[i],
                                        sc->num_normals);
    }
    const double *fields[3] = { sc->positions, sc->normals, sc->normals2 };
    static const char *const fname[3] = { "position", "normal", "second normal" };
    for (int k = 0; k < 3; k++) {
        if (!fields[k]) continue;
        uint32_t n = k ? nent : sc->num_vertices;
        for (size_t i = 0; i < 3 * (size_t)n; i++)
            if (!isfinite(fields[k][i]))
                return ss_error_set(err, SS_ERR_ARG, "scene %s %zu has a non-finite %s", k ? ent : "vertex",
                                    i / 3, fname[k]);
    }
    if (c->o.mode == SS_RENDER_ANGLE && !sc->normals2)
        return ss_error_set(err, SS_ERR_ARG, "angle mode needs a second normal field (normals2)");
    if (c->o.mode == SS_RENDER_WEIGHTS && !sc->scalars)
        return ss_error_set(err, SS_ERR_ARG, "weights mode needs per-vertex scalars");
    if (sc->scalars)
        for (uint32_t v = 0; v < nent; v++)
            if (!isfinite(sc->scalars[v]))
                return ss_error_set(err, SS_ERR_ARG, "scene %s %u has a non-finite scalar", ent, v);
    if (sc->num_wire_edges) {
        if (sc->wire_edges) {
            uint32_t nv = sc->wire_vertices ? sc->num_wire_vertices : sc->num_vertices;
            if (sc->wire_vertices && !sc->num_wire_vertices)
                return ss_error_set(err, SS_ERR_ARG, "scene wire_vertices given with num_wire_vertices 0");
            for (size_t i = 0; i < 2 * (size_t)sc->num_wire_edges; i++)
                if (sc->wire_edges[i] >= nv)
                    return ss_error_set(err, SS_ERR_ARG, "scene wire edge %zu: vertex %u out of range "
                                        "(%u vertices)", i / 2, sc->wire_edges[i], nv);
        } else if (!sc->wire_points) {
            return ss_error_set(err, SS_ERR_ARG, "scene has wire edges but neither wire_edges nor wire_points");
        }
    }
    if (sc->num_marks && !sc->mark_points)
        return ss_error_set(err, SS_ERR_ARG, "scene has marks but no mark_points");
    return SS_OK;
}

ss_render_buffers *ss_render_buffers_new(void) { return calloc(1, sizeof(ss_render_buffers)); }

void ss_render_buffers_free(ss_render_buffers *b)
{
    if (!b) return;
    rs_pool_free(b->pool);
    for (int i = 0; i < RB_COUNT; i++) free(b->p[i]);
    free(b);
}

void *rs_buf(ss_render_buffers *b, int which, size_t bytes)
{
    if (bytes == 0) bytes = 1;
    if (b->cap[which] >= bytes) return b->p[which];
    free(b->p[which]);
    b->p[which] = malloc(bytes);
    b->cap[which] = b->p[which] ? bytes : 0;
    return b->p[which];
}

/* Colour-map range: the options', or the mode's default. */
static void colour_range(rs_ctx *c)
{
    if (c->o.scalar_min != 0 || c->o.scalar_max != 0) {
        c->range_lo = c->o.scalar_min;
        c->range_hi = c->o.scalar_max;
        return;
    }
    c->range_lo = 0;
    c->range_hi = 1;
    if (c->o.mode != SS_RENDER_ANGLE) return;
    /* The largest visible angle (a max, so the order of the scan does not
     * matter), rounded up to a 1-2-5 step so the bar's ticks are round. */
    double m = 0;
    size_t n = (size_t)c->SW * c->SH;
    for (size_t i = 0; i < n; i++)
        if (c->ids[i] != UINT32_MAX && c->sval[i] > m) m = c->sval[i];
    if (m < 1e-9) return; /* the fields agree: keep [0, 1] */
    double p = pow(10, floor(log10(m))), steps[4] = { 1, 2, 5, 10 };
    for (int i = 0; i < 4; i++)
        if (steps[i] * p >= m * (1 - 1e-9)) { c->range_hi = steps[i] * p; break; }
}

typedef struct enc_job { const rs_ctx *c; ss_image *img; } enc_job;

/* Linear pixel row y to sRGB bytes. */
static void task_encode(void *ctx, uint32_t y)
{
    enc_job *j = ctx;
    size_t n = 3 * (size_t)j->c->W, o = n * y;
    for (size_t i = 0; i < n; i++) j->img->rgb[o + i] = rs_linear_to_srgb8(j->c->pix[o + i]);
}

/* The pipeline; with stripes non-NULL it stops after shading and gives the
 * isophote count in use instead of an image. */
static ss_result render(const ss_scene *scene, const ss_render_options *opts, ss_image *out,
                        uint32_t *stripes, ss_error *err)
{
    rs_ctx c;
    memset(&c, 0, sizeof c);
    c.sc = scene;
    ss_result r = resolve_options(&c, opts, err);
    if (r == SS_OK) r = check_scene(&c, err);
    if (r != SS_OK) return r;
    c.W = c.o.width;
    c.H = c.o.height;
    c.k = (uint32_t)lround(sqrt((double)c.o.samples));
    c.SW = c.W * c.k;
    c.SH = c.H * c.k;
    /* Viewport: the whole image, or its left part when a colour bar takes a
     * strip on the right. */
    int bar = (c.o.mode == SS_RENDER_WEIGHTS || c.o.mode == SS_RENDER_ANGLE) && !c.o.no_colorbar;
    double vw = bar ? c.W * 0.84 : c.W;
    c.vp_cx = vw / 2;
    c.vp_cy = c.H / 2.0;
    c.vp_half = (vw < c.H ? vw : c.H) / 2.0;
    if (c.o.camera) c.cam = *c.o.camera;
    else if ((r = ss_camera_fit(scene, &c.o, &c.cam, err)) != SS_OK) return r;

    for (int i = 0; i < 3; i++) {
        c.rot[i] = c.cam.right[i];
        c.rot[3 + i] = c.cam.up[i];
        c.rot[6 + i] = c.cam.back[i];
    }

    ss_render_buffers local;
    memset(&local, 0, sizeof local);
    c.buf = c.o.buffers ? c.o.buffers : &local;
    size_t ns = (size_t)c.SW * c.SH, np = (size_t)c.W * c.H;
    c.zbuf = rs_buf(c.buf, RB_ZBUF, sizeof *c.zbuf * ns);
    c.ids = rs_buf(c.buf, RB_IDS, sizeof *c.ids * ns);
    c.sval = rs_needs_sval(&c) ? rs_buf(c.buf, RB_SVAL, sizeof *c.sval * ns) : NULL;
    c.pix = rs_buf(c.buf, RB_PIX, sizeof *c.pix * 3 * np);
    if (!c.zbuf || !c.ids || (!c.sval && rs_needs_sval(&c)) || !c.pix)
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for a %ux%u image with %u samples", c.W, c.H,
                         c.o.samples);
    if (r == SS_OK && c.o.buffers) {
        if (c.buf->pool_threads != c.threads) {
            rs_pool_free(c.buf->pool);
            c.buf->pool = rs_pool_new(c.threads);
            c.buf->pool_threads = c.threads;
        }
        c.pool = c.buf->pool;
    } else if (r == SS_OK) {
        c.pool = rs_pool_new(c.threads);
    }
    if (r == SS_OK) r = rs_raster(&c, err);
    if (r == SS_OK && stripes) {
        rs_shade(&c);
        *stripes = c.o.stripes;
    } else if (r == SS_OK) {
        rs_shade(&c);
        colour_range(&c);
        rs_resolve(&c);
        r = rs_wire(&c, err);
    }
    if (r == SS_OK && !stripes) r = ss_image_alloc(out, c.W, c.H, NULL, err);
    if (r == SS_OK && !stripes) {
        enc_job ej = { &c, out };
        rs_parallel(c.pool, c.H, task_encode, &ej);
        if (bar) r = rs_colorbar(&c, out, err);
        if (r == SS_OK) r = rs_mark_labels(&c, out, err);
        if (r != SS_OK) ss_image_free(out);
    }
    if (!c.o.buffers) rs_pool_free(c.pool);
    for (int i = 0; i < RB_COUNT; i++) free(local.p[i]);
    return r;
}

ss_result ss_render(const ss_scene *scene, const ss_render_options *opts, ss_image *out, ss_error *err)
{
    if (!scene || !out) return ss_error_set(err, SS_ERR_ARG, "ss_render: scene or image is NULL");
    out->width = out->height = 0;
    out->rgb = NULL;
    return render(scene, opts, out, NULL, err);
}

ss_result ss_render_stripes(const ss_scene *scene, const ss_render_options *opts, uint32_t *stripes,
                            ss_error *err)
{
    if (!scene || !stripes) return ss_error_set(err, SS_ERR_ARG, "ss_render_stripes: scene or count is NULL");
    ss_render_options o;
    static const ss_render_options defaults;
    o = opts ? *opts : defaults;
    *stripes = o.stripes ? o.stripes : 16;
    if (o.mode != SS_RENDER_ISOPHOTES || o.stripes) return SS_OK;
    return render(scene, &o, NULL, stripes, err);
}
