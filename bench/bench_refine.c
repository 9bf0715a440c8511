/* bench_refine - our side of the refinement benchmark (peer: osd_peer.cpp).
 *
 *   bench_refine MESH.obj catmark|loop LEVEL [--threads N] [--budget-ms MS]
 *                [--limit faces|direct|tables]
 *
 * The pipeline runs once ("first": cold, paying every first-touch page
 * fault); with a budget (default 0 ms: none) it runs at least three more
 * times and until the budget is spent, and "min" is each phase's minimum over the
 * repeats after the first.  Phases:
 *   refine  ss_refiner_build: level-0 topology, every level's topology and
 *           the stencils between levels (OpenSubdiv: Create + RefineUniform)
 *   interp  ss_refine_data of xyz doubles from level 0 to LEVEL
 *   limit   position and both tangents at LEVEL, no normals (what
 *           OpenSubdiv's Limit computes).  By default (--limit faces, what
 *           `subshade subdivide --limit` does) the last level is built with
 *           faces only (faces_only_last_level) and ss_limit_eval
 *           reads its rings off the parent level; --limit direct builds the
 *           full last level (as OpenSubdiv is asked to) and evaluates with
 *           ss_limit_eval; --limit tables builds the full level,
 *           then ss_limit_stencils_build + ss_limit_eval, shown split as
 *           lbuild + leval (lbuild is 0 on the other paths)
 * Outside the total, measured once after the first run: ss_mesh_validate
 * ("validate") and ss_topology_build of level 0 alone ("topo0", the part of
 * refine that matches OpenSubdiv's Create).
 * Peak memory is ru_maxrss right after the first run; run one row per
 * process.  Prints one "RESULT key=value ..." line for bench/run.sh. */
#define _DEFAULT_SOURCE /* madvise in prefault.h */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "peers/ours_refine.h"
#include "prefault.h"

static void die(const char *what, const ss_error *err)
{
    fprintf(stderr, "bench_refine: %s: %s\n", what, err ? err->message : "failed");
    exit(1);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: bench_refine MESH.obj catmark|loop LEVEL [--threads N] [--budget-ms MS]\n");
        return 2;
    }
    const char *path = argv[1];
    int loop = strcmp(argv[2], "loop") == 0;
    int level = atoi(argv[3]);
    int threads = 1, tables = 0, faces_only = 1;
    double budget = 0.0;
    size_t prefault_mb = 0;
    for (int a = 4; a + 1 < argc; ++a) {
        if (strcmp(argv[a], "--threads") == 0) threads = atoi(argv[a + 1]);
        if (strcmp(argv[a], "--limit") == 0) {
            tables = strcmp(argv[a + 1], "tables") == 0;
            faces_only = strcmp(argv[a + 1], "faces") == 0;
        }
        if (strcmp(argv[a], "--budget-ms") == 0) budget = atof(argv[a + 1]);
        if (strcmp(argv[a], "--prefault-mb") == 0) prefault_mb = (size_t)atol(argv[a + 1]);
    }
    if (level < 1 || level > SS_MAX_LEVEL || threads < 1) {
        fprintf(stderr, "bench_refine: bad level or thread count\n");
        return 2;
    }

    ss_mesh m;
    memset(&m, 0, sizeof m);
    bench_read_obj(path, &m);
    bench_prefault(prefault_mb);
    long base_kb = bench_maxrss_kb();
    const bench_limit_path lpath = tables ? BENCH_LIMIT_TABLES : faces_only ? BENCH_LIMIT_FACES : BENCH_LIMIT_DIRECT;

    /* phases: refine, interp, lbuild, leval */
    double first[4] = {0, 0, 0, 0}, best[4] = {1e300, 1e300, 1e300, 1e300};
    bench_run first_run = { { 0, 0, 0, 0 }, 0, 0, 0, 0 };
    long peak_kb = 0;
    int reps = 0;
    long faults0 = 0;
    double start = bench_now_ms();
    do {
        if (reps == 1) faults0 = bench_minor_faults();
        bench_run run;
        bench_ours_run(&m, loop, level, threads, lpath, &run);
        for (int k = 0; k < 4; ++k) {
            if (reps == 0) first[k] = run.ph[k];
            else if (run.ph[k] < best[k]) best[k] = run.ph[k];
        }
        if (reps == 0) {
            first_run = run;
            peak_kb = bench_maxrss_kb();
        }
        ++reps;
    } while (budget > 0 && (reps < 4 || bench_now_ms() - start < budget) && reps < 50);
    long warm_faults = reps > 1 ? bench_minor_faults() - faults0 : 0;
    if (reps == 1)
        for (int k = 0; k < 4; ++k) best[k] = first[k];

    /* Informational, outside the total. */
    double validate_ms, topo0_ms;
    {
        ss_error err;
        ss_warnings w;
        ss_topology t;
        memset(&w, 0, sizeof w);
        memset(&t, 0, sizeof t);
        double t0 = bench_now_ms();
        if (ss_mesh_validate(&m, NULL, &w, &err) != SS_OK) die("ss_mesh_validate", &err);
        double t1 = bench_now_ms();
        if (ss_topology_build(&t, &m, &err) != SS_OK) die("ss_topology_build", &err);
        double t2 = bench_now_ms();
        validate_ms = t1 - t0;
        topo0_ms = t2 - t1;
        ss_topology_free(&t);
        ss_warnings_free(&w);
    }

    printf("RESULT peer=ours limit_path=%s threads=%d mesh=%s scheme=%s level=%d verts_out=%lu faces_out=%lu "
           "first_refine_ms=%.3f first_interp_ms=%.3f first_lbuild_ms=%.3f first_leval_ms=%.3f "
           "first_limit_ms=%.3f first_total_ms=%.3f min_refine_ms=%.3f min_interp_ms=%.3f "
           "min_lbuild_ms=%.3f min_leval_ms=%.3f min_limit_ms=%.3f min_total_ms=%.3f "
           "validate_ms=%.3f topo0_ms=%.3f peak_kb=%ld base_kb=%ld reps=%d warm_faults=%ld checksum=%.12e sumsq=%.12e\n",
           tables ? "tables" : faces_only ? "faces" : "direct", threads, path, loop ? "loop" : "catmark", level, first_run.verts_out, first_run.faces_out, first[0], first[1],
           first[2], first[3], first[2] + first[3], first[0] + first[1] + first[2] + first[3],
           best[0], best[1], best[2], best[3], best[2] + best[3], best[0] + best[1] + best[2] + best[3],
           validate_ms, topo0_ms, peak_kb, base_kb, reps, warm_faults, first_run.sum, first_run.sumsq);
    ss_mesh_free(&m);
    return 0;
}
