/* Shading with the file's own data, through ss_shade and the CLI:
 *   - normals_from input: with the area normals as the file's normals every field equals the
 *     area-normal run; with one vertex's normal changed, n_S changes exactly where that
 *     vertex reaches (its refinement stencils and the limit mask), and nowhere else;
 *   - split normals at a vertex start n_S from the normalised sum of its corners' normals;
 *   - the refusals (no normals, K_n > 0);
 *   - face_parent: each control face's children, consecutive, k 4^(L-1) (Catmull-Clark) or
 *     4^L (Loop) of them; shade and subdivide write each child with its face's material. */
#include "check.h"
#include "subshade.h"
#include "support/cli_run.h"

#include <stdint.h>
#include <unistd.h>

enum { L = 2 };

/* m's normals set to its area normals (per vertex, corner_normals = face_verts). */
static void give_area_normals(ss_mesh *m)
{
    ss_topology t = { 0 };
    ss_error err = { 0 };
    CHECK(ss_topology_build(&t, m, &err) == SS_OK, "%s", err.message);
    m->num_normals = m->num_vertices;
    m->normals = malloc(3 * (size_t)m->num_vertices * sizeof *m->normals);
    ss_area_normals(&t, m->positions, m->normals);
    uint32_t nc = m->face_start[m->num_faces];
    m->corner_normals = malloc(nc * sizeof *m->corner_normals);
    memcpy(m->corner_normals, m->face_verts, nc * sizeof *m->face_verts);
    ss_topology_free(&t);
}

static void shade(const ss_mesh *m, ss_normals_from from, ss_shade_result *r)
{
    ss_shade_options o = { 0 };
    o.levels = L;
    o.normals_from = from;
    ss_error err = { 0 };
    CHECK(ss_shade(m, &o, r, NULL, &err) == SS_OK, "%s", err.message);
}

static double diff3(const double *a, const double *b)
{
    return fabs(a[0] - b[0]) + fabs(a[1] - b[1]) + fabs(a[2] - b[2]);
}

SS_TEST(input_normals_equal_to_area_normals_change_nothing)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_default_mesh(&m, &err) == SS_OK, "%s", err.message);
    give_area_normals(&m);
    ss_shade_result a = { 0 }, b = { 0 };
    shade(&m, SS_NORMALS_FROM_AREA, &a);
    shade(&m, SS_NORMALS_FROM_INPUT, &b);
    CHECK(a.num_vertices == b.num_vertices && a.num_vertices > 0, "vertices");
    double worst = 0;
    for (uint32_t v = 0; v < a.num_vertices && b.subdiv_normals; v++) {
        CHECK(!memcmp(a.positions + 3 * v, b.positions + 3 * v, 3 * sizeof(double)), "position %u", v);
        CHECK(!memcmp(a.limit_normals + 3 * v, b.limit_normals + 3 * v, 3 * sizeof(double)), "n_L %u", v);
        CHECK(a.weight[SS_APPROACH_A4][v] == b.weight[SS_APPROACH_A4][v], "weight %u", v);
        worst = fmax(worst, diff3(a.subdiv_normals + 3 * v, b.subdiv_normals + 3 * v));
        worst = fmax(worst, diff3(a.blended[SS_APPROACH_A4] + 3 * v, b.blended[SS_APPROACH_A4] + 3 * v));
    }
    /* the file's unit normals are normalised once more: at most rounding apart */
    CHECK(worst < 1e-14, "n_S or n_B differ by %g", worst);
    ss_shade_result_free(&a);
    ss_shade_result_free(&b);
    ss_mesh_free(&m);
}

