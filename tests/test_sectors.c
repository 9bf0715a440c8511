/* Per-sector shading (shade.h, "Sectors"): the properties of issue 25.  A
 * cube with every edge infinitely sharp shades each face with its own plane;
 * far from creases nothing changes by a bit; n_S never reads across an edge
 * still sharp; semi-sharp sectors merge after ceil(s) levels; without
 * sharpness the result is today's.  Both schemes. */
#include "check.h"
#include "subshade.h"

static void read_obj(const char *text, ss_mesh *m)
{
    ss_error err = { 0 };
    ss_result r = ss_read_obj_memory(text, strlen(text), "s.obj", m, NULL, &err);
    if (r == SS_OK) r = ss_mesh_validate(m, NULL, NULL, &err);
    if (r != SS_OK) {
        fprintf(stderr, "test mesh: %s\n", err.message);
        abort();
    }
}

#define CUBE_V "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
#define CUBE_F "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
#define CUBE_CREASES "t crease 24/12/0 0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7 10 10 10 10 10 10 10 10 10 10 10 10\n"
/* the cube cut into triangles (each quad along its diagonal from its first corner) */
#define TCUBE_F "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n"

static ss_result shade_at(const ss_mesh *m, ss_scheme s, int levels, unsigned fields, int weights_level,
                          ss_shade_result *r)
{
    ss_shade_options o = { 0 };
    o.scheme = s;
    o.levels = levels;
    o.fields = fields;
    o.weights_level = weights_level;
    ss_error err = { 0 };
    ss_result res = ss_shade(m, &o, r, NULL, &err);
    if (res != SS_OK) fprintf(stderr, "shade: %s\n", err.message);
    return res;
}

static ss_result shade(const ss_mesh *m, ss_scheme s, int levels, unsigned fields, ss_shade_result *r)
{
    return shade_at(m, s, levels, fields, SS_SHADE_LEVEL_AUTO, r);
}

/* The normal of the cube face holding the level-L face f: the axis its centre lies furthest along. */
static void face_axis(const ss_shade_result *r, uint32_t f, double n[3])
{
    double c[3] = { 0, 0, 0 };
    uint32_t b = r->face_start[f], e = r->face_start[f + 1];
    for (uint32_t i = b; i < e; i++)
        for (int d = 0; d < 3; d++) c[d] += r->positions[3 * (size_t)r->face_verts[i] + d] / (double)(e - b);
    int best = 0;
    for (int d = 1; d < 3; d++)
        if (fabs(c[d]) > fabs(c[best])) best = d;
    n[0] = n[1] = n[2] = 0.0;
    n[best] = c[best] > 0 ? 1.0 : -1.0;
}

static double dist3(const double *a, const double *b)
{
    return fmax(fabs(a[0] - b[0]), fmax(fabs(a[1] - b[1]), fabs(a[2] - b[2])));
}

static void check_sharp_cube(ss_scheme s, const char *faces)
{
    char text[1024];
    snprintf(text, sizeof text, "%s%s%s", CUBE_V, faces, CUBE_CREASES);
    ss_mesh m = { 0 };
    read_obj(text, &m);
    for (int L = 1; L <= 3; L++) {
        ss_shade_result r = { 0 };
        if (shade(&m, s, L, SS_FIELD_ALL, &r) != SS_OK) {
            CHECK(0, "shade failed");
            break;
        }
        CHECK(r.num_sectors > r.num_vertices && r.corner_sector && r.sector_vertex, "level %d: no sectors", L);
        double worst = 0.0;
        uint32_t bad_c = SS_NONE;
        for (uint32_t f = 0; r.corner_sector && f < r.num_faces; f++) {
            double n[3];
            face_axis(&r, f, n);
            for (uint32_t c = r.face_start[f]; c < r.face_start[f + 1]; c++) {
                uint32_t sc = r.corner_sector[c];
                const double *fields[2 + SS_NUM_APPROACHES] = { r.limit_normals + 3 * (size_t)sc,
                                                                r.subdiv_normals + 3 * (size_t)sc };
                for (int a = 0; a < SS_NUM_APPROACHES; a++) fields[2 + a] = r.blended[a] + 3 * (size_t)sc;
                for (int k = 0; k < 2 + SS_NUM_APPROACHES; k++) {
                    double d = dist3(fields[k], n);
                    if (d > worst) worst = d, bad_c = c;
                }
                CHECK(r.sector_vertex[sc] == r.face_verts[c], "corner %u: sector %u of vertex %u", c, sc,
                      r.sector_vertex[sc]);
            }
        }
        CHECK(worst <= 1e-12, "level %d: a corner's n_L, n_S or n_B is %g off its face normal (corner %u)", L,
              worst, bad_c);
        ss_shade_result_free(&r);
    }
    ss_mesh_free(&m);
}

