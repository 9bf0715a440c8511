/* The glTF 2.0 writer (ss_write_glb, ss_write_gltf) against the Khronos
 * glTF-Validator and an independent reader:
 *   - every file written (quads, triangles, split normals, UVs, materials,
 *     weights, a mesh that needs uint32 indices, points, an empty mesh; both
 *     .glb and .gltf) gets 0 errors and 0 warnings from the validator;
 *   - read back by tests/gltf/dump.mjs (its own GLB / base64 decoding), every
 *     triangle corner carries the input's position, normal, uv and weight, per
 *     material in the documented order, with the documented index type;
 *   - the GLB container's header, chunk lengths and padding, checked here in C;
 *   - refusals before any byte is written: bad indices, colliding attribute
 *     names, non-finite values, a buffer past glTF's 32-bit lengths.
 * The validator comes from `make gltf-validator` (npm ci of
 * tests/gltf/package-lock.json into $SS_BUILD/gltf/npm); without node or
 * without it installed the cases that need it skip and say so. */
#include "check.h"
#include "subshade/io.h"
#include "support/cli_run.h"
#include "support/shapes.h"

#include <stdint.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char modules[512];
static const char *no_validator; /* why the validator cannot run, or NULL */

static void find_validator(void)
{
    const char *build = getenv("SS_BUILD");
    if (!build || !*build) build = "build";
    snprintf(modules, sizeof modules, "%s/gltf/npm/node_modules", build);
    char probe[600];
    snprintf(probe, sizeof probe, "%s/gltf-validator/package.json", modules);
    if (system("node --version >/dev/null 2>&1") != 0) no_validator = "node is not installed (Debian: nodejs)";
    else if (access(probe, R_OK) != 0)
        no_validator = "the glTF-Validator is not installed (make gltf-validator: npm ci of tests/gltf)";
}

/* ---- test meshes ---------------------------------------------------------- */

typedef struct tcase {
    const char *name;
    ss_mesh mesh;                 /* owns positions and faces */
    ss_write_mesh w;
    double *normals, *uvs, *weight, *vec;
    uint32_t *corner_normals, *corner_uvs, *face_material;
    ss_vertex_property props[4];
    int expect_wide;              /* uint32 indices expected */
} tcase;

static void free_case(tcase *t)
{
    ss_mesh_free(&t->mesh);
    free(t->normals), free(t->uvs), free(t->weight), free(t->vec);
    free(t->corner_normals), free(t->corner_uvs), free(t->face_material);
    memset(t, 0, sizeof *t);
}

/* A bumpy grid: z from a smooth function, normals from its gradient. */
static void bumpy_grid(tcase *t, int nx, int ny, int triangles)
{
    sst_grid(&t->mesh, nx, ny, triangles);
    ss_mesh *m = &t->mesh;
    t->normals = malloc(3 * sizeof(double) * m->num_vertices);
    for (uint32_t v = 0; v < m->num_vertices; v++) {
        double *p = m->positions + 3 * (size_t)v, x = p[0] / nx, y = p[1] / ny;
        p[2] = 0.3 * sin(6 * x) * cos(5 * y);
        double dx = 0.3 * 6 * cos(6 * x) * cos(5 * y) / nx, dy = -0.3 * 5 * sin(6 * x) * sin(5 * y) / ny;
        t->normals[3 * v] = -dx, t->normals[3 * v + 1] = -dy, t->normals[3 * v + 2] = 1; /* not unit */
    }
    t->w = ss_write_mesh_of(m);
    t->w.normals = t->normals;
}

