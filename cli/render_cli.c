/* Picture options and scenes from shading results (see render_cli.h). */
#include "render_cli.h"
#include "level_sharp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char ss_render_cli_help[] =
    "  --wire control|refined       draw the control net or the level-L edges\n"
    "  --sharp-color R,G,B|none     sharp edges of the wire (control: the tagged ones; refined:\n"
    "                               those still sharp at level L), sRGB 0..1 (default\n"
    "                               0.9,0.35,0; none: as the other edges)\n"
    "  --view AZ,EL                 azimuth, elevation in degrees (default 30,20)\n"
    "  --view AZ,EL|NAME            azimuth, elevation in degrees (default 30,20), or front, back,\n"
    "                               left, right, top, bottom\n"
    "  --up x|y|z|-x|-y|-z          world axis shown upwards (default y; Blender data: z)\n"
    "  --target X,Y,Z[,R]           frame the sphere of radius R (default: the model's) around a point\n"
    "  --focus-vertex N             frame control vertex N's limit point and its ring of faces,\n"
    "                               seen along its normal unless --view is given\n"
    "  --zoom Z                     magnification (default 1)\n"
    "  --size WxH                   image size in pixels (default 1024x1024)\n"
    "  --samples N                  samples per pixel: 1, 4, 9, ... 64 (default 4)\n"
    "  --stripes N                  isophote / reflection bands, 1..1000 (default: reflection 16,\n"
    "                               isophotes about 12 bands over the visible range of n.l)\n"
    "  --shininess S                highlight exponent of the shaded mode, 1..10000 (default 48)\n"
    "  --stripe-dir X,Y,Z           reflection lines' direction, camera coordinates (default 0,1,0)\n"
    "  --light-dir X,Y,Z            isophote light, camera coordinates (default 0.3,0.45,1)\n"
    "  --color R,G,B                material colour, sRGB 0..1 (default 0.78,0.78,0.76)\n"
    "  --range LO,HI                colour-map range of weights / angle images\n"
    "  --no-colorbar                no colour bar on weights / angle images\n"
    "  --ortho                      orthographic camera (default perspective)\n"
    "  --fov DEG                    perspective field of view, degrees (default 30)\n"
    "  --threads N                  threads, 1..64 (default: 1 for shading, all processors for drawing)\n";

const char *ss_render_cli_shade_help(void)
{
    /* ss_shade_cli_help without its --threads line (picture options have one) */
    static char buf[8192];
    if (!buf[0]) {
        size_t o = 0;
        for (const char *l = ss_shade_cli_help; *l;) {
            const char *e = strchr(l, '\n');
            size_t n = e ? (size_t)(e - l) + 1 : strlen(l);
            if (strncmp(l, "  --threads ", 12) && o + n < sizeof buf) {
                memcpy(buf + o, l, n);
                o += n;
            }
            l += n;
        }
        buf[o] = 0;
    }
    return buf;
}

void ss_render_cli_init(ss_render_cli *c)
{
    memset(c, 0, sizeof *c);
    c->focus_vertex = -1;
}

