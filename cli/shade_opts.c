/* Parsing the shared shading options (see shade_opts.h). */
#include "shade_opts.h"
#include "budget.h"

#include <errno.h>
#include <sys/stat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

const char ss_shade_cli_help[] =
    "  --scheme auto|catmark|loop   subdivision scheme (default auto: Loop for all-triangle meshes)\n"
    "  --levels L                   subdivision levels 0..12 (default 3)\n"
    "  --boundary edge|corner       boundary interpolation (default corner, or the file's\n"
    "                               't interpolateboundary')\n"
    "  --normals nL|nS|A1|A2|A3|A4  normal field: limit, subdivided, or blended with approach\n"
    "                               A1..A4 (default A4, the paper's recommendation)\n"
    "  --p P                        blend exponent p > 0 (default 1)\n"
    "  --p-file F                   per-control-vertex p: lines 'vertex_index p' (0-based; '#'\n"
    "                               comments); unlisted vertices get --p\n"
    "  --normals-level K            level K_n at which normals are initialised, 0..L (default 0)\n"
    "  --weights-level K|auto       level K_w at which blend weights are initialised, 0..L, or\n"
    "                               auto: the lowest that works (A3 needs separated EVs) (default 0)\n"
    "  --average linear|spherical   how normals are averaged (default linear)\n"
    "  --sharp-weights theory|regular|boundary|zero\n"
    "                               which crease, corner and dart vertices count as extraordinary\n"
    "                               for the blend (default theory: Theorem 1 per sector; the others\n"
    "                               are ssss's 'sharp is regular / boundary / 0', for comparison)\n"
    "  --uv-linear MODE             how texture coordinates are refined (OpenSubdiv's face-varying\n"
    "                               linear interpolation): all (default), none, corners-only,\n"
    "                               corners-plus1, corners-plus2, boundaries\n"
    "  --normals-from area|input    n_S starts from area-weighted normals (default) or the file's\n"
    "                               vn / nx ny nz at level 0 (needs --normals-level 0)\n"
    "  --threads N                  threads, 1..64 (default 1)\n"
    "  --fix-orientation            flip faces so orientation agrees instead of failing\n"
    "  --triangulate                split polygons into triangle fans first (for Loop)\n"
    "  --sharpen-angle DEG          edges whose dihedral angle exceeds DEG become infinitely sharp\n"
    "  --ignore-sharpness           drop the file's sharpness tags (fs/as lines, t crease/corner)\n"
    "  --weld [TOL]                 merge vertices closer than TOL times the bounding box diagonal\n"
    "                               (default 1e-6): meshes split at UV seams become one surface\n"
    SS_CLI_MAX_MEMORY_HELP;

void ss_shade_cli_init(ss_shade_cli *c)
{
    memset(c, 0, sizeof *c);
    c->scheme_auto = 1;
    c->levels = SS_SHADE_DEFAULT_LEVELS;
    c->normals = SS_APPROACH_A4;
    c->opts.p = 1.0;
    c->opts.threads = 1;
}

const char *ss_shade_cli_normals_name(int normals)
{
    if (normals == SS_SHADE_CLI_NL) return "nL";
    if (normals == SS_SHADE_CLI_NS) return "nS";
    return ss_approach_name((ss_approach)normals);
}

static int parse_normals(const char *v)
{
    if (!strcmp(v, "nL") || !strcmp(v, "nl")) return SS_SHADE_CLI_NL;
    if (!strcmp(v, "nS") || !strcmp(v, "ns")) return SS_SHADE_CLI_NS;
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        const char *n = ss_approach_name((ss_approach)a);
        if (!strcmp(v, n) || (v[0] == 'a' && !strcmp(v + 1, n + 1))) return a;
    }
    return -100;
}

