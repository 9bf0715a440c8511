/* Measured smoothness (issue 5): Theorem 1 on meshes built in code.
 *   - a generic (deterministically jittered, not symmetric) Catmull-Clark
 *     valence-8 point: n_L's growth factor exceeds 1 and rises towards
 *     mu/lambda^2 with the level; n_B of A4 with p = 1 does not grow (nor
 *     n_S, A3); A2 (b = w_n at the EP) grows like n_L - the paper's point;
 *   - the same for Loop;
 *   - a rotationally symmetric mesh hides the mu mode: n_L's growth then
 *     settles at another eigenvalue (mode 0) and the result says so;
 *   - a mesh without extraordinary vertices is not an error;
 *   - bad options in the library and the CLI (exit status 2). */
#include "check.h"
#include "subshade.h"
#include "support/cli_run.h"
#include "support/shapes.h"

#include <stdint.h>

/* A star of valence n (3 rings) on the surface z = a (x^2 - y^2) + c (x^2 + y^2)
 * - the saddle part excites the mode-2 (mu) eigenvector - plus a jitter of
 * amplitude j on every coordinate (0: rotationally symmetric when a = 0). */
static int star(ss_mesh *m, ss_scheme s, uint32_t n, double a, double c, double j)
{
    ss_error e = { 0 };
    if (ss_eigen_star_mesh(m, s, n, 3, NULL, &e) != SS_OK) {
        fprintf(stderr, "  star mesh: %s\n", e.message);
        return 0;
    }
    for (uint32_t v = 0; v < m->num_vertices; v++) {
        double *p = m->positions + 3 * (size_t)v, x = p[0], y = p[1];
        p[2] = a * (x * x - y * y) + c * (x * x + y * y);
        for (int k = 0; k < 3; k++) p[k] += j * sst_noise(17, 3 * (uint64_t)v + k);
    }
    return 1;
}

static const ss_smooth_point *centre(const ss_smooth_result *r)
{
    for (uint32_t i = 0; i < r->num_points; i++)
        if (r->points[i].vertex == 0) return &r->points[i];
    return NULL;
}

static int measure(const ss_mesh *m, ss_scheme s, int from, int to, ss_smooth_result *r)
{
    ss_smooth_options o = { 0 };
    o.shade.scheme = s;
    o.from = from;
    o.to = to;
    ss_error e = { 0 };
    ss_result rc = ss_smooth_measure(m, &o, r, NULL, &e);
    if (rc != SS_OK) fprintf(stderr, "  ss_smooth_measure: %s\n", e.message);
    return rc == SS_OK;
}

static void generic_case(ss_scheme s)
{
    ss_mesh m = { 0 };
    ss_smooth_result r = { 0 };
    if (!star(&m, s, 8, 0.1, 0.03, 0.075) || !measure(&m, s, 3, 6, &r)) {
        CHECK(0, "setup failed");
        ss_mesh_free(&m);
        return;
    }
    const ss_smooth_point *p = centre(&r);
    CHECK(p != NULL, "the valence-8 point was not measured");
    if (p) {
        int nl = r.to - r.from + 1;
        double want = p->expected;
        CHECK(fabs(want - p->mu / (p->lambda * p->lambda)) < 1e-15 && want > 1.2,
              "expected growth %.17g", want);
        for (int i = 1; i < nl; i++) {
            double g = p->growth[SS_SMOOTH_NL][i];
            CHECK(g > 1.0, "n_L growth %d->%d = %.6f is not above 1", r.from + i - 1, r.from + i, g);
            CHECK(g < want + 0.01, "n_L growth %.6f overshoots mu/lambda^2 = %.6f", g, want);
            if (i > 1)
                CHECK(g > p->growth[SS_SMOOTH_NL][i - 1], "n_L growth does not rise: %.6f after %.6f", g,
                      p->growth[SS_SMOOTH_NL][i - 1]);
        }
        double last = p->growth[SS_SMOOTH_NL][nl - 1];
        CHECK(last > 0.95 * want, "n_L growth %.6f is not near mu/lambda^2 = %.6f", last, want);
        CHECK(p->not_c1[SS_SMOOTH_NL], "n_L not flagged");
        CHECK(!p->other_eigenvalue[SS_SMOOTH_NL], "generic mesh: n_L attributed to another eigenvalue");
        CHECK(fabs(p->nearest[SS_SMOOTH_NL] - p->mu) < 1e-12, "n_L's rate is nearest %.6f, not mu",
              p->nearest[SS_SMOOTH_NL]);
        static const int bounded[] = { SS_SMOOTH_NS, SS_SMOOTH_A3, SS_SMOOTH_A4 };
        for (int k = 0; k < 3; k++) {
            int f = bounded[k];
            CHECK(r.have[f], "%s not computed", ss_smooth_field_name((ss_smooth_field)f));
            for (int i = 1; i < nl; i++)
                CHECK(p->growth[f][i] < 1.02, "%s grows %d->%d by %.6f",
                      ss_smooth_field_name((ss_smooth_field)f), r.from + i - 1, r.from + i, p->growth[f][i]);
            CHECK(!p->not_c1[f], "%s flagged not C1", ss_smooth_field_name((ss_smooth_field)f));
        }
        /* A2: b(EP) = w_n < 1 leaves (1 - w_n) n_L's divergence in n_B */
        CHECK(p->not_c1[SS_SMOOTH_A2] && p->growth[SS_SMOOTH_A2][nl - 1] > 1.1,
              "A2 growth %.6f should follow n_L's", p->growth[SS_SMOOTH_A2][nl - 1]);
    }
    ss_smooth_free(&r);
    ss_mesh_free(&m);
}