int ss_render_cli_frame(ss_render_cli *c, const char *cmd, const ss_mesh *control, const ss_shade_result *r)
{
    if (c->focus_vertex < 0) return SS_EXIT_OK;
    uint32_t v = (uint32_t)c->focus_vertex;
    if (v >= control->num_vertices || v >= r->num_vertices)
        return ss_cli_fail(cmd, "--focus-vertex %u: the control mesh has %u vertices (0 .. %u)", v,
                           control->num_vertices, control->num_vertices ? control->num_vertices - 1 : 0);
    /* Vertex v of the control mesh is vertex v of level L: its limit point
     * is the centre; the radius reaches the farthest limit point of the
     * control vertices of the faces around it (its ring). */
    const double *p = r->positions + 3 * (size_t)v;
    double r2 = 0;
    for (uint32_t f = 0; f < control->num_faces; f++) {
        uint32_t b = control->face_start[f], e = control->face_start[f + 1], k;
        for (k = b; k < e && control->face_verts[k] != v; k++) {}
        if (k == e) continue;
        for (k = b; k < e; k++) {
            const double *q = r->positions + 3 * (size_t)control->face_verts[k];
            double d2 = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]);
            if (d2 > r2) r2 = d2;
        }
    }
    if (!(r2 > 0))
        return ss_cli_fail(cmd, "--focus-vertex %u: the vertex is in no face with other vertices", v);
    c->ro.target_given = 1;
    memcpy(c->ro.target, p, sizeof c->ro.target);
    c->ro.target_radius = sqrt(r2);
    /* Without --view, look at the point head-on: along its normal (any field
     * computed; they agree at a vertex up to the blend), in the up frame. */
    const double *nf = r->limit_normals ? r->limit_normals : r->subdiv_normals;
    for (int a = 0; !nf && a < SS_NUM_APPROACHES; a++) nf = r->blended[a];
    if (!c->ro.view_given && nf) {
        const double *n = nf + 3 * (size_t)v;
        double m[3][3], q[3];
        ss_up_frame(c->ro.up_axis, m);
        for (int k = 0; k < 3; k++) q[k] = m[k][0] * n[0] + m[k][1] * n[1] + m[k][2] * n[2];
        double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        if (len > 0) {
            double el = asin(fmax(-1, fmin(1, q[1] / len))) * 180 / 3.14159265358979323846;
            double az = atan2(q[0], q[2]) * 180 / 3.14159265358979323846;
            c->ro.view_given = 1;
            c->ro.view_az_deg = fabs(el) > 89.999 ? 0 : az;
            c->ro.view_el_deg = el;
        }
    }
    return SS_EXIT_OK;
}

/* "a,b,c" with exactly n finite numbers in [lo, hi]; 0 on success. */
static int parse_list(const char *s, int n, double lo, double hi, double *out)
{
    char buf[256];
    if (strlen(s) >= sizeof buf) return -1;
    memcpy(buf, s, strlen(s) + 1);
    char *p = buf;
    for (int i = 0; i < n; i++) {
        char *comma = strchr(p, ',');
        if ((comma != NULL) != (i < n - 1)) return -1;
        if (comma) *comma = 0;
        if (ss_cli_parse_double(p, lo, hi, &out[i])) return -1;
        p = comma + 1;
    }
    return 0;
}

