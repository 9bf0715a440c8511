/* subshade view: shade a mesh once with p = 1 (so the stored weights are the
 * blend functions b of A1-A4 before the power) and write one self-contained
 * HTML page in which the browser blends n_B = normalize((1 - b^p) n_L +
 * b^p n_S) per fragment for any p (viewer/viewer.js). */
#include "level_sharp.h"
#include "render_cli.h"
#include "view_page.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <zlib.h>

/* Browsers refuse strings much beyond 2^29 characters: the page's base64. */
#define VIEW_MAX_BLOB ((size_t)384 << 20)

static void usage(FILE *f)
{
    fprintf(f, "usage: subshade view MESH -o VIEW.html [options]\n"
               "Writes one HTML file (no server, no network needed) that shows the level-L limit\n"
               "surface with n_L, n_S and the blend weights of A1-A4; the blend runs per fragment on\n"
               "the GPU, so p moves live.  Options give the page's initial state:\n"
               "  --mode shaded|isophotes|reflection|weights|angle|ev   (default shaded)\n"
               "  --against nL|nS|A1|A2|A3|A4  angle mode: the field compared with --normals (nL)\n"
               "  --normals F, --p P           the field shown and the initial p (the weights are\n"
               "                               stored before the power; --p-file is not supported)\n"
               "Sharp edges (tagged, or from --sharpen-angle) are drawn in orange, lighter for semi-sharp\n"
               "ones: those still sharp at level L on the surface, and the control net's ('sharp edges'\n"
               "control, sharp=level|control|both|none).\n"
               "shading options:\n%s"
               "picture options (--size, --samples, --range and --no-colorbar do not apply):\n%s",
            ss_render_cli_shade_help(), ss_render_cli_help);
}

/* ---- the binary block: little-endian arrays, each 4-byte aligned ---- */

typedef struct blob {
    unsigned char *p;
    size_t len, cap;
} blob;

static int blob_reserve(blob *b, size_t n)
{
    if (n > VIEW_MAX_BLOB - b->len) return -1;
    if (b->len + n <= b->cap) return 0;
    size_t cap = b->cap ? b->cap : 1 << 16;
    while (cap < b->len + n) cap *= 2;
    unsigned char *q = realloc(b->p, cap);
    if (!q) return -1;
    b->p = q;
    b->cap = cap;
    return 0;
}

static void put32(blob *b, uint32_t v)
{
    for (int i = 0; i < 4; i++) b->p[b->len++] = (unsigned char)(v >> (8 * i));
}
static void put16(blob *b, uint16_t v)
{
    b->p[b->len++] = (unsigned char)v;
    b->p[b->len++] = (unsigned char)(v >> 8);
}
static void putf(blob *b, double x)
{
    float f = (float)x;
    uint32_t u;
    memcpy(&u, &f, 4);
    put32(b, u);
}
static void align4(blob *b)
{
    while (b->len % 4) b->p[b->len++] = 0;
}

/* Octahedral map of a unit vector to two snorm16 (Cigolle et al. 2014,
 * "A Survey of Efficient Representations for Independent Unit Vectors"):
 * at most about 3e-5 rad of error, invisible in reflection lines. */
static void put_oct(blob *b, const double n[3])
{
    double s = fabs(n[0]) + fabs(n[1]) + fabs(n[2]);
    double x = s > 0 ? n[0] / s : 0, y = s > 0 ? n[1] / s : 0;
    if (n[2] < 0) {
        double ox = (1 - fabs(y)) * (x >= 0 ? 1 : -1), oy = (1 - fabs(x)) * (y >= 0 ? 1 : -1);
        x = ox;
        y = oy;
    }
    put16(b, (uint16_t)(int16_t)lround(x * 32767));
    put16(b, (uint16_t)(int16_t)lround(y * 32767));
}

/* One named array in the JSON index: byte offset, element count, type. */
typedef struct entry {
    const char *name, *type;
    size_t offset, count;
} entry;

typedef struct view_data {
    blob b;
    entry e[16];
    int ne;
    uint32_t num_sharp;       /* control edges with sharpness > 0 */
    uint32_t num_level_sharp; /* level-L edges with sharpness > 0 */
    double center[3], radius;
} view_data;