SS_TEST(sharp_cube_shades_every_face_flat_catmark) { check_sharp_cube(SS_SCHEME_CATMARK, CUBE_F); }
SS_TEST(sharp_cube_shades_every_face_flat_loop) { check_sharp_cube(SS_SCHEME_LOOP, TCUBE_F); }

/* An n x n grid of quads, vertex j*(n+1)+i at (i, j, z(i, j)); tri: each quad cut along its
 * diagonal; diag: the quad at (diag, diag) alone cut (extraordinary vertices for Catmull-Clark);
 * bend: z = 0 for j <= bend and rising beyond, else a gentle bump; extra: appended lines. */
static char *grid_obj(int n, int tri, int diag, int bend, const char *extra)
{
    size_t cap = 64 * (size_t)(n + 1) * (n + 1) + 64 * (size_t)n * n * 2 + strlen(extra) + 1, len = 0;
    char *t = malloc(cap);
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) {
            double z = bend >= 0 ? (j > bend ? 0.5 * (j - bend) + 0.1 * sin(i) : 0.0)
                                 : 0.3 * sin(0.7 * i + 0.2) * cos(0.5 * j) + 0.05 * i * j / n;
            len += (size_t)snprintf(t + len, cap - len, "v %d %d %.17g\n", i, j, z);
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
            if (tri || (i == diag && j == diag))
                len += (size_t)snprintf(t + len, cap - len, "f %d %d %d\nf %d %d %d\n", a, b, c, a, c, d);
            else len += (size_t)snprintf(t + len, cap - len, "f %d %d %d %d\n", a, b, c, d);
        }
    snprintf(t + len, cap - len, "%s", extra);
    return t;
}

static void read_grid(ss_mesh *m, int n, int tri, int diag, int bend, const char *extra)
{
    char *t = grid_obj(n, tri, diag, bend, extra);
    read_obj(t, m);
    free(t);
}

static int same_bits(const double *a, const double *b, size_t n)
{
    return memcmp(a, b, n * sizeof *a) == 0;
}

/* The grid with a crease in one corner against the same grid without: every vertex of level L
 * five control edges or more from the crease gets the same bits in every field. */
static void check_far_unchanged(ss_scheme s)
{
    const int n = 14, tri = s == SS_SCHEME_LOOP;
    ss_mesh plain = { 0 }, creased = { 0 };
    read_grid(&plain, n, tri, 10, -1, "");
    /* edges (0,1)-(1,1)-(2,1)-(3,1) infinitely sharp, (1,1)-(1,2) semi-sharp: darts, creases, a corner */
    read_grid(&creased, n, tri, 10, -1, "t crease 8/4/0 15 16 16 17 17 18 16 31 10 10 10 2.5\n");
    for (int L = 2; L <= 3; L++) {
        ss_shade_result a = { 0 }, b = { 0 };
        /* one K_w for both: A3's is global, and Loop's crease has extraordinary sectors (its
         * darts and ends) that first separate at level 1, where the plain grid's auto is 0 */
        const int kw = s == SS_SCHEME_LOOP ? 1 : SS_SHADE_LEVEL_AUTO;
        if (shade_at(&plain, s, L, SS_FIELD_ALL, kw, &a) != SS_OK ||
            shade_at(&creased, s, L, SS_FIELD_ALL, kw, &b) != SS_OK) {
            CHECK(0, "shade failed");
            ss_shade_result_free(&a);
            ss_shade_result_free(&b);
            break;
        }
        CHECK(b.corner_sector != NULL, "level %d: the crease splits no vertex", L);
        uint32_t checked = 0, bad = 0, first = SS_NONE;
        for (uint32_t v = 0; v < a.num_vertices; v++) {
            const double *p = a.positions + 3 * (size_t)v;
            if (p[0] < 8.0) continue;
            checked++;
            int ok = same_bits(a.positions + 3 * (size_t)v, b.positions + 3 * (size_t)v, 3) &&
                     same_bits(a.limit_normals + 3 * (size_t)v, b.limit_normals + 3 * (size_t)v, 3) &&
                     same_bits(a.subdiv_normals + 3 * (size_t)v, b.subdiv_normals + 3 * (size_t)v, 3);
            for (int k = 0; k < SS_NUM_APPROACHES; k++)
                ok = ok && same_bits(a.weight[k] + v, b.weight[k] + v, 1) &&
                     same_bits(a.blended[k] + 3 * (size_t)v, b.blended[k] + 3 * (size_t)v, 3);
            if (!ok && bad++ == 0) first = v;
        }
        CHECK(checked > 100 && bad == 0, "level %d: %u of %u far vertices changed (first %u)", L, bad, checked, first);
        /* the approaches' weights do reach the far side: the test compares blends, not copies of n_L */
        double wsum = 0;
        for (uint32_t v = 0; v < a.num_vertices; v++) wsum += a.weight[SS_APPROACH_A4][v];
        CHECK(wsum > 1.0, "level %d: no blend weight near the extraordinary vertices (%g)", L, wsum);
        ss_shade_result_free(&a);
        ss_shade_result_free(&b);
    }
    ss_mesh_free(&plain);
    ss_mesh_free(&creased);
}