int ss_shade_cli_parse(ss_shade_cli *c, const char *cmd, int argc, char **argv, int *i)
{
    const char *a = argv[*i], *v;
    long n;
    if (!strcmp(a, "--scheme")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (!strcmp(v, "auto")) c->scheme_auto = 1;
        else if (!strcmp(v, "catmark")) c->scheme_auto = 0, c->opts.scheme = SS_SCHEME_CATMARK;
        else if (!strcmp(v, "loop")) c->scheme_auto = 0, c->opts.scheme = SS_SCHEME_LOOP;
        else return ss_cli_fail(cmd, "--scheme must be auto, catmark or loop (got '%s')", v), -1;
    } else if (!strcmp(a, "--fix-orientation")) {
        c->mesh.fix_orientation = 1;
    } else if (!strcmp(a, "--triangulate")) {
        c->mesh.triangulate = 1;
    } else if (!strcmp(a, "--max-memory")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (ss_cli_parse_size(v, &c->mesh.max_memory))
            return ss_cli_fail(cmd, "--max-memory must be a size such as 512M or 4G (got '%s')", v), -1;
    } else if (!strcmp(a, "--levels")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (ss_cli_parse_int(v, 0, SS_MAX_LEVEL, &c->levels))
            return ss_cli_fail(cmd, "--levels must be a whole number from 0 to %d (got '%s')", SS_MAX_LEVEL, v), -1;
    } else if (!strcmp(a, "--boundary")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        c->boundary_set = 1;
        if (!strcmp(v, "edge")) c->opts.boundary = SS_BOUNDARY_EDGE;
        else if (!strcmp(v, "corner")) c->opts.boundary = SS_BOUNDARY_CORNER;
        else return ss_cli_fail(cmd, "--boundary must be edge or corner (got '%s')", v), -1;
    } else if (!strcmp(a, "--normals")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        int k = parse_normals(v);
        if (k == -100) return ss_cli_fail(cmd, "--normals must be nL, nS, A1, A2, A3 or A4 (got '%s')", v), -1;
        c->normals = k;
    } else if (!strcmp(a, "--p")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (ss_cli_parse_double(v, SS_CLI_P_MIN, SS_CLI_P_MAX, &c->opts.p))
            return ss_cli_fail(cmd, "--p must be a positive number, at most %g (got '%s')", SS_CLI_P_MAX, v), -1;
    } else if (!strcmp(a, "--p-file")) {
        if (!(c->p_file = ss_cli_value(cmd, argc, argv, i))) return -1;
    } else if (!strcmp(a, "--normals-level")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (ss_cli_parse_int(v, 0, SS_MAX_LEVEL, &n))
            return ss_cli_fail(cmd, "--normals-level must be a whole number from 0 to %d (got '%s')", SS_MAX_LEVEL,
                               v), -1;
        c->opts.normals_level = (int)n;
    } else if (!strcmp(a, "--weights-level")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        c->weights_level_set = 1;
        if (!strcmp(v, "auto")) c->opts.weights_level = SS_SHADE_LEVEL_AUTO;
        else if (ss_cli_parse_int(v, 0, SS_MAX_LEVEL, &n))
            return ss_cli_fail(cmd, "--weights-level must be auto or a whole number from 0 to %d (got '%s')",
                               SS_MAX_LEVEL, v), -1;
        else c->opts.weights_level = (int)n;
    } else if (!strcmp(a, "--sharp-weights")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        static const char *const names[] = { "theory", "regular", "boundary", "zero" };
        int k = 0;
        while (k < 4 && strcmp(v, names[k])) k++;
        if (k == 4) return ss_cli_fail(cmd, "--sharp-weights must be theory, regular, boundary or zero (got '%s')", v), -1;
        c->opts.sharp_weights = (ss_sharp_weights)k;
    } else if (!strcmp(a, "--average")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (!strcmp(v, "linear")) c->opts.average = SS_AVERAGE_LINEAR;
        else if (!strcmp(v, "spherical")) c->opts.average = SS_AVERAGE_SPHERICAL;
        else return ss_cli_fail(cmd, "--average must be linear or spherical (got '%s')", v), -1;
    } else if (!strcmp(a, "--uv-linear")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (ss_fvar_linear_parse(v, &c->opts.uv_linear))
            return ss_cli_fail(cmd, "--uv-linear must be all, none, corners-only, corners-plus1, corners-plus2 "
                                    "or boundaries (got '%s')", v), -1;
    } else if (!strcmp(a, "--normals-from")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (!strcmp(v, "area")) c->opts.normals_from = SS_NORMALS_FROM_AREA;
        else if (!strcmp(v, "input")) c->opts.normals_from = SS_NORMALS_FROM_INPUT;
        else return ss_cli_fail(cmd, "--normals-from must be area or input (got '%s')", v), -1;
    } else if (!strcmp(a, "--threads")) {
        if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
        if (ss_cli_parse_int(v, 1, 64, &n))
            return ss_cli_fail(cmd, "--threads must be a whole number from 1 to 64 (got '%s')", v), -1;
        c->opts.threads = (int)n;
    } else {
        return ss_cli_sharpness_option(cmd, argc, argv, i, &c->mesh);
    }
    return 1;
}

/* Progress state: one line per process, drawn only on a terminal. */
static double progress_start = -1.0;
static int progress_drawn;