SS_TEST(a_changed_input_normal_changes_n_S_exactly_where_it_reaches)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_default_mesh(&m, &err) == SS_OK, "%s", err.message);
    give_area_normals(&m);
    ss_shade_result a = { 0 }, b = { 0 };
    shade(&m, SS_NORMALS_FROM_AREA, &a);
    const uint32_t v0 = 0;
    double *n = m.normals + 3 * v0; /* tilt vertex 0's normal */
    n[0] += 0.5, n[1] -= 0.25;
    shade(&m, SS_NORMALS_FROM_INPUT, &b);

    /* where vertex 0 reaches: its indicator through the refinement stencils to level L, then
       the limit mask (the level-L faces around a vertex) */
    ss_refiner ref = { 0 };
    ss_refine_options ro = { 0 };
    ro.levels = L;
    CHECK(ss_refiner_build(&ref, &m, &ro, &err) == SS_OK, "%s", err.message);
    double *e = calloc(m.num_vertices, sizeof *e), *eL = NULL;
    e[v0] = 1;
    CHECK(ss_refine_data(&ref, 0, L, e, 1, &eL, &err) == SS_OK, "%s", err.message);
    uint8_t *reach = calloc(b.num_vertices, 1);
    for (uint32_t f = 0; eL && f < b.num_faces; f++) {
        int any = 0;
        for (uint32_t c = b.face_start[f]; c < b.face_start[f + 1]; c++) any |= eL[b.face_verts[c]] != 0;
        for (uint32_t c = b.face_start[f]; any && c < b.face_start[f + 1]; c++) reach[b.face_verts[c]] = 1;
    }
    uint32_t changed = 0, reached = 0;
    for (uint32_t v = 0; v < b.num_vertices && a.subdiv_normals && b.subdiv_normals; v++) {
        double d = diff3(a.subdiv_normals + 3 * v, b.subdiv_normals + 3 * v);
        reached += reach[v];
        changed += d > 1e-9;
        if (reach[v]) CHECK(d > 1e-9, "vertex %u is reached but n_S moved by %g only", v, d);
        else CHECK(d < 1e-14, "vertex %u is out of reach but n_S moved by %g", v, d);
        CHECK(!memcmp(a.limit_normals + 3 * v, b.limit_normals + 3 * v, 3 * sizeof(double)), "n_L %u", v);
    }
    CHECK(changed > 0 && changed == reached && changed < b.num_vertices, "%u changed, %u reached of %u", changed,
          reached, b.num_vertices);
    free(e), free(eL), free(reach);
    ss_refiner_free(&ref);
    ss_shade_result_free(&a);
    ss_shade_result_free(&b);
    ss_mesh_free(&m);
}

SS_TEST(split_normals_start_from_the_sum_of_the_corners)
{
    ss_mesh m = { 0 }, one = { 0 };
    ss_error err = { 0 };
    CHECK(ss_default_mesh(&m, &err) == SS_OK, "%s", err.message);
    give_area_normals(&m);
    CHECK(ss_mesh_copy(&one, &m, &err) == SS_OK, "%s", err.message);
    /* vertex 0's corners alternate between two normals, one of them twice as long */
    static const double n1[3] = { 0, 0, 2 }, n2[3] = { 1, 0, 0 };
    uint32_t nn = m.num_normals;
    m.normals = realloc(m.normals, 3 * ((size_t)nn + 2) * sizeof *m.normals);
    memcpy(m.normals + 3 * nn, n1, sizeof n1);
    memcpy(m.normals + 3 * nn + 3, n2, sizeof n2);
    m.num_normals = nn + 2;
    uint32_t k = 0;
    for (uint32_t c = 0; c < m.face_start[m.num_faces]; c++)
        if (m.face_verts[c] == 0) m.corner_normals[c] = nn + (k++ % 2);
    CHECK(k >= 2, "vertex 0 has %u corners", k);
    /* the same start as one normal: the sum of the corners' unit normals */
    double s[3] = { (double)(k / 2), 0, (double)((k + 1) / 2) };
    memcpy(one.normals, s, sizeof s);
    ss_shade_result a = { 0 }, b = { 0 };
    shade(&m, SS_NORMALS_FROM_INPUT, &a);
    shade(&one, SS_NORMALS_FROM_INPUT, &b);
    double worst = 0;
    for (uint32_t v = 0; v < a.num_vertices && a.subdiv_normals && b.subdiv_normals; v++)
        worst = fmax(worst, diff3(a.subdiv_normals + 3 * v, b.subdiv_normals + 3 * v));
    CHECK(worst < 1e-15, "split vs summed normal: %g", worst);
    ss_shade_result c = { 0 }; /* and not the area normal's start */
    shade(&m, SS_NORMALS_FROM_AREA, &c);
    CHECK(a.subdiv_normals && c.subdiv_normals && diff3(a.subdiv_normals, c.subdiv_normals) > 1e-6, "vertex 0 as with area normals");
    ss_shade_result_free(&c);
    ss_shade_result_free(&a);
    ss_shade_result_free(&b);
    ss_mesh_free(&one);
    ss_mesh_free(&m);
}

SS_TEST(input_normals_are_refused_without_normals_or_above_level_0)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_default_mesh(&m, &err) == SS_OK, "%s", err.message);
    ss_shade_options o = { 0 };
    o.normals_from = SS_NORMALS_FROM_INPUT;
    ss_shade_result r = { 0 };
    CHECK(ss_shade(&m, &o, &r, NULL, &err) == SS_ERR_ARG && strstr(err.message, "has none"), "%s", err.message);
    give_area_normals(&m);
    o.normals_level = 1;
    CHECK(ss_shade(&m, &o, &r, NULL, &err) == SS_ERR_ARG && strstr(err.message, "level must be 0"), "%s", err.message);
    o.normals_level = 0;
    o.normals_from = (ss_normals_from)7;
    CHECK(ss_shade(&m, &o, &r, NULL, &err) == SS_ERR_ARG, "unknown source");
    ss_mesh_free(&m);
}

