/* Eigen-analysis of the local subdivision matrix (issue 5), against oracles:
 *   - lambda against Stam's closed form (Catmull-Clark) and 3/8 + cos(2 pi/n)/4
 *     (Loop), 1e-12, multiplicity 2; mu against the closed form of mode 2
 *     where mode 2 is the subsubdominant one;
 *   - the left eigenvector of eigenvalue 1 equals the limit position mask of
 *     ss_limit_stencils_build on the same star mesh;
 *   - the whole-matrix and Fourier-block decompositions agree;
 *   - the paper's statements: p = 0.5 holds for Catmull-Clark up to n = 9
 *     and for Loop up to n = 11 and fails just after; p >= 1 holds for every
 *     valence 3..30; for p = 1 the ratio rises monotonically towards 1;
 *   - Figure 3 profiles: b(0) = 1, b'(0) = 0, support, powers;
 *   - bad input in the library and the CLI (exit status 2, clear messages).
 * The matrices come from the library's stencils; the closed forms here are
 * only oracles. */
#include "check.h"
#include "subshade.h"
#include "support/cli_run.h"

#include <stdint.h>

#define PI 3.14159265358979323846

static double stam_catmark(uint32_t n, uint32_t k)
{
    double c = cos(2 * PI * k / n);
    return (5.0 + c + cos(PI * k / n) * sqrt(2.0 * (9.0 + c))) / 16.0;
}

static double loop_mode(uint32_t n, uint32_t k) { return 0.375 + 0.25 * cos(2 * PI * k / n); }

static int analyze(ss_eigen_result *r, ss_scheme s, uint32_t n, ss_eigen_method m)
{
    ss_eigen_options o = { 0 };
    o.method = m;
    ss_error e = { 0 };
    ss_result rc = ss_eigen_analyze(r, s, n, &o, &e);
    if (rc != SS_OK) fprintf(stderr, "  ss_eigen_analyze(%d, %u): %s\n", (int)s, n, e.message);
    return rc == SS_OK;
}

SS_TEST(lambda_matches_stam_catmark)
{
    for (uint32_t n = 3; n <= 30; n++) {
        ss_eigen_result r = { 0 };
        if (!analyze(&r, SS_SCHEME_CATMARK, n, SS_EIGEN_AUTO)) { CHECK(0, "n = %u failed", n); continue; }
        CHECK(fabs(r.lambda - stam_catmark(n, 1)) < 1e-12, "n = %u: lambda %.17g, Stam %.17g", n,
              r.lambda, stam_catmark(n, 1));
        CHECK(r.lambda_multiplicity == 2, "n = %u: lambda multiplicity %u", n, r.lambda_multiplicity);
        CHECK(r.size == 6 * n + 1, "n = %u: size %u", n, r.size);
        CHECK(fabs(r.values[0].re - 1.0) < 1e-12, "n = %u: dominant %.17g", n, r.values[0].re);
        if (n != 4) CHECK(r.lambda_mode == 1, "n = %u: lambda from mode %d", n, r.lambda_mode);
        /* mode 2 is the subsubdominant eigenvalue from n = 5 on (n = 3: mode 2 = mode 1) */
        if (n >= 5) {
            CHECK(fabs(r.mu - stam_catmark(n, 2)) < 1e-12, "n = %u: mu %.17g, mode 2 %.17g", n, r.mu,
                  stam_catmark(n, 2));
            CHECK(r.mu_mode == 2 && r.mu_multiplicity == 2, "n = %u: mu mode %d x%u", n, r.mu_mode,
                  r.mu_multiplicity);
        }
        ss_eigen_free(&r);
    }
}

SS_TEST(lambda_matches_closed_form_loop)
{
    for (uint32_t n = 3; n <= 30; n++) {
        ss_eigen_result r = { 0 };
        if (!analyze(&r, SS_SCHEME_LOOP, n, SS_EIGEN_AUTO)) { CHECK(0, "n = %u failed", n); continue; }
        CHECK(fabs(r.lambda - loop_mode(n, 1)) < 1e-12, "n = %u: lambda %.17g, closed form %.17g", n,
              r.lambda, loop_mode(n, 1));
        CHECK(r.lambda_multiplicity == 2, "n = %u: lambda multiplicity %u", n, r.lambda_multiplicity);
        CHECK(r.size == 3 * n + 1, "n = %u: size %u", n, r.size);
        if (n >= 7) CHECK(fabs(r.mu - loop_mode(n, 2)) < 1e-12, "n = %u: mu %.17g, mode 2 %.17g", n,
                          r.mu, loop_mode(n, 2));
        ss_eigen_free(&r);
    }
}

