/* subshade analyze: the eigenstructure behind Theorem 1 (Figure 2), the
 * blending profiles (Figure 3) and measured smoothness of the normal fields
 * (cli/analyze_smooth.c). */
#include "cli.h"
#include "analyze.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char *const usage_text =
    "usage: subshade analyze eigen [--scheme catmark|loop|both] [--valence LIST] [--p LIST]\n"
    "                              [--method auto|full|fourier] [--csv] [--plot FILE.svg|FILE.png]\n"
    "                              [--rule smooth|dart|crease|corner]\n"
    "       subshade analyze profile [--p LIST] --plot FILE.svg|FILE.png\n"
    "       subshade analyze smoothness MESH [shade options] [--from K --to L] [--tol T] [--json]\n"
    "\n"
    "eigen: the local subdivision matrix of the two-ring of a valence-n vertex (6n+1 points for\n"
    "  Catmull-Clark, 3n+1 for Loop), assembled from the library's own refinement stencils, and\n"
    "  its spectrum (LAPACK dgeev): lambda (subdominant), mu (next), the Fourier mode and ring\n"
    "  each comes from, Theorem 1's ratio mu^(p+1)/lambda^2 per p (C1 when < 1) and\n"
    "  p_crit = 2 ln(lambda)/ln(mu) - 1, the p above which the ratio is < 1.\n"
    "  --scheme   default both            --valence  default 3..30 (e.g. 5 or 3..12,16,24)\n"
    "  --p        default 0.5,1,2         --method   default auto (full matrix up to n = 64)\n"
    "  --csv      rows scheme,valence,lambda,mu,p,ratio,holds on standard output\n"
    "  --plot     the paper's Figure 2: ratio against valence, one curve per p, and ratio = 1\n"
    "  --rule     the centre's vertex rule (default smooth).  dart: a valence-n vertex with one\n"
    "             infinitely sharp edge, the whole two-ring; crease / corner: one sector of k\n"
    "             faces between two infinitely sharp edges (--valence gives k, default 1..12;\n"
    "             corner: the vertex sharp too), its two-ring of 6k+3 or 3k+3 points.  lambda,\n"
    "             lambda2 and mu are the three largest eigenvalues below 1 (with multiplicity),\n"
    "             the ratio is mu^(p+1)/lambda2^2, and the vertex is extraordinary for the\n"
    "             blend (needs b = 1) when mu > lambda2^2 (n_L's derivative grows).\n"
    "             --csv rows: scheme,rule,k,lambda,lambda2,mu,p,ratio,holds (a ratio of 1\n"
    "             within 1e-9 does not hold)\n"
    "profile: the paper's Figure 3, the cubic B-spline equivalents of the A3 and A4 blending\n"
    "  functions raised to each p (default 0.5,1,2), with their control polygons.\n"
    "smoothness: see 'subshade analyze smoothness --help'.\n";

int ss_analyze_usage(FILE *f)
{
    fputs(usage_text, f);
    return f == stdout ? SS_EXIT_OK : SS_EXIT_USAGE;
}

/* ---- argument lists ----------------------------------------------------- */

#define MAX_VALENCES 4096
#define MAX_PS 16

/* "3..30", "8", "3..12,16,24"; each valence within min..SS_EIGEN_MAX_VALENCE (min 3, or 1
 * for the faces of a crease or corner sector). */
static int parse_valences(const char *s, uint32_t *out, int *count, long min)
{
    const char *cmd = "analyze eigen";
    char buf[256];
    if (strlen(s) >= sizeof buf) return ss_cli_fail(cmd, "--valence list is too long");
    strcpy(buf, s);
    *count = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        char *dots = strstr(tok, "..");
        long lo, hi;
        if (dots) {
            *dots = 0;
            if (ss_cli_parse_int(tok, -1000000000L, 1000000000L, &lo) ||
                ss_cli_parse_int(dots + 2, -1000000000L, 1000000000L, &hi))
                return ss_cli_fail(cmd, "--valence: '%s..%s' is not a range of integers", tok, dots + 2);
        } else {
            if (ss_cli_parse_int(tok, -1000000000L, 1000000000L, &lo))
                return ss_cli_fail(cmd, "--valence: '%s' is not an integer", tok);
            hi = lo;
        }
        if (lo > hi) return ss_cli_fail(cmd, "--valence: range %ld..%ld is empty", lo, hi);
        if (lo < min && min == 3)
            return ss_cli_fail(cmd, "--valence: %ld is below 3 (a vertex of a closed surface has "
                                    "at least 3 edges)", lo);
        if (lo < min)
            return ss_cli_fail(cmd, "--valence: %ld is below 1 (a sector has at least one face)", lo);
        if (hi > (long)SS_EIGEN_MAX_VALENCE)
            return ss_cli_fail(cmd, "--valence: %ld is absurdly high (the limit is %u)", hi,
                               SS_EIGEN_MAX_VALENCE);
        for (long v = lo; v <= hi; v++) {
            if (*count >= MAX_VALENCES)
                return ss_cli_fail(cmd, "--valence: more than %d valences", MAX_VALENCES);
            out[(*count)++] = (uint32_t)v;
        }
    }
    if (*count == 0) return ss_cli_fail(cmd, "--valence: empty list");
    return 0;
}