SS_TEST(generic_catmark_valence8) { generic_case(SS_SCHEME_CATMARK); }
SS_TEST(generic_loop_valence8) { generic_case(SS_SCHEME_LOOP); }

/* p = 1 is the paper's default; check it explicitly with A4 at another
 * valence and a larger p for good measure. */
SS_TEST(a4_bounded_for_p_at_least_one)
{
    static const double ps[] = { 1.0, 2.0 };
    for (int k = 0; k < 2; k++) {
        ss_mesh m = { 0 };
        ss_smooth_result r = { 0 };
        ss_smooth_options o = { 0 };
        o.shade.p = ps[k];
        o.from = 3;
        o.to = 5;
        ss_error e = { 0 };
        if (!star(&m, SS_SCHEME_CATMARK, 5, 0.1, 0.0, 0.075) || ss_smooth_measure(&m, &o, &r, NULL, &e)) {
            CHECK(0, "setup: %s", e.message);
            ss_mesh_free(&m);
            continue;
        }
        const ss_smooth_point *p = centre(&r);
        CHECK(p && !p->not_c1[SS_SMOOTH_A4], "A4 with p = %g flagged", ps[k]);
        CHECK(p && p->not_c1[SS_SMOOTH_NL], "n_L at valence 5 should grow (mu/lambda^2 = %.4f)",
              p ? p->expected : 0.0);
        ss_smooth_free(&r);
        ss_mesh_free(&m);
    }
}

SS_TEST(symmetric_mesh_hides_mu_mode)
{
    ss_mesh m = { 0 };
    ss_smooth_result r = { 0 };
    if (!star(&m, SS_SCHEME_CATMARK, 8, 0.0, 0.1, 0.0) || !measure(&m, SS_SCHEME_CATMARK, 3, 6, &r)) {
        CHECK(0, "setup failed");
        ss_mesh_free(&m);
        return;
    }
    const ss_smooth_point *p = centre(&r);
    CHECK(p != NULL, "no centre point");
    if (p) {
        int nl = r.to - r.from + 1;
        double last = p->growth[SS_SMOOTH_NL][nl - 1];
        CHECK(last < p->expected - 0.05, "symmetric n_L growth %.6f should stay below mu/lambda^2 %.6f",
              last, p->expected);
        CHECK(p->other_eigenvalue[SS_SMOOTH_NL], "not reported as governed by another eigenvalue");
        CHECK(p->nearest_mode[SS_SMOOTH_NL] == 0, "governing mode %d, expected 0",
              p->nearest_mode[SS_SMOOTH_NL]);
        CHECK(fabs(p->implied[SS_SMOOTH_NL] - p->nearest[SS_SMOOTH_NL]) < 0.01 * p->nearest[SS_SMOOTH_NL],
              "implied %.6f vs eigenvalue %.6f", p->implied[SS_SMOOTH_NL], p->nearest[SS_SMOOTH_NL]);
        CHECK(!p->not_c1[SS_SMOOTH_A4], "A4 flagged on the symmetric mesh");
    }
    ss_smooth_free(&r);
    ss_mesh_free(&m);
}