static double seconds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int ss_shade_cli_read_p_file(const char *cmd, const char *path, uint32_t nv, double global_p, double *p)
{
    FILE *f = fopen(path, "r");
    if (!f) return ss_cli_fail(cmd, "%s: cannot open the p-file: %s", path, strerror(errno)), -1;
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        return ss_cli_fail(cmd, "%s: is a directory, not a p-file", path), -1;
    }
    /* first_line[v]: the line that set vertex v (0: none), for duplicates. */
    unsigned long *first_line = calloc((size_t)nv + 1, sizeof *first_line);
    if (!first_line) {
        fclose(f);
        return ss_cli_fail(cmd, "%s: out of memory", path), -1;
    }
    for (uint32_t v = 0; v < nv; v++) p[v] = global_p;
    char *line = NULL;
    size_t cap = 0;
    unsigned long lineno = 0;
    int status = 0;
    ssize_t got;
    while ((got = getline(&line, &cap, f)) != -1) {
        lineno++;
        if (strlen(line) != (size_t)got) {
            status = ss_cli_fail(cmd, "%s:%lu: a NUL byte: this is not a text p-file", path, lineno);
            break;
        }
        /* a UTF-8 byte-order mark before the first line is not content */
        if (lineno == 1 && !strncmp(line, "\xEF\xBB\xBF", 3)) memmove(line, line + 3, (size_t)got - 2);
        char *hash = strchr(line, '#');
        if (hash) *hash = 0;
        /* Trailing blanks and the line end (LF or CRLF) are not content. */
        size_t len = strlen(line);
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r' || line[len - 1] == ' ' ||
                       line[len - 1] == '\t'))
            line[--len] = 0;
        char *s = line;
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') s++;
        if (!*s) continue;
        char *end;
        errno = 0;
        if (*s < '0' || *s > '9') {
            status = ss_cli_fail(cmd, "%s:%lu: expected 'vertex_index p', got '%.40s'", path, lineno, s);
            break;
        }
        unsigned long long idx = strtoull(s, &end, 10);
        if (errno || end == s || (*end && *end != ' ' && *end != '\t')) {
            status = ss_cli_fail(cmd, "%s:%lu: expected 'vertex_index p', got '%.40s'", path, lineno, s);
            break;
        }
        if (idx >= nv) {
            status = ss_cli_fail(cmd, "%s:%lu: vertex %llu out of range (the mesh has %u vertices)", path, lineno,
                                 idx, nv);
            break;
        }
        s = end;
        errno = 0;
        double val = strtod(s, &end);
        if (end == s) {
            status = ss_cli_fail(cmd, "%s:%lu: missing p after vertex %llu", path, lineno, idx);
            break;
        }
        while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n') end++;
        if (*end) {
            status = ss_cli_fail(cmd, "%s:%lu: unexpected '%.40s' after 'vertex_index p'", path, lineno, end);
            break;
        }
        if (errno == ERANGE || !isfinite(val) || !(val >= SS_CLI_P_MIN && val <= SS_CLI_P_MAX)) {
            status = ss_cli_fail(cmd, "%s:%lu: p = %g for vertex %llu must be positive, at most %g (as --p)", path,
                                 lineno, val, idx, SS_CLI_P_MAX);
            break;
        }
        if (first_line[idx]) {
            status = ss_cli_fail(cmd, "%s:%lu: vertex %llu already given on line %lu", path, lineno, idx,
                                 first_line[idx]);
            break;
        }
        first_line[idx] = lineno;
        p[idx] = val;
    }
    if (!status && ferror(f)) status = ss_cli_fail(cmd, "%s: read error: %s", path, strerror(errno));
    free(line);
    free(first_line);
    fclose(f);
    return status ? -1 : 0;
}

int ss_shade_cli_finish(ss_shade_cli *c, const char *cmd, const ss_mesh *m)
{
    if (c->scheme_auto) {
        int all_tri = 1;
        for (uint32_t f = 0; f < m->num_faces && all_tri; f++)
            all_tri = m->face_start[f + 1] - m->face_start[f] == 3;
        c->opts.scheme = all_tri ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
    }
    c->opts.boundary = ss_cli_boundary(m, c->boundary_set, c->opts.boundary);
    if (c->opts.normals_level > c->levels)
        return ss_cli_fail(cmd, "--normals-level %d is above --levels %ld", c->opts.normals_level, c->levels);
    if (c->opts.weights_level > c->levels)
        return ss_cli_fail(cmd, "--weights-level %d is above --levels %ld", c->opts.weights_level, c->levels);
    c->opts.levels = c->levels == 0 ? SS_SHADE_NO_REFINEMENT : (int)c->levels;
    /* A3 takes the lowest level that separates its EVs when the level in use
     * does not; a warning only when the user chose that level. */
    c->opts.a3_level_fallback = c->weights_level_set ? 2 : 1;
    if (c->normals == SS_SHADE_CLI_NL) c->opts.fields = SS_FIELD_NL;
    else if (c->normals == SS_SHADE_CLI_NS) c->opts.fields = SS_FIELD_NS;
    else c->opts.fields = SS_FIELD_APPROACH(c->normals);
    if (c->p_file) {
        free(c->p_vertex);
        c->p_vertex = malloc(((size_t)m->num_vertices + 1) * sizeof *c->p_vertex);
        if (!c->p_vertex) return ss_cli_fail(cmd, "out of memory for the p-file");
        if (ss_shade_cli_read_p_file(cmd, c->p_file, m->num_vertices, c->opts.p, c->p_vertex))
            return SS_EXIT_USAGE;
        c->opts.p_vertex = c->p_vertex;
    }
    progress_start = seconds_now(); /* ss_shade runs next: time it from here */
    return SS_EXIT_OK;
}