int ss_analyze_parse_ps(const char *cmd, const char *s, double *out, int *count)
{
    char buf[256];
    if (strlen(s) >= sizeof buf) return ss_cli_fail(cmd, "--p list is too long");
    strcpy(buf, s);
    *count = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        double p;
        if (ss_cli_parse_double(tok, -INFINITY, INFINITY, &p))
            return ss_cli_fail(cmd, "--p: '%s' is not a finite number", tok);
        if (!(p > 0.0)) return ss_cli_fail(cmd, "--p: %s is not positive (p must be > 0)", tok);
        if (p > 1000.0) return ss_cli_fail(cmd, "--p: %s is absurdly high (the limit is 1000)", tok);
        if (*count >= MAX_PS) return ss_cli_fail(cmd, "--p: more than %d values", MAX_PS);
        out[(*count)++] = p;
    }
    if (*count == 0) return ss_cli_fail(cmd, "--p: empty list");
    return 0;
}

/* ---- eigen ----------------------------------------------------------------- */

static const uint32_t p_colours[MAX_PS] = { 0x1f5fbf, 0x000000, 0xc02020, 0x209040, 0x9040b0,
                                            0xd08000, 0x00a0a0, 0x806040, 0x606060, 0xff40a0,
                                            0x4080ff, 0x80c000, 0xa00060, 0x004080, 0xc0a000,
                                            0x40c0c0 };

static void describe(char *buf, size_t n, int mode, int ring, uint32_t mult)
{
    char m[16];
    if (mode < 0) snprintf(m, sizeof m, "mixed");
    else snprintf(m, sizeof m, "%d", mode);
    snprintf(buf, n, "mode %s ring %s x%u", m, ring == 1 ? "1" : ring == 2 ? "2" : "1+2", mult);
}

static const char *ss_analyze_rule_name(ss_vertex_rule r)
{
    return r == SS_RULE_DART ? "dart" : r == SS_RULE_CREASE ? "crease" : r == SS_RULE_CORNER ? "corner" : "smooth";
}

/* The table (or CSV rows) of a sharp rule for one scheme; lam2 and mu receive
 * lambda2 and mu per entry of val.  Returns the exit status. */