/* A cube with one normal per face: 6 normals, corners split into 24 vertices. */
static void split_cube(tcase *t)
{
    sst_builder b = { 0 };
    for (int i = 0; i < 8; i++) sst_vert(&b, i & 1, (i >> 1) & 1, (i >> 2) & 1);
    sst_quad(&b, 0, 2, 3, 1), sst_quad(&b, 4, 5, 7, 6), sst_quad(&b, 0, 1, 5, 4);
    sst_quad(&b, 2, 6, 7, 3), sst_quad(&b, 0, 4, 6, 2), sst_quad(&b, 1, 3, 7, 5);
    sst_finish(&b, &t->mesh);
    static const double fn[18] = { 0, 0, -1, 0, 0, 1, 0, -1, 0, 0, 1, 0, -1, 0, 0, 1, 0, 0 };
    t->normals = malloc(sizeof fn);
    memcpy(t->normals, fn, sizeof fn);
    t->corner_normals = malloc(24 * sizeof(uint32_t));
    for (uint32_t c = 0; c < 24; c++) t->corner_normals[c] = c / 4;
    t->w = ss_write_mesh_of(&t->mesh);
    t->w.normals = t->normals;
    t->w.num_normals = 6;
    t->w.corner_normals = t->corner_normals;
    /* a weight per normal (per sector), as shade's sector fields are */
    t->weight = malloc(6 * sizeof(double));
    for (int i = 0; i < 6; i++) t->weight[i] = 0.125 * i;
    t->props[0] = (ss_vertex_property){ .name = "sector_weight", .data = t->weight };
    t->w.num_normal_properties = 1;
    t->w.normal_properties = t->props;
}

/* UVs with a seam: the grid's column x = nx/2 gets two uv values. */
static void seam_uvs(tcase *t, int nx)
{
    ss_mesh *m = &t->mesh;
    uint32_t corners = m->face_start[m->num_faces];
    t->uvs = malloc(2 * sizeof(double) * (m->num_vertices + (size_t)nx + 40));
    t->corner_uvs = malloc(corners * sizeof(uint32_t));
    uint32_t nuv = m->num_vertices;
    for (uint32_t v = 0; v < m->num_vertices; v++) {
        t->uvs[2 * v] = m->positions[3 * v] / nx;
        t->uvs[2 * v + 1] = 0.25 + m->positions[3 * v + 1] / 8;
    }
    uint32_t extra0 = nuv;
    for (uint32_t v = 0; v < m->num_vertices; v++)
        if (m->positions[3 * v] == nx / 2) {
            t->uvs[2 * nuv] = 0.9; /* the other side of the seam */
            t->uvs[2 * nuv + 1] = t->uvs[2 * v + 1];
            nuv++;
        }
    for (uint32_t f = 0; f < m->num_faces; f++) {
        int right = 0;
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++)
            if (m->positions[3 * m->face_verts[c]] > nx / 2) right = 1;
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            uint32_t v = m->face_verts[c];
            t->corner_uvs[c] = v;
            if (right && m->positions[3 * v] == nx / 2) {
                uint32_t k = extra0;
                for (uint32_t u = 0; u < v; u++) k += m->positions[3 * u] == nx / 2;
                t->corner_uvs[c] = k;
            }
        }
    }
    t->w.num_uvs = nuv;
    t->w.uvs = t->uvs;
    t->w.corner_uvs = t->corner_uvs;
}

static const char *const material_names[3] = { "red \"paint\"", "unused", "gr\xc3\xbcn" };

static void materials(tcase *t)
{
    ss_mesh *m = &t->mesh;
    t->face_material = malloc(m->num_faces * sizeof(uint32_t));
    for (uint32_t f = 0; f < m->num_faces; f++) t->face_material[f] = f % 3 == 0 ? 2 : f % 3 == 1 ? 0 : SS_NONE;
    t->w.num_materials = 3;
    t->w.material_names = material_names;
    t->w.face_material = t->face_material;
}

static void weights(tcase *t)
{
    uint32_t n = t->mesh.num_vertices;
    t->weight = malloc(n * sizeof(double));
    t->vec = malloc(3 * n * sizeof(double));
    for (uint32_t v = 0; v < n; v++) {
        t->weight[v] = sst_noise(7, v) * 0.5 + 0.5;
        for (int k = 0; k < 3; k++) t->vec[3 * v + k] = sst_noise(11 + k, v);
    }
    t->props[0] = (ss_vertex_property){ .name = "weight", .data = t->weight };
    t->props[1] = (ss_vertex_property){ .name = "nl_x", .data = t->vec, .stride = 3 };
    t->props[2] = (ss_vertex_property){ .name = "nl_y", .data = t->vec + 1, .stride = 3 };
    t->props[3] = (ss_vertex_property){ .name = "nl_z", .data = t->vec + 2, .stride = 3 };
    t->w.num_properties = 4;
    t->w.properties = t->props;
}

