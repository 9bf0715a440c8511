/* bench/render_bench.h - what bench_render and render_peer share: the
 * benchmark scene (a mesh shaded to level L: limit positions and n_L, fan
 * triangles) and a clock.  Both programs draw exactly these triangles. */
#ifndef SS_BENCH_RENDER_H
#define SS_BENCH_RENDER_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "subshade.h"

static double bench_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* CPU time of the whole process (all threads), ms: less disturbed than the
 * wall clock when other processes compete for the cores. */
static double bench_cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static void bench_die(const char *prog, const char *what, const ss_error *err)
{
    fprintf(stderr, "%s: %s: %s\n", prog, what, err && err->message[0] ? err->message : "failed");
    exit(1);
}

/* Read path, shade it to `levels` (n_L only: geometry is all a frame needs)
 * with 2 threads, and return the result; the caller frees it. */
static void bench_load(const char *prog, const char *path, int levels, ss_shade_result *res)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    if (ss_read_mesh(path, &m, NULL, &err) != SS_OK) bench_die(prog, path, &err);
    if (ss_mesh_validate(&m, NULL, NULL, &err) != SS_OK) bench_die(prog, path, &err);
    ss_shade_options o = { 0 };
    int tri = 1;
    for (uint32_t f = 0; f < m.num_faces && tri; f++) tri = m.face_start[f + 1] - m.face_start[f] == 3;
    o.scheme = tri ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
    o.levels = levels;
    o.fields = SS_FIELD_NL;
    o.threads = 2;
    memset(res, 0, sizeof *res);
    if (ss_shade(&m, &o, res, NULL, &err) != SS_OK) bench_die(prog, "shade", &err);
    ss_mesh_free(&m);
}

static int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
#endif