SS_TEST(far_from_creases_nothing_changes_catmark) { check_far_unchanged(SS_SCHEME_CATMARK); }
SS_TEST(far_from_creases_nothing_changes_loop) { check_far_unchanged(SS_SCHEME_LOOP); }

/* A plane z = 0 (rows j <= 4) meets a bent part along an infinitely sharp crease (row 4):
 * on the flat side every sector's n_S, n_L and n_B is exactly up, so nothing was averaged in
 * from the other side; on the other side n_S is not up. */
static void check_no_mixing(ss_scheme s)
{
    const int n = 8, tri = s == SS_SCHEME_LOOP;
    char crease[512];
    size_t len = (size_t)snprintf(crease, sizeof crease, "t crease %d/%d/0", 2 * n, 1);
    for (int i = 0; i < n; i++) len += (size_t)snprintf(crease + len, sizeof crease - len, " %d %d", 4 * (n + 1) + i, 4 * (n + 1) + i + 1);
    snprintf(crease + len, sizeof crease - len, " 10\n");
    ss_mesh m = { 0 };
    read_grid(&m, n, tri, -1, 4, crease);
    for (int K = 0; K <= 1; K++) {
        ss_shade_options o = { 0 };
        o.scheme = s;
        o.levels = 3;
        o.normals_level = K;
        o.fields = SS_FIELD_ALL;
        o.weights_level = SS_SHADE_LEVEL_AUTO;
        ss_shade_result r = { 0 };
        ss_error err = { 0 };
        if (ss_shade(&m, &o, &r, NULL, &err) != SS_OK || !r.corner_sector) {
            CHECK(0, "shade: %s (or no sectors)", err.message);
            ss_shade_result_free(&r);
            break;
        }
        double worst = 0, other = 1;
        const double up[3] = { 0, 0, 1 };
        for (uint32_t f = 0; f < r.num_faces; f++) {
            double cy = 0;
            uint32_t b = r.face_start[f], e = r.face_start[f + 1];
            for (uint32_t c = b; c < e; c++) cy += r.positions[3 * (size_t)r.face_verts[c] + 1] / (double)(e - b);
            for (uint32_t c = b; c < e; c++) {
                uint32_t sc = r.corner_sector[c];
                if (cy < 4.0) {
                    worst = fmax(worst, dist3(r.subdiv_normals + 3 * (size_t)sc, up));
                    worst = fmax(worst, dist3(r.limit_normals + 3 * (size_t)sc, up));
                    for (int a = 0; a < SS_NUM_APPROACHES; a++) worst = fmax(worst, dist3(r.blended[a] + 3 * (size_t)sc, up));
                } else {
                    other = fmin(other, r.subdiv_normals[3 * (size_t)sc + 2]);
                }
            }
        }
        CHECK(worst <= 1e-12, "K_n %d: a flat-side normal is %g off up", K, worst);
        CHECK(other < 0.95, "K_n %d: the bent side looks flat (n_S z >= %g)", K, other);
        ss_shade_result_free(&r);
    }
    ss_mesh_free(&m);
}

SS_TEST(subdivided_normals_never_cross_a_sharp_edge_catmark) { check_no_mixing(SS_SCHEME_CATMARK); }
SS_TEST(subdivided_normals_never_cross_a_sharp_edge_loop) { check_no_mixing(SS_SCHEME_LOOP); }

/* An edge of sharpness s splits its vertices at level L exactly while s - L > 0: the sectors
 * merge after ceil(s) levels. */
