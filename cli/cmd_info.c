/* subshade info: read and validate a mesh, then report its counts,
 * histograms, extraordinary vertices, boundary loops, components, Euler
 * characteristic and genus, and every warning - as text or JSON. */
#include "budget.h"
#include "cli.h"
#include "weld_cli.h"
#include "info_sharp.h"
#include "subshade/io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const usage_text =
    "usage: subshade info MESH [--json] [--fix-orientation] [--sharpen-angle DEG] [--ignore-sharpness]\n"
    "                          [--max-memory SIZE]\n"
    "  --json             print one JSON object instead of text\n"
    "  --fix-orientation  flip faces so orientation agrees instead of failing, and turn closed\n"
    "                     components outward\n"
    "  --sharpen-angle DEG, --ignore-sharpness, --weld [TOL]  as for subdivide, before the report\n"
    "  --max-memory SIZE  read at most SIZE bytes (K, M, G suffixes; default the memory budget)\n"
    "Sharp features: tagged edges and corners with a histogram of their sharpness, and the\n"
    "vertices they touch by OpenSubdiv's rule (dart: one sharp edge, crease: two, corner:\n"
    "more, or a sharp vertex; boundary edges count as sharp).\n";

/* Lists (extraordinary vertices, components) are cut after this many. */
#define MAX_LISTED 20

typedef struct component {
    uint64_t vertices, edges, faces, loops;
    double   volume6;   /* six times the signed enclosed volume (meaningful when closed) */
} component;

typedef struct info {
    const ss_mesh *m;
    const ss_topology *t;
    uint64_t *face_hist;      /* SS_MAX_FACE_SIZE + 1 */
    uint64_t *val_int, *val_bnd; /* SS_MAX_VALENCE + 1 */
    uint32_t max_face, max_val;
    uint32_t unused;          /* vertices no face uses */
    uint32_t *loop_len; size_t nloops;
    uint32_t *loop_comp;      /* component of each loop */
    uint32_t *vcomp;          /* vertex -> component (SS_NONE unused) */
    component *comps; size_t ncomps;
    uint32_t *extra[2]; size_t nextra[2]; /* catmark, loop: first MAX_LISTED and the count */
    ss_info_sharp sharp;
} info;

static uint32_t uf_find(uint32_t *p, uint32_t x)
{
    while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
    return x;
}

static int histograms(info *in)
{
    const ss_topology *t = in->t;
    in->face_hist = calloc(SS_MAX_FACE_SIZE + 1, sizeof *in->face_hist);
    in->val_int = calloc(SS_MAX_VALENCE + 1, sizeof *in->val_int);
    in->val_bnd = calloc(SS_MAX_VALENCE + 1, sizeof *in->val_bnd);
    if (!in->face_hist || !in->val_int || !in->val_bnd) return -1;
    for (uint32_t f = 0; f < t->num_faces; f++) {
        uint32_t k = t->face_start[f + 1] - t->face_start[f];
        in->face_hist[k]++;
        if (k > in->max_face) in->max_face = k;
    }
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        if (t->vert_flags[v] & SS_VFLAG_UNUSED) { in->unused++; continue; }
        uint32_t k = ss_valence(t, v);
        if (k > SS_MAX_VALENCE) k = SS_MAX_VALENCE;
        (t->vert_flags[v] & SS_VFLAG_BOUNDARY ? in->val_bnd : in->val_int)[k]++;
        if (k > in->max_val) in->max_val = k;
    }
    return 0;
}

static int extraordinary(info *in, ss_topology *t)
{
    for (int s = 0; s < 2; s++) {
        ss_topology_mark_extraordinary(t, s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK);
        if (!(in->extra[s] = malloc(MAX_LISTED * sizeof *in->extra[s]))) return -1;
        for (uint32_t v = 0; v < t->num_vertices; v++)
            if ((t->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) && !(t->vert_flags[v] & SS_VFLAG_UNUSED)) {
                if (in->nextra[s] < MAX_LISTED) in->extra[s][in->nextra[s]] = v;
                in->nextra[s]++;
            }
    }
    return 0;
}