static int eigen_rule_rows(ss_scheme sc, const ss_eigen_options *eo, const uint32_t *val, int nval,
                           const double *ps, int nps, int csv, double *lam2, double *mu)
{
    const char *cmd = "analyze eigen", *rn = ss_analyze_rule_name(eo->rule);
    int sector = eo->rule != SS_RULE_DART, loop = sc == SS_SCHEME_LOOP;
    if (!csv) {
        printf("%s, %s rule: %s, assembled from the library's stencils\n", loop ? "Loop" : "Catmull-Clark", rn,
               sector ? (loop ? "the sector's two-ring of 3k+3 points" : "the sector's two-ring of 6k+3 points")
                      : (loop ? "the two-ring of 3n+1 points" : "the two-ring of 6n+1 points"));
        printf("%5s  %-18s %-18s %-18s %-9s %-8s %-15s", sector ? "k" : "n", "lambda", "lambda2", "mu",
               "mu/l2^2", "p_crit", "blend");
        for (int q = 0; q < nps; q++) {
            char h[32];
            snprintf(h, sizeof h, "ratio p=%g", ps[q]);
            printf(" %-12s", h);
        }
        printf("\n");
    }
    for (int k = 0; k < nval; k++) {
        ss_eigen_result er = { 0 };
        ss_error e = { 0 };
        ss_result r = ss_eigen_analyze(&er, sc, val[k], eo, &e);
        if (r != SS_OK) return ss_cli_report(cmd, r, &e);
        lam2[k] = er.lambda2;
        mu[k] = er.mu;
        double growth = er.mu / (er.lambda2 * er.lambda2);
        /* mu = lambda2^2 exactly (1/4 = (1/2)^2) is the regular case: allow rounding */
        int extraordinary = growth > 1 + 1e-9;
        /* p_crit = 2 ln(lambda2)/ln(mu) - 1, also where mu = lambda2 (then 1) */
        double pc = er.mu > 0 && er.mu <= er.lambda2 * (1 + 1e-12) && er.lambda2 < 1
                        ? fmax(0.0, 2 * log(er.lambda2) / log(er.mu) - 1) : NAN;
        if (csv) {
            for (int q = 0; q < nps; q++) {
                double ratio = ss_eigen_ratio(er.lambda2, er.mu, ps[q]);
                printf("%s,%s,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", ss_scheme_name(sc), rn, val[k], er.lambda,
                       er.lambda2, er.mu, ps[q], ratio, ratio < 1.0 - 1e-9);
            }
        } else {
            printf("%5u  %-18.15f %-18.15f %-18.15f %-9.5f %-8.4f %-15s", val[k], er.lambda, er.lambda2, er.mu,
                   growth, pc, extraordinary ? "needs b = 1" : "n_L is C1");
            for (int q = 0; q < nps; q++) {
                double ratio = ss_eigen_ratio(er.lambda2, er.mu, ps[q]);
                char cell[32];
                /* a ratio of 1 up to rounding does not satisfy the strict condition */
                snprintf(cell, sizeof cell, "%.6f%s", ratio, ratio < 1.0 - 1e-9 ? "" : " !");
                printf(" %-12s", cell);
            }
            printf("\n");
        }
        ss_eigen_free(&er);
    }
    if (!csv) printf("\n");
    return SS_EXIT_OK;
}