SS_TEST(no_extraordinary_vertices)
{
    ss_mesh m = { 0 };
    sst_grid(&m, 4, 4, 0);
    ss_smooth_result r = { 0 };
    CHECK(measure(&m, SS_SCHEME_CATMARK, 2, 3, &r), "a regular grid must not fail");
    CHECK(r.num_points == 0, "%u points on a regular grid", r.num_points);
    ss_smooth_free(&r);
    ss_mesh_free(&m);
}

SS_TEST(library_bad_options)
{
    ss_mesh m = { 0 };
    sst_grid(&m, 2, 2, 0);
    ss_smooth_result r = { 0 };
    ss_smooth_options o = { 0 };
    ss_error e = { 0 };
    o.from = 5;
    o.to = 4;
    CHECK(ss_smooth_measure(&m, &o, &r, NULL, &e) == SS_ERR_ARG, "to below from");
    CHECK(strstr(e.message, "to level") != NULL, "message: %s", e.message);
    o.from = 3;
    o.to = SS_MAX_LEVEL + 1;
    CHECK(ss_smooth_measure(&m, &o, &r, NULL, &e) == SS_ERR_ARG, "to above the deepest level");
    o.to = 5;
    o.tol = -1;
    CHECK(ss_smooth_measure(&m, &o, &r, NULL, &e) == SS_ERR_ARG, "negative tolerance");
    o.tol = 0;
    o.shade.p = -1;
    CHECK(ss_smooth_measure(&m, &o, &r, NULL, &e) == SS_ERR_ARG, "p = -1 accepted");
    CHECK(r.points == NULL, "failed result left non-empty");
    ss_mesh_free(&m);
}

/* A cube: eight valence-3 EVs, each face holding four - A3 cannot be
 * initialised at level 0; the other fields are still measured. */