static int is_boundary_edge(const ss_topology *t, uint32_t e)
{
    return t->edge_faces[2 * e] == SS_NONE || t->edge_faces[2 * e + 1] == SS_NONE;
}

/* Boundary loops: at a (manifold) boundary vertex the two boundary edges
 * are its ring edges 0 and k-1; walk from edge to edge until back. */
static int boundary_loops(info *in)
{
    const ss_topology *t = in->t;
    uint8_t *seen = calloc(t->num_edges ? t->num_edges : 1, 1);
    if (!seen) return -1;
    size_t cap = 0;
    for (uint32_t e0 = 0; e0 < t->num_edges; e0++) {
        if (seen[e0] || !is_boundary_edge(t, e0)) continue;
        uint32_t e = e0, v = t->edge_verts[2 * e0], len = 0;
        while (!seen[e]) {
            seen[e] = 1;
            len++;
            v = ss_edge_other(t, e, v);
            uint32_t first = t->vert_edges[t->vert_start[v]], last = t->vert_edges[t->vert_start[v + 1] - 1];
            e = first == e ? last : first;
        }
        if (in->nloops == cap) {
            cap = cap ? 2 * cap : 16;
            uint32_t *a = realloc(in->loop_len, cap * sizeof *a), *b = realloc(in->loop_comp, cap * sizeof *b);
            if (a) in->loop_len = a;
            if (b) in->loop_comp = b;
            if (!a || !b) { free(seen); return -1; }
        }
        in->loop_len[in->nloops] = len;
        in->loop_comp[in->nloops++] = t->edge_verts[2 * e0]; /* a vertex for now; mapped below */
    }
    free(seen);
    return 0;
}

/* Connected components by union-find over the edges; unused vertices
 * belong to none. */
static int components(info *in)
{
    const ss_topology *t = in->t;
    uint32_t nv = t->num_vertices;
    in->vcomp = malloc((nv ? nv : 1) * sizeof *in->vcomp);
    if (!in->vcomp) return -1;
    for (uint32_t v = 0; v < nv; v++) in->vcomp[v] = v;
    for (uint32_t e = 0; e < t->num_edges; e++) {
        uint32_t a = uf_find(in->vcomp, t->edge_verts[2 * e]), b = uf_find(in->vcomp, t->edge_verts[2 * e + 1]);
        if (a != b) in->vcomp[a > b ? a : b] = a < b ? a : b;
    }
    /* Number the roots in vertex order (roots are the smallest vertex). */
    uint32_t *id = malloc((nv ? nv : 1) * sizeof *id);
    if (!id) return -1;
    for (uint32_t v = 0; v < nv; v++) {
        if (t->vert_flags[v] & SS_VFLAG_UNUSED) { id[v] = SS_NONE; continue; }
        uint32_t r = uf_find(in->vcomp, v);
        id[v] = r == v ? (uint32_t)in->ncomps++ : id[r];
    }
    for (uint32_t v = 0; v < nv; v++) in->vcomp[v] = id[v];
    free(id);
    in->comps = calloc(in->ncomps ? in->ncomps : 1, sizeof *in->comps);
    if (!in->comps) return -1;
    for (uint32_t v = 0; v < nv; v++)
        if (in->vcomp[v] != SS_NONE) in->comps[in->vcomp[v]].vertices++;
    for (uint32_t e = 0; e < t->num_edges; e++) in->comps[in->vcomp[t->edge_verts[2 * e]]].edges++;
    const double *P = in->m->positions;
    for (uint32_t f = 0; f < t->num_faces; f++) {
        uint32_t b = t->face_start[f], k = t->face_start[f + 1] - b;
        component *c = &in->comps[in->vcomp[t->face_verts[b]]];
        c->faces++;
        /* divergence theorem, each polygon fanned from its first corner */
        const double *p0 = P + 3 * (size_t)t->face_verts[b];
        for (uint32_t j = 1; j + 1 < k; j++) {
            const double *p = P + 3 * (size_t)t->face_verts[b + j], *q = P + 3 * (size_t)t->face_verts[b + j + 1];
            c->volume6 += p0[0] * (p[1] * q[2] - p[2] * q[1]) - p0[1] * (p[0] * q[2] - p[2] * q[0]) +
                          p0[2] * (p[0] * q[1] - p[1] * q[0]);
        }
    }
    for (size_t l = 0; l < in->nloops; l++) {
        in->loop_comp[l] = in->vcomp[in->loop_comp[l]];
        in->comps[in->loop_comp[l]].loops++;
    }
    return 0;
}