static int cmd_eigen(int argc, char **argv)
{
    const char *cmd = "analyze eigen";
    uint32_t *val = malloc(MAX_VALENCES * sizeof *val);
    if (!val) return ss_cli_fail(cmd, "out of memory");
    int nval = 0, nps = 3, csv = 0, schemes = 3, rc = SS_EXIT_OK;
    double ps[MAX_PS] = { 0.5, 1.0, 2.0 };
    const char *plot_path = NULL;
    ss_eigen_options eo = { 0 };
    const char *val_s = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { free(val); return ss_analyze_usage(stdout); }
        else if (!strcmp(a, "--csv")) csv = 1;
        else if (!strcmp(a, "--scheme")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) { rc = SS_EXIT_USAGE; goto out; }
            if (!strcmp(v, "catmark")) schemes = 1;
            else if (!strcmp(v, "loop")) schemes = 2;
            else if (!strcmp(v, "both")) schemes = 3;
            else { rc = ss_cli_fail(cmd, "--scheme '%s': use catmark, loop or both", v); goto out; }
        } else if (!strcmp(a, "--valence")) {
            if (!(val_s = ss_cli_value(cmd, argc, argv, &i))) { rc = SS_EXIT_USAGE; goto out; }
        } else if (!strcmp(a, "--rule")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) { rc = SS_EXIT_USAGE; goto out; }
            if (!strcmp(v, "smooth")) eo.rule = SS_RULE_SMOOTH;
            else if (!strcmp(v, "dart")) eo.rule = SS_RULE_DART;
            else if (!strcmp(v, "crease")) eo.rule = SS_RULE_CREASE;
            else if (!strcmp(v, "corner")) eo.rule = SS_RULE_CORNER;
            else { rc = ss_cli_fail(cmd, "--rule '%s': use smooth, dart, crease or corner", v); goto out; }
        } else if (!strcmp(a, "--p")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i)) || ss_analyze_parse_ps(cmd, v, ps, &nps)) {
                rc = SS_EXIT_USAGE;
                goto out;
            }
        } else if (!strcmp(a, "--method")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) { rc = SS_EXIT_USAGE; goto out; }
            if (!strcmp(v, "auto")) eo.method = SS_EIGEN_AUTO;
            else if (!strcmp(v, "full")) eo.method = SS_EIGEN_FULL;
            else if (!strcmp(v, "fourier")) eo.method = SS_EIGEN_FOURIER;
            else { rc = ss_cli_fail(cmd, "--method '%s': use auto, full or fourier", v); goto out; }
        } else if (!strcmp(a, "--plot")) {
            if (!(plot_path = ss_cli_value(cmd, argc, argv, &i))) { rc = SS_EXIT_USAGE; goto out; }
        } else {
            rc = ss_cli_fail(cmd, "unknown option '%s' (see --help)", a);
            goto out;
        }
    }
    int sector = eo.rule == SS_RULE_CREASE || eo.rule == SS_RULE_CORNER, sharp = eo.rule != SS_RULE_SMOOTH;
    if (val_s) {
        if (parse_valences(val_s, val, &nval, sector ? 1 : 3)) { rc = SS_EXIT_USAGE; goto out; }
    } else {
        for (uint32_t v = sector ? 1 : 3; v <= (sharp ? 12u : 30u); v++) val[nval++] = v;
    }
    if (sharp && eo.method == SS_EIGEN_FOURIER) {
        rc = ss_cli_fail(cmd, "--method fourier needs rotational symmetry, which a %s has not (use auto or "
                         "full)", ss_analyze_rule_name(eo.rule));
        goto out;
    }
    if (eo.method == SS_EIGEN_FULL || sharp)
        for (int k = 0; k < nval; k++)
            if (val[k] > SS_EIGEN_FULL_MAX_VALENCE) {
                rc = sharp ? ss_cli_fail(cmd, "--rule %s handles up to %u, not %u", ss_analyze_rule_name(eo.rule),
                                         SS_EIGEN_FULL_MAX_VALENCE, val[k])
                           : ss_cli_fail(cmd, "--method full handles valences up to %u, not %u (use auto "
                                         "or fourier)", SS_EIGEN_FULL_MAX_VALENCE, val[k]);
                goto out;
            }
    static const char *const plot_exts[] = { ".svg", ".png", NULL };
    if (plot_path) { /* refuse a bad extension or place before the work */
        if (ss_cli_check_output(cmd, plot_path, plot_exts)) {
            rc = SS_EXIT_USAGE;
            goto out;
        }
    }

    /* per scheme, per valence: lambda, mu */
    double *lam = calloc(2 * (size_t)nval, sizeof *lam), *mu = calloc(2 * (size_t)nval, sizeof *mu);
    double *xs = calloc((size_t)nval, sizeof *xs), *ys = calloc(2 * (size_t)MAX_PS * nval, sizeof *ys);
    if (!lam || !mu || !xs || !ys) { rc = ss_cli_fail(cmd, "out of memory"); goto out2; }
    if (csv) printf(sharp ? "scheme,rule,k,lambda,lambda2,mu,p,ratio,holds\n" : "scheme,valence,lambda,mu,p,ratio,holds\n");
    for (int s = 0; s < 2; s++) {
        if (!(schemes & (1 << s))) continue;
        ss_scheme sc = s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        if (sharp) {
            /* lam holds lambda2: the ratio and the plot use the smaller tangent eigenvalue */
            if ((rc = eigen_rule_rows(sc, &eo, val, nval, ps, nps, csv, lam + s * nval, mu + s * nval)))
                goto out2;
            continue;
        }
        if (!csv) {
            printf("%s: two-ring matrix of %s points, assembled from the library's stencils\n",
                   s ? "Loop" : "Catmull-Clark", s ? "3n+1" : "6n+1");
            printf("%5s  %-18s %-22s %-18s %-22s %-8s", "n", "lambda", "lambda from", "mu", "mu from",
                   "p_crit");
            for (int k = 0; k < nps; k++) {
                char h[32];
                snprintf(h, sizeof h, "ratio p=%g", ps[k]);
                printf(" %-12s", h);
            }
            printf("\n");
        }
        for (int k = 0; k < nval; k++) {
            ss_eigen_result er = { 0 };
            ss_error e = { 0 };
            ss_result r = ss_eigen_analyze(&er, sc, val[k], &eo, &e);
            if (r != SS_OK) { rc = ss_cli_report(cmd, r, &e); goto out2; }
            lam[s * nval + k] = er.lambda;
            mu[s * nval + k] = er.mu;
            if (csv) {
                for (int q = 0; q < nps; q++) {
                    double ratio = ss_eigen_ratio(er.lambda, er.mu, ps[q]);
                    printf("%s,%u,%.17g,%.17g,%.17g,%.17g,%d\n", ss_scheme_name(sc), val[k], er.lambda,
                           er.mu, ps[q], ratio, ratio < 1.0);
                }
            } else {
                char lf[48], mf[48];
                describe(lf, sizeof lf, er.lambda_mode, er.lambda_ring, er.lambda_multiplicity);
                describe(mf, sizeof mf, er.mu_mode, er.mu_ring, er.mu_multiplicity);
                printf("%5u  %-18.15f %-22s %-18.15f %-22s %-8.4f", val[k], er.lambda, lf, er.mu, mf,
                       ss_eigen_p_crit(er.lambda, er.mu));
                for (int q = 0; q < nps; q++) {
                    double ratio = ss_eigen_ratio(er.lambda, er.mu, ps[q]);
                    char cell[32];
                    snprintf(cell, sizeof cell, "%.6f%s", ratio, ratio < 1.0 ? "" : " !");
                    printf(" %-12s", cell);
                }
                printf("\n");
            }
            ss_eigen_free(&er);
        }
        if (!csv) {
            /* the largest valence up to which the condition holds throughout */
            for (int q = 0; q < nps; q++) {
                int first_fail = -1, holds_after = 0;
                for (int k = 0; k < nval; k++) {
                    int h = ss_eigen_ratio(lam[s * nval + k], mu[s * nval + k], ps[q]) < 1.0;
                    if (!h && first_fail < 0) first_fail = k;
                    if (h && first_fail >= 0) holds_after = 1;
                }
                printf("  p = %-5g ", ps[q]);
                if (first_fail < 0)
                    printf("mu^(p+1) < lambda^2 for every valence tested (%u..%u): n_B is C1\n",
                           val[0], val[nval - 1]);
                else if (first_fail == 0)
                    printf("mu^(p+1) >= lambda^2 already at valence %u\n", val[0]);
                else
                    printf("holds up to valence %u, fails at %u%s\n", val[first_fail - 1],
                           val[first_fail], holds_after ? " (and holds again at some valences)" : "");
            }
            printf("\n");
        }
    }
    if (plot_path) {
        ss_plot plot = { 0 };
        for (int k = 0; k < nval; k++) xs[k] = val[k];
        for (int s = 0; s < 2; s++) {
            if (!(schemes & (1 << s))) continue;
            ss_plot_panel *pn = &plot.panel[plot.num_panels++];
            static char titles[2][64];
            snprintf(titles[s], sizeof titles[s], "%s%s%s", s ? "Loop" : "Catmull-Clark", sharp ? ", " : "",
                     sharp ? ss_analyze_rule_name(eo.rule) : "");
            pn->title = titles[s];
            pn->xlabel = sector ? "faces k in the sector" : "valence n";
            pn->ylabel = sharp ? "μᵖ⁺¹ / λ₂²" : "μᵖ⁺¹ / λ²";
            pn->has_hline = 1;
            pn->hline = 1.0;
            pn->hline_label = "ratio = 1";
            pn->legend = 1; /* bottom right: below the curves, which rise to the right */
            static char labels[MAX_PS][32];
            for (int q = 0; q < nps; q++) {
                double *y = ys + ((size_t)s * MAX_PS + q) * nval;
                for (int k = 0; k < nval; k++) y[k] = ss_eigen_ratio(lam[s * nval + k], mu[s * nval + k], ps[q]);
                snprintf(labels[q], sizeof labels[q], "p = %g", ps[q]);
                ss_plot_series *se = &pn->series[pn->num_series++];
                se->x = xs;
                se->y = y;
                se->count = (uint32_t)nval;
                se->rgb = p_colours[q];
                se->markers = nval <= 60;
                se->label = labels[q];
            }
        }
        if (plot.num_panels == 1) plot.width = 600;
        ss_warnings w = { 0 };
        ss_error e = { 0 };
        ss_result r = ss_plot_write(&plot, plot_path, &w, &e);
        ss_cli_print_warnings(&w);
        ss_warnings_free(&w);
        if (r != SS_OK) { rc = ss_cli_report(cmd, r, &e); goto out2; }
        if (!csv) printf("plot written to %s\n", plot_path);
    }
