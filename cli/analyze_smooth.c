/* subshade analyze smoothness: Theorem 1 measured on the user's mesh - the
 * discrete normal derivative of every field around every extraordinary
 * point, level by level, its growth factor, and the eigenvalue prediction
 * mu/lambda^2 for n_L. */
#include "budget.h"
#include "cli.h"
#include "analyze.h"
#include "shade_opts.h"
#include "subshade/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const smooth_usage =
    "usage: subshade analyze smoothness MESH [shade options] [--from K] [--to L] [--tol T] [--json]\n"
    "  Around every extraordinary point and for every field (n_L, n_S, and n_B of A1-A4): the\n"
    "  discrete normal derivative D_l = max angle(N_v, N_j) / |P_v - P_j| over the level-l\n"
    "  one-ring j, for l = K..L, and its growth factor D_l / D_(l-1).  A factor above 1 + T at\n"
    "  the last level flags the field as not C1 there; n_L is compared with mu/lambda^2 of the\n"
    "  valence (Theorem 1).  A symmetric mesh may not excite the mu mode: then the growth\n"
    "  follows another eigenvalue, and the output says which.  Pairs are taken within faces,\n"
    "  so a point whose ring is split by sharp edges is measured in each sector, never across\n"
    "  a sharp edge (\"N sectors\" in the table, \"sectors\" in JSON).\n"
    "  --from K (default 3)  --to L (default 7, lowered to the deepest level with at most 4M\n"
    "  faces unless given)  --tol T (default 0.05)  --json\n"
    "  shading options (--levels and --normals are ignored: every field is measured at every\n"
    "  level K..L; --normals-level and --weights-level must be <= K):\n";

#define MAX_TABLE_POINTS 20
#define SMOOTH_DEFAULT_MAX_FACES (4u << 20)

static void json_num(double v)
{
    if (isfinite(v)) printf("%.17g", v);
    else printf("null");
}

static void print_json(const char *path, const ss_smooth_result *r)
{
    printf("{\"mesh\": ");
    ss_cli_json_string(stdout, path);
    printf(", \"scheme\": \"%s\", \"from\": %d, \"to\": %d, \"tol\": ", ss_scheme_name(r->scheme),
           r->from, r->to);
    json_num(r->tol);
    printf(", \"points\": [");
    int nl = r->to - r->from + 1;
    for (uint32_t p = 0; p < r->num_points; p++) {
        const ss_smooth_point *pt = &r->points[p];
        printf("%s\n  {\"vertex\": %u, \"valence\": %u, \"boundary\": %s, ", p ? "," : "",
               pt->vertex, pt->valence, pt->boundary ? "true" : "false");
        if (pt->sectors > 1) printf("\"sectors\": %u, ", pt->sectors); /* split by sharp edges */
        printf("\"lambda\": ");
        json_num(pt->lambda);
        printf(", \"mu\": ");
        json_num(pt->mu);
        printf(", \"expected_growth\": ");
        json_num(pt->expected);
        printf(", \"fields\": {");
        int first = 1;
        for (int f = 0; f < SS_SMOOTH_NUM_FIELDS; f++) {
            if (!r->have[f]) continue;
            printf("%s\n    \"%s\": {\"deriv\": [", first ? "" : ",", ss_smooth_field_name((ss_smooth_field)f));
            first = 0;
            for (int i = 0; i < nl; i++) { if (i) printf(", "); json_num(pt->deriv[f][i]); }
            printf("], \"growth\": [");
            for (int i = 0; i < nl; i++) { if (i) printf(", "); json_num(pt->growth[f][i]); }
            printf("], \"not_c1\": %s, \"rising\": %s, \"falling\": %s, \"implied_eigenvalue\": ",
                   pt->not_c1[f] ? "true" : "false", pt->rising[f] ? "true" : "false",
                   pt->falling[f] ? "true" : "false");
            json_num(pt->implied[f]);
            printf(", \"nearest_eigenvalue\": ");
            json_num(pt->nearest[f]);
            printf(", \"nearest_mode\": %d, \"other_eigenvalue\": %s}", pt->nearest_mode[f],
                   pt->other_eigenvalue[f] ? "true" : "false");
        }
        printf("}}");
    }
    printf("\n]}\n");
}