void ss_shade_cli_free(ss_shade_cli *c)
{
    free(c->p_vertex);
    c->p_vertex = NULL;
    c->opts.p_vertex = NULL;
}

const double *ss_shade_cli_normals(const ss_shade_cli *c, const ss_shade_result *r)
{
    if (c->normals == SS_SHADE_CLI_NL) return r->limit_normals;
    if (c->normals == SS_SHADE_CLI_NS) return r->subdiv_normals;
    return r->blended[c->normals];
}

const double *ss_shade_cli_weight(const ss_shade_cli *c, const ss_shade_result *r)
{
    return c->normals >= 0 ? r->weight[c->normals] : NULL;
}

void ss_shade_cli_progress(void *user, const char *stage, double fraction)
{
    double t = seconds_now();
    if (progress_start < 0) progress_start = t;
    if (t - progress_start < 1.0 || !isatty(STDERR_FILENO)) return;
    fprintf(stderr, "\rsubshade %s: %-8s %3d%%", user ? (const char *)user : "shade", stage,
            (int)(100.0 * fraction + 0.5));
    fflush(stderr);
    progress_drawn = 1;
}

void ss_shade_cli_progress_end(void)
{
    if (progress_drawn) fputc('\n', stderr);
    progress_drawn = 0;
    progress_start = -1.0;
}

int ss_shade_cli_check_memory(const ss_shade_cli *c, const char *cmd, const ss_mesh *m, ss_cli_estimate *e)
{
    e->scheme = c->opts.scheme;
    e->levels = (int)c->levels;
    char job[96];
    snprintf(job, sizeof job, "shading %u faces at %ld levels%s", m->num_faces, c->levels,
             e->extra_results ? " for every value of the sweep" : "");
    return ss_cli_check_budget(cmd, job, ss_cli_estimate_bytes(m, e), c->mesh.max_memory,
                               "raise it with --max-memory, or use fewer --levels");
}

void ss_shade_cli_report(const ss_shade_result *r, FILE *f)
{
    uint32_t nv = r->num_vertices;
    if (!nv) return;
    double worst_share = 0;
    int worst = -1;
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        if (!r->weight[a]) continue;
        uint32_t pos = 0, one = 0;
        for (uint32_t v = 0; v < nv; v++) {
            pos += r->weight[a][v] > 0;
            one += r->weight[a][v] >= 1;
        }
        double share = (double)pos / nv;
        fprintf(f, "  A%d: b > 0 at %.1f%% of the %u vertices, b^p = 1 (n_B = n_S) at %.1f%%\n", a + 1,
                100 * share, nv, 100.0 * one / nv);
        if (share >= worst_share) { worst_share = share; worst = a; } /* ties: the later (A4) */
    }
    double angle = -1;
    uint32_t at = 0;
    if (r->limit_normals && r->subdiv_normals) {
        for (uint32_t v = 0; v < nv; v++) {
            const double *x = r->limit_normals + 3 * (size_t)v, *y = r->subdiv_normals + 3 * (size_t)v;
            double cr[3] = { x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0] };
            double g = atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]),
                             x[0] * y[0] + x[1] * y[1] + x[2] * y[2]) * (180 / 3.14159265358979323846);
            if (g > angle) { angle = g; at = v; }
        }
        fprintf(f, "  n_L and n_S differ by up to %.1f degrees (level-%d vertex %u)\n", angle, r->levels, at);
    }
    int kw = worst >= 0 ? r->weights_level[worst] : 0, kn = r->normals_level, L = r->levels;
    if (worst >= 0 && worst_share >= 0.9) {
        fprintf(f, "  note: A%d blends towards n_S on %.0f%% of the surface: the rings of the extraordinary "
                   "vertices at weights level %d cover nearly all of it", worst + 1, 100 * worst_share, kw);
        if (kw < L) fprintf(f, "; --weights-level %d or more confines it to the extraordinary points", kw + 1);
        else fprintf(f, "; more --levels with a higher --weights-level confine it to the extraordinary points");
        if (angle < 0) fprintf(f,  " (with n_L and n_S computed too, as by shade --all-fields, the largest angle between them is reported)");
        fputc('\n', f);
    }
    if (angle > 20 && kn < L)
        fprintf(f, "  note: n_S is averaged from level %d and leaves n_L by up to %.0f degrees: "
                   "--normals-level %d or more brings it closer\n", kn, angle, kn + 1);
}