/* ---- the expected read-back ---------------------------------------------- */

static void put_float(char **q, double x) { *q += sprintf(*q, " %.9g", (double)(float)x); }

/* One line per corner, as dump.mjs prints them (with %.9g floats). */
static void expect_corner(const ss_write_mesh *w, uint32_t c, char *line)
{
    char *q = line;
    uint32_t v = w->face_verts[c];
    q += sprintf(q, "c");
    for (int k = 0; k < 3; k++) put_float(&q, w->positions[3 * v + k]);
    if (w->normals) {
        const double *n = w->normals + 3 * (size_t)(w->corner_normals ? w->corner_normals[c] : v);
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int k = 0; k < 3; k++) put_float(&q, n[k] / len);
    }
    if (w->uvs) {
        const double *t = w->uvs + 2 * (size_t)w->corner_uvs[c];
        put_float(&q, t[0]);
        put_float(&q, 1 - t[1]);
    }
    for (size_t i = 0; i < w->num_properties; i++) {
        const ss_vertex_property *p = &w->properties[i];
        put_float(&q, p->data[v * (p->stride ? p->stride : 1)]);
    }
    for (size_t i = 0; i < w->num_normal_properties; i++)
        put_float(&q, w->normal_properties[i].data[w->corner_normals[c]]);
}

/* The semantics in dump order. */
static void semantics(const tcase *t, char *s)
{
    strcpy(s, "POSITION");
    if (t->w.normals) strcat(s, " NORMAL");
    if (t->w.uvs) strcat(s, " TEXCOORD_0");
    if (t->w.num_properties) strcat(s, " _WEIGHT _NL"); /* weights(): one SCALAR, one VEC3 */
    if (t->w.num_normal_properties) strcat(s, " _SECTOR_WEIGHT");
}

/* Distinct (vertex, normal, uv) of the corners: the glTF vertex count of a split mesh. */
static uint32_t distinct_corners(const ss_write_mesh *w)
{
    uint32_t n = 0, corners = w->face_start[w->num_faces];
    for (uint32_t c = 0; c < corners; c++) {
        int seen = 0;
        for (uint32_t d = 0; d < c && !seen; d++)
            seen = w->face_verts[d] == w->face_verts[c] &&
                   (!w->corner_normals || w->corner_normals[d] == w->corner_normals[c]) &&
                   (!w->corner_uvs || w->corner_uvs[d] == w->corner_uvs[c]);
        n += !seen;
    }
    return n;
}