/* -1: beyond VIEW_MAX_BLOB, -2: out of memory. */
static int begin(view_data *d, const char *name, const char *type, size_t count, size_t bytes_each)
{
    if (count > VIEW_MAX_BLOB / (bytes_each ? bytes_each : 1) || count * bytes_each + 4 > VIEW_MAX_BLOB - d->b.len)
        return -1;
    if (blob_reserve(&d->b, count * bytes_each + 4)) return -2;
    d->e[d->ne++] = (entry){ name, type, d->b.len, count };
    return 0;
}

/* Everything the page needs from the shading result and the control mesh.
 * Where sharp edges split level-L vertices into sectors (corner_sector set),
 * the page's vertices are the sectors: a sector's position is its vertex's,
 * its normals and weights its own, and the faces name sectors, so creases
 * stay crisp in the GPU's interpolation.  Entry v < num_vertices is vertex v
 * either way (its first sector), so vertex-indexed arrays below still hold. */
static int pack(view_data *d, const ss_shade_result *r, const ss_mesh *m, const ss_topology *top,
                const ss_cli_level_sharp *ls)
{
    uint32_t nv = r->num_vertices, ne = top->num_edges, nev = 0;
    int k;
    const uint32_t *corner = r->corner_sector ? r->corner_sector : r->face_verts;
    uint32_t ns_ = r->corner_sector ? r->num_sectors : nv; /* the page's vertices */
    for (uint32_t v = 0; v < top->num_vertices; v++)
        nev += (top->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) && v < nv;
    if ((k = begin(d, "position", "f32", 3 * (size_t)ns_, 4))) return k;
    for (uint32_t s = 0; s < ns_; s++) {
        uint32_t v = r->corner_sector ? r->sector_vertex[s] : s;
        for (int c = 0; c < 3; c++) putf(&d->b, r->positions[3 * (size_t)v + c]);
    }
    if ((k = begin(d, "nL", "i16", 2 * (size_t)ns_, 2))) return k;
    for (uint32_t v = 0; v < ns_; v++) put_oct(&d->b, r->limit_normals + 3 * (size_t)v);
    if ((k = begin(d, "nS", "i16", 2 * (size_t)ns_, 2))) return k;
    for (uint32_t v = 0; v < ns_; v++) put_oct(&d->b, r->subdiv_normals + 3 * (size_t)v);
    /* b of A1..A4 interleaved per vertex as unorm16 (b = 0 and b = 1 exact). */
    if ((k = begin(d, "b", "u16", 4 * (size_t)ns_, 2))) return k;
    for (uint32_t v = 0; v < ns_; v++)
        for (int a = 0; a < SS_NUM_APPROACHES; a++) {
            double w = r->weight[a] ? r->weight[a][v] : 0;
            put16(&d->b, (uint16_t)lround((w < 0 ? 0 : w > 1 ? 1 : w) * 65535));
        }
    if ((k = begin(d, "faceStart", "u32", (size_t)r->num_faces + 1, 4))) return k;
    for (uint32_t f = 0; f <= r->num_faces; f++) put32(&d->b, r->face_start[f]);
    if ((k = begin(d, "faceVerts", "u32", r->face_start[r->num_faces], 4))) return k;
    for (uint32_t i = 0; i < r->face_start[r->num_faces]; i++) put32(&d->b, corner[i]);
    if ((k = begin(d, "controlPosition", "f32", 3 * (size_t)m->num_vertices, 4))) return k;
    for (size_t i = 0; i < 3 * (size_t)m->num_vertices; i++) putf(&d->b, m->positions[i]);
    if ((k = begin(d, "controlEdges", "u32", 2 * (size_t)ne, 4))) return k;
    for (size_t i = 0; i < 2 * (size_t)ne; i++) put32(&d->b, top->edge_verts[i]);
    /* Extraordinary vertices: vertex v of the control mesh is vertex v of
     * level L, so its limit position is r->positions[v]. */
    if ((k = begin(d, "evVertex", "u32", nev, 4))) return k;
    for (uint32_t v = 0; v < top->num_vertices; v++)
        if ((top->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) && v < nv) put32(&d->b, v);
    if ((k = begin(d, "evValence", "u32", nev, 4))) return k;
    for (uint32_t v = 0; v < top->num_vertices; v++)
        if ((top->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) && v < nv) put32(&d->b, ss_valence(top, v));
    /* Sharp edges: only the tagged ones (after --sharpen-angle and
     * --ignore-sharpness), as vertex pairs of the control net and their sharpness. */
    uint32_t ns = 0;
    for (uint32_t e = 0; e < ne; e++) ns += ss_edge_sharpness(top, m, e) > 0;
    d->num_sharp = ns;
    if ((k = begin(d, "sharpEdges", "u32", 2 * (size_t)ns, 4))) return k;
    for (uint32_t e = 0; e < ne; e++)
        if (ss_edge_sharpness(top, m, e) > 0) {
            put32(&d->b, top->edge_verts[2 * e]);
            put32(&d->b, top->edge_verts[2 * e + 1]);
        }
    if ((k = begin(d, "sharpness", "f32", ns, 4))) return k;
    for (uint32_t e = 0; e < ne; e++) {
        float sv = ss_edge_sharpness(top, m, e);
        if (sv > 0) putf(&d->b, sv);
    }
    /* Sharp edges of level L, on the surface (vertex numbers of level L). */
    if ((k = begin(d, "levelSharpEdges", "u32", 2 * (size_t)ls->n, 4))) return k;
    for (size_t i = 0; i < 2 * (size_t)ls->n; i++) put32(&d->b, ls->pairs[i]);
    if ((k = begin(d, "levelSharpness", "f32", ls->n, 4))) return k;
    for (uint32_t i = 0; i < ls->n; i++) putf(&d->b, ls->value[i]);
    d->num_level_sharp = ls->n;
    align4(&d->b);
    return 0;
}