int ss_render_cli_parse(ss_render_cli *c, const char *cmd, int argc, char **argv, int *i)
{
    const char *a = argv[*i], *v;
    ss_render_options *o = &c->ro;
    double t[3];
    long n;
#define VALUE() do { if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1; } while (0)
    if (!strcmp(a, "--threads")) {
        if (*i + 1 < argc && !ss_cli_parse_int(argv[*i + 1], 1, 64, &n)) c->threads = n;
        return 0; /* the shading parser consumes it and reports bad values */
    }
    if (!strcmp(a, "--weights-level")) { c->weights_level_given = 1; return 0; }
    if (!strcmp(a, "--wire")) {
        VALUE();
        if (!strcmp(v, "control")) c->wire = SS_WIRE_CONTROL;
        else if (!strcmp(v, "refined")) c->wire = SS_WIRE_REFINED;
        else { ss_cli_fail(cmd, "--wire must be control or refined (got '%s')", v); return -1; }
    } else if (!strcmp(a, "--sharp-color")) {
        VALUE();
        if (!strcmp(v, "none")) {
            static const double wire_default[3] = { 0.08, 0.08, 0.10 }; /* ss_render's wire colour */
            memcpy(o->wire_sharp_color, wire_default, sizeof wire_default);
        } else if (parse_list(v, 3, 0, 1, t)) {
            ss_cli_fail(cmd, "--sharp-color must be R,G,B with each in 0..1, or none (got '%s')", v);
            return -1;
        } else {
            for (int k = 0; k < 3; k++) o->wire_sharp_color[k] = t[k] > 0 ? t[k] : 1e-4; /* 0,0,0: default */
        }
    } else if (!strcmp(a, "--view")) {
        VALUE();
        if (ss_view_named(v, &t[0], &t[1], NULL) != SS_OK &&
            (parse_list(v, 2, -1e6, 1e6, t) || t[1] < -90 || t[1] > 90)) {
            ss_cli_fail(cmd, "--view must be AZ,EL in degrees with EL in -90..90, or front, back, "
                        "left, right, top or bottom (got '%s')", v);
            return -1;
        }
        o->view_given = 1;
        o->view_az_deg = t[0];
        o->view_el_deg = t[1];
    } else if (!strcmp(a, "--up")) {
        VALUE();
        if (ss_up_axis_parse(v, &o->up_axis, NULL) != SS_OK) {
            ss_cli_fail(cmd, "--up must be x, y, z, -x, -y or -z (got '%s')", v);
            return -1;
        }
    } else if (!strcmp(a, "--target")) {
        VALUE();
        double q[4] = { 0, 0, 0, 0 };
        if ((parse_list(v, 3, -1e300, 1e300, q) && (parse_list(v, 4, -1e300, 1e300, q) || !(q[3] > 0)))) {
            ss_cli_fail(cmd, "--target must be X,Y,Z or X,Y,Z,R with R above 0 (got '%s')", v);
            return -1;
        }
        o->target_given = 1;
        memcpy(o->target, q, sizeof o->target);
        o->target_radius = q[3];
        c->focus_vertex = -1;
    } else if (!strcmp(a, "--focus-vertex")) {
        VALUE();
        if (ss_cli_parse_int(v, 0, UINT32_MAX - 1, &n)) {
            ss_cli_fail(cmd, "--focus-vertex must be a vertex index 0, 1, 2, ... (got '%s')", v);
            return -1;
        }
        c->focus_vertex = n;
        o->target_given = 0;
    } else if (!strcmp(a, "--shininess")) {
        VALUE();
        if (ss_cli_parse_double(v, 1, 10000, &o->shininess)) {
            ss_cli_fail(cmd, "--shininess must be a number 1..10000 (got '%s')", v);
            return -1;
        }
    } else if (!strcmp(a, "--zoom")) {
        VALUE();
        if (ss_cli_parse_double(v, 1e-6, 1e6, &o->zoom)) {
            ss_cli_fail(cmd, "--zoom must be a number in (0, 1e6] (got '%s')", v);
            return -1;
        }
    } else if (!strcmp(a, "--size")) {
        VALUE();
        char buf[64], *x;
        long w, h;
        snprintf(buf, sizeof buf, "%s", v);
        x = strchr(buf, 'x');
        if (x) *x = 0;
        if (!x || ss_cli_parse_int(buf, 1, SS_IMAGE_MAX_SIZE, &w) ||
            ss_cli_parse_int(x + 1, 1, SS_IMAGE_MAX_SIZE, &h)) {
            ss_cli_fail(cmd, "--size must be WxH with each side 1..%u pixels (got '%s')",
                        SS_IMAGE_MAX_SIZE, v);
            return -1;
        }
        o->width = (uint32_t)w;
        o->height = (uint32_t)h;
    } else if (!strcmp(a, "--samples")) {
        VALUE();
        if (ss_cli_parse_int(v, 1, SS_RENDER_MAX_SAMPLES, &n)) {
            ss_cli_fail(cmd, "--samples must be a square number 1, 4, 9, ... %u (got '%s')",
                        SS_RENDER_MAX_SAMPLES, v);
            return -1;
        }
        o->samples = (uint32_t)n; /* squareness is checked by ss_render */
    } else if (!strcmp(a, "--stripes")) {
        VALUE();
        if (ss_cli_parse_int(v, 1, SS_RENDER_MAX_STRIPES, &n)) {
            ss_cli_fail(cmd, "--stripes must be a whole number 1..%u (got '%s')", SS_RENDER_MAX_STRIPES, v);
            return -1;
        }
        o->stripes = (uint32_t)n;
    } else if (!strcmp(a, "--stripe-dir") || !strcmp(a, "--light-dir")) {
        VALUE();
        if (parse_list(v, 3, -1e6, 1e6, t) || (t[0] == 0 && t[1] == 0 && t[2] == 0)) {
            ss_cli_fail(cmd, "%s must be X,Y,Z, not all zero (got '%s')", a, v);
            return -1;
        }
        memcpy(!strcmp(a, "--stripe-dir") ? o->stripe_dir : o->light_dir, t, sizeof t);
    } else if (!strcmp(a, "--color")) {
        VALUE();
        if (parse_list(v, 3, 0, 1, t)) {
            ss_cli_fail(cmd, "--color must be R,G,B with each in 0..1 (got '%s')", v);
            return -1;
        }
        for (int k = 0; k < 3; k++) o->color[k] = t[k] > 0 ? t[k] : 1e-4; /* 0,0,0 means default */
    } else if (!strcmp(a, "--range")) {
        VALUE();
        if (parse_list(v, 2, -1e12, 1e12, t) || !(t[0] < t[1])) {
            ss_cli_fail(cmd, "--range must be LO,HI with LO < HI (got '%s')", v);
            return -1;
        }
        o->scalar_min = t[0];
        o->scalar_max = t[1];
    } else if (!strcmp(a, "--fov")) {
        VALUE();
        if (ss_cli_parse_double(v, 0.2, 169, &o->fov_deg)) {
            ss_cli_fail(cmd, "--fov must be 0.2..169 degrees (got '%s')", v);
            return -1;
        }
    } else if (!strcmp(a, "--no-colorbar")) {
        o->no_colorbar = 1;
    } else if (!strcmp(a, "--ortho")) {
        o->ortho = 1;
    } else {
        return 0;
    }
#undef VALUE
    return 1;
}