out2:
    free(lam);
    free(mu);
    free(xs);
    free(ys);
out:
    free(val);
    return rc;
}

/* ---- profile ------------------------------------------------------------ */

static int cmd_profile(int argc, char **argv)
{
    const char *cmd = "analyze profile";
    int nps = 3;
    double ps[MAX_PS] = { 0.5, 1.0, 2.0 };
    const char *plot_path = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) return ss_analyze_usage(stdout);
        else if (!strcmp(a, "--p")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i)) || ss_analyze_parse_ps(cmd, v, ps, &nps))
                return SS_EXIT_USAGE;
        } else if (!strcmp(a, "--plot")) {
            if (!(plot_path = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
        } else
            return ss_cli_fail(cmd, "unknown option '%s' (see --help)", a);
    }
    if (!plot_path) return ss_cli_fail(cmd, "--plot FILE.svg|FILE.png is required");
    static const char *const exts[] = { ".svg", ".png", NULL };
    if (ss_cli_check_output(cmd, plot_path, exts)) return SS_EXIT_USAGE;

    enum { NS = 321 };
    static double x[NS], y[2][MAX_PS][NS], cx[9], cy[2][9];
    static char labels[2][MAX_PS][40];
    for (int i = 0; i < NS; i++) x[i] = -4.0 + 8.0 * i / (NS - 1);
    for (int i = 0; i < 9; i++) {
        cx[i] = i - 4;
        cy[0][i] = ss_profile_control(SS_PROFILE_A3, i - 4);
        cy[1][i] = ss_profile_control(SS_PROFILE_A4, i - 4);
    }
    ss_plot plot = { 0 };
    plot.num_panels = 1;
    plot.width = 800;
    plot.height = 500;
    ss_plot_panel *pn = &plot.panel[0];
    pn->title = "Univariate blending functions: A3 (solid), A4 (dashed)";
    pn->xlabel = "parameter (control points at the integers)";
    pn->ylabel = "bᵖ";
    pn->ymin = 0.0;
    pn->ymax = 1.6;
    pn->legend = 2; /* top left: the curves are low there */
    for (int k = 0; k < 2; k++) { /* control polygons in grey */
        ss_plot_series *se = &pn->series[pn->num_series++];
        se->x = cx;
        se->y = cy[k];
        se->count = 9;
        se->rgb = k ? 0xb0b0b0 : 0x909090;
        se->width = 1.2;
        se->dashed = k;
        se->markers = 1;
        se->label = k ? "A4 control polygon" : "A3 control polygon";
    }
    printf("%-6s %-4s", "p", "kind");
    for (int i = 0; i <= 6; i++) printf("  b(%.1f)  ", 0.5 * i);
    printf("\n");
    for (int q = 0; q < nps && pn->num_series + 2 <= SS_PLOT_MAX_SERIES; q++) {
        /* dark red (smallest p) to bright red (largest p), as the paper's figure */
        double t = nps > 1 ? (double)q / (nps - 1) : 1.0;
        uint32_t red = (uint32_t)lround(110 + 145 * t), gb = (uint32_t)lround(60 * t);
        for (int k = 0; k < 2; k++) {
            ss_profile_kind kind = k ? SS_PROFILE_A4 : SS_PROFILE_A3;
            for (int i = 0; i < NS; i++) y[k][q][i] = ss_profile_eval(kind, ps[q], x[i]);
            snprintf(labels[k][q], sizeof labels[k][q], "%s, p = %g", k ? "A4" : "A3", ps[q]);
            ss_plot_series *se = &pn->series[pn->num_series++];
            se->x = x;
            se->y = y[k][q];
            se->count = NS;
            se->rgb = red << 16 | gb << 8 | gb;
            se->dashed = k;
            se->label = labels[k][q];
            printf("%-6g %-4s", ps[q], k ? "A4" : "A3");
            for (int i = 0; i <= 6; i++) printf("  %-9.6f", ss_profile_eval(kind, ps[q], 0.5 * i));
            printf("\n");
        }
    }
    ss_warnings w = { 0 };
    ss_error e = { 0 };
    ss_result r = ss_plot_write(&plot, plot_path, &w, &e);
    ss_cli_print_warnings(&w);
    ss_warnings_free(&w);
    if (r != SS_OK) return ss_cli_report(cmd, r, &e);
    printf("plot written to %s\n", plot_path);
    return SS_EXIT_OK;
}

int ss_cmd_analyze(int argc, char **argv)
{
    if (argc < 2) return ss_analyze_usage(stderr);
    const char *sub = argv[1];
    if (!strcmp(sub, "--help") || !strcmp(sub, "-h") || !strcmp(sub, "help"))
        return ss_analyze_usage(stdout);
    if (!strcmp(sub, "eigen")) return ss_cli_command = "analyze eigen", cmd_eigen(argc - 1, argv + 1);
    if (!strcmp(sub, "profile")) return ss_cli_command = "analyze profile", cmd_profile(argc - 1, argv + 1);
    if (!strcmp(sub, "smoothness"))
        return ss_cli_command = "analyze smoothness", ss_analyze_smoothness(argc - 1, argv + 1);
    ss_cli_fail("analyze", "unknown analysis '%s': use eigen, profile or smoothness", sub);
    return ss_analyze_usage(stderr);
}
