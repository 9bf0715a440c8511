/* Welding coincident vertices (ss_mesh_weld) and the "split at seams" warning:
 *   - a cube split into 6 separate faces welds into the cube: same vertices and faces, its
 *     corners' uvs untouched, and shading it gives the cube's fields bit for bit;
 *   - the tolerance is relative to the bounding box: 1e-9 of the diagonal apart merges at
 *     1e-6, not at 1e-12; a face whose corners would merge is refused, the mesh unchanged;
 *   - info warns about open boundaries along coincident vertices, and --weld silences it. */
#include "check.h"
#include "subshade.h"
#include "support/cli_run.h"

#include <unistd.h>

static const double cube_v[8][3] = { { -1, -1, -1 }, { 1, -1, -1 }, { 1, 1, -1 }, { -1, 1, -1 },
                                     { -1, -1, 1 },  { 1, -1, 1 },  { 1, 1, 1 },  { -1, 1, 1 } };
static const uint32_t cube_f[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 },
                                       { 1, 2, 6, 5 }, { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };

static void cube(ss_mesh *m)
{
    ss_mesh_alloc(m, 8, 6, 24, NULL);
    memcpy(m->positions, cube_v, sizeof cube_v);
    for (uint32_t f = 0; f < 6; f++) {
        m->face_start[f] = 4 * f;
        for (int c = 0; c < 4; c++) m->face_verts[4 * f + (uint32_t)c] = cube_f[f][c];
    }
}

/* The cube's 8 vertices (used by no face), then each face with 4 copies of its own, uvs per
   corner: the seams of a cube unfolded face by face. */
static void split_cube(ss_mesh *m)
{
    ss_mesh_alloc(m, 32, 6, 24, NULL);
    memcpy(m->positions, cube_v, sizeof cube_v);
    m->num_uvs = 4;
    m->uvs = malloc(8 * sizeof *m->uvs);
    static const double uv[8] = { 0, 0, 1, 0, 1, 1, 0, 1 };
    memcpy(m->uvs, uv, sizeof uv);
    m->corner_uvs = malloc(24 * sizeof *m->corner_uvs);
    for (uint32_t f = 0; f < 6; f++) {
        m->face_start[f] = 4 * f;
        for (uint32_t c = 0; c < 4; c++) {
            uint32_t v = 8 + 4 * f + c;
            memcpy(m->positions + 3 * v, cube_v[cube_f[f][c]], 3 * sizeof(double));
            m->face_verts[4 * f + c] = v;
            m->corner_uvs[4 * f + c] = c;
        }
    }
}