SS_TEST(a3_skipped_when_evs_share_faces)
{
    static const double pos[8][3] = { {0,0,0}, {1,0,0}, {1,1,0}, {0,1,0}, {0,0,1}, {1,0,1}, {1,1,1}, {0,1,1} };
    static const uint32_t quads[6][4] = { {0,3,2,1}, {4,5,6,7}, {0,1,5,4}, {1,2,6,5}, {2,3,7,6}, {3,0,4,7} };
    ss_mesh m = { 0 };
    ss_error e = { 0 };
    if (ss_mesh_alloc(&m, 8, 6, 24, &e) != SS_OK) { CHECK(0, "%s", e.message); return; }
    memcpy(m.positions, pos, sizeof pos);
    for (uint32_t f = 0; f < 6; f++) {
        m.face_start[f] = 4 * f;
        memcpy(m.face_verts + 4 * f, quads[f], sizeof quads[f]);
    }
    m.face_start[6] = 24;
    CHECK(ss_mesh_validate(&m, NULL, NULL, &e) == SS_OK, "cube: %s", e.message);
    ss_smooth_options o = { 0 };
    o.from = 2;
    o.to = 4;
    ss_smooth_result r = { 0 };
    ss_warnings w = { 0 };
    CHECK(ss_smooth_measure(&m, &o, &r, &w, &e) == SS_OK, "%s", e.message);
    CHECK(r.num_points == 8, "%u points on a cube", r.num_points);
    CHECK(!r.have[SS_SMOOTH_A3] && r.have[SS_SMOOTH_A4] && r.have[SS_SMOOTH_NL], "fields measured");
    int warned = 0;
    for (size_t i = 0; i < w.count; i++) warned |= strstr(w.lines[i], "A3 not measured") != NULL;
    CHECK(warned, "no warning saying why A3 is missing");
    for (uint32_t i = 0; i < r.num_points; i++)
        CHECK(!r.points[i].not_c1[SS_SMOOTH_A3], "unmeasured A3 flagged");
    ss_smooth_free(&r);
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

/* A memory budget lowers `to` (with a warning) instead of running out. */
SS_TEST(memory_budget_lowers_levels)
{
    ss_mesh m = { 0 };
    if (!star(&m, SS_SCHEME_CATMARK, 5, 0.1, 0.0, 0.05)) { CHECK(0, "setup"); return; }
    ss_refine_options ro = { 0 };
    ro.levels = 4;
    ss_smooth_options o = { 0 };
    o.from = 2;
    o.to = 7;
    o.max_bytes = 3 * ss_refine_estimate_bytes(&m, &ro) + 1;
    ss_smooth_result r = { 0 };
    ss_warnings w = { 0 };
    ss_error e = { 0 };
    CHECK(ss_smooth_measure(&m, &o, &r, &w, &e) == SS_OK, "%s", e.message);
    CHECK(r.to == 4, "to lowered to %d, expected 4", r.to);
    CHECK(w.count >= 1 && strstr(w.lines[0], "would not fit") != NULL, "no warning about the budget");
    ss_smooth_free(&r);
    ss_warnings_free(&w);
    o.from = 4;
    CHECK(ss_smooth_measure(&m, &o, &r, NULL, &e) == SS_ERR_LIMIT, "budget below from + 1 must fail");
    /* a face budget: level 3 of the 45-quad star has 180 * 4^2 faces */
    o.from = 2;
    o.max_bytes = 0;
    o.max_faces = 180u * 16u;
    CHECK(m.num_faces == 45, "star has %u faces", m.num_faces);
    CHECK(ss_smooth_measure(&m, &o, &r, NULL, &e) == SS_OK && r.to == 3, "face budget: to = %d", r.to);
    ss_smooth_free(&r);
    ss_mesh_free(&m);
}

/* ---- CLI --------------------------------------------------------------- */

static int has(const char *hay, const char *needle) { return strstr(hay, needle) != NULL; }

SS_TEST(cli_smoothness)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    char gen[400], grid[400], args[1024];
    snprintf(gen, sizeof gen, "%s/star8.obj", dir);
    snprintf(grid, sizeof grid, "%s/grid.obj", dir);
    ss_mesh m = { 0 }, g = { 0 };
    CHECK(star(&m, SS_SCHEME_CATMARK, 8, 0.1, 0.03, 0.075) && sst_write_obj(&m, gen) == 0, "write %s", gen);
    sst_grid(&g, 3, 3, 0);
    CHECK(sst_write_obj(&g, grid) == 0, "write %s", grid);
    ss_mesh_free(&m);
    ss_mesh_free(&g);

    cli_result r;
    snprintf(args, sizeof args, "analyze smoothness %s --scheme catmark --from 3 --to 5", gen);
    cli_run(&r, args);
    CHECK(r.status == 0, "exit %d: %s", r.status, r.err);
    CHECK(has(r.out, "valence 8") && has(r.out, "mu/lambda^2 = 1.3388"), "table header: %.300s", r.out);
    const char *nl = strstr(r.out, "  n_L "), *a4 = strstr(r.out, "  A4 ");
    CHECK(nl && has(nl, "grows: not C1"), "n_L verdict missing");
    CHECK(a4 && !strncmp(strchr(a4, '\n') - 12, "bounded (C1)", 12), "A4 verdict: %.200s", a4 ? a4 : "");

    snprintf(args, sizeof args, "analyze smoothness %s --from 3 --to 4 --json", gen);
    cli_run(&r, args);
    CHECK(r.status == 0, "json: exit %d: %s", r.status, r.err);
    CHECK(r.out[0] == '{' && has(r.out, "\"points\": [") && has(r.out, "\"n_L\": {\"deriv\": ["),
          "json: %.200s", r.out);

    snprintf(args, sizeof args, "analyze smoothness %s --scheme catmark --from 2 --to 3", grid);
    cli_run(&r, args);
    CHECK(r.status == 0, "grid: exit %d: %s", r.status, r.err);
    CHECK(has(r.out, "no extraordinary vertices"), "grid: %.200s", r.out);

    static const struct { const char *opts, *msg; } bad[] = {
        { "--from 5 --to 4", "must be below" },
        { "--from 0", "1..12" },
        { "--to 13", "1..12" },
        { "--p 0", "p" },
        { "--tol -1", "--tol" },
        { "--bogus", "unknown option" },
        { "--weights-level 4 --from 3", "above --from 3" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(args, sizeof args, "analyze smoothness %s %s", gen, bad[i].opts);
        cli_run(&r, args);
        CHECK(r.status == 2, "'%s': exit %d", bad[i].opts, r.status);
        CHECK(has(r.err, bad[i].msg), "'%s': stderr lacks '%s': %s", bad[i].opts, bad[i].msg, r.err);
    }
    cli_run(&r, "analyze smoothness");
    CHECK(r.status == 2 && has(r.err, "no mesh"), "no mesh: exit %d: %s", r.status, r.err);
    snprintf(args, sizeof args, "analyze smoothness %s/missing.obj", dir);
    cli_run(&r, args);
    CHECK(r.status == 2 && has(r.err, "missing.obj"), "missing file: exit %d: %s", r.status, r.err);
    remove(gen);
    remove(grid);
    remove(dir);
}

/* A star of valence n whose sectors are laid out with rays at the given angles
 * (degrees, two of them 0 and 180) and folded by `fold` degrees about the x
 * axis where y < 0; the edges on the x axis are tagged infinitely sharp.  Each side of
 * the crease is planar, so each sector's n_L is exactly its plane's normal. */
static int folded_star(ss_mesh *m, ss_scheme s, uint32_t n, const double *deg, double fold)
{
    ss_error e = { 0 };
    if (ss_eigen_star_mesh(m, s, n, 3, NULL, &e) != SS_OK) {
        fprintf(stderr, "  star mesh: %s\n", e.message);
        return 0;
    }
    const double PI_ = 3.14159265358979323846;
    for (uint32_t v = 0; v < m->num_vertices; v++) {
        double *p = m->positions + 3 * (size_t)v;
        /* grid coordinates (i, j) in the sector holding p: p = i e_k + j e_(k+1) */
        for (uint32_t k = 0; k < n; k++) {
            double a0 = 2 * PI_ * k / n, a1 = 2 * PI_ * (k + 1) / n;
            double det = cos(a0) * sin(a1) - sin(a0) * cos(a1);
            double i = (p[0] * sin(a1) - p[1] * cos(a1)) / det, j = (cos(a0) * p[1] - sin(a0) * p[0]) / det;
            if (i < -1e-9 || j < -1e-9) continue;
            double b0 = deg[k] * PI_ / 180, b1 = deg[(k + 1) % n] * PI_ / 180 + (k + 1 == n ? 2 * PI_ : 0);
            double x = i * cos(b0) + j * cos(b1), y = i * sin(b0) + j * sin(b1);
            if (fabs(y) < 1e-12) y = 0;
            double f = y < 0 ? fold * PI_ / 180 : 0;
            p[0] = x;
            p[1] = y * cos(f);
            p[2] = y * sin(f);
            break;
        }
    }
    uint32_t nc = m->face_start[m->num_faces];
    m->edge_sharpness = calloc(nc, sizeof *m->edge_sharpness);
    if (!m->edge_sharpness) return 0;
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            uint32_t d = c + 1 < m->face_start[f + 1] ? c + 1 : m->face_start[f];
            const double *a = m->positions + 3 * (size_t)m->face_verts[c], *b = m->positions + 3 * (size_t)m->face_verts[d];
            if (a[1] == 0 && a[2] == 0 && b[1] == 0 && b[2] == 0) m->edge_sharpness[c] = SS_INFINITELY_SHARP;
        }
    return 1;
}