/* Large valences go through the Fourier blocks; lambda must still match. */
SS_TEST(lambda_large_valence_fourier)
{
    static const uint32_t ns[] = { 201, 500, 1000 };
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++)
        for (int s = 0; s < 2; s++) {
            ss_eigen_result r = { 0 };
            if (!analyze(&r, (ss_scheme)s, ns[i], SS_EIGEN_AUTO)) { CHECK(0, "n = %u", ns[i]); continue; }
            double want = s ? loop_mode(ns[i], 1) : stam_catmark(ns[i], 1);
            CHECK(r.method == SS_EIGEN_FOURIER, "n = %u used method %d", ns[i], (int)r.method);
            CHECK(fabs(r.lambda - want) < 1e-12, "scheme %d n = %u: lambda %.17g want %.17g", s, ns[i],
                  r.lambda, want);
            CHECK(r.lambda_multiplicity == 2, "n = %u: multiplicity %u", ns[i], r.lambda_multiplicity);
            ss_eigen_free(&r);
        }
}

SS_TEST(full_and_fourier_spectra_agree)
{
    static const uint32_t ns[] = { 3, 4, 5, 7, 8, 12, 17 };
    for (int s = 0; s < 2; s++)
        for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
            ss_eigen_result a = { 0 }, b = { 0 };
            if (!analyze(&a, (ss_scheme)s, ns[i], SS_EIGEN_FULL) ||
                !analyze(&b, (ss_scheme)s, ns[i], SS_EIGEN_FOURIER)) {
                CHECK(0, "scheme %d n = %u failed", s, ns[i]);
                ss_eigen_free(&a);
                continue;
            }
            double worst = 0.0;
            for (uint32_t k = 0; k < a.size; k++)
                worst = fmax(worst, fabs(hypot(a.values[k].re, a.values[k].im) -
                                         hypot(b.values[k].re, b.values[k].im)));
            CHECK(worst < 1e-9, "scheme %d n = %u: spectra differ by %g", s, ns[i], worst);
            CHECK(fabs(a.mu - b.mu) < 1e-12 && fabs(a.lambda - b.lambda) < 1e-12,
                  "scheme %d n = %u: lambda/mu differ", s, ns[i]);
            ss_eigen_free(&a);
            ss_eigen_free(&b);
        }
}

/* Every row of S is an affine combination inside the two-ring. */
SS_TEST(matrix_rows_affine_within_two_ring)
{
    for (int s = 0; s < 2; s++)
        for (uint32_t n = 3; n <= 12; n++) {
            ss_eigen_result r = { 0 };
            if (!analyze(&r, (ss_scheme)s, n, SS_EIGEN_FULL)) { CHECK(0, "n = %u", n); continue; }
            CHECK(r.max_outside == 0.0, "scheme %d n = %u: weight %g outside the two-ring", s, n,
                  r.max_outside);
            for (uint32_t i = 0; i < r.size; i++) {
                double sum = 0.0;
                for (uint32_t j = 0; j < r.size; j++) sum += r.matrix[(size_t)i * r.size + j];
                CHECK(fabs(sum - 1.0) < 1e-13, "scheme %d n = %u row %u sums to %.17g", s, n, i, sum);
            }
            ss_eigen_free(&r);
        }
}

/* u^T S = u^T with u the limit position mask (rows of the library's limit
 * stencils on the same star mesh). */