static void verdict(const ss_smooth_point *pt, int f, char *buf, size_t n)
{
    if (pt->not_c1[f]) {
        if (pt->other_eigenvalue[f])
            snprintf(buf, n, "grows: not C1; rate = %.4f/lambda^2 (mode %d), not mu: the mesh "
                             "hides the mu mode (symmetric?)", pt->nearest[f], pt->nearest_mode[f]);
        else if (pt->falling[f])
            snprintf(buf, n, "grows at these levels, but the factor falls (mu/lambda^2 = %.4f): "
                             "measure deeper (--to)", pt->expected);
        else if (pt->expected <= 1.0 && (f == SS_SMOOTH_NL || f == SS_SMOOTH_A2))
            snprintf(buf, n, "grows at these levels, though mu/lambda^2 = %.4f <= 1 predicts "
                             "bounded: measure deeper (--to)", pt->expected);
        else if (pt->rising[f])
            snprintf(buf, n, "grows: not C1 (rate still rising; mu/lambda^2 = %.4f)", pt->expected);
        else
            snprintf(buf, n, "grows: not C1 (mu/lambda^2 = %.4f)", pt->expected);
    } else if (f == SS_SMOOTH_NL && pt->other_eigenvalue[f] && pt->expected > 1.0)
        snprintf(buf, n, "bounded: the mu mode is not excited (symmetric mesh?)");
    else
        snprintf(buf, n, "bounded (C1)");
}

static void print_table(const char *path, const ss_smooth_result *r)
{
    int nl = r->to - r->from + 1;
    uint32_t flagged[SS_SMOOTH_NUM_FIELDS] = { 0 };
    for (uint32_t p = 0; p < r->num_points; p++)
        for (int f = 0; f < SS_SMOOTH_NUM_FIELDS; f++) flagged[f] += (uint32_t)r->points[p].not_c1[f];
    printf("%s: %s, levels %d..%d, %u extraordinary point%s\n", path,
           r->scheme == SS_SCHEME_LOOP ? "Loop" : "Catmull-Clark", r->from, r->to, r->num_points,
           r->num_points == 1 ? "" : "s");
    printf("D_l = max angle(N_v, N_j) / |P_v - P_j| over the level-l one-ring (rad per unit length);"
           " growth = D_l / D_(l-1)\n");
    for (uint32_t p = 0; p < r->num_points && p < MAX_TABLE_POINTS; p++) {
        const ss_smooth_point *pt = &r->points[p];
        printf("\nvertex %u: valence %u, %s", pt->vertex, pt->valence, pt->boundary ? "boundary" : "interior");
        if (pt->sectors > 1) printf(", %u sectors between sharp edges (measured within each)", pt->sectors);
        if (isfinite(pt->expected))
            printf(", lambda %.6f, mu %.6f, predicted n_L growth mu/lambda^2 = %.4f\n", pt->lambda,
                   pt->mu, pt->expected);
        else
            printf(" (no interior eigen prediction)\n");
        printf("  %-5s", "field");
        for (int i = 0; i < nl; i++) printf(" D_%-8d", r->from + i);
        for (int i = 1; i < nl; i++) printf(" %2d->%-4d", r->from + i - 1, r->from + i);
        printf("  verdict\n");
        for (int f = 0; f < SS_SMOOTH_NUM_FIELDS; f++) {
            printf("  %-5s", ss_smooth_field_name((ss_smooth_field)f));
            if (!r->have[f]) { printf(" (not computed)\n"); continue; }
            for (int i = 0; i < nl; i++) printf(" %-10.4g", pt->deriv[f][i]);
            for (int i = 1; i < nl; i++) printf(" %-8.4f", pt->growth[f][i]);
            char v[160];
            verdict(pt, f, v, sizeof v);
            printf("  %s\n", v);
        }
    }
    if (r->num_points > MAX_TABLE_POINTS)
        printf("\n(%u more points; --json lists all)\n", r->num_points - MAX_TABLE_POINTS);
    printf("\nnot C1 (growth > 1 + %g at level %d):", r->tol, r->to);
    for (int f = 0; f < SS_SMOOTH_NUM_FIELDS; f++)
        if (r->have[f]) printf("  %s %u/%u", ss_smooth_field_name((ss_smooth_field)f), flagged[f], r->num_points);
    printf("\n");
}

static int run(ss_shade_cli *sc, ss_smooth_options *op, int argc, char **argv);

int ss_analyze_smoothness(int argc, char **argv)
{
    ss_smooth_options o = { 0 };
    ss_shade_cli sc;
    ss_shade_cli_init(&sc);
    int rc = run(&sc, &o, argc, argv);
    ss_shade_cli_free(&sc);
    return rc;
}

