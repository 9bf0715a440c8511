/* subshade subdivide: refine a mesh uniformly and write the level-N mesh,
 * optionally moved to the limit surface with limit normals. */
#include "cli.h"
#include "subshade/io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/resource.h>
#include <time.h>

static const char *const usage_text =
    "usage: subshade subdivide MESH -o OUT.obj|OUT.ply [options]\n"
    "  --scheme auto|catmark|loop  subdivision scheme (default auto: Loop for all-triangle meshes)\n"
    "  --levels N                  refinement levels, 0..12 (default 2)\n"
    "  --boundary edge|corner      boundary interpolation (default corner)\n"
    "  --limit                     move vertices to the limit surface and write limit normals\n"
    "  --ascii                     PLY as text (default binary little endian)\n"
    "  --double                    PLY values as float64 (default float32)\n"
    "  --max-memory SIZE           refuse jobs estimated above SIZE bytes (K, M, G suffixes;\n"
    "                              default half the physical memory)\n"
    "  --fix-orientation           flip faces so orientation agrees instead of failing\n"
    "  --triangulate               split polygons into triangle fans first (for Loop)\n"
    "  --threads N                 threads for refinement and limit evaluation (default 1)\n"
    "  --timings                   print the time of each phase and the peak memory to stderr\n";

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* "123", "64M", "2G" -> bytes; -1 when malformed. */
static int parse_size(const char *s, unsigned long long *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || !(v > 0)) return -1;
    double mult = 1;
    if (*end == 'K' || *end == 'k') mult = 1024.0, end++;
    else if (*end == 'M' || *end == 'm') mult = 1024.0 * 1024.0, end++;
    else if (*end == 'G' || *end == 'g') mult = 1024.0 * 1024.0 * 1024.0, end++;
    if (*end == 'B' || *end == 'b') end++;
    if (*end) return -1;
    double b = v * mult;
    if (b > 1.8e19) return -1;
    *out = (unsigned long long)b;
    return 0;
}

static long peak_memory_kib(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
}