SS_TEST(left_eigenvector_is_limit_mask)
{
    static const uint32_t ns[] = { 3, 4, 5, 6, 8, 12 };
    for (int s = 0; s < 2; s++)
        for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
            uint32_t n = ns[i], N = ss_eigen_size((ss_scheme)s, n);
            ss_eigen_result r = { 0 };
            if (!analyze(&r, (ss_scheme)s, n, SS_EIGEN_FULL)) { CHECK(0, "n = %u", n); continue; }
            ss_mesh m = { 0 };
            ss_refiner ref = { 0 };
            ss_limit_stencils ls = { 0 };
            uint32_t *slot = malloc(N * sizeof *slot);
            ss_error e = { 0 };
            ss_refine_options ro = { 0 };
            ro.scheme = (ss_scheme)s;
            int ok = slot && ss_eigen_star_mesh(&m, (ss_scheme)s, n, 0, slot, &e) == SS_OK &&
                     ss_refiner_build(&ref, &m, &ro, &e) == SS_OK &&
                     ss_limit_stencils_build(&ls, &ref.level[0], (ss_scheme)s, SS_BOUNDARY_CORNER, 1, &e) == SS_OK;
            CHECK(ok, "scheme %d n = %u: %s", s, n, e.message);
            if (ok) {
                double *mask = calloc(N, sizeof *mask);
                uint32_t scratch[SS_STENCILS_ROW_SCRATCH], nr;
                const double *wr;
                const uint32_t *ix = ss_stencils_row(ls.position, 0, scratch, &nr, &wr);
                int outside = 0;
                for (uint32_t j = 0; j < nr; j++) {
                    double w = wr[j];
                    uint32_t k = 0;
                    while (k < N && slot[k] != ix[j]) k++;
                    if (k == N) outside |= w != 0.0;
                    else mask[k] += w;
                }
                CHECK(!outside, "scheme %d n = %u: limit mask reaches outside the two-ring", s, n);
                double worst = 0.0;
                for (uint32_t k = 0; k < N; k++) worst = fmax(worst, fabs(mask[k] - r.left_dominant[k]));
                CHECK(worst < 1e-12, "scheme %d n = %u: left eigenvector differs from the limit "
                                     "mask by %g", s, n, worst);
                CHECK(fabs(ls.self_weight[0] - r.left_dominant[0]) < 1e-12, "self weight %.17g vs %.17g",
                      ls.self_weight[0], r.left_dominant[0]);
                if (s == SS_SCHEME_CATMARK) /* the centre's limit weight n/(n+5) */
                    CHECK(fabs(r.left_dominant[0] - (double)n / (n + 5)) < 1e-12, "n = %u: w_n %.17g", n,
                          r.left_dominant[0]);
                free(mask);
            }
            free(slot);
            ss_limit_stencils_free(&ls);
            ss_refiner_free(&ref);
            ss_mesh_free(&m);
            ss_eigen_free(&r);
        }
}

/* Theorem 1 / Figure 2: the valence limits the paper states. */
static void ratios(ss_scheme s, double p, double *out /* index n, 3..30 */)
{
    for (uint32_t n = 3; n <= 30; n++) {
        ss_eigen_result r = { 0 };
        out[n] = analyze(&r, s, n, SS_EIGEN_AUTO) ? ss_eigen_ratio(r.lambda, r.mu, p) : NAN;
        ss_eigen_free(&r);
    }
}

SS_TEST(p_half_holds_up_to_paper_valences)
{
    double q[31];
    ratios(SS_SCHEME_CATMARK, 0.5, q);
    for (uint32_t n = 3; n <= 9; n++) CHECK(q[n] < 1.0, "Catmull-Clark n = %u ratio %.17g", n, q[n]);
    CHECK(q[10] > 1.0, "Catmull-Clark n = 10 ratio %.17g should fail", q[10]);
    for (uint32_t n = 10; n <= 30; n++) CHECK(q[n] > 1.0, "Catmull-Clark n = %u ratio %.17g", n, q[n]);
    ratios(SS_SCHEME_LOOP, 0.5, q);
    for (uint32_t n = 3; n <= 11; n++) CHECK(q[n] < 1.0, "Loop n = %u ratio %.17g", n, q[n]);
    CHECK(q[12] > 1.0, "Loop n = 12 ratio %.17g should fail", q[12]);
    for (uint32_t n = 12; n <= 30; n++) CHECK(q[n] > 1.0, "Loop n = %u ratio %.17g", n, q[n]);
}

SS_TEST(p_at_least_one_holds_everywhere)
{
    static const double ps[] = { 1.0, 1.25, 2.0, 3.0 };
    double q[31];
    for (int s = 0; s < 2; s++)
        for (size_t k = 0; k < sizeof ps / sizeof ps[0]; k++) {
            ratios((ss_scheme)s, ps[k], q);
            for (uint32_t n = 3; n <= 30; n++)
                CHECK(q[n] < 1.0, "scheme %d p = %g n = %u: ratio %.17g", s, ps[k], n, q[n]);
        }
}

SS_TEST(p_one_ratio_tends_to_one)
{
    double q[31];
    for (int s = 0; s < 2; s++) {
        ratios((ss_scheme)s, 1.0, q);
        /* monotone from n = 4 (Loop's n = 3 has mu from the outer ring) */
        for (uint32_t n = 5; n <= 30; n++)
            CHECK(q[n] > q[n - 1], "scheme %d: ratio(%u) = %.17g not above ratio(%u) = %.17g", s, n,
                  q[n], n - 1, q[n - 1]);
        CHECK(q[30] > 0.94 && q[30] < 1.0, "scheme %d: ratio(30) = %.17g", s, q[30]);
        ss_eigen_result r = { 0 };
        if (analyze(&r, (ss_scheme)s, 1000, SS_EIGEN_AUTO)) {
            double big = ss_eigen_ratio(r.lambda, r.mu, 1.0);
            CHECK(big > 0.9999 && big < 1.0, "scheme %d: ratio(1000) = %.17g", s, big);
        }
        ss_eigen_free(&r);
    }
}