static void check_merge(ss_scheme s)
{
    const float sharp[] = { 0.5f, 1.0f, 1.5f, 2.0f, 2.7f };
    for (size_t q = 0; q < sizeof sharp / sizeof *sharp; q++) {
        char crease[128];
        /* along row 2 of a 6 x 6 grid, from column 1 to 5 */
        snprintf(crease, sizeof crease, "t crease 8/4/0 15 16 16 17 17 18 18 19 %g %g %g %g\n", sharp[q], sharp[q],
                 sharp[q], sharp[q]);
        ss_mesh m = { 0 };
        read_grid(&m, 6, s == SS_SCHEME_LOOP, -1, -1, crease);
        for (int L = 1; L <= 4; L++) {
            ss_shade_result r = { 0 };
            if (shade(&m, s, L, SS_FIELD_NL | SS_FIELD_NS | SS_FIELD_A4, &r) != SS_OK) {
                CHECK(0, "shade failed");
                break;
            }
            int split = r.num_sectors > r.num_vertices, want = (double)L < ceil((double)sharp[q]);
            CHECK(split == want, "s = %g, level %d: split %d, want %d", sharp[q], L, split, want);
            CHECK(split == (r.corner_sector != NULL) && split == (r.sector_vertex != NULL),
                  "s = %g, level %d: sector arrays do not match num_sectors", sharp[q], L);
            ss_shade_result_free(&r);
        }
        ss_mesh_free(&m);
    }
}

SS_TEST(semi_sharp_sectors_merge_after_ceil_s_levels_catmark) { check_merge(SS_SCHEME_CATMARK); }
SS_TEST(semi_sharp_sectors_merge_after_ceil_s_levels_loop) { check_merge(SS_SCHEME_LOOP); }

/* Tags of sharpness 0 everywhere: the result of the untagged mesh, bit for bit. */
static void check_zero_tags(ss_scheme s)
{
    ss_mesh plain = { 0 }, tagged = { 0 };
    read_grid(&plain, 6, s == SS_SCHEME_LOOP, 3, -1, "");
    read_grid(&tagged, 6, s == SS_SCHEME_LOOP, 3, -1, "t crease 4/2/0 15 16 16 17 0 0\nt corner 1/1/0 20 0\n");
    ss_shade_result a = { 0 }, b = { 0 };
    if (shade(&plain, s, 3, SS_FIELD_ALL, &a) == SS_OK && shade(&tagged, s, 3, SS_FIELD_ALL, &b) == SS_OK) {
        size_t n = a.num_vertices;
        int ok = a.num_vertices == b.num_vertices && b.num_sectors == b.num_vertices && !b.corner_sector &&
                 same_bits(a.positions, b.positions, 3 * n) && same_bits(a.limit_normals, b.limit_normals, 3 * n) &&
                 same_bits(a.subdiv_normals, b.subdiv_normals, 3 * n);
        for (int k = 0; k < SS_NUM_APPROACHES && ok; k++)
            ok = same_bits(a.weight[k], b.weight[k], n) && same_bits(a.blended[k], b.blended[k], 3 * n);
        CHECK(ok, "sharpness 0 tags change the result");
    } else {
        CHECK(0, "shade failed");
    }
    ss_shade_result_free(&a);
    ss_shade_result_free(&b);
    ss_mesh_free(&plain);
    ss_mesh_free(&tagged);
}

SS_TEST(without_sharpness_the_result_is_unchanged_catmark) { check_zero_tags(SS_SCHEME_CATMARK); }
SS_TEST(without_sharpness_the_result_is_unchanged_loop) { check_zero_tags(SS_SCHEME_LOOP); }

/* The weight rule (shade.h, "Sectors"): A4's b^p at the sectors of control vertex v, level 3. */
static int sector_weights_of(const ss_mesh *m, ss_sharp_weights how, uint32_t v, double *w, int max)
{
    ss_shade_options o = { 0 };
    o.levels = 3;
    o.fields = SS_FIELD_A4;
    o.sharp_weights = how;
    ss_shade_result r = { 0 };
    ss_error err = { 0 };
    if (ss_shade(m, &o, &r, NULL, &err) != SS_OK) {
        fprintf(stderr, "shade: %s\n", err.message);
        return -1;
    }
    int n = 0;
    for (uint32_t sc = 0; sc < r.num_sectors && n < max; sc++)
        if ((r.sector_vertex ? r.sector_vertex[sc] : sc) == v) w[n++] = r.weight[SS_APPROACH_A4][sc];
    ss_shade_result_free(&r);
    return n;
}