static long long chi_of(const component *c)
{
    return (long long)c->vertices - (long long)c->edges + (long long)c->faces;
}

/* chi = 2 - 2g - b for an orientable surface with b boundary loops. */
static long long genus_of(const component *c)
{
    return (2 - chi_of(c) - (long long)c->loops) / 2;
}

/* Sum over the components: unused vertices are not part of the surface. */
static long long total_chi(const info *in)
{
    long long chi = 0;
    for (size_t c = 0; c < in->ncomps; c++) chi += chi_of(&in->comps[c]);
    return chi;
}

static void print_hist(FILE *f, const uint64_t *h, uint32_t max, int json)
{
    int first = 1;
    for (uint32_t k = 0; k <= max; k++) {
        if (!h[k]) continue;
        if (json) fprintf(f, "%s\"%u\": %llu", first ? "" : ", ", k, (unsigned long long)h[k]);
        else fprintf(f, "%s%u:%llu", first ? "" : " ", k, (unsigned long long)h[k]);
        first = 0;
    }
    if (first && !json) fprintf(f, "-");
}

static void print_text(FILE *f, const info *in, const char *path, const ss_warnings *w)
{
    const ss_topology *t = in->t;
    long long chi = total_chi(in);
    fputs("mesh: ", f);
    ss_cli_text_string(f, path);
    fputc('\n', f);
    fprintf(f, "vertices %u, faces %u, edges %u, corners %u", t->num_vertices, t->num_faces, t->num_edges,
            t->face_start[t->num_faces]);
    if (in->unused) fprintf(f, " (%u vertices unused)", in->unused);
    fputc('\n', f);
    if (in->m->corner_uvs) fprintf(f, "texture coordinates: %u values, per corner\n", in->m->num_uvs);
    fprintf(f, "face sizes (size:count): ");
    print_hist(f, in->face_hist, in->max_face, 0);
    fprintf(f, "\nvalence, interior (valence:count): ");
    print_hist(f, in->val_int, in->max_val, 0);
    fprintf(f, "\nvalence, boundary (valence:count): ");
    print_hist(f, in->val_bnd, in->max_val, 0);
    fputc('\n', f);
    for (int s = 0; s < 2; s++) {
        fprintf(f, "extraordinary vertices (%s): %zu", s ? "loop" : "catmark", in->nextra[s]);
        for (size_t i = 0; i < in->nextra[s] && i < MAX_LISTED; i++) fprintf(f, "%s%u", i ? " " : ": ", in->extra[s][i]);
        if (in->nextra[s] > MAX_LISTED) fprintf(f, " ...");
        fputc('\n', f);
    }
    fprintf(f, "boundary loops: %zu", in->nloops);
    for (size_t l = 0; l < in->nloops && l < MAX_LISTED; l++) fprintf(f, "%s%u", l ? " " : " (edges: ", in->loop_len[l]);
    fprintf(f, "%s\n", in->nloops > MAX_LISTED ? " ...)" : in->nloops ? ")" : "");
    fprintf(f, "components: %zu\n", in->ncomps);
    for (size_t c = 0; c < in->ncomps && c < MAX_LISTED; c++) {
        const component *k = &in->comps[c];
        fprintf(f, "  component %zu: V %llu E %llu F %llu, ", c, (unsigned long long)k->vertices,
                (unsigned long long)k->edges, (unsigned long long)k->faces);
        if (k->loops)
            fprintf(f, "%llu boundary loops, chi %lld, genus %lld (from chi = 2 - 2g - b)\n",
                    (unsigned long long)k->loops, chi_of(k), genus_of(k));
        else fprintf(f, "closed, chi %lld, genus %lld, faces wound %s\n", chi_of(k), genus_of(k),
                     k->volume6 < 0 ? "inward (negative volume)" : "outward");
    }
    if (in->ncomps > MAX_LISTED) fprintf(f, "  ... %zu more components\n", in->ncomps - MAX_LISTED);
    fprintf(f, "euler characteristic: %lld\n", chi);
    ss_info_sharp_text(f, &in->sharp, in->m);
    fprintf(f, "warnings: %zu\n", w->count + w->dropped);
    for (size_t i = 0; i < w->count; i++) {
        fputs("  ", f);
        ss_cli_text_string(f, w->lines[i]);
        fputc('\n', f);
    }
    if (w->dropped) fprintf(f, "  (%zu more)\n", w->dropped);
}