SS_TEST(p_crit_is_the_threshold)
{
    for (int s = 0; s < 2; s++)
        for (uint32_t n = 5; n <= 30; n++) {
            ss_eigen_result r = { 0 };
            if (!analyze(&r, (ss_scheme)s, n, SS_EIGEN_AUTO)) continue;
            double pc = ss_eigen_p_crit(r.lambda, r.mu);
            if (pc > 0.01) {
                CHECK(fabs(ss_eigen_ratio(r.lambda, r.mu, pc) - 1.0) < 1e-12, "n = %u: ratio at p_crit", n);
                CHECK(ss_eigen_ratio(r.lambda, r.mu, pc + 1e-3) < 1.0, "n = %u above p_crit", n);
                CHECK(ss_eigen_ratio(r.lambda, r.mu, pc - 1e-3) > 1.0, "n = %u below p_crit", n);
            }
            CHECK(pc < 1.0, "scheme %d n = %u: p_crit %.17g >= 1", s, n, pc);
            ss_eigen_free(&r);
        }
}

SS_TEST(profiles_match_theorem_conditions)
{
    for (int k = 0; k < 2; k++) {
        ss_profile_kind kind = k ? SS_PROFILE_A4 : SS_PROFILE_A3;
        double support = k ? 3.0 : 2.0;
        CHECK(fabs(ss_profile_eval(kind, 1.0, 0.0) - 1.0) < 1e-15, "kind %d: b(0) = %.17g", k,
              ss_profile_eval(kind, 1.0, 0.0));
        double h = 1e-5, d = (ss_profile_eval(kind, 1.0, h) - ss_profile_eval(kind, 1.0, -h)) / (2 * h);
        CHECK(fabs(d) < 1e-9, "kind %d: b'(0) = %g", k, d);
        CHECK(ss_profile_eval(kind, 1.0, 0.5) < 1.0, "kind %d: b(0.5) is not below 1", k);
        for (double x = -5; x <= 5; x += 0.125) {
            double b = ss_profile_eval(kind, 1.0, x);
            CHECK(b >= 0.0 && b <= 1.0, "kind %d: b(%g) = %g", k, x, b);
            CHECK(fabs(b - ss_profile_eval(kind, 1.0, -x)) < 1e-15, "kind %d: asymmetric at %g", k, x);
            if (fabs(x) >= support) CHECK(b == 0.0, "kind %d: b(%g) = %g outside the support", k, x, b);
            else CHECK(b > 0.0, "kind %d: b(%g) = 0 inside the support", k, x);
            CHECK(fabs(ss_profile_eval(kind, 2.0, x) - b * b) < 1e-15, "kind %d: b^2 at %g", k, x);
            CHECK(fabs(ss_profile_eval(kind, 0.5, x) - sqrt(b)) < 1e-15, "kind %d: b^0.5 at %g", k, x);
        }
    }
    CHECK(fabs(ss_profile_control(SS_PROFILE_A3, 0) - 1.5) < 1e-15, "A3 centre control 1/w = 3/2");
    CHECK(isnan(ss_profile_eval(SS_PROFILE_A3, 0.0, 0.0)), "p = 0 must be refused (NAN)");
}

SS_TEST(library_bad_input)
{
    ss_eigen_result r = { 0 };
    ss_error e = { 0 };
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_CATMARK, 2, NULL, &e) == SS_ERR_ARG, "valence 2");
    CHECK(strstr(e.message, "below 3") != NULL, "message: %s", e.message);
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_LOOP, 1001, NULL, &e) == SS_ERR_LIMIT, "valence 1001");
    CHECK(strstr(e.message, "1001") != NULL, "message: %s", e.message);
    ss_eigen_options o = { 0 };
    o.method = SS_EIGEN_FULL;
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_CATMARK, SS_EIGEN_FULL_MAX_VALENCE + 1, &o, &e) == SS_ERR_LIMIT,
          "full method above its limit");
    CHECK(ss_eigen_analyze(&r, (ss_scheme)7, 5, NULL, &e) == SS_ERR_ARG, "unknown scheme");
    CHECK(r.values == NULL && r.matrix == NULL, "failed result left empty");
    CHECK(isnan(ss_eigen_p_crit(0.5, 0.7)), "p_crit with mu > lambda must be NAN");
    ss_plot plot = { 0 };
    CHECK(ss_plot_write(&plot, "/tmp/x.svg", NULL, &e) == SS_ERR_ARG, "plot without panels");
    plot.num_panels = 1;
    CHECK(ss_plot_write(&plot, "/tmp/x.txt", NULL, &e) == SS_ERR_ARG, "plot with a bad extension");
}