void ss_render_cli_apply(ss_render_cli *c, ss_shade_cli *sc)
{
    if (c->threads > 0) {
        sc->opts.threads = (int)c->threads;
        c->ro.threads = (uint32_t)c->threads;
    }
}

int ss_cli_field_parse(const char *name)
{
    static const char *const names[] = { "nL", "nS", "A1", "A2", "A3", "A4" };
    for (int i = 0; i < 6; i++)
        if (!strcmp(name, names[i])) return i - 2;
    return -100;
}

unsigned ss_cli_field_bit(int field)
{
    if (field == SS_SHADE_CLI_NL) return SS_FIELD_NL;
    if (field == SS_SHADE_CLI_NS) return SS_FIELD_NS;
    return SS_FIELD_APPROACH(field);
}

int ss_cli_against_option(const char *cmd, int argc, char **argv, int *i, int *against)
{
    const char *v = ss_cli_value(cmd, argc, argv, i);
    if (!v) return SS_EXIT_USAGE;
    if ((*against = ss_cli_field_parse(v)) < -2)
        return ss_cli_fail(cmd, "--against must be nL, nS, A1, A2, A3 or A4 (got '%s')", v);
    return SS_EXIT_OK;
}

const double *ss_cli_field_normals(const ss_shade_result *r, int field)
{
    if (field == SS_SHADE_CLI_NL) return r->limit_normals;
    if (field == SS_SHADE_CLI_NS) return r->subdiv_normals;
    if (field >= 0 && field < SS_NUM_APPROACHES) return r->blended[field];
    return NULL;
}

const char *ss_cli_field_label(int field)
{
    static const char *const labels[] = { "n_L", "n_S", "A_1", "A_2", "A_3", "A_4" };
    return field >= -2 && field < SS_NUM_APPROACHES ? labels[field + 2] : "?";
}

void ss_cli_escape_markup(const char *s, char *buf, size_t n)
{
    size_t o = 0;
    for (; *s && o + 2 < n; s++) {
        if (*s == '_' || *s == '^' || *s == '\\') buf[o++] = '\\';
        buf[o++] = *s;
    }
    buf[o] = 0;
}

ss_result ss_scene_build_fields(ss_scene_build *b, const ss_shade_result *r, int field, int field2,
                                ss_error *err)
{
    ss_scene *s = &b->scene;
    /* Where sharp edges split vertices, every field holds one entry per sector. */
    uint32_t n = r->num_vertices;
    if (r->corner_sector) {
        n = r->num_sectors;
        s->num_normals = r->num_sectors;
        s->corner_normals = r->corner_sector;
    } else {
        s->num_normals = 0;
        s->corner_normals = NULL;
    }
    s->normals = ss_cli_field_normals(r, field);
    if (!s->normals)
        return ss_error_set(err, SS_ERR_ARG, "field %s was not computed", ss_cli_field_label(field));
    s->normals2 = NULL;
    if (field2 >= -2) {
        s->normals2 = ss_cli_field_normals(r, field2);
        if (!s->normals2)
            return ss_error_set(err, SS_ERR_ARG, "field %s was not computed", ss_cli_field_label(field2));
    }
    if (field >= 0) {
        s->scalars = r->weight[field];
    } else {
        if (!b->scalars || b->num_scalars < n) {
            free(b->scalars);
            b->num_scalars = 0;
            b->scalars = malloc(sizeof *b->scalars * (n ? n : 1));
            if (!b->scalars) return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
            b->num_scalars = n;
        }
        /* n_L is n_B with b^p = 0 everywhere, n_S with b^p = 1. */
        for (uint32_t v = 0; v < n; v++) b->scalars[v] = field == SS_SHADE_CLI_NS;
        s->scalars = b->scalars;
    }
    return SS_OK;
}