/* Compare dump.mjs's view of path with the input, number by number. */
static void check_read_back(const tcase *t, const char *path)
{
    char sem[128], cmd[1024];
    semantics(t, sem);
    snprintf(cmd, sizeof cmd, "node tests/gltf/dump.mjs '%s' %s", path, sem);
    FILE *p = popen(cmd, "r");
    CHECK(p != NULL, "cannot run %s", cmd);
    if (!p) return;
    const ss_write_mesh *w = &t->w;
    static char got[4096], want[4096];
    uint32_t nv = 0;
    CHECK(fgets(got, sizeof got, p) && sscanf(got, "vertices %u", &nv) == 1, "%s: no vertex count", path);
    uint32_t expect_nv = w->corner_normals || w->corner_uvs ? distinct_corners(w) : w->num_vertices;
    CHECK(nv == expect_nv, "%s: %u glTF vertices, expected %u", path, nv, expect_nv);
    long mismatches = 0, corners = 0;
    /* materials in index order when used, then the faces without one */
    for (uint32_t slot = 0; slot <= w->num_materials; slot++) {
        uint64_t tris = 0;
        for (uint32_t f = 0; f < w->num_faces; f++) {
            uint32_t fm = w->face_material ? w->face_material[f] : SS_NONE;
            if ((slot < w->num_materials ? fm == slot : fm == SS_NONE))
                tris += w->face_start[f + 1] - w->face_start[f] - 2;
        }
        if (!tris) continue;
        int mode = 0, ctype = 0, at = 0;
        unsigned long count = 0;
        CHECK(fgets(got, sizeof got, p) && sscanf(got, "primitive %d %d %lu %n", &mode, &ctype, &count, &at) == 3 && at,
              "%s: no primitive line for slot %u (got '%s')", path, slot, got);
        got[strcspn(got, "\n")] = 0;
        const char *want_name = slot < w->num_materials ? w->material_names[slot] : "-";
        CHECK(!strcmp(got + at, want_name), "%s: primitive named '%s', expected '%s'", path, got + at, want_name);
        CHECK(mode == 4 && count == 3 * tris, "%s: mode %d with %lu indices, expected triangles and %llu", path,
              mode, count, (unsigned long long)(3 * tris));
        CHECK(ctype == (t->expect_wide ? 5125 : 5123), "%s: index component type %d", path, ctype);
        for (uint32_t f = 0; f < w->num_faces; f++) {
            uint32_t fm = w->face_material ? w->face_material[f] : SS_NONE;
            if (!(slot < w->num_materials ? fm == slot : fm == SS_NONE)) continue;
            uint32_t b = w->face_start[f], n = w->face_start[f + 1] - b;
            for (uint32_t k = 1; k + 1 < n; k++) {
                uint32_t tri[3] = { b, b + k, b + k + 1 };
                for (int i = 0; i < 3; i++, corners++) {
                    if (!fgets(got, sizeof got, p)) got[0] = 0;
                    got[strcspn(got, "\n")] = 0;
                    /* dump.mjs prints JavaScript's shortest form: reformat as %.9g */
                    char norm[4096] = "c", *q = norm + 1, *s = got + 1, *end;
                    for (double x = strtod(s, &end); end != s; s = end, x = strtod(s, &end)) put_float(&q, x);
                    expect_corner(w, tri[i], want);
                    if (strcmp(norm, want) && mismatches++ < 3)
                        CHECK(0, "%s: face %u corner %u: read '%s', expected '%s'", path, f, tri[i] - b, norm, want);
                }
            }
        }
    }
    CHECK(mismatches == 0, "%s: %ld of %ld corners differ", path, mismatches, corners);
    CHECK(!fgets(got, sizeof got, p), "%s: more read back than written: '%s'", path, got);
    int st = pclose(p);
    CHECK(st == 0, "%s: dump.mjs failed (status %d)", path, st);
}

/* The validator on one or two files (one node run). */
static void validate2(const char *path, const char *path2)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "node tests/gltf/validate.mjs '%s' '%s' %s%s%s 2>&1", modules, path,
             path2 ? "'" : "", path2 ? path2 : "", path2 ? "'" : "");
    FILE *p = popen(cmd, "r");
    char out[8192] = "";
    size_t n = p ? fread(out, 1, sizeof out - 1, p) : 0;
    out[n] = 0;
    int st = p ? pclose(p) : -1;
    CHECK(st == 0, "glTF-Validator on %s: %s", path, out);
    CHECK(strstr(out, ": 0 errors, 0 warnings"), "glTF-Validator on %s printed: %s", path, out);
}

static void validate(const char *path) { validate2(path, NULL); }

/* ---- the container, in C ---------------------------------------------------- */

static unsigned char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)n + 1);
    *len = b ? fread(b, 1, (size_t)n, f) : 0;
    if (b) b[*len] = 0; /* text searches stop here */
    fclose(f);
    return b;
}

static uint32_t u32le(const unsigned char *p) { return p[0] | p[1] << 8 | p[2] << 16 | (uint32_t)p[3] << 24; }