int ss_cmd_subdivide(int argc, char **argv)
{
    const char *cmd = "subdivide", *in = NULL, *out = NULL;
    const char *scheme_s = "auto";
    long levels = 2, threads = 1;
    int limit = 0, timings = 0;
    ss_cli_mesh_options mopts = { 0, 0 };
    ss_boundary boundary = SS_BOUNDARY_CORNER;
    ss_write_options wopts = { 0 };
    unsigned long long max_memory = ss_cli_physical_memory() / 2;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage_text, stdout);
            return SS_EXIT_OK;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!(out = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
        } else if (!strcmp(a, "--scheme")) {
            if (!(scheme_s = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (strcmp(scheme_s, "auto") && strcmp(scheme_s, "catmark") && strcmp(scheme_s, "loop"))
                return ss_cli_fail(cmd, "--scheme must be auto, catmark or loop (got '%s')", scheme_s);
        } else if (!strcmp(a, "--levels")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (ss_cli_parse_int(v, 0, SS_MAX_LEVEL, &levels))
                return ss_cli_fail(cmd, "--levels must be a whole number from 0 to %d (got '%s')", SS_MAX_LEVEL, v);
        } else if (!strcmp(a, "--boundary")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (!strcmp(v, "edge")) boundary = SS_BOUNDARY_EDGE;
            else if (!strcmp(v, "corner")) boundary = SS_BOUNDARY_CORNER;
            else return ss_cli_fail(cmd, "--boundary must be edge or corner (got '%s')", v);
        } else if (!strcmp(a, "--threads")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (ss_cli_parse_int(v, 1, 64, &threads))
                return ss_cli_fail(cmd, "--threads must be a whole number from 1 to 64 (got '%s')", v);
        } else if (!strcmp(a, "--max-memory")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (parse_size(v, &max_memory))
                return ss_cli_fail(cmd, "--max-memory must be a size such as 512M or 4G (got '%s')", v);
        } else if (!strcmp(a, "--limit")) {
            limit = 1;
        } else if (!strcmp(a, "--ascii")) {
            wopts.ascii = 1;
        } else if (!strcmp(a, "--double")) {
            wopts.double_precision = 1;
        } else if (!strcmp(a, "--timings")) {
            timings = 1;
        } else if (!strcmp(a, "--fix-orientation")) {
            mopts.fix_orientation = 1;
        } else if (!strcmp(a, "--triangulate")) {
            mopts.triangulate = 1;
        } else if (a[0] == '-' && a[1]) {
            return ss_cli_fail(cmd, "unknown option '%s' (see 'subshade subdivide --help')", a);
        } else if (!in) {
            in = a;
        } else {
            return ss_cli_fail(cmd, "more than one input mesh ('%s' and '%s')", in, a);
        }
    }
    if (!in) return ss_cli_fail(cmd, "no input mesh given (see 'subshade subdivide --help')");
    if (!out) return ss_cli_fail(cmd, "no output file given: use -o OUT.obj or -o OUT.ply");
    const char *dot = strrchr(out, '.');
    if (!dot || (strcasecmp(dot, ".obj") && strcasecmp(dot, ".ply")))
        return ss_cli_fail(cmd, "output '%s' must end in .obj or .ply", out);

    double t0 = now_seconds(), t_read, t_refine, t_interp, t_limit = 0, t_write;
    ss_mesh mesh = { 0 };
    ss_error err = { 0 };
    ss_refiner ref = { 0 };
    double *pos = NULL, *lpos = NULL, *lnrm = NULL;
    int status = SS_EXIT_OK;
    status = ss_cli_load_mesh(cmd, in, &mopts, &mesh);
    t_read = now_seconds();
    if (status != SS_EXIT_OK) goto done;
    ss_result r;

    ss_refine_options ropts = { 0 };
    int all_tri = 1;
    for (uint32_t f = 0; f < mesh.num_faces && all_tri; f++) all_tri = mesh.face_start[f + 1] - mesh.face_start[f] == 3;
    if (!strcmp(scheme_s, "loop") || (!strcmp(scheme_s, "auto") && all_tri)) ropts.scheme = SS_SCHEME_LOOP;
    ropts.boundary = boundary;
    ropts.levels = (int)levels;
    ropts.threads = (int)threads;
    ropts.faces_only_last_level = 1; /* the output needs its faces; the limit reads rings off the parent */
    uint64_t need = ss_refine_estimate_bytes(&mesh, &ropts);
    if (need > max_memory) {
        status = ss_cli_fail(cmd,
                             "refining %u faces %ld times would need about %.1f MiB, above the memory budget "
                             "of %.1f MiB (raise it with --max-memory, or use fewer --levels)",
                             mesh.num_faces, levels, (double)need / 1048576.0, (double)max_memory / 1048576.0);
        goto done;
    }
    r = ss_refiner_build(&ref, &mesh, &ropts, &err);
    t_refine = now_seconds();
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto done; }
    r = ss_refine_data(&ref, 0, ref.levels, mesh.positions, 3, &pos, &err);
    t_interp = now_seconds();
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto done; }
    const ss_topology *top = &ref.level[ref.levels];
    ss_write_mesh wm = { 0 };
    wm.num_vertices = top->num_vertices;
    wm.positions = pos;
    wm.num_faces = top->num_faces;
    wm.face_start = top->face_start;
    wm.face_verts = top->face_verts;
    if (limit) {
        size_t n3 = (size_t)top->num_vertices * 3;
        lpos = ss_alloc_array(n3 + 1, sizeof *lpos);
        lnrm = ss_alloc_array(n3 + 1, sizeof *lnrm);
        if (!lpos || !lnrm) { status = ss_cli_fail(cmd, "out of memory for the limit surface"); goto done; }
        uint32_t degenerate = 0;
        ss_limit_desc ld = { .points = pos, .position = lpos, .normal = lnrm, .num_degenerate = &degenerate,
                             .threads = (int)threads };
        r = ss_limit_eval(&ref, &ld, &err);
        if (r != SS_OK) {
            if (ref.levels == 0 && r == SS_ERR_SCHEME)
                status = ss_cli_fail(cmd, "--limit at level 0 needs an all-quad mesh for Catmull-Clark: use "
                                          "--levels 1 or more");
            else status = ss_cli_report(cmd, r, &err);
            goto done;
        }
        if (degenerate)
            fprintf(stderr, "subshade: warning: %u vertices have a degenerate limit normal (written as 0,0,0)\n",
                    degenerate);
        wm.positions = lpos;
        wm.normals = lnrm;
        t_limit = now_seconds() - t_interp;
    }
    double t_before_write = now_seconds();
    r = ss_write_mesh_file(out, &wm, &wopts, &err);
    t_write = now_seconds();
    if (r != SS_OK) { status = ss_cli_report(cmd, r, &err); goto done; }
    if (timings) {
        fprintf(stderr,
                "timings: read+validate %.3f s, topology+stencils %.3f s, interpolate %.3f s, "
                "limit %.3f s, write %.3f s, total %.3f s; peak memory %.1f MiB\n",
                t_read - t0, t_refine - t_read, t_interp - t_refine, t_limit,
                t_write - t_before_write, t_write - t0, (double)peak_memory_kib() / 1024.0);
    }
    printf("wrote %s: %u vertices, %u faces (%s, level %d%s)\n", out, top->num_vertices, top->num_faces,
           ss_scheme_name(ropts.scheme), ref.levels, limit ? ", limit positions and normals" : "");
done:
    free(pos);
    free(lpos);
    free(lnrm);
    ss_refiner_free(&ref);
    ss_mesh_free(&mesh);
    return status;
}