static int run(ss_shade_cli *sc, ss_smooth_options *op, int argc, char **argv)
{
    const char *cmd = "analyze smoothness";
    const char *path = NULL;
    int json = 0;
    long n;
    ss_smooth_options o = *op;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        int k = ss_shade_cli_parse(sc, cmd, argc, argv, &i);
        if (k < 0) return SS_EXIT_USAGE;
        if (k > 0) continue;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(smooth_usage, stdout);
            fputs(ss_shade_cli_help, stdout);
            return SS_EXIT_OK;
        }
        else if (!strcmp(a, "--json")) json = 1;
        else if (!strcmp(a, "--from") || !strcmp(a, "--to")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (ss_cli_parse_int(v, 1, SS_MAX_LEVEL, &n))
                return ss_cli_fail(cmd, "%s '%s': use a level in 1..%d", a, v, SS_MAX_LEVEL);
            if (a[2] == 'f') o.from = (int)n;
            else o.to = (int)n;
        } else if (!strcmp(a, "--tol")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (ss_cli_parse_double(v, 1e-9, 10.0, &o.tol))
                return ss_cli_fail(cmd, "--tol '%s': use a number in (0, 10]", v);
        } else if (a[0] == '-' && a[1]) {
            return ss_cli_fail(cmd, "unknown option '%s' (see --help)", a);
        } else if (path) {
            return ss_cli_fail(cmd, "more than one mesh given ('%s' and '%s')", path, a);
        } else
            path = a;
    }
    if (!path) {
        ss_cli_fail(cmd, "no mesh given (see --help)");
        return SS_EXIT_USAGE;
    }
    int from = o.from ? o.from : 3, to = o.to ? o.to : 7;
    if (from >= to)
        return ss_cli_fail(cmd, "--from %d must be below --to %d (at least two levels give one "
                                "growth factor)", from, to);
    if (from >= SS_MAX_LEVEL)
        return ss_cli_fail(cmd, "--from %d: the deepest level is %d", from, SS_MAX_LEVEL);

    ss_mesh mesh = { 0 };
    ss_warnings w = { 0 };
    ss_error e = { 0 };
    ss_result r;
    int loaded = ss_cli_load_mesh(cmd, path, &sc->mesh, &mesh);
    if (loaded != SS_EXIT_OK) return loaded;
    /* K_n and K_w must exist at the first level measured */
    if (sc->opts.normals_level > from || sc->opts.weights_level > from) {
        ss_warnings_free(&w);
        ss_mesh_free(&mesh);
        return ss_cli_fail(cmd, "--%s-level %d is above --from %d (the first level measured)",
                           sc->opts.normals_level > from ? "normals" : "weights",
                           sc->opts.normals_level > from ? sc->opts.normals_level : sc->opts.weights_level,
                           from);
    }
    sc->levels = from;
    int st = ss_shade_cli_finish(sc, cmd, &mesh);
    if (st != SS_EXIT_OK) {
        ss_warnings_free(&w);
        ss_mesh_free(&mesh);
        return st;
    }
    o.shade = sc->opts;
    o.shade.progress = ss_shade_cli_progress; /* long runs show progress on a terminal */
    o.shade.progress_user = (void *)cmd;
    uint64_t budget = ss_cli_budget(sc->mesh.max_memory);
    o.max_bytes = budget == UINT64_MAX ? 0 : budget;
    /* The default --to 7 should not take minutes on a big mesh: without an
     * explicit --to, stop at the deepest level with at most 4M faces. */
    if (!o.to) o.max_faces = SMOOTH_DEFAULT_MAX_FACES;
    ss_smooth_result res = { 0 };
    r = ss_smooth_measure(&mesh, &o, &res, &w, &e);
    ss_shade_cli_progress_end();
    ss_cli_print_warnings(&w);
    ss_warnings_free(&w);
    ss_mesh_free(&mesh);
    if (r != SS_OK) return ss_cli_report(cmd, r, &e);
    if (res.num_points == 0) {
        const char *s = o.shade.scheme == SS_SCHEME_LOOP ? "Loop" : "Catmull-Clark";
        if (json) {
            printf("{\"mesh\": ");
            ss_cli_json_string(stdout, path);
            printf(", \"scheme\": \"%s\", \"points\": [], \"note\": \"no extraordinary vertices\"}\n",
                   ss_scheme_name(o.shade.scheme));
        } else
            printf("%s: no extraordinary vertices for %s: nothing to measure (the surface is C2 "
                   "away from extraordinary points)\n", path, s);
        ss_smooth_free(&res);
        return SS_EXIT_OK;
    }
    if (json) print_json(path, &res);
    else print_table(path, &res);
    ss_smooth_free(&res);
    return SS_EXIT_OK;
}