static void check_glb_container(const char *path)
{
    size_t len = 0;
    unsigned char *b = slurp(path, &len);
    CHECK(b && len >= 20, "%s: missing or short", path);
    if (!b || len < 20) { free(b); return; }
    CHECK(!memcmp(b, "glTF", 4) && u32le(b + 4) == 2, "%s: not a GLB version 2 header", path);
    CHECK(u32le(b + 8) == len, "%s: header length %u, file %zu bytes", path, u32le(b + 8), len);
    uint32_t jl = u32le(b + 12);
    CHECK(!memcmp(b + 16, "JSON", 4) && jl % 4 == 0 && 20 + (size_t)jl <= len, "%s: bad JSON chunk", path);
    if (20 + (size_t)jl <= len) {
        const char *j = (const char *)b + 20;
        CHECK(!strncmp(j, "{\"asset\":{\"version\":\"2.0\",\"generator\":\"subshade " SS_VERSION_STRING "\"", 49),
              "%s: asset does not lead", path);
        size_t end = jl;
        while (end > 0 && j[end - 1] == ' ') end--;
        CHECK(end > 0 && j[end - 1] == '}' && jl - end < 4, "%s: JSON padding is not 0-3 spaces", path);
        size_t at = 20 + jl;
        if (at < len) {
            CHECK(at + 8 <= len && !memcmp(b + at + 4, "BIN\0", 4), "%s: second chunk is not BIN", path);
            CHECK(u32le(b + at) % 4 == 0 && at + 8 + u32le(b + at) == len, "%s: BIN chunk length %u does not end the file",
                  path, u32le(b + at));
        }
    }
    free(b);
}

/* ---- the cases ---------------------------------------------------------------- */

/* Both containers; node_checks: the validator (one run for both) and the read-back. */
static void write_and_check(tcase *t, int node_checks)
{
    const char *dir = cli_tmpdir();
    char path[2][512];
    int ok = 1;
    for (int binary = 1; binary >= 0; binary--) {
        char *p = path[binary];
        snprintf(p, 512, "%s/%s.%s", dir, t->name, binary ? "glb" : "gltf");
        ss_error err = { 0 };
        ss_write_options o = { .no_fsync = 1 };
        ss_result r = ss_write_mesh_file(p, &t->w, &o, &err);
        CHECK(r == SS_OK, "%s: %s", p, err.message);
        if (r) ok = 0;
        else if (binary) check_glb_container(p);
        /* the index type, from the JSON */
        size_t len;
        unsigned char *b = slurp(p, &len);
        const char *json = b && len > 20 ? (char *)b + (binary ? 20 : 0) : NULL; /* past GLB's binary header */
        CHECK(json && strstr(json, t->expect_wide ? "\"componentType\":5125" : "\"componentType\":5123") &&
                  !strstr(json, t->expect_wide ? "\"componentType\":5123" : "\"componentType\":5125"),
              "%s: indices are not %s", p, t->expect_wide ? "uint32" : "uint16");
        free(b);
    }
    if (ok && node_checks && !no_validator) {
        validate2(path[1], path[0]);
        for (int binary = 1; binary >= 0; binary--) check_read_back(t, path[binary]);
    }
    remove(path[0]), remove(path[1]);
    rmdir(dir);
}

#define NEED_VALIDATOR() do { if (no_validator) SS_SKIP("%s", no_validator); } while (0)