/* ---- the CLI ----------------------------------------------------------- */

static int has(const char *hay, const char *needle) { return strstr(hay, needle) != NULL; }

SS_TEST(cli_bad_input)
{
    static const struct { const char *args, *msg; } cases[] = {
        { "analyze eigen --valence 2", "below 3" },
        { "analyze eigen --valence 2..8", "below 3" },
        { "analyze eigen --valence 5000", "absurdly high" },
        { "analyze eigen --valence 3..1001", "absurdly high" },
        { "analyze eigen --valence x", "not an integer" },
        { "analyze eigen --valence 9..4", "empty" },
        { "analyze eigen --p 0", "not positive" },
        { "analyze eigen --p -1", "not positive" },
        { "analyze eigen --p 0.5,abc", "not a finite number" },
        { "analyze eigen --p", "needs a value" },
        { "analyze eigen --scheme bogus", "catmark, loop or both" },
        { "analyze eigen --method full --valence 300", "up to 200" },
        { "analyze eigen --plot out.txt", ".svg or .png" },
        { "analyze eigen --frobnicate", "unknown option" },
        { "analyze profile", "--plot" },
        { "analyze profile --p 0 --plot x.svg", "not positive" },
        { "analyze nothing", "unknown analysis" },
        { "analyze", "usage" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cli_result r;
        cli_run(&r, cases[i].args);
        CHECK(r.status == 2, "'%s': exit %d, stderr: %s", cases[i].args, r.status, r.err);
        CHECK(has(r.err, cases[i].msg), "'%s': stderr lacks '%s': %s", cases[i].args, cases[i].msg, r.err);
    }
}

SS_TEST(cli_csv_columns_and_values)
{
    cli_result r;
    cli_run(&r, "analyze eigen --scheme both --valence 3..5,9 --p 0.5,1 --csv");
    CHECK(r.status == 0, "exit %d: %s", r.status, r.err);
    const char *line = r.out;
    CHECK(!strncmp(line, "scheme,valence,lambda,mu,p,ratio,holds\n", 39), "header: %.60s", line);
    line = strchr(line, '\n');
    int rows = 0;
    while (line && line[1]) {
        line++;
        char scheme[16];
        unsigned n;
        double lam, mu, p, ratio;
        int holds;
        int got = sscanf(line, "%15[a-z],%u,%lf,%lf,%lf,%lf,%d", scheme, &n, &lam, &mu, &p, &ratio, &holds);
        CHECK(got == 7, "row %d unparsable: %.80s", rows, line);
        if (got == 7) {
            ss_scheme s = !strcmp(scheme, "loop") ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
            CHECK(!strcmp(scheme, "loop") || !strcmp(scheme, "catmark"), "scheme '%s'", scheme);
            double want = s == SS_SCHEME_LOOP ? loop_mode(n, 1) : stam_catmark(n, 1);
            CHECK(fabs(lam - want) < 1e-12, "row %d: lambda %.17g vs %.17g", rows, lam, want);
            CHECK(ratio == ss_eigen_ratio(lam, mu, p), "row %d: ratio not full precision", rows);
            CHECK(holds == (ratio < 1.0), "row %d: holds %d for ratio %.17g", rows, holds, ratio);
            if (s == SS_SCHEME_CATMARK && n == 9 && p == 0.5) CHECK(holds == 1, "CC n=9 p=0.5 holds");
        }
        rows++;
        line = strchr(line, '\n');
    }
    CHECK(rows == 2 * 4 * 2, "%d rows, expected 16", rows);
}

SS_TEST(cli_table_states_valence_limits)
{
    cli_result r;
    cli_run(&r, "analyze eigen --p 0.5,1");
    CHECK(r.status == 0, "exit %d: %s", r.status, r.err);
    CHECK(has(r.out, "holds up to valence 9, fails at 10"), "Catmull-Clark p = 0.5 limit missing");
    CHECK(has(r.out, "holds up to valence 11, fails at 12"), "Loop p = 0.5 limit missing");
    CHECK(has(r.out, "every valence tested (3..30)"), "p = 1 statement missing");
}

SS_TEST(cli_plots_are_written)
{
    const char *dir = cli_tmpdir();
    CHECK(dir != NULL, "no temporary directory");
    if (!dir) return;
    static const char *const names[] = { "fig2.svg", "fig2.png", "fig3.svg", "fig3.png" };
    for (int i = 0; i < 4; i++) {
        char args[512], path[400];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        snprintf(args, sizeof args, "analyze %s --plot %s", i < 2 ? "eigen --valence 3..12" : "profile", path);
        cli_result r;
        cli_run(&r, args);
        CHECK(r.status == 0, "'%s': exit %d: %s", args, r.status, r.err);
        FILE *f = fopen(path, "rb");
        CHECK(f != NULL, "%s not written", path);
        if (!f) continue;
        char head[64] = { 0 };
        size_t got = fread(head, 1, sizeof head - 1, f);
        fclose(f);
        if (i % 2 == 0) CHECK(got > 5 && !strncmp(head, "<?xml", 5), "%s is not SVG", path);
        else CHECK(got > 8 && !memcmp(head, "\x89PNG\r\n\x1a\n", 8), "%s is not PNG", path);
        remove(path);
    }
    char bad[512];
    snprintf(bad, sizeof bad, "analyze profile --plot %s/no/such/dir/f.svg", dir);
    cli_result r;
    cli_run(&r, bad);
    CHECK(r.status == 2 && has(r.err, "no/such/dir"), "unwritable path: exit %d: %s", r.status, r.err);
    remove(dir);
}

/* ---- sharp rules (dart, crease, corner) -------------------------------- */

/* Copies of the real eigenvalue x in the spectrum (complex distance below
 * tol: a defective double eigenvalue comes out of dgeev split by about the
 * square root of the rounding error). */
static int count_value(const ss_eigen_result *r, double x, double tol)
{
    int c = 0;
    for (uint32_t i = 0; i < r->size; i++) c += hypot(r->values[i].re - x, r->values[i].im) < tol;
    return c;
}

/* A crease sector of k faces holds the crease curve, whose cubic B-spline
 * rule 1/8 6/8 1/8 on the five curve points of the two-ring has eigenvalues
 * 1, 1/2, 1/4, 1/8, 1/8; and the functions vanishing on both sharp rays,
 * which the interior rules treat as the odd functions of a valence-2k star,
 * so its rotational mode 1 value (Stam's for Catmull-Clark, 3/8 +
 * cos(pi/k)/4 for Loop) is in the spectrum too.  A corner's curves end at the
 * fixed centre (1, 1/2, 1/8 each: 1/2 twice) and keep the odd functions. */
SS_TEST(crease_and_corner_spectra_match_closed_forms)
{
    for (int s = 0; s < 2; s++) {
        ss_scheme sc = s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        for (uint32_t k = 1; k <= 8; k++) {
            double cross = s ? loop_mode(2 * k, 1) : stam_catmark(2 * k, 1);
            for (int corner = 0; corner < 2; corner++) {
                ss_eigen_options o = { 0 };
                o.rule = corner ? SS_RULE_CORNER : SS_RULE_CREASE;
                ss_eigen_result r = { 0 };
                ss_error e = { 0 };
                CHECK(ss_eigen_analyze(&r, sc, k, &o, &e) == SS_OK, "%s k=%u: %s", s ? "loop" : "cc", k, e.message);
                if (!r.values) continue;
                const char *what = corner ? "corner" : "crease";
                CHECK(r.size == (s ? 3 * k + 3 : 6 * k + 3), "%s k=%u size %u", what, k, r.size);
                CHECK(r.max_outside == 0, "%s k=%u: weight %g outside the sector", what, k, r.max_outside);
                CHECK(fabs(r.values[0].re - 1) < 1e-12, "%s k=%u: dominant %.17g", what, k, r.values[0].re);
                if (corner) {
                    CHECK(count_value(&r, 0.5, 1e-7) >= 2, "corner k=%u: 1/2 of the two curves", k);
                    CHECK(count_value(&r, 0.125, 1e-7) >= 2, "corner k=%u: 1/8 of the two curves", k);
                } else {
                    CHECK(count_value(&r, 0.5, 1e-7) >= 1 && count_value(&r, 0.25, 1e-7) >= 1 &&
                          count_value(&r, 0.125, 1e-7) >= 2, "%s crease k=%u: no curve eigenvalues 1/2, 1/4, 1/8",
                          s ? "loop" : "cc", k);
                }
                CHECK(count_value(&r, cross, 1e-7) >= 1, "%s %s k=%u: cross value %.15f missing",
                      s ? "loop" : "cc", what, k, cross);
                /* rows are affine combinations */
                for (uint32_t i = 0; r.matrix && i < r.size; i++) {
                    double sum = 0;
                    for (uint32_t j = 0; j < r.size; j++) sum += r.matrix[(size_t)i * r.size + j];
                    CHECK(fabs(sum - 1) < 1e-12, "%s k=%u row %u sums to %.17g", what, k, i, sum);
                }
                /* the crease rule 1/8 6/8 1/8 in the centre's row (corner: the centre stays) */
                if (r.matrix) {
                    uint32_t last = 1 + (s ? 3 : 6) * k; /* the closing ray's (1,0) */
                    double c = r.matrix[0], a = r.matrix[1], b = r.matrix[last];
                    CHECK(corner ? c == 1 && a == 0 && b == 0 : fabs(c - 0.75) < 1e-15 && fabs(a - 0.125) < 1e-15 &&
                          fabs(b - 0.125) < 1e-15, "%s k=%u centre row %g %g %g", what, k, c, a, b);
                }
                ss_eigen_free(&r);
            }
        }
    }
}

/* The regular sharp neighbourhoods behave as the regular grid: lambda =
 * lambda2 = 1/2, mu = 1/4 = lambda2^2 (the crease of 2 Catmull-Clark or 3
 * Loop faces, the Catmull-Clark corner of 1 face); a Loop corner of 1 face
 * has mu = 1/8 (no twist term), other sectors have mu > lambda2^2. */
SS_TEST(regular_sharp_sectors_have_regular_ratio)
{
    struct { ss_scheme sc; ss_vertex_rule rule; uint32_t k; double mu; } reg[] = {
        { SS_SCHEME_CATMARK, SS_RULE_CREASE, 2, 0.25 }, { SS_SCHEME_LOOP, SS_RULE_CREASE, 3, 0.25 },
        { SS_SCHEME_CATMARK, SS_RULE_CORNER, 1, 0.25 }, { SS_SCHEME_LOOP, SS_RULE_CORNER, 1, 0.125 },
    };
    for (size_t i = 0; i < sizeof reg / sizeof reg[0]; i++) {
        ss_eigen_options o = { 0 };
        o.rule = reg[i].rule;
        ss_eigen_result r = { 0 };
        ss_error e = { 0 };
        CHECK(ss_eigen_analyze(&r, reg[i].sc, reg[i].k, &o, &e) == SS_OK, "%s", e.message);
        CHECK(fabs(r.lambda - 0.5) < 1e-12 && fabs(r.lambda2 - 0.5) < 1e-12 && fabs(r.mu - reg[i].mu) < 1e-12,
              "case %zu: lambda %.15f lambda2 %.15f mu %.15f", i, r.lambda, r.lambda2, r.mu);
        ss_eigen_free(&r);
    }
    for (int s = 0; s < 2; s++)
        for (uint32_t k = 1; k <= 8; k++)
            for (int rule = SS_RULE_CREASE; rule <= SS_RULE_CORNER; rule++) {
                uint32_t regular = rule == SS_RULE_CORNER ? 1 : s ? 3 : 2;
                if (k == regular) continue;
                ss_eigen_options o = { 0 };
                o.rule = (ss_vertex_rule)rule;
                ss_eigen_result r = { 0 };
                ss_error e = { 0 };
                CHECK(ss_eigen_analyze(&r, s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK, k, &o, &e) == SS_OK, "%s",
                      e.message);
                CHECK(r.mu > r.lambda2 * r.lambda2 * (1 + 1e-6), "%s rule %d k=%u: mu %.15f, lambda2^2 %.15f",
                      s ? "loop" : "cc", rule, k, r.mu, r.lambda2 * r.lambda2);
                ss_eigen_free(&r);
            }
}

/* A dart keeps the smooth vertex rule at the centre (its row equals the
 * smooth two-ring's) while the sharp edge's point is its midpoint. */
SS_TEST(dart_centre_row_is_smooth)
{
    for (int s = 0; s < 2; s++)
        for (uint32_t n = 3; n <= 7; n++) {
            ss_scheme sc = s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
            ss_eigen_options o = { 0 }, f = { 0 };
            o.rule = SS_RULE_DART;
            f.method = SS_EIGEN_FULL;
            ss_eigen_result d = { 0 }, sm = { 0 };
            ss_error e = { 0 };
            CHECK(ss_eigen_analyze(&d, sc, n, &o, &e) == SS_OK, "dart: %s", e.message);
            CHECK(ss_eigen_analyze(&sm, sc, n, &f, &e) == SS_OK, "smooth: %s", e.message);
            if (!d.matrix || !sm.matrix) { ss_eigen_free(&d); ss_eigen_free(&sm); continue; }
            CHECK(d.size == sm.size, "sizes %u %u", d.size, sm.size);
            double worst = 0;
            for (uint32_t j = 0; j < d.size; j++) worst = fmax(worst, fabs(d.matrix[j] - sm.matrix[j]));
            CHECK(worst < 1e-15, "%s n=%u: dart centre row differs from the smooth one by %g", s ? "loop" : "cc", n,
                  worst);
            /* child slot 1 is the edge point of the sharp edge: the midpoint of centre and (1,0) */
            const double *row = d.matrix + (size_t)1 * d.size;
            CHECK(fabs(row[0] - 0.5) < 1e-15 && fabs(row[1] - 0.5) < 1e-15, "%s n=%u: sharp edge point %g %g",
                  s ? "loop" : "cc", n, row[0], row[1]);
            CHECK(fabs(d.values[0].re - 1) < 1e-12 && d.lambda < 1 && d.lambda2 <= d.lambda && d.mu <= d.lambda2,
                  "dart n=%u: %g %g %g", n, d.lambda, d.lambda2, d.mu);
            ss_eigen_free(&d);
            ss_eigen_free(&sm);
        }
}

SS_TEST(sharp_rules_bad_input_and_cli)
{
    ss_eigen_options o = { 0 };
    ss_eigen_result r = { 0 };
    ss_error e = { 0 };
    o.rule = SS_RULE_CREASE;
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_CATMARK, 0, &o, &e) == SS_ERR_ARG, "k = 0 accepted");
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_CATMARK, SS_EIGEN_FULL_MAX_VALENCE + 1, &o, &e) == SS_ERR_LIMIT,
          "huge k accepted");
    o.method = SS_EIGEN_FOURIER;
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_CATMARK, 3, &o, &e) == SS_ERR_ARG && strstr(e.message, "symmetry"),
          "fourier accepted: %s", e.message);
    o.method = SS_EIGEN_AUTO;
    o.rule = SS_RULE_DART;
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_LOOP, 2, &o, &e) == SS_ERR_ARG, "dart of valence 2 accepted");
    o.rule = (ss_vertex_rule)7;
    CHECK(ss_eigen_analyze(&r, SS_SCHEME_LOOP, 4, &o, &e) == SS_ERR_ARG, "rule 7 accepted");

    cli_result c;
    CHECK(cli_run(&c, "analyze eigen --rule crease --scheme catmark --valence 2,3 --p 1 --csv") == 0, "status %d: %s",
          c.status, c.err);
    CHECK(strstr(c.out, "scheme,rule,k,lambda,lambda2,mu,p,ratio,holds\n") != NULL, "header: %s", c.out);
    CHECK(strstr(c.out, "catmark,crease,2,0.5,0.5") != NULL, "k = 2 row: %s", c.out);
    CHECK(cli_run(&c, "analyze eigen --rule corner --scheme loop --valence 1..3") == 0, "status %d: %s", c.status,
          c.err);
    CHECK(strstr(c.out, "corner rule") && strstr(c.out, "n_L is C1") && strstr(c.out, "needs b = 1"), "table: %s",
          c.out);
    CHECK(cli_run(&c, "analyze eigen --rule bevel") == 2 && strstr(c.err, "bevel"), "bad rule: %d %s", c.status, c.err);
    CHECK(cli_run(&c, "analyze eigen --rule dart --valence 2") == 2 && strstr(c.err, "below 3"), "dart 2: %s", c.err);
    CHECK(cli_run(&c, "analyze eigen --rule crease --method fourier") == 2 && strstr(c.err, "fourier"), "fourier: %s",
          c.err);
}

int main(void)
{
    SS_RUN(lambda_matches_stam_catmark);
    SS_RUN(lambda_matches_closed_form_loop);
    SS_RUN(lambda_large_valence_fourier);
    SS_RUN(full_and_fourier_spectra_agree);
    SS_RUN(matrix_rows_affine_within_two_ring);
    SS_RUN(left_eigenvector_is_limit_mask);
    SS_RUN(p_half_holds_up_to_paper_valences);
    SS_RUN(p_at_least_one_holds_everywhere);
    SS_RUN(p_one_ratio_tends_to_one);
    SS_RUN(p_crit_is_the_threshold);
    SS_RUN(profiles_match_theorem_conditions);
    SS_RUN(library_bad_input);
    SS_RUN(cli_bad_input);
    SS_RUN(cli_csv_columns_and_values);
    SS_RUN(cli_table_states_valence_limits);
    SS_RUN(cli_plots_are_written);
    SS_RUN(crease_and_corner_spectra_match_closed_forms);
    SS_RUN(regular_sharp_sectors_have_regular_ratio);
    SS_RUN(dart_centre_row_is_smooth);
    SS_RUN(sharp_rules_bad_input_and_cli);
    SS_TEST_EXIT();
}