SS_TEST(face_parents_are_each_control_faces_children)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_default_mesh(&m, &err) == SS_OK, "%s", err.message);
    for (int scheme = 0; scheme < 2; scheme++) {
        ss_mesh t = { 0 };
        const ss_mesh *src = &m;
        if (scheme == 1) {
            CHECK(ss_mesh_triangulate(&t, &m, &err) == SS_OK, "%s", err.message);
            src = &t;
        }
        ss_shade_options o = { 0 };
        o.levels = L;
        o.scheme = scheme ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        ss_shade_result r = { 0 };
        CHECK(ss_shade(src, &o, &r, NULL, &err) == SS_OK, "%s", err.message);
        CHECK(r.face_parent != NULL, "face_parent filled");
        uint32_t f = 0;
        for (uint32_t p = 0; p < src->num_faces && r.face_parent; p++) {
            uint32_t k = src->face_start[p + 1] - src->face_start[p];
            uint32_t n = scheme ? 16 : k * 4; /* 4^L triangles, or k 4^(L-1) quads */
            for (uint32_t i = 0; i < n; i++, f++) CHECK(f < r.num_faces && r.face_parent[f] == p, "face %u of %u", f, p);
        }
        CHECK(f == r.num_faces, "%u faces, %u children counted", r.num_faces, f);
        ss_shade_result_free(&r);
        ss_mesh_free(&t);
    }
    ss_mesh_free(&m);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *s = calloc(1 << 20, 1);
    if (s) s[fread(s, 1, (1 << 20) - 1, f)] = 0;
    fclose(f);
    return s;
}

/* Faces written after each "usemtl" line of an OBJ, in order, into n[0..max). */
static int faces_per_material(const char *text, char names[][16], int *n, int max)
{
    int k = -1;
    for (const char *l = text; l && *l; l = strchr(l, '\n'), l = l ? l + 1 : NULL) {
        if (!strncmp(l, "usemtl ", 7) && k + 1 < max) {
            k++;
            sscanf(l + 7, "%15s", names[k]);
            n[k] = 0;
        } else if (!strncmp(l, "f ", 2) && k >= 0) {
            n[k]++;
        }
    }
    return k + 1;
}

SS_TEST(shade_and_subdivide_write_each_child_with_its_material)
{
    const char *dir = cli_tmpdir();
    const char *in = cli_write_file(dir, "m.obj",
                                    "mtllib cube.mtl\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\n"
                                    "v 1 -1 1\nv 1 1 1\nv -1 1 1\no cube\nusemtl red\nf 1 4 3 2\nf 5 6 7 8\n"
                                    "g sides\nusemtl blue\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nusemtl red\nf 4 1 5 8\n");
    char inpath[400], cmd[1200], out[400];
    snprintf(inpath, sizeof inpath, "%s", in);
    snprintf(out, sizeof out, "%s/o.obj", dir);
    static const char *const runs[] = { "subdivide '%s' -o '%s' --levels 2", "shade '%s' -o '%s' --levels 2",
                                        "subdivide '%s' -o '%s' --levels 2 --triangles" };
    for (int i = 0; i < 3; i++) {
        cli_result r;
        snprintf(cmd, sizeof cmd, runs[i], inpath, out);
        CHECK(cli_run(&r, cmd) == 0, "%s: %s", cmd, r.err);
        char *text = slurp(out);
        char names[8][16];
        int n[8];
        int k = faces_per_material(text, names, n, 8);
        int per = i == 2 ? 32 : 16; /* children of a quad at level 2 (as triangles: twice as many) */
        CHECK(k == 3 && !strcmp(names[0], "red") && !strcmp(names[1], "blue") && !strcmp(names[2], "red") &&
                  n[0] == 2 * per && n[1] == 3 * per && n[2] == per,
              "%s: %d runs: %s %d, %s %d", cmd, k, k > 0 ? names[0] : "", k > 0 ? n[0] : 0, k > 1 ? names[1] : "",
              k > 1 ? n[1] : 0);
        CHECK(text && strstr(text, "\nmtllib cube.mtl\n") && strstr(text, "\no cube\n") && strstr(text, "\ng sides\n") &&
                  strstr(text, "\ns 1\n"), "%s: tables", cmd);
        free(text);
    }
    unlink(out);
    unlink(inpath);
    rmdir(dir);
}

int main(void)
{
    SS_RUN(input_normals_equal_to_area_normals_change_nothing);
    SS_RUN(a_changed_input_normal_changes_n_S_exactly_where_it_reaches);
    SS_RUN(split_normals_start_from_the_sum_of_the_corners);
    SS_RUN(input_normals_are_refused_without_normals_or_above_level_0);
    SS_RUN(face_parents_are_each_control_faces_children);
    SS_RUN(shade_and_subdivide_write_each_child_with_its_material);
    SS_TEST_EXIT();
}