SS_TEST(split_cube_welds_into_the_cube_and_shades_as_it)
{
    ss_mesh a = { 0 }, b = { 0 };
    ss_error err = { 0 };
    cube(&a);
    split_cube(&b);
    CHECK(ss_mesh_validate(&b, NULL, NULL, &err) == SS_OK, "%s", err.message);
    uint8_t mask[32];
    memset(mask, 1, sizeof mask);
    CHECK(ss_mesh_coincident(&b, 1e-6, NULL) == 24 && ss_mesh_coincident(&b, 1e-6, mask) == 24, "24 to merge");
    mask[8] = 0;
    CHECK(ss_mesh_coincident(&b, 1e-6, mask) == 23, "mask respected");
    uint32_t merged = 0;
    CHECK(ss_mesh_weld(&b, 1e-6, &merged, &err) == SS_OK, "%s", err.message);
    CHECK(merged == 24 && b.num_vertices == 8, "%u merged, %u vertices", merged, b.num_vertices);
    CHECK(!memcmp(a.positions, b.positions, sizeof cube_v) && !memcmp(a.face_verts, b.face_verts, 24 * sizeof(uint32_t)),
          "the cube's vertices and faces");
    for (uint32_t c = 0; c < 24; c++) CHECK(b.corner_uvs[c] == c % 4, "corner %u keeps its uv", c);
    CHECK(ss_mesh_validate(&b, NULL, NULL, &err) == SS_OK, "%s", err.message);
    ss_shade_options o = { 0 };
    o.levels = 2;
    o.fields = SS_FIELD_ALL;
    o.weights_level = SS_SHADE_LEVEL_AUTO;
    ss_shade_result ra = { 0 }, rb = { 0 };
    CHECK(ss_shade(&a, &o, &ra, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_shade(&b, &o, &rb, NULL, &err) == SS_OK, "%s", err.message);
    size_t n = 3 * (size_t)ra.num_vertices * sizeof(double);
    CHECK(ra.num_vertices == rb.num_vertices && !memcmp(ra.positions, rb.positions, n) &&
              !memcmp(ra.limit_normals, rb.limit_normals, n) && !memcmp(ra.subdiv_normals, rb.subdiv_normals, n),
          "positions, n_L, n_S bit for bit");
    for (int k = 0; k < SS_NUM_APPROACHES; k++)
        CHECK(!memcmp(ra.blended[k], rb.blended[k], n), "A%d bit for bit", k + 1);
    ss_shade_result_free(&ra);
    ss_shade_result_free(&rb);
    ss_mesh_free(&a);
    ss_mesh_free(&b);
}

SS_TEST(tolerance_is_relative_to_the_bounding_box)
{
    ss_error err = { 0 };
    for (int k = 0; k < 2; k++) {
        ss_mesh b = { 0 };
        split_cube(&b);
        double diag = sqrt(12.0);
        b.positions[3 * 9] += 1e-9 * diag; /* one copy slightly off */
        uint32_t merged = 0;
        CHECK(ss_mesh_weld(&b, k ? 1e-12 : 1e-6, &merged, &err) == SS_OK, "%s", err.message);
        CHECK(merged == (k ? 23u : 24u), "tolerance %g: %u merged", k ? 1e-12 : 1e-6, merged);
        ss_mesh_free(&b);
    }
    /* scaled by 1e6, the same relative tolerance merges the same vertices */
    ss_mesh b = { 0 };
    split_cube(&b);
    for (int i = 0; i < 96; i++) b.positions[i] *= 1e6;
    b.positions[3 * 9] += 1e-9 * sqrt(12.0) * 1e6;
    uint32_t merged = 0;
    CHECK(ss_mesh_weld(&b, 1e-6, &merged, &err) == SS_OK && merged == 24, "scaled: %u merged", merged);
    ss_mesh_free(&b);
    /* two corners of one face would merge: refused, the mesh unchanged */
    ss_mesh t = { 0 };
    ss_mesh_alloc(&t, 4, 2, 6, NULL);
    static const double p[12] = { 0, 0, 0, 1, 0, 0, 1e-9, 1e-9, 0, 0, 1, 0 };
    static const uint32_t fv[6] = { 0, 1, 2, 0, 2, 3 };
    memcpy(t.positions, p, sizeof p);
    memcpy(t.face_verts, fv, sizeof fv);
    t.face_start[1] = 3;
    CHECK(ss_mesh_weld(&t, 1e-6, &merged, &err) == SS_ERR_TOPOLOGY && strstr(err.message, "face 0"), "%s", err.message);
    CHECK(t.num_vertices == 4 && !memcmp(t.face_verts, fv, sizeof fv), "unchanged");
    CHECK(ss_mesh_weld(&t, -1, &merged, &err) == SS_ERR_ARG, "negative tolerance");
    ss_mesh_free(&t);
}

SS_TEST(info_warns_about_seams_and_weld_closes_them)
{
    const char *dir = cli_tmpdir();
    char text[4096], path[400], args[600];
    size_t len = 0;
    ss_mesh b = { 0 };
    split_cube(&b);
    for (uint32_t v = 8; v < 32; v++)
        len += (size_t)snprintf(text + len, sizeof text - len, "v %g %g %g\n", b.positions[3 * v], b.positions[3 * v + 1],
                                b.positions[3 * v + 2]);
    for (uint32_t f = 0; f < 6; f++)
        len += (size_t)snprintf(text + len, sizeof text - len, "f %u %u %u %u\n", 4 * f + 1, 4 * f + 2, 4 * f + 3, 4 * f + 4);
    ss_mesh_free(&b);
    snprintf(path, sizeof path, "%s", cli_write_file(dir, "split.obj", text));
    cli_result r;
    snprintf(args, sizeof args, "info '%s'", path);
    CHECK(cli_run(&r, args) == 0 && strstr(r.out, "looks split at seams: try --weld") && strstr(r.out, "vertices 24,"),
          "%s", r.out);
    snprintf(args, sizeof args, "info '%s' --weld", path);
    CHECK(cli_run(&r, args) == 0 && !strstr(r.out, "looks split") && strstr(r.out, "vertices 8,") &&
              strstr(r.out, "--weld merged 16"), "%s", r.out);
    snprintf(args, sizeof args, "info '%s' --weld 2", path);
    CHECK(cli_run(&r, args) == 2 && strstr(r.err, "--weld tolerance"), "%s", r.err);
    snprintf(args, sizeof args, "subdivide '%s' --weld 1e-6 -o '%s/w.obj' --levels 1", path, dir);
    CHECK(cli_run(&r, args) == 0 && strstr(r.out, "26 vertices"), "%s %s", r.out, r.err);
    char out[450];
    snprintf(out, sizeof out, "%s/w.obj", dir);
    unlink(out);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    SS_RUN(split_cube_welds_into_the_cube_and_shades_as_it);
    SS_RUN(tolerance_is_relative_to_the_bounding_box);
    SS_RUN(info_warns_about_seams_and_weld_closes_them);
    SS_TEST_EXIT();
}