static void print_json(FILE *f, const info *in, const char *path, const ss_warnings *w)
{
    const ss_topology *t = in->t;
    long long chi = total_chi(in);
    fprintf(f, "{\"mesh\": ");
    ss_cli_json_string(f, path);
    fprintf(f, ", \"vertices\": %u, \"faces\": %u, \"edges\": %u, \"corners\": %u, \"unused_vertices\": %u",
            t->num_vertices, t->num_faces, t->num_edges, t->face_start[t->num_faces], in->unused);
    if (in->m->corner_uvs) fprintf(f, ", \"texture_coordinates\": %u", in->m->num_uvs); /* only when present */
    fprintf(f, ",\n \"face_sizes\": {");
    print_hist(f, in->face_hist, in->max_face, 1);
    fprintf(f, "},\n \"valence_interior\": {");
    print_hist(f, in->val_int, in->max_val, 1);
    fprintf(f, "},\n \"valence_boundary\": {");
    print_hist(f, in->val_bnd, in->max_val, 1);
    fprintf(f, "}");
    for (int s = 0; s < 2; s++) {
        fprintf(f, ",\n \"extraordinary_%s\": {\"count\": %zu, \"first\": [", s ? "loop" : "catmark", in->nextra[s]);
        for (size_t i = 0; i < in->nextra[s] && i < MAX_LISTED; i++) fprintf(f, "%s%u", i ? ", " : "", in->extra[s][i]);
        fprintf(f, "]}");
    }
    fprintf(f, ",\n \"boundary_loops\": [");
    for (size_t l = 0; l < in->nloops; l++) fprintf(f, "%s%u", l ? ", " : "", in->loop_len[l]);
    fprintf(f, "],\n \"components\": [");
    for (size_t c = 0; c < in->ncomps; c++) {
        const component *k = &in->comps[c];
        fprintf(f, "%s\n  {\"vertices\": %llu, \"edges\": %llu, \"faces\": %llu, \"boundary_loops\": %llu, "
                   "\"closed\": %s, \"euler\": %lld, \"genus\": %lld, \"volume\": %.17g}",
                c ? "," : "", (unsigned long long)k->vertices, (unsigned long long)k->edges,
                (unsigned long long)k->faces, (unsigned long long)k->loops, k->loops ? "false" : "true",
                chi_of(k), genus_of(k), k->volume6 / 6);
    }
    fprintf(f, "],\n \"euler\": %lld", chi);
    ss_info_sharp_json(f, &in->sharp, in->m);
    fprintf(f, ",\n \"warnings\": [");
    for (size_t i = 0; i < w->count; i++) {
        fprintf(f, "%s", i ? ", " : "");
        ss_cli_json_string(f, w->lines[i]);
    }
    fprintf(f, "], \"warnings_dropped\": %zu}\n", w->dropped);
}