/* ---- writing the page ---- */

/* printf can fail without marking the stream (its own allocations run out):
 * every formatted write of the page goes through pf, which remembers that. */
static int page_failed;
static void pf(FILE *f, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (vfprintf(f, fmt, ap) < 0) page_failed = 1;
    va_end(ap);
}

static void base64(FILE *f, const unsigned char *p, size_t n)
{
    static const char al[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char line[4 * 1024 + 1];
    size_t o = 0;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)p[i] << 16 | (i + 1 < n ? (uint32_t)p[i + 1] << 8 : 0) | (i + 2 < n ? p[i + 2] : 0);
        line[o++] = al[v >> 18 & 63];
        line[o++] = al[v >> 12 & 63];
        line[o++] = i + 1 < n ? al[v >> 6 & 63] : '=';
        line[o++] = i + 2 < n ? al[v & 63] : '=';
        if (o == sizeof line - 1) { fwrite(line, 1, o, f); o = 0; }
    }
    fwrite(line, 1, o, f);
}

/* A JSON string; '<' escaped so that no text can close the script element. */
static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') pf(f, "\\%c", c);
        else if (c < 0x20 || c == '<' || c == '>' || c == '&') pf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

typedef struct view_state {
    const char *field, *against, *mode;
    int no_a3;                  /* A3 could not be computed at this level */
    double p;
    const ss_render_options *ro;
    int wire;
} view_state;