/* Is edge e of the control mesh tagged sharp (boundary edges aside)? */
static int edge_tagged(const ss_topology *t, const ss_mesh *m, uint32_t e)
{
    return t->edge_faces[2 * (size_t)e] != SS_NONE && t->edge_faces[2 * (size_t)e + 1] != SS_NONE &&
           ss_edge_sharpness(t, m, e) > 0;
}

/* Flag the wire overlay's sharp edges (b->wire_top is the control topology). */
static ss_result mark_sharp_wire(ss_scene_build *b, const ss_mesh *control, ss_error *err)
{
    const ss_topology *t = &b->wire_top;
    uint32_t any = 0;
    for (uint32_t e = 0; e < t->num_edges && !any; e++) any = edge_tagged(t, control, e);
    if (!any) return SS_OK; /* no flags: the picture is the plain net */
    b->wire_sharp = malloc(t->num_edges ? t->num_edges : 1);
    if (!b->wire_sharp) return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
    for (uint32_t e = 0; e < t->num_edges; e++) b->wire_sharp[e] = (uint8_t)edge_tagged(t, control, e);
    b->scene.wire_sharp = b->wire_sharp;
    return SS_OK;
}

static int cmp_key(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

static uint64_t edge_key(uint32_t a, uint32_t b)
{
    return a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
}

/* Flag the level-L wire edges (b->wire_top of r's faces) that are still
 * sharp at level L; none flagged without tags, so such pictures keep their bytes. */
static ss_result mark_level_sharp_wire(ss_scene_build *b, const ss_mesh *control, const ss_shade_result *r,
                                       ss_error *err)
{
    ss_cli_level_sharp ls;
    ss_result res = ss_cli_level_sharp_edges(&ls, control, r, 1, err);
    if (res != SS_OK || !ls.n) {
        ss_cli_level_sharp_free(&ls);
        return res;
    }
    const ss_topology *t = &b->wire_top;
    uint64_t *key = malloc((size_t)ls.n * sizeof *key);
    b->wire_sharp = malloc(t->num_edges ? t->num_edges : 1);
    if (!key || !b->wire_sharp) {
        free(key);
        ss_cli_level_sharp_free(&ls);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for %u sharp edges", ls.n);
    }
    for (uint32_t i = 0; i < ls.n; i++) key[i] = edge_key(ls.pairs[2 * i], ls.pairs[2 * i + 1]);
    qsort(key, ls.n, sizeof *key, cmp_key);
    for (uint32_t e = 0; e < t->num_edges; e++) {
        uint64_t k = edge_key(t->edge_verts[2 * e], t->edge_verts[2 * e + 1]);
        b->wire_sharp[e] = bsearch(&k, key, ls.n, sizeof *key, cmp_key) != NULL;
    }
    b->scene.wire_sharp = b->wire_sharp;
    free(key);
    ss_cli_level_sharp_free(&ls);
    return SS_OK;
}

/* The level-0 rule of v when tags make it (a sharp vertex or a tagged sharp
 * edge at v); SS_RULE_SMOOTH for the rest, boundary-only creases included. */
static ss_vertex_rule tagged_rule(const ss_topology *t, const ss_mesh *m, const ss_shade_result *r, uint32_t v)
{
    int tagged = m->vertex_sharpness && m->vertex_sharpness[v] > 0;
    for (uint32_t i = t->vert_start[v]; i < t->vert_start[v + 1] && !tagged; i++)
        tagged = edge_tagged(t, m, t->vert_edges[i]);
    return tagged ? ss_vertex_rule_at(t, m, r->boundary, v) : SS_RULE_SMOOTH;
}

ss_result ss_scene_build_make(ss_scene_build *b, const ss_mesh *control, const ss_shade_result *r,
                              int field, int field2, int wire, int marks, ss_error *err)
{
    ss_scene *s = &b->scene;
    memset(s, 0, sizeof *s);
    s->num_vertices = r->num_vertices;
    s->positions = r->positions;
    s->num_faces = r->num_faces;
    s->face_start = r->face_start;
    s->face_verts = r->face_verts;
    ss_result res = ss_scene_build_fields(b, r, field, field2, err);
    if (res != SS_OK) return res;
    if (wire == SS_WIRE_CONTROL) {
        if ((res = ss_topology_build(&b->wire_top, control, err)) != SS_OK) return res;
        s->num_wire_edges = b->wire_top.num_edges;
        s->wire_edges = b->wire_top.edge_verts;
        s->num_wire_vertices = control->num_vertices;
        s->wire_vertices = control->positions;
        if ((res = mark_sharp_wire(b, control, err)) != SS_OK) return res;
    } else if (wire == SS_WIRE_REFINED) {
        /* A view of the level-L faces as a mesh, for its edge list. */
        ss_mesh view;
        memset(&view, 0, sizeof view);
        view.num_vertices = r->num_vertices;
        view.num_faces = r->num_faces;
        view.positions = r->positions;
        view.face_start = r->face_start;
        view.face_verts = r->face_verts;
        if ((res = ss_topology_build(&b->wire_top, &view, err)) != SS_OK) return res;
        s->num_wire_edges = b->wire_top.num_edges;
        s->wire_edges = b->wire_top.edge_verts;
        if ((res = mark_level_sharp_wire(b, control, r, err)) != SS_OK) return res;
    }
    if (marks) {
        if ((res = ss_topology_build(&b->ev_top, control, err)) != SS_OK) return res;
        ss_topology_mark_extraordinary(&b->ev_top, r->scheme);
        uint32_t n = 0;
        for (uint32_t v = 0; v < b->ev_top.num_vertices; v++)
            n += (b->ev_top.vert_flags[v] & SS_VFLAG_EXTRAORDINARY) || tagged_rule(&b->ev_top, control, r, v);
        b->mark_points = malloc(sizeof *b->mark_points * 3 * (n ? n : 1));
        b->mark_labels = calloc(n ? n : 1, sizeof *b->mark_labels);
        if (!b->mark_points || !b->mark_labels) return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
        static const char *const rule_names[] = { "", "dart", "crease", "corner" };
        for (uint32_t v = 0; v < b->ev_top.num_vertices; v++) {
            int ev = (b->ev_top.vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0;
            ss_vertex_rule rule = tagged_rule(&b->ev_top, control, r, v);
            if ((!ev && !rule) || v >= r->num_vertices) continue;
            uint32_t k = b->num_marks;
            memcpy(b->mark_points + 3 * (size_t)k, r->positions + 3 * (size_t)v, 3 * sizeof(double));
            b->mark_labels[k] = malloc(24);
            if (!b->mark_labels[k]) return ss_error_set(err, SS_ERR_NOMEM, "out of memory");
            if (ev && rule) snprintf(b->mark_labels[k], 24, "%u, %s", ss_valence(&b->ev_top, v), rule_names[rule]);
            else if (ev) snprintf(b->mark_labels[k], 24, "%u", ss_valence(&b->ev_top, v));
            else snprintf(b->mark_labels[k], 24, "%s", rule_names[rule]);
            b->num_marks++;
        }
        s->num_marks = b->num_marks;
        s->mark_points = b->mark_points;
        s->mark_labels = (const char *const *)b->mark_labels;
    }
    return SS_OK;
}

void ss_scene_build_free(ss_scene_build *b)
{
    free(b->scalars);
    free(b->wire_sharp);
    ss_topology_free(&b->wire_top);
    ss_topology_free(&b->ev_top);
    for (uint32_t i = 0; i < b->num_marks; i++) free(b->mark_labels[i]);
    free(b->mark_labels);
    free(b->mark_points);
    memset(b, 0, sizeof *b);
}

double ss_cli_angle_range(const double *n1, const double *n2, uint32_t nv)
{
    double m = 0;
    for (uint32_t v = 0; v < nv; v++) {
        const double *a = n1 + 3 * (size_t)v, *b = n2 + 3 * (size_t)v;
        double c[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
        double ang = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                           a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * (180 / 3.14159265358979323846);
        if (ang > m) m = ang;
    }
    if (m < 1e-9) return 1;
    double p = pow(10, floor(log10(m)));
    static const double steps[4] = { 1, 2, 5, 10 };
    for (int i = 0; i < 4; i++)
        if (steps[i] * p >= m * (1 - 1e-9)) return steps[i] * p;
    return 10 * p;
}