SS_TEST(quad_mesh)
{
    tcase t = { .name = "quads" };
    bumpy_grid(&t, 7, 5, 0);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(triangle_mesh)
{
    tcase t = { .name = "triangles" };
    bumpy_grid(&t, 6, 6, 1);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(pentagon_fans)
{
    tcase t = { .name = "pentagons" };
    sst_builder b = { 0 };
    for (int i = 0; i < 7; i++) sst_vert(&b, cos(i), sin(i), 0.1 * i);
    uint32_t f1[5] = { 0, 1, 2, 3, 4 }, f2[4] = { 0, 4, 5, 6 };
    sst_face(&b, 5, f1);
    sst_face(&b, 4, f2);
    sst_finish(&b, &t.mesh);
    t.w = ss_write_mesh_of(&t.mesh);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(split_normals)
{
    tcase t = { .name = "split" };
    split_cube(&t);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(uvs_with_a_seam)
{
    tcase t = { .name = "uvs" };
    bumpy_grid(&t, 6, 4, 0);
    seam_uvs(&t, 6);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(materials)
{
    tcase t = { .name = "materials" };
    bumpy_grid(&t, 5, 5, 1);
    materials(&t);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(weights)
{
    tcase t = { .name = "weights" };
    bumpy_grid(&t, 5, 4, 0);
    weights(&t);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(everything_at_once)
{
    tcase t = { .name = "all" };
    bumpy_grid(&t, 8, 6, 0);
    seam_uvs(&t, 8);
    materials(&t);
    weights(&t);
    write_and_check(&t, 1);
    free_case(&t);
    NEED_VALIDATOR();
}

SS_TEST(uint32_indices)
{
    tcase t = { .name = "big", .expect_wide = 1 };
    bumpy_grid(&t, 300, 220, 0); /* 66521 vertices: past uint16 */
    write_and_check(&t, 1);
    free_case(&t);
    /* at the edge: 65535 is glTF's primitive-restart value, so indices up to 65534 are uint16 */
    tcase s = { .name = "edge16" };
    bumpy_grid(&s, 254, 256, 0); /* 255 * 257 = 65535 vertices: largest index 65534 */
    write_and_check(&s, 0);
    free_case(&s);
    tcase u = { .name = "edge32", .expect_wide = 1 };
    bumpy_grid(&u, 255, 255, 0); /* 65536 vertices: index 65535 needs uint32 */
    write_and_check(&u, 0);
    free_case(&u);
    NEED_VALIDATOR();
}

SS_TEST(points_and_empty)
{
    /* no faces: the vertices as one POINTS primitive; no vertices: an asset alone */
    ss_mesh m = { 0 };
    sst_grid(&m, 2, 2, 0);
    ss_write_mesh w = ss_write_mesh_of(&m);
    w.num_faces = 0;
    const char *dir = cli_tmpdir();
    char path[2][512];
    snprintf(path[0], sizeof path[0], "%s/points.glb", dir);
    snprintf(path[1], sizeof path[1], "%s/empty.gltf", dir);
    ss_error err = { 0 };
    CHECK(ss_write_glb(path[0], &w, NULL, &err) == SS_OK, "%s", err.message);
    w.num_vertices = 0;
    CHECK(ss_write_gltf(path[1], &w, NULL, &err) == SS_OK, "%s", err.message);
    check_glb_container(path[0]);
    if (!no_validator) {
        validate(path[0]);
        validate(path[1]);
    }
    remove(path[0]), remove(path[1]), rmdir(dir);
    ss_mesh_free(&m);
    NEED_VALIDATOR();
}

SS_TEST(provenance)
{
    ss_mesh m = { 0 };
    sst_grid(&m, 1, 1, 0);
    ss_write_mesh w = ss_write_mesh_of(&m);
    const char *dir = cli_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/p.gltf", dir);
    ss_write_options o = { .generator = "subshade test", .command_line = "subshade \"x\"\n\xff" };
    ss_error err = { 0 };
    CHECK(ss_write_gltf(path, &w, &o, &err) == SS_OK, "%s", err.message);
    size_t len;
    unsigned char *b = slurp(path, &len);
    CHECK(b && strstr((char *)b, "\"generator\":\"subshade test\",\"extras\":{\"command\":\"subshade \\\"x\\\"\\u000a\xef\xbf\xbd\"}"),
          "asset: %.200s", b ? (char *)b : "");
    free(b);
    if (!no_validator) validate(path);
    /* OBJ and PLY: comment lines, control characters as spaces; none without the fields */
    snprintf(path, sizeof path, "%s/p.obj", dir);
    CHECK(ss_write_obj(path, &w, &o, &err) == SS_OK, "%s", err.message);
    b = slurp(path, &len);
    CHECK(b && strstr((char *)b, "faces\n# generator: subshade test\n# command: subshade \"x\" \xff\nv "), "obj: %.200s",
          b ? (char *)b : "");
    free(b);
    CHECK(ss_write_obj(path, &w, NULL, &err) == SS_OK, "%s", err.message);
    b = slurp(path, &len);
    CHECK(b && !strstr((char *)b, "generator") && !strncmp((char *)b, "# written by subshade: 4 vertices, 1 faces\nv ", 45),
          "obj without provenance: %.100s", b ? (char *)b : "");
    free(b);
    snprintf(path, sizeof path, "%s/p.ply", dir);
    o.ascii = 1;
    CHECK(ss_write_ply(path, &w, &o, &err) == SS_OK, "%s", err.message);
    b = slurp(path, &len);
    CHECK(b && strstr((char *)b, "comment written by subshade\ncomment generator: subshade test\ncomment command: subshade \"x\" \xff\nelement"),
          "ply: %.200s", b ? (char *)b : "");
    free(b);
    remove(path);
    snprintf(path, sizeof path, "%s/p.obj", dir), remove(path);
    snprintf(path, sizeof path, "%s/p.gltf", dir), remove(path);
    rmdir(dir);
    ss_mesh_free(&m);
}

/* A refusal leaves no file (and names the path). */
static void expect_refusal(const ss_write_mesh *w, ss_result want, const char *what)
{
    const char *dir = cli_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/bad.glb", dir);
    ss_error err = { 0 };
    ss_result r = ss_write_glb(path, w, NULL, &err);
    CHECK(r == want, "%s: result %d (%s), expected %d", what, r, err.message, want);
    CHECK(strstr(err.message, path) != NULL, "%s: message does not name the file: %s", what, err.message);
    CHECK(access(path, F_OK) != 0, "%s: a file was left behind", what);
    remove(path);
    rmdir(dir);
}

SS_TEST(refusals)
{
    tcase t = { .name = "bad" };
    split_cube(&t);
    t.corner_normals[5] = 6;
    expect_refusal(&t.w, SS_ERR_ARG, "normal index out of range");
    t.corner_normals[5] = 1;
    t.props[0].name = "bad name";
    expect_refusal(&t.w, SS_ERR_ARG, "bad property name");
    t.props[0].name = "ok";
    t.weight[2] = INFINITY;
    expect_refusal(&t.w, SS_ERR_ARG, "infinite weight");
    t.weight[2] = 1e300;
    expect_refusal(&t.w, SS_ERR_ARG, "weight past float range");
    t.weight[2] = 0;
    ss_vertex_property two[2] = { { .name = "Weight", .data = t.weight }, { .name = "weight", .data = t.weight } };
    t.w.normal_properties = two;
    t.w.num_normal_properties = 2;
    expect_refusal(&t.w, SS_ERR_ARG, "colliding attribute names");
    t.w.num_normal_properties = 0;
    uint32_t fm[6] = { 0, 0, 0, 0, 0, 3 };
    static const char *const names[2] = { "a", "b" };
    t.w.num_materials = 2, t.w.material_names = names, t.w.face_material = fm;
    expect_refusal(&t.w, SS_ERR_ARG, "material out of range");
    t.w.num_materials = 0, t.w.face_material = NULL;
    t.w.corner_uvs = t.corner_normals; /* uvs missing */
    expect_refusal(&t.w, SS_ERR_ARG, "corner_uvs without uvs");
    free_case(&t);
}

SS_TEST(size_limit_checked_first)
{
    /* 100000 vertices and 11000 float properties: 4.4 GB of attributes */
    enum { NV = 100000, NP = 11000 };
    double *pos = calloc(3 * NV, sizeof *pos), *val = calloc(NV, sizeof *val);
    ss_vertex_property *p = calloc(NP, sizeof *p);
    char (*names)[16] = calloc(NP, sizeof *names);
    CHECK(pos && val && p && names, "out of memory");
    if (pos && val && p && names) {
        for (int i = 0; i < NP; i++) {
            snprintf(names[i], sizeof names[i], "p%d", i);
            p[i].name = names[i];
            p[i].data = val;
        }
        ss_write_mesh w = { .num_vertices = NV, .positions = pos, .num_properties = NP, .properties = p };
        expect_refusal(&w, SS_ERR_LIMIT, "4.4 GB buffer");
    }
    free(pos), free(val), free(p), free(names);
}

SS_TEST(cli_writes_gltf)
{
    /* shade -o .glb: NORMAL is the --normals field, _WEIGHT its b^p; subdivide -o .gltf */
    const char *dir = cli_tmpdir();
    ss_mesh m = { 0 };
    sst_grid(&m, 3, 3, 0);
    for (uint32_t v = 0; v < m.num_vertices; v++) m.positions[3 * v + 2] = sst_noise(3, v) * 0.2;
    char obj[512], glb[512], gltf[512], args[2048];
    snprintf(obj, sizeof obj, "%s/in.obj", dir);
    snprintf(glb, sizeof glb, "%s/out.glb", dir);
    snprintf(gltf, sizeof gltf, "%s/out.gltf", dir);
    CHECK(sst_write_obj(&m, obj) == 0, "cannot write %s", obj);
    cli_result r;
    snprintf(args, sizeof args, "shade '%s' -o '%s' --levels 2 --all-fields", obj, glb);
    CHECK(cli_run(&r, args) == 0, "shade: %s", r.err);
    snprintf(args, sizeof args, "subdivide '%s' -o '%s' --levels 1 --limit", obj, gltf);
    CHECK(cli_run(&r, args) == 0, "subdivide: %s", r.err);
    size_t len;
    unsigned char *b = slurp(gltf, &len);
    char want[2048];
    snprintf(want, sizeof want, "\"extras\":{\"command\":\"subshade subdivide %s -o %s --levels 1 --limit\"}", obj,
             gltf);
    CHECK(b && strstr((char *)b, want), "no command line in %s: %.300s", gltf, b ? (char *)b : "");
    free(b);
    b = slurp(glb, &len);
    CHECK(b && len > 20 && strstr((char *)b + 20, "\"NORMAL\":1,\"_WEIGHT\":2,\"_NL\":3,\"_NS\":4,\"_A1\":5,\"_A1_WEIGHT\":6"),
          "shade's attributes: %.400s", b ? (char *)b + 20 : "");
    free(b);
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.stl'", obj, dir);
    CHECK(cli_run(&r, args) == 2 && strstr(r.err, "must end in .obj, .ply, .glb or .gltf"), "bad extension: %s", r.err);
    if (!no_validator) {
        validate(glb);
        validate(gltf);
    }
    remove(obj), remove(glb), remove(gltf), rmdir(dir);
    ss_mesh_free(&m);
}

SS_TEST(version)
{
    cli_result r;
    CHECK(cli_run(&r, "--version") == 0 && !strcmp(r.out, "subshade " SS_VERSION_STRING "\n"), "--version: '%s'", r.out);
    CHECK(cli_run(&r, "version") == 0 && !strcmp(r.out, "subshade " SS_VERSION_STRING "\n"), "version: '%s'", r.out);
    CHECK(!strcmp(ss_version(), SS_VERSION_STRING), "ss_version() = %s", ss_version());
}

int main(void)
{
    find_validator();
    SS_RUN(quad_mesh);
    SS_RUN(triangle_mesh);
    SS_RUN(pentagon_fans);
    SS_RUN(split_normals);
    SS_RUN(uvs_with_a_seam);
    SS_RUN(materials);
    SS_RUN(weights);
    SS_RUN(everything_at_once);
    SS_RUN(uint32_indices);
    SS_RUN(points_and_empty);
    SS_RUN(provenance);
    SS_RUN(refusals);
    SS_RUN(size_limit_checked_first);
    SS_RUN(cli_writes_gltf);
    SS_RUN(version);
    SS_TEST_EXIT();
}