SS_TEST(sharp_weight_rules_per_sector)
{
    /* 6 x 6 grid, vertex 17 = (3, 2), 24 = (3, 3) */
    ss_mesh m = { 0 };
    double w[4];
    /* a crease straight across: two faces on each side, regular for Catmull-Clark */
    read_grid(&m, 6, 0, -1, -1, "t crease 12/6/0 21 22 22 23 23 24 24 25 25 26 26 27 10 10 10 10 10 10\n");
    /* theory, regular (valence 4), zero: no weight; boundary (valence 4, not 3): both sides */
    const double want_crease[4] = { 0, 0, 1, 0 };
    for (int how = 0; how < 4; how++) {
        int n = sector_weights_of(&m, (ss_sharp_weights)how, 24, w, 4);
        CHECK(n == 2 && fabs(w[0] - want_crease[how]) <= 1e-12 && fabs(w[1] - want_crease[how]) <= 1e-12,
              "rule %d: a regular crease got weights %d: %g %g", how, n, w[0], w[1]);
    }
    ss_mesh_free(&m);
    /* a crease from the boundary ending at vertex 24: a dart, extraordinary by Theorem 1 and as a
     * boundary vertex of valence 4 */
    read_grid(&m, 6, 0, -1, -1, "t crease 6/3/0 21 22 22 23 23 24 10 10 10\n");
    const double want_dart[4] = { 1, 0, 1, 0 };
    for (int how = 0; how < 4; how++) {
        int n = sector_weights_of(&m, (ss_sharp_weights)how, 24, w, 4);
        CHECK(n == 1 && fabs(w[0] - want_dart[how]) <= 1e-12, "rule %d: the dart's weight %g, want %g", how, n == 1 ? w[0] : -1,
              want_dart[how]);
    }
    ss_mesh_free(&m);
    /* a crease turning at vertex 24 ((2,3) -> (3,3) -> (3,4)): sectors of 1 and 3 faces */
    read_grid(&m, 6, 0, -1, -1, "t crease 12/6/0 21 22 22 23 23 24 24 31 31 38 38 45 10 10 10 10 10 10\n");
    for (int how = 0; how < 4; how++) {
        int n = sector_weights_of(&m, (ss_sharp_weights)how, 24, w, 4);
        if (n != 2) {
            CHECK(0, "rule %d: %d sectors at the turn", how, n);
            continue;
        }
        double lo = fmin(w[0], w[1]), hi = fmax(w[0], w[1]);
        /* theory (sectors of 1 and 3 faces), boundary (valence 4): both extraordinary;
         * regular (valence 4), zero: neither */
        double want_lo = how == 0 || how == 2 ? 1.0 : 0.0, want_hi = want_lo;
        CHECK(fabs(lo - want_lo) <= 1e-12 && fabs(hi - want_hi) <= 1e-12, "rule %d: weights %g %g, want %g %g", how, lo, hi, want_lo, want_hi);
    }
    ss_mesh_free(&m);
}

/* At a crease, the sector on the side OpenSubdiv's limit tangents take (ss_limit_eval, checked
 * against OpenSubdiv in test_osd) gets that very normal; the other side a normal of its own. */
