/* subshade subdivide: refine a mesh uniformly and write the level-N mesh,
 * optionally moved to the limit surface with limit normals. */
#include "budget.h"
#include "cli.h"
#include "subshade/io.h"
#include "uvs.h"
#include "write_opts.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/resource.h>
#include <time.h>

static const char *const usage_text =
    "usage: subshade subdivide MESH -o OUT.obj|OUT.ply|OUT.glb|OUT.gltf [options]\n"
    "  --scheme auto|catmark|loop  subdivision scheme (default auto: Loop for all-triangle meshes)\n"
    "  --levels N                  refinement levels, 0..12 (default 2)\n"
    "  --boundary edge|corner      boundary interpolation (default corner, or the file's\n"
    "                              't interpolateboundary')\n"
    "  --limit                     move vertices to the limit surface and write limit normals\n"
    "                              (and limit texture coordinates)\n"
    "  --uv-linear MODE            how texture coordinates are refined (OpenSubdiv's face-varying\n"
    "                              linear interpolation): all (default), none, corners-only,\n"
    "                              corners-plus1, corners-plus2, boundaries\n"
    "  --ascii                     PLY as text (default binary little endian)\n"
    "  --double                    PLY values as float64 (default float32)\n"
    "  --no-fsync                  do not wait for the data to reach the disk before renaming\n"
    "                              the finished file into place (faster; a crash may lose it)\n"
    "  --max-memory SIZE           refuse jobs estimated above SIZE bytes (K, M, G suffixes; default\n"
    "                              half the physical memory, or less under ulimit -v/-d or a cgroup limit)\n"
    "  --fix-orientation           flip faces so orientation agrees instead of failing\n"
    "  --triangulate               split polygons into triangle fans first (for Loop)\n"
    "  --threads N                 threads for refinement and limit evaluation (default 1)\n"
    "  --timings                   print the time of each phase and the peak memory to stderr\n"
    "  --sharpen-angle DEG         edges whose dihedral angle exceeds DEG become infinitely sharp\n"
    "  --ignore-sharpness          drop the file's sharpness tags (fs/as lines, t crease/corner)\n"
    "  --weld [TOL]                merge vertices closer than TOL times the bounding box diagonal\n"
    "                              (default 1e-6): meshes split at UV seams become one surface\n";

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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
    int limit = 0, timings = 0, sharp, boundary_given = 0;
    ss_cli_mesh_options mopts = { 0 };
    ss_boundary boundary = SS_BOUNDARY_CORNER;
    ss_write_options wopts = { 0 };
    ss_fvar_linear uv_linear = SS_FVAR_LINEAR_ALL;
    ss_cli_write wcli = { &wopts, NULL };
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage_text, stdout);
            fputs(ss_cli_write_help, stdout);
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
            boundary_given = 1;
            if (!strcmp(v, "edge")) boundary = SS_BOUNDARY_EDGE;
            else if (!strcmp(v, "corner")) boundary = SS_BOUNDARY_CORNER;
            else return ss_cli_fail(cmd, "--boundary must be edge or corner (got '%s')", v);
        } else if (!strcmp(a, "--threads")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (ss_cli_parse_int(v, 1, 64, &threads))
                return ss_cli_fail(cmd, "--threads must be a whole number from 1 to 64 (got '%s')", v);
        } else if (!strcmp(a, "--max-memory")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (ss_cli_parse_size(v, &mopts.max_memory))
                return ss_cli_fail(cmd, "--max-memory must be a size such as 512M or 4G (got '%s')", v);
        } else if (!strcmp(a, "--limit")) {
            limit = 1;
        } else if (!strcmp(a, "--uv-linear")) {
            if (!(v = ss_cli_value(cmd, argc, argv, &i))) return SS_EXIT_USAGE;
            if (ss_fvar_linear_parse(v, &uv_linear))
                return ss_cli_fail(cmd, "--uv-linear must be all, none, corners-only, corners-plus1, corners-plus2 "
                                        "or boundaries (got '%s')", v);
        } else if (!strcmp(a, "--ascii")) {
            wopts.ascii = 1;
        } else if (!strcmp(a, "--double")) {
            wopts.double_precision = 1;
        } else if (!strcmp(a, "--no-fsync")) {
            wopts.no_fsync = 1;
        } else if (!strcmp(a, "--timings")) {
            timings = 1;
        } else if (!strcmp(a, "--fix-orientation")) {
            mopts.fix_orientation = 1;
        } else if (!strcmp(a, "--triangulate")) {
            mopts.triangulate = 1;
        } else if ((sharp = ss_cli_sharpness_option(cmd, argc, argv, &i, &mopts)) != 0) {
            if (sharp < 0) return SS_EXIT_USAGE;
        } else if ((sharp = ss_cli_write_option(&wcli, cmd, argc, argv, &i)) != 0) {
            if (sharp < 0) return SS_EXIT_USAGE;
        } else if (a[0] == '-' && a[1]) {
            return ss_cli_fail(cmd, "unknown option '%s' (see 'subshade subdivide --help')", a);
        } else if (!in) {
            in = a;
        } else {
            return ss_cli_fail(cmd, "more than one input mesh ('%s' and '%s')", in, a);
        }
    }
    if (!in) return ss_cli_fail(cmd, "no input mesh given (see 'subshade subdivide --help')");
    if (!out) return ss_cli_fail(cmd, "no output file given: use -o OUT.obj, OUT.ply, OUT.glb or OUT.gltf");
    static const char *const exts[] = { ".obj", ".ply", ".glb", ".gltf", NULL };
    if (ss_cli_check_output(cmd, out, exts)) return SS_EXIT_USAGE;

    double t0 = now_seconds(), t_read, t_refine, t_interp, t_limit = 0, t_write;
    ss_mesh mesh = { 0 };
    ss_error err = { 0 };
    ss_refiner ref = { 0 };
    ss_cli_uvs uvs = { 0 };
    double *pos = NULL, *lpos = NULL, *lnrm = NULL;
    char *command_line = NULL;
    uint32_t *parent = NULL, *tables = NULL;
    int status = SS_EXIT_OK;
    status = ss_cli_load_mesh(cmd, in, &mopts, &mesh);
    t_read = now_seconds();
    if (status != SS_EXIT_OK) goto done;
    ss_result r;

    ss_refine_options ropts = { 0 };
    int all_tri = 1;
    for (uint32_t f = 0; f < mesh.num_faces && all_tri; f++) all_tri = mesh.face_start[f + 1] - mesh.face_start[f] == 3;
    if (!strcmp(scheme_s, "loop") || (!strcmp(scheme_s, "auto") && all_tri)) ropts.scheme = SS_SCHEME_LOOP;
    ropts.boundary = ss_cli_boundary(&mesh, boundary_given, boundary);
    ropts.levels = (int)levels;
    ropts.threads = (int)threads;
    ropts.faces_only_last_level = 1; /* the output needs its faces; the limit reads rings off the parent */
    if (limit && mesh.corner_uvs) ropts.faces_only_last_level = 0; /* limit UVs read the last level's rings */
    ss_cli_estimate est = { .job = limit ? SS_JOB_LIMIT : SS_JOB_SUBDIVIDE, .scheme = ropts.scheme,
                            .levels = ropts.levels, .file_bytes = ss_cli_file_bytes(in) };
    uint64_t need = ss_cli_estimate_bytes(&mesh, &est);
    char job[96];
    snprintf(job, sizeof job, "refining %u faces %ld times%s", mesh.num_faces, levels, limit ? " with --limit" : "");
    if ((status = ss_cli_check_budget(cmd, job, need, mopts.max_memory,
                                      "raise it with --max-memory, or use fewer --levels")))
        goto done;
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
            fprintf(stderr, "subshade %s: warning: %u vertices have a degenerate limit normal (written as 0,0,0)\n",
                    cmd, degenerate);
        wm.positions = lpos;
        wm.normals = lnrm;
        t_limit = now_seconds() - t_interp;
    }
    if (!(command_line = ss_cli_command_line())) { status = ss_cli_fail(cmd, "out of memory"); goto done; }
    wopts.generator = SS_CLI_GENERATOR;
    wopts.command_line = command_line;
    if ((status = ss_cli_level_uvs(cmd, &mesh, &ref, uv_linear, limit, &uvs)) != SS_EXIT_OK) goto done;
    wm.num_uvs = uvs.num; /* NULL when the mesh has none */
    wm.uvs = uvs.uvs;
    wm.corner_uvs = uvs.corner;
    if (ss_cli_has_tables(&mesh)) { /* a face's children keep its material, group and object */
        if ((r = ss_refiner_face_parents(&ref, ref.levels, &parent, &err)) != SS_OK) { status = ss_cli_report(cmd, r, &err); goto done; }
        if (ss_cli_write_tables(cmd, &wm, &mesh, parent, &tables)) { status = SS_EXIT_USAGE; goto done; }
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
    /* with --triangles the file holds triangles: say how many */
    uint32_t written = wopts.triangles ? top->face_start[top->num_faces] - 2 * top->num_faces : top->num_faces;
    printf("wrote %s: %u vertices, %u %s (%s, level %d%s)\n", out, top->num_vertices, written,
           wopts.triangles ? "triangles" : "faces", ss_scheme_name(ropts.scheme), ref.levels,
           limit ? ", limit positions and normals" : "");
done:
    free(command_line);
    ss_cli_uvs_free(&uvs);
    free(pos);
    free(lpos);
    free(lnrm);
    free(parent);
    free(tables);
    ss_refiner_free(&ref);
    ss_mesh_free(&mesh);
    return status;
}