static void info_free(info *in)
{
    free(in->face_hist);
    free(in->val_int);
    free(in->val_bnd);
    free(in->loop_len);
    free(in->loop_comp);
    free(in->vcomp);
    free(in->comps);
    free(in->extra[0]);
    free(in->extra[1]);
}

int ss_cmd_info(int argc, char **argv)
{
    const char *cmd = "info", *path = NULL;
    int json = 0;
    ss_validate_options vopts = { .split_nonmanifold = 1 };
    ss_cli_mesh_options mopts = { 0 };
    uint64_t max_memory = 0;
    for (int i = 1; i < argc; i++) {
        int sharp = ss_cli_sharpness_option(cmd, argc, argv, &i, &mopts);
        if (sharp < 0) return SS_EXIT_USAGE;
        if (sharp) continue;
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--fix-orientation")) vopts.fix_orientation = 1;
        else if (!strcmp(argv[i], "--max-memory")) {
            const char *v = ss_cli_value(cmd, argc, argv, &i);
            if (!v) return SS_EXIT_USAGE;
            if (ss_cli_parse_size(v, &max_memory))
                return ss_cli_fail(cmd, "--max-memory must be a size such as 512M or 4G (got '%s')", v);
        }
        else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { fputs(usage_text, stdout); return SS_EXIT_OK; }
        else if (argv[i][0] == '-' && argv[i][1]) return ss_cli_fail(cmd, "unknown option '%s'\n%s", argv[i], usage_text);
        else if (path) return ss_cli_fail(cmd, "more than one mesh given\n%s", usage_text);
        else path = argv[i];
    }
    if (!path) return ss_cli_fail(cmd, "no mesh given\n%s", usage_text);

    ss_mesh mesh = { 0 };
    ss_topology topo = { 0 };
    ss_warnings warn = { 0 };
    ss_error err = { 0 };
    info in;
    memset(&in, 0, sizeof in);
    int status = SS_EXIT_OK;
    ss_result r = ss_read_mesh_limited(path, ss_cli_budget(max_memory), &mesh, &warn, &err);
    if (!r && mopts.ignore_sharpness) ss_mesh_drop_sharpness(&mesh); /* the split adds its own */
    if (!r) r = ss_mesh_validate(&mesh, &vopts, &warn, &err);
    if (!r) r = ss_cli_weld(&mesh, &mopts, &vopts, &warn, &err);
    if (!r) r = ss_topology_build(&topo, &mesh, &err);
    if (!r && mopts.sharpen) r = ss_mesh_sharpen_angle(&mesh, &topo, mopts.sharpen_degrees, NULL, &err);
    if (r) {
        status = ss_cli_report(cmd, r, &err);
        ss_cli_print_warnings(&warn);
        goto done;
    }
    in.m = &mesh;
    in.t = &topo;
    ss_info_sharp_collect(&in.sharp, &topo, &mesh);
    if (histograms(&in) || extraordinary(&in, &topo) || boundary_loops(&in) || components(&in)) {
        status = ss_cli_report(cmd, SS_ERR_NOMEM, NULL);
        goto done;
    }
    for (size_t c = 0; c < in.ncomps; c++)
        if (!in.comps[c].loops && in.comps[c].volume6 < 0)
            ss_warn(&warn, "component %zu is closed and its faces are wound inward (negative enclosed volume), so "
                           "its normals point inside: --fix-orientation turns it outward", c);
    if (ss_cli_warn_split(&warn, &mesh, &topo)) {
        status = ss_cli_report(cmd, SS_ERR_NOMEM, NULL);
        goto done;
    }
    if (json) print_json(stdout, &in, path, &warn);
    else print_text(stdout, &in, path, &warn);
    if (fflush(stdout) != 0) status = ss_cli_fail(cmd, "cannot write the output");
done:
    info_free(&in);
    ss_topology_free(&topo);
    ss_mesh_free(&mesh);
    ss_warnings_free(&warn);
    return status;
}