static void check_crease_sides(ss_scheme s)
{
    const int n = 8, L = 3;
    char crease[512];
    size_t len = (size_t)snprintf(crease, sizeof crease, "t crease %d/%d/0", 2 * n, 1);
    for (int i = 0; i < n; i++)
        len += (size_t)snprintf(crease + len, sizeof crease - len, " %d %d", 4 * (n + 1) + i, 4 * (n + 1) + i + 1);
    snprintf(crease + len, sizeof crease - len, " 10\n");
    ss_mesh m = { 0 };
    read_grid(&m, n, s == SS_SCHEME_LOOP, -1, 4, crease);
    ss_refiner r = { 0 };
    ss_refine_options ro = { 0 };
    ro.scheme = s;
    ro.levels = L;
    ss_error err = { 0 };
    ss_shade_result sh = { 0 };
    if (ss_refiner_build(&r, &m, &ro, &err) != SS_OK || shade(&m, s, L, SS_FIELD_NL, &sh) != SS_OK) {
        CHECK(0, "refine or shade: %s", err.message);
        ss_refiner_free(&r);
        ss_mesh_free(&m);
        return;
    }
    double *pts = NULL, *nrm = malloc(3 * (size_t)sh.num_vertices * sizeof *nrm);
    ss_refine_data(&r, 0, L, m.positions, 3, &pts, &err);
    ss_limit_desc d = { 0 };
    d.points = pts;
    d.normal = nrm;
    CHECK(pts && ss_limit_eval(&r, &d, &err) == SS_OK, "limit: %s", err.message);
    uint32_t creases = 0, bad = 0;
    for (uint32_t v = 0; pts && v < sh.num_vertices; v++) {
        double x = sh.positions[3 * (size_t)v];
        if (x < 1e-9 || x > n - 1e-9) continue; /* the crease's ends on the boundary are corners */
        double best = 1e9, other = 0;
        int k = 0;
        for (uint32_t sc = 0; sc < sh.num_sectors; sc++) {
            if ((sh.sector_vertex ? sh.sector_vertex[sc] : sc) != v) continue;
            double dd = dist3(sh.limit_normals + 3 * (size_t)sc, nrm + 3 * (size_t)v);
            other = fmax(other, dd);
            best = fmin(best, dd);
            k++;
        }
        if (k < 2) continue;
        creases++;
        if (!(best <= 1e-12 && other > 0.1)) bad++;
    }
    CHECK(creases >= (uint32_t)(8 << (L - 1)) - 1 && bad == 0,
          "%u of %u crease vertices without OpenSubdiv's side and a side of their own", bad, creases);
    free(pts);
    free(nrm);
    ss_shade_result_free(&sh);
    ss_refiner_free(&r);
    ss_mesh_free(&m);
}

SS_TEST(crease_sides_one_is_opensubdivs_catmark) { check_crease_sides(SS_SCHEME_CATMARK); }
SS_TEST(crease_sides_one_is_opensubdivs_loop) { check_crease_sides(SS_SCHEME_LOOP); }

/* A3 per sector: the sharp cube's valence-3 corners are single-face corners, regular for the
 * blend, so nothing blocks A3 at weights level 0 (auto picks it, and its weights are 0, n_B the
 * face normals); ssss's "sharp is regular" keeps the valence rule and still fails there. */
static void check_a3_sharp_cube(ss_scheme s)
{
    char text[1024];
    const char *diagonals = "t crease 12/6/0 0 2 4 6 0 5 1 6 2 7 3 4 10 10 10 10 10 10\n";
    snprintf(text, sizeof text, "%s%s%s%s", CUBE_V, s == SS_SCHEME_LOOP ? TCUBE_F : CUBE_F, CUBE_CREASES,
             s == SS_SCHEME_LOOP ? diagonals : "");
    ss_mesh m = { 0 };
    read_obj(text, &m);
    for (int k = 0; k < 3; k++) {
        ss_shade_options o = { 0 };
        o.scheme = s;
        o.levels = 2;
        o.fields = SS_FIELD_A3;
        o.weights_level = k == 1 ? SS_SHADE_LEVEL_AUTO : 0;
        o.sharp_weights = k == 2 ? SS_SHARP_WEIGHTS_REGULAR : SS_SHARP_WEIGHTS_THEORY;
        ss_shade_result r = { 0 };
        ss_error err = { 0 };
        ss_result res = ss_shade(&m, &o, &r, NULL, &err);
        if (k == 2) {
            CHECK(res == SS_ERR_ARG && strstr(err.message, "A3"), "sharp is regular: A3 at level 0 gave %d (%s)",
                  res, err.message);
            continue;
        }
        CHECK(res == SS_OK, "case %d: A3 at level 0 refused: %s", k, err.message);
        if (res != SS_OK) continue;
        CHECK(r.weights_level[SS_APPROACH_A3] == 0, "case %d: A3 used level %d", k, r.weights_level[SS_APPROACH_A3]);
        double hi = 0.0, worst = 0.0;
        for (uint32_t sc = 0; sc < r.num_sectors; sc++) hi = fmax(hi, r.weight[SS_APPROACH_A3][sc]);
        for (uint32_t f = 0; r.corner_sector && f < r.num_faces; f++) {
            double n[3];
            face_axis(&r, f, n);
            for (uint32_t c = r.face_start[f]; c < r.face_start[f + 1]; c++)
                worst = fmax(worst, dist3(r.blended[SS_APPROACH_A3] + 3 * (size_t)r.corner_sector[c], n));
        }
        CHECK(hi == 0.0 && worst <= 1e-12, "case %d: A3 weight up to %g, n_B %g off the face normals", k, hi, worst);
        ss_shade_result_free(&r);
    }
    ss_mesh_free(&m);
}
SS_TEST(a3_works_at_level_0_on_the_sharp_cube_catmark) { check_a3_sharp_cube(SS_SCHEME_CATMARK); }
SS_TEST(a3_works_at_level_0_on_the_sharp_cube_loop) { check_a3_sharp_cube(SS_SCHEME_LOOP); }