static void write_meta(FILE *f, const view_data *d, const ss_shade_result *r, const char *source,
                       const view_state *s)
{
    const ss_render_options *o = s->ro;
    pf(f, "<script type=\"application/json\" id=\"ss-meta\">{\"format\": 1, \"missing\": [%s], \"source\": ",
            s->no_a3 ? "\"A3\"" : "");
    json_string(f, source);
    pf(f, ", \"scheme\": \"%s\", \"levels\": %d, \"numVertices\": %u, \"numFaces\": %u,\n"
               " \"center\": [%.17g, %.17g, %.17g], \"radius\": %.17g,\n \"arrays\": {",
            ss_scheme_name(r->scheme), r->levels, r->num_vertices, r->num_faces, d->center[0],
            d->center[1], d->center[2], d->radius);
    for (int i = 0; i < d->ne; i++)
        pf(f, "%s\"%s\": [%zu, %zu, \"%s\"]", i ? ", " : "", d->e[i].name, d->e[i].offset,
                d->e[i].count, d->e[i].type);
    /* Defaults of the page state; the URL fragment overrides them. */
    double az = o->view_given ? o->view_az_deg : 30, el = o->view_given ? o->view_el_deg : 20;
    const double *ld = o->light_dir, *sd = o->stripe_dir;
    int ld0 = ld[0] == 0 && ld[1] == 0 && ld[2] == 0, sd0 = sd[0] == 0 && sd[1] == 0 && sd[2] == 0;
    int c0 = o->color[0] == 0 && o->color[1] == 0 && o->color[2] == 0;
    pf(f, "},\n \"state\": {\"field\": \"%s\", \"against\": \"%s\", \"mode\": \"%s\", \"p\": %.17g, "
               "\"view\": [%.17g, %.17g], \"zoom\": %.17g, \"fov\": %.17g, \"ortho\": %d, "
               "\"stripes\": %u, \"light\": [%.17g, %.17g, %.17g], \"dir\": [%.17g, %.17g, %.17g], "
               "\"color\": [%.17g, %.17g, %.17g], \"wire\": \"%s\", \"sharp\": \"%s\", \"shin\": %.17g, "
               "\"up\": \"%s\", \"target\": ",
            s->field, s->against, s->mode, s->p, az, el, o->zoom ? o->zoom : 1, o->fov_deg ? o->fov_deg : 30,
            o->ortho, o->stripes ? o->stripes : 16, ld0 ? 0.3 : ld[0], ld0 ? 0.45 : ld[1], ld0 ? 1 : ld[2],
            sd0 ? 0 : sd[0], sd0 ? 1 : sd[1], sd0 ? 0 : sd[2], c0 ? 0.78 : o->color[0],
            c0 ? 0.78 : o->color[1], c0 ? 0.76 : o->color[2],
            s->wire == SS_WIRE_CONTROL ? "control" : s->wire == SS_WIRE_REFINED ? "level" : "none",
            d->num_level_sharp ? "level" : d->num_sharp ? "control" : "none", o->shininess ? o->shininess : 48,
            ss_up_axis_name(o->up_axis));
    if (o->target_given)
        pf(f, "[%.17g, %.17g, %.17g, %.17g]", o->target[0], o->target[1], o->target[2], o->target_radius);
    else
        pf(f, "null");
    pf(f, "}}</script>\n");
}

/* The data block gzip-compressed (the page inflates it with the browser's
 * DecompressionStream, as it does the libraries): lossless, so the pictures
 * are those of the raw arrays, in about half the bytes.  Fastest level: the
 * float positions and oct normals barely compress further at higher ones. */