/* Smoothness is measured per sector: an extraordinary point on an infinitely
 * sharp crease between two planar sides (Catmull-Clark valence 5 = 2 + 3
 * faces, Loop valence 7 = 3 + 4) has a constant n_L in each sector, so D of
 * n_L is 0 at every level; measured across the crease it would be the fold
 * angle over the ring's size, doubling per level. */
SS_TEST(smoothness_is_measured_per_sector)
{
    static const double cc_deg[5] = { 0, 90, 180, 240, 300 }, loop_deg[7] = { 0, 60, 120, 180, 225, 270, 315 };
    for (int si = 0; si < 2; si++) {
        ss_scheme s = si ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        ss_mesh m = { 0 };
        ss_smooth_result r = { 0 };
        int ok = folded_star(&m, s, si ? 7 : 5, si ? loop_deg : cc_deg, 50) && measure(&m, s, 2, 5, &r);
        CHECK(ok, "%s: setup failed", si ? "loop" : "catmark");
        const ss_smooth_point *p = ok ? centre(&r) : NULL;
        CHECK(p != NULL, "%s: the crease point was not measured", si ? "loop" : "catmark");
        if (p) {
            CHECK(p->sectors == 2, "%s: %u sectors", si ? "loop" : "catmark", p->sectors);
            for (int l = 0; l <= r.to - r.from; l++)
                CHECK(p->deriv[SS_SMOOTH_NL][l] < 1e-9, "%s: D(n_L) at level %d is %g across the crease",
                      si ? "loop" : "catmark", r.from + l, p->deriv[SS_SMOOTH_NL][l]);
            CHECK(!p->not_c1[SS_SMOOTH_NL], "%s: n_L flagged", si ? "loop" : "catmark");
        }
        if (ok && !si) {
            /* the command says so: the Catmull-Clark fold as OBJ with "t crease" tags */
            const char *dir = cli_tmpdir();
            char path[512], args[700];
            snprintf(path, sizeof path, "%s/fold.obj", dir ? dir : "/tmp");
            FILE *f = fopen(path, "w");
            CHECK(f != NULL, "cannot write %s", path);
            if (f) {
                for (uint32_t v = 0; v < m.num_vertices; v++)
                    fprintf(f, "v %.17g %.17g %.17g\n", m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
                for (uint32_t fc = 0; fc < m.num_faces; fc++) {
                    fprintf(f, "f");
                    for (uint32_t c = m.face_start[fc]; c < m.face_start[fc + 1]; c++) fprintf(f, " %u", m.face_verts[c] + 1);
                    fprintf(f, "\n");
                }
                for (uint32_t fc = 0; fc < m.num_faces; fc++)
                    for (uint32_t c = m.face_start[fc]; c < m.face_start[fc + 1]; c++) {
                        uint32_t d = c + 1 < m.face_start[fc + 1] ? c + 1 : m.face_start[fc];
                        if (m.edge_sharpness[c] > 0)
                            fprintf(f, "t crease 2/1/0 %u %u 10\n", m.face_verts[c], m.face_verts[d]);
                    }
                fclose(f);
                cli_result cr;
                snprintf(args, sizeof args, "analyze smoothness %s --scheme catmark --from 2 --to 4", path);
                CHECK(cli_run(&cr, args) == 0 && strstr(cr.out, "2 sectors between sharp edges"), "table: %d %s %s",
                      cr.status, cr.out, cr.err);
                snprintf(args, sizeof args, "analyze smoothness %s --scheme catmark --from 2 --to 4 --json", path);
                CHECK(cli_run(&cr, args) == 0 && strstr(cr.out, "\"sectors\": 2,"), "json: %d %s %s", cr.status, cr.out,
                      cr.err);
            }
        }
        /* without the tags the fold is smooth and n_L turns around the point */
        ss_mesh_drop_sharpness(&m);
        ss_smooth_free(&r);
        ok = measure(&m, s, 2, 5, &r);
        p = ok ? centre(&r) : NULL;
        CHECK(p && p->sectors == 1 && p->deriv[SS_SMOOTH_NL][0] > 1e-3, "%s: untagged fold: sectors %u, D %g",
              si ? "loop" : "catmark", p ? p->sectors : 0, p ? p->deriv[SS_SMOOTH_NL][0] : -1);
        ss_smooth_free(&r);
        ss_mesh_free(&m);
    }
}

int main(void)
{
    SS_RUN(generic_catmark_valence8);
    SS_RUN(generic_loop_valence8);
    SS_RUN(a4_bounded_for_p_at_least_one);
    SS_RUN(symmetric_mesh_hides_mu_mode);
    SS_RUN(no_extraordinary_vertices);
    SS_RUN(library_bad_options);
    SS_RUN(memory_budget_lowers_levels);
    SS_RUN(a3_skipped_when_evs_share_faces);
    SS_RUN(smoothness_is_measured_per_sector);
    SS_RUN(cli_smoothness);
    SS_TEST_EXIT();
}