/* A smooth mesh's A3 is the paper's, bit for bit: at level K_w (auto: 1 for the cube, whose faces
 * hold several EVs at level 0) the EV indicator taken to the limit gives w_n, and 1/w_n at the EVs
 * taken to the limit through the same public stencils gives b. */
static void check_a3_smooth(ss_scheme s)
{
    char text[1024];
    snprintf(text, sizeof text, "%s%s", CUBE_V, s == SS_SCHEME_LOOP ? TCUBE_F : CUBE_F);
    ss_mesh m = { 0 };
    read_obj(text, &m);
    const int L = 3, K = 1;
    ss_shade_result r = { 0 };
    ss_refiner rf = { 0 };
    ss_limit_stencils ls = { 0 };
    ss_refine_options ro = { s, SS_BOUNDARY_CORNER, L, 1, 0, 0 };
    ss_error err = { 0 };
    double *ind = NULL, *w = NULL, *b = NULL;
    if (shade(&m, s, L, SS_FIELD_A3, &r) != SS_OK || ss_refiner_build(&rf, &m, &ro, &err) != SS_OK ||
        ss_limit_stencils_build_refined(&ls, &rf, 1, &err) != SS_OK) {
        CHECK(0, "setup: %s", err.message);
        goto done;
    }
    CHECK(r.weights_level[SS_APPROACH_A3] == K, "A3 auto chose level %d", r.weights_level[SS_APPROACH_A3]);
    ss_topology *t = &rf.level[K];
    ss_topology_mark_extraordinary(t, s);
    uint32_t nk = t->num_vertices, nv = rf.level[L].num_vertices;
    ind = calloc(nk, sizeof *ind);
    w = calloc(nv, sizeof *w);
    b = calloc(nv, sizeof *b);
    double *fine = NULL;
    for (int pass = 0; pass < 2; pass++) {
        for (uint32_t v = 0; v < nk; v++)
            ind[v] = !(t->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) ? 0.0 : pass ? 1.0 / w[v] : 1.0;
        if (ss_refine_data(&rf, K, L, ind, 1, &fine, &err) != SS_OK) {
            CHECK(0, "refine: %s", err.message);
            goto done;
        }
        ss_stencils_apply(ls.position, fine, 1, pass ? b : w, 1, 1, 1);
        free(fine);
        fine = NULL;
    }
    uint32_t bad = 0;
    for (uint32_t v = 0; v < nv; v++) {
        double want = b[v] < 0 ? 0 : b[v] > 1 ? 1 : b[v];
        bad += memcmp(&want, &r.weight[SS_APPROACH_A3][v], sizeof want) != 0;
    }
    CHECK(r.num_sectors == nv && bad == 0, "%u of %u A3 weights differ from 1/w_n taken to the limit", bad, nv);
done:
    free(ind);
    free(w);
    free(b);
    ss_limit_stencils_free(&ls);
    ss_refiner_free(&rf);
    ss_shade_result_free(&r);
    ss_mesh_free(&m);
}
SS_TEST(a3_of_a_smooth_mesh_is_unchanged_catmark) { check_a3_smooth(SS_SCHEME_CATMARK); }
SS_TEST(a3_of_a_smooth_mesh_is_unchanged_loop) { check_a3_smooth(SS_SCHEME_LOOP); }

/* The sectors' fields are the same bits for any thread count. */
/* Corners of one face are regular for the blend in both schemes (Loop's: mu = 1/8 < lambda^2, shade.h
 * "Sectors"): a cube with every edge sharp, its triangles' diagonals too for Loop, has no weight
 * anywhere by the theory, while ssss's "sharp is regular" weights its valence-3 corners. */