static int gzip_blob(const blob *in, blob *out)
{
    z_stream z;
    memset(&z, 0, sizeof z);
    if (deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return -1;
    uLong cap = deflateBound(&z, (uLong)in->len);
    if ((out->p = malloc(cap ? cap : 1)) == NULL) { deflateEnd(&z); return -1; }
    out->cap = cap;
    z.next_in = in->p;
    z.next_out = out->p;
    z.avail_out = (uInt)cap;
    int rc = Z_OK;
    for (size_t done = 0; rc == Z_OK;) {
        /* avail_in is 32-bit: feed the blob in pieces */
        size_t n = in->len - done < ((size_t)1 << 30) ? in->len - done : (size_t)1 << 30;
        z.next_in = in->p + done;
        z.avail_in = (uInt)n;
        done += n;
        rc = deflate(&z, done == in->len ? Z_FINISH : Z_NO_FLUSH);
        if (rc == Z_OK && z.avail_in) rc = Z_BUF_ERROR;
    }
    out->len = z.total_out;
    deflateEnd(&z);
    return rc == Z_STREAM_END ? 0 : -1;
}

/* Write the page to a temporary name beside out and rename it into place
 * (ss_output_open: signals, fsync, mode and leftovers as for every output). */
static int write_page(const char *cmd, const char *out, const view_data *d, const blob *packed,
                      const ss_shade_result *r, const char *source, const view_state *s)
{
    ss_output *o;
    FILE *f;
    ss_error err = { 0 };
    ss_result res = ss_output_open(&o, &f, out, 0, &err);
    if (res != SS_OK) return ss_cli_report(cmd, res, &err);
    page_failed = 0;
    errno = 0;
    fwrite(ss_view_page, 1, ss_view_page_data_at, f);
    write_meta(f, d, r, source, s);
    pf(f, "<script type=\"application/octet-stream\" id=\"ss-data\" data-encoding=\"gzip\">");
    base64(f, packed->p, packed->len);
    pf(f, "</script>\n");
    fwrite(ss_view_page + ss_view_page_data_at, 1, ss_view_page_len - ss_view_page_data_at, f);
    if (page_failed || ferror(f)) {
        int nomem = errno == ENOMEM;
        ss_output_close(o, 0, NULL);
        return ss_cli_fail(cmd, "%s: %s while writing the page", out, nomem ? "out of memory" : strerror(errno));
    }
    res = ss_output_close(o, 1, &err);
    if (res != SS_OK) return ss_cli_report(cmd, res, &err);
    return SS_EXIT_OK;
}

int ss_cmd_view(int argc, char **argv)
{
    const char *cmd = "view", *in = NULL, *out = NULL, *v;
    ss_render_cli rc;
    ss_shade_cli sc;
    ss_render_cli_init(&rc);
    ss_shade_cli_init(&sc);
    int against = SS_SHADE_CLI_NL, status = SS_EXIT_OK;
    ss_render_mode mode = SS_RENDER_SHADED;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--size") || !strcmp(a, "--samples") || !strcmp(a, "--range") ||
            !strcmp(a, "--no-colorbar")) {
            status = ss_cli_fail(cmd, "%s does not apply to the viewer (the page fills the browser "
                                 "window and draws on the GPU)", a);
            goto done;
        }
        int k = ss_render_cli_parse(&rc, cmd, argc, argv, &i);
        if (k < 0) { status = SS_EXIT_USAGE; goto done; }
        if (k > 0) continue;
        k = ss_shade_cli_parse(&sc, cmd, argc, argv, &i);
        if (k < 0) { status = SS_EXIT_USAGE; goto done; }
        if (k > 0) continue;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            goto done;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!(out = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
        } else if (!strcmp(a, "--mode")) {
            ss_error err = { 0 };
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) { status = SS_EXIT_USAGE; goto done; }
            if (ss_render_mode_parse(v, &mode, &err) != SS_OK) {
                status = ss_cli_fail(cmd, "--mode: %s", err.message);
                goto done;
            }
        } else if (!strcmp(a, "--against")) {
            if ((status = ss_cli_against_option(cmd, argc, argv, &i, &against))) goto done;
        } else if (a[0] == '-' && a[1]) {
            status = ss_cli_fail(cmd, "unknown option '%s' (see 'subshade view --help')", a);
            goto done;
        } else if (!in) {
            in = a;
        } else {
            status = ss_cli_fail(cmd, "more than one input mesh ('%s' and '%s')", in, a);
            goto done;
        }
    }
    if (!in) { status = ss_cli_fail(cmd, "no input mesh given (see 'subshade view --help')"); goto done; }
    if (!out) { status = ss_cli_fail(cmd, "no output file given: use -o VIEW.html"); goto done; }
    static const char *const exts[] = { ".html", ".htm", NULL };
    if ((status = ss_cli_check_output(cmd, out, exts))) goto done;
    if (sc.p_file) {
        status = ss_cli_fail(cmd, "--p-file is not supported by the viewer: its p slider is global "
                             "(use 'subshade render' for per-vertex p)");
        goto done;
    }
    if (ss_view_page_len == 0) {
        status = ss_cli_fail(cmd, "this subshade was built without the viewer: %s", ss_view_page_missing);
        goto done;
    }

    ss_mesh mesh = { 0 };
    ss_warnings warn = { 0 };
    ss_error err = { 0 };
    ss_shade_result res = { 0 };
    ss_topology top;
    view_data d;
    ss_cli_level_sharp ls = { 0 };
    blob gz = { 0 };
    memset(&top, 0, sizeof top);
    memset(&d, 0, sizeof d);
    ss_result r;
    if ((status = ss_cli_load_mesh(cmd, in, &sc.mesh, &mesh)) != SS_EXIT_OK) goto free_all;
    ss_render_cli_apply(&rc, &sc);
    if ((status = ss_shade_cli_finish(&sc, cmd, &mesh)) != SS_EXIT_OK) goto free_all;
    ss_cli_estimate est = { .job = SS_JOB_SHADE_ALL };
    if ((status = ss_shade_cli_check_memory(&sc, cmd, &mesh, &est)) != SS_EXIT_OK) goto free_all;
    /* p = 1: the weights are then b itself (clamped); the page applies p. */
    double p = sc.opts.p > 0 ? sc.opts.p : 1;
    sc.opts.p = 1;
    sc.opts.fields = SS_FIELD_ALL;
    r = ss_shade(&mesh, &sc.opts, &res, &warn, &err);
    int no_a3 = 0;
    if (r == SS_ERR_ARG && strstr(err.message, "A3")) {
        /* A3 needs its extraordinary vertices separated below L; the page
         * still shows every other field. */
        ss_cli_warn("A3 left out of the page: %s", err.message);
        no_a3 = 1;
        sc.opts.fields = SS_FIELD_ALL & ~SS_FIELD_A3;
        memset(&err, 0, sizeof err);
        r = ss_shade(&mesh, &sc.opts, &res, &warn, &err);
    }
    ss_cli_print_warnings(&warn);
    ss_warnings_free(&warn);
    if (r == SS_OK) r = ss_topology_build(&top, &mesh, &err);
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    ss_topology_mark_extraordinary(&top, res.scheme);
    if ((status = ss_render_cli_frame(&rc, cmd, &mesh, &res)) != SS_EXIT_OK) goto free_all;

    /* The renderer's auto-fit sphere: centre and radius from ss_camera_fit
     * (orthographic, default view: the eye sits 3R along back). */
    ss_scene scene;
    memset(&scene, 0, sizeof scene);
    scene.num_vertices = res.num_vertices;
    scene.positions = res.positions;
    ss_render_options fit = { 0 };
    fit.ortho = 1;
    ss_camera cam;
    if ((r = ss_camera_fit(&scene, &fit, &cam, &err)) != SS_OK) { status = ss_cli_report(cmd, r, &err); goto free_all; }
    d.radius = cam.scene_radius;
    for (int k = 0; k < 3; k++) d.center[k] = cam.eye[k] - 3 * cam.scene_radius * cam.back[k];
    if (mode == SS_RENDER_ISOPHOTES && !rc.ro.stripes && ss_cli_field_normals(&res, sc.normals)) {
        /* The renderer's automatic isophote count for the initial view (at
         * p = 1), so that the page opens as `subshade render` draws it. */
        scene.num_faces = res.num_faces;
        scene.face_start = res.face_start;
        scene.face_verts = res.face_verts;
        scene.normals = ss_cli_field_normals(&res, sc.normals);
        ss_render_options iso = rc.ro;
        iso.mode = SS_RENDER_ISOPHOTES;
        if (!iso.width) iso.width = iso.height = 512;
        iso.samples = 1;
        if ((r = ss_render_stripes(&scene, &iso, &rc.ro.stripes, &err)) != SS_OK) {
            status = ss_cli_report(cmd, r, &err);
            goto free_all;
        }
    }

    uint32_t tagged = 0;
    for (uint32_t e = 0; e < top.num_edges; e++) tagged += ss_edge_sharpness(&top, &mesh, e) > 0;
    if (tagged && (r = ss_cli_level_sharp_edges(&ls, &mesh, &res, sc.opts.threads, &err)) != SS_OK) {
        status = ss_cli_report(cmd, r, &err);
        goto free_all;
    }
    int packed = pack(&d, &res, &mesh, &top, &ls);
    if (packed == -2) {
        status = ss_cli_fail(cmd, "%s: out of memory for the page's data", in);
        goto free_all;
    } else if (packed) {
        status = ss_cli_fail(cmd, "%s: the page's data would exceed %zu MiB; use fewer --levels", in,
                             VIEW_MAX_BLOB >> 20);
        goto free_all;
    }
    const char *base = strrchr(in, '/');
    if (no_a3 && (sc.normals == SS_APPROACH_A3 || against == SS_APPROACH_A3)) {
        status = ss_cli_fail(cmd, "%s: A3 was asked for but cannot be computed at level %d", in, res.levels);
        goto free_all;
    }
    view_state st = { ss_shade_cli_normals_name(sc.normals), ss_shade_cli_normals_name(against),
                      ss_render_mode_name(mode), no_a3, p, &rc.ro, rc.wire };
    if (gzip_blob(&d.b, &gz)) {
        status = ss_cli_fail(cmd, "%s: compressing the page's %zu bytes of mesh data failed (out of memory)", in,
                             d.b.len);
        goto free_all;
    }
    if ((status = write_page(cmd, out, &d, &gz, &res, base ? base + 1 : in, &st)) != SS_EXIT_OK) goto free_all;
    printf("%s: %u vertices, %u faces at level %d (%s), %zu bytes of mesh data (%zu gzip-compressed)\n", out,
           res.num_vertices, res.num_faces, res.levels, ss_scheme_name(res.scheme), d.b.len, gz.len);
free_all:
    free(d.b.p);
    ss_cli_level_sharp_free(&ls);
    free(gz.p);
    ss_topology_free(&top);
    ss_shade_result_free(&res);
    ss_mesh_free(&mesh);
done:
    ss_shade_cli_free(&sc);
    return status;
}