static void check_single_face_corners(ss_scheme s)
{
    char text[1024];
    const char *diagonals = "t crease 12/6/0 0 2 4 6 0 5 1 6 2 7 3 4 10 10 10 10 10 10\n";
    snprintf(text, sizeof text, "%s%s%s%s", CUBE_V, s == SS_SCHEME_LOOP ? TCUBE_F : CUBE_F, CUBE_CREASES,
             s == SS_SCHEME_LOOP ? diagonals : "");
    ss_mesh m = { 0 };
    read_obj(text, &m);
    for (int how = 0; how < 2; how++) {
        ss_shade_options o = { 0 };
        o.scheme = s;
        o.levels = 2;
        o.fields = SS_FIELD_A4;
        o.sharp_weights = how ? SS_SHARP_WEIGHTS_REGULAR : SS_SHARP_WEIGHTS_THEORY;
        ss_shade_result r = { 0 };
        ss_error err = { 0 };
        if (ss_shade(&m, &o, &r, NULL, &err) != SS_OK) {
            CHECK(0, "shade: %s", err.message);
            continue;
        }
        double hi = 0.0;
        for (uint32_t sc = 0; sc < r.num_sectors; sc++) hi = fmax(hi, r.weight[SS_APPROACH_A4][sc]);
        CHECK(how ? hi == 1.0 : hi == 0.0, "rule %d: the largest weight is %g", how, hi);
        ss_shade_result_free(&r);
    }
    ss_mesh_free(&m);
}
SS_TEST(single_face_corners_need_no_blend_catmark) { check_single_face_corners(SS_SCHEME_CATMARK); }
SS_TEST(single_face_corners_need_no_blend_loop) { check_single_face_corners(SS_SCHEME_LOOP); }

SS_TEST(sector_fields_do_not_depend_on_threads)
{
    ss_mesh m = { 0 };
    read_grid(&m, 10, 0, 4, -1, "t crease 8/4/0 23 24 24 25 25 26 24 35 10 10 10 1.5\n");
    ss_shade_result r[2] = { { 0 }, { 0 } };
    int ok = 1;
    for (int k = 0; k < 2; k++) {
        ss_shade_options o = { 0 };
        o.levels = 3;
        o.fields = SS_FIELD_ALL;
        o.weights_level = SS_SHADE_LEVEL_AUTO;
        o.average = SS_AVERAGE_SPHERICAL;
        o.threads = k ? 3 : 1;
        ss_error err = { 0 };
        ok = ok && ss_shade(&m, &o, &r[k], NULL, &err) == SS_OK;
    }
    CHECK(ok && r[0].num_sectors == r[1].num_sectors && r[0].num_sectors > r[0].num_vertices, "shade failed or no sectors");
    if (ok && r[0].num_sectors == r[1].num_sectors) {
        size_t n = r[0].num_sectors;
        int same = same_bits(r[0].limit_normals, r[1].limit_normals, 3 * n) &&
                   same_bits(r[0].subdiv_normals, r[1].subdiv_normals, 3 * n);
        for (int a = 0; a < SS_NUM_APPROACHES; a++)
            same = same && same_bits(r[0].weight[a], r[1].weight[a], n) && same_bits(r[0].blended[a], r[1].blended[a], 3 * n);
        CHECK(same, "1 and 3 threads differ");
    }
    ss_shade_result_free(&r[0]);
    ss_shade_result_free(&r[1]);
    ss_mesh_free(&m);
}

int main(void)
{
    SS_RUN(sharp_cube_shades_every_face_flat_catmark);
    SS_RUN(sharp_cube_shades_every_face_flat_loop);
    SS_RUN(far_from_creases_nothing_changes_catmark);
    SS_RUN(far_from_creases_nothing_changes_loop);
    SS_RUN(subdivided_normals_never_cross_a_sharp_edge_catmark);
    SS_RUN(subdivided_normals_never_cross_a_sharp_edge_loop);
    SS_RUN(semi_sharp_sectors_merge_after_ceil_s_levels_catmark);
    SS_RUN(semi_sharp_sectors_merge_after_ceil_s_levels_loop);
    SS_RUN(without_sharpness_the_result_is_unchanged_catmark);
    SS_RUN(without_sharpness_the_result_is_unchanged_loop);
    SS_RUN(sharp_weight_rules_per_sector);
    SS_RUN(single_face_corners_need_no_blend_catmark);
    SS_RUN(single_face_corners_need_no_blend_loop);
    SS_RUN(a3_works_at_level_0_on_the_sharp_cube_catmark);
    SS_RUN(a3_works_at_level_0_on_the_sharp_cube_loop);
    SS_RUN(a3_of_a_smooth_mesh_is_unchanged_catmark);
    SS_RUN(a3_of_a_smooth_mesh_is_unchanged_loop);
    SS_RUN(sector_fields_do_not_depend_on_threads);
    SS_RUN(crease_sides_one_is_opensubdivs_catmark);
    SS_RUN(crease_sides_one_is_opensubdivs_loop);
    SS_TEST_EXIT();
}
