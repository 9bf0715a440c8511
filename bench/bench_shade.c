/* bench_shade - the shading pipeline against refinement plus limit alone.
 *
 *   bench_shade MESH.obj catmark|loop LEVEL shade|shade-all|base|alternate [--threads N] [--budget-ms MS]
 *               [--prefault-mb MB] [--settle-ms MS]
 *
 * shade: ss_shade as `subshade shade` runs it by default: fields = A4 (limit
 *        positions, n_L, A4's b^p and n_B; p = 1, K_n = K_w = 0, linear
 *        averaging) - the whole pipeline, with n_S computed where it can
 *        reach n_B (shade.h, "n_S on the support only").
 * shade-all: the same with n_S asked for too (the library's default fields
 *        NL | NS | A4): n_S at every vertex.
 * alternate: the three in one process, at one thread and (N > 1) at N,
 *        one run of each per round, the order rotating from round to
 *        round; one RESULT line per mode and thread count.  On a shared
 *        machine they then see the same interference, so their ratios and
 *        speed-ups are far steadier than those of separate processes
 *        (bench/run.sh uses it for the warm tables).  Each run starts
 *        after a pause of --settle-ms (default 100) with no work, because
 *        on a VM a run right after a two-thread run starts slow, and in
 *        the rotation each mode follows the same neighbour.
 * base:  what the same output costs without shading, by the fastest
 *        public path: ss_refiner_build with a faces-only last level,
 *        ss_refine_data of the positions to LEVEL, ss_limit_eval
 *        of limit positions and n_L (what `subshade subdivide --limit` does).
 * As bench_refine: the first run is "first" (cold: page faults included),
 * "min" is the minimum over the repeats the budget allows; peak memory is
 * ru_maxrss right after the first run.  Prints one "RESULT ..." line. */
#define _DEFAULT_SOURCE /* madvise in prefault.h */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "prefault.h"
#include "subshade.h"
#include "subshade/shade.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* Sleep for ms milliseconds (none when ms <= 0), resumed after signals. */
static void pause_ms(double ms)
{
    struct timespec ts = { (time_t)(ms / 1000), (long)((ms - 1000.0 * (double)(time_t)(ms / 1000)) * 1e6) };
    while (ms > 0 && nanosleep(&ts, &ts) != 0) {
    }
}

static long maxrss_kb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

static long minor_faults(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_minflt;
}

static void die(const char *what, const ss_error *err)
{
    fprintf(stderr, "bench_shade: %s: %s\n", what, err ? err->message : "failed");
    exit(1);
}

/* The benchmark's own OBJ files through the library reader (validated as
 * the pipeline requires; reading and validation are not timed). */
static void load(const char *path, ss_mesh *m)
{
    ss_error err;
    ss_warnings w;
    memset(&w, 0, sizeof w);
    if (ss_read_mesh(path, m, &w, &err) != SS_OK) die(path, &err);
    if (ss_mesh_validate(m, NULL, &w, &err) != SS_OK) die("ss_mesh_validate", &err);
    ss_warnings_free(&w);
}

/* One run; returns its time in ms and adds an order-independent checksum of
 * the normals it produced. */
static double run_once(const ss_mesh *m, int loop, int level, int shade, int threads, double *check)
/* shade: 0 base, 1 shade, 2 shade-all */
{
    ss_error err;
    double t0 = now_ms(), sum = 0.0;
    if (shade) {
        ss_shade_options o;
        ss_shade_result r;
        memset(&o, 0, sizeof o);
        memset(&r, 0, sizeof r);
        o.scheme = loop ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        o.levels = level;
        o.threads = threads;
        o.fields = shade == 2 ? SS_FIELD_NL | SS_FIELD_NS | SS_FIELD_A4 : SS_FIELD_A4;
        if (ss_shade(m, &o, &r, NULL, &err) != SS_OK) die("ss_shade", &err);
        double t1 = now_ms();
        const double *nb = r.blended[SS_APPROACH_A4];
        for (size_t i = 0; nb && i < 3 * (size_t)r.num_vertices; ++i) sum += nb[i];
        ss_shade_result_free(&r);
        *check = sum;
        return t1 - t0;
    }
    ss_refine_options ro;
    ss_refiner rf;
    double *pts = NULL;
    memset(&ro, 0, sizeof ro);
    memset(&rf, 0, sizeof rf);
    ro.scheme = loop ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
    ro.levels = level;
    ro.threads = threads;
    ro.faces_only_last_level = 1;
    if (ss_refiner_build(&rf, m, &ro, &err) != SS_OK) die("ss_refiner_build", &err);
    if (ss_refine_data(&rf, 0, level, m->positions, 3, &pts, &err) != SS_OK) die("ss_refine_data", &err);
    const ss_topology *top = &rf.level[level];
    size_t n = top->num_vertices;
    double *lp = ss_alloc_array(3 * n, sizeof(double)), *nl = ss_alloc_array(3 * n, sizeof(double));
    if (!lp || !nl) die("malloc", NULL);
    ss_limit_desc ld = { .points = pts, .position = lp, .normal = nl, .threads = threads };
    if (ss_limit_eval(&rf, &ld, &err) != SS_OK) die("ss_limit_eval", &err);
    double t1 = now_ms();
    for (size_t i = 0; i < 3 * n; ++i) sum += nl[i];
    free(lp);
    free(nl);
    free(pts);
    ss_refiner_free(&rf);
    *check = sum;
    return t1 - t0;
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr,
                "usage: bench_shade MESH.obj catmark|loop LEVEL shade|shade-all|base|alternate [--threads N] "
                "[--budget-ms MS] [--prefault-mb MB] [--settle-ms MS]\n");
        return 2;
    }
    int loop = strcmp(argv[2], "loop") == 0, level = atoi(argv[3]);
    int shade = !strcmp(argv[4], "shade") ? 1 : !strcmp(argv[4], "shade-all") ? 2 : 0, threads = 1;
    int alternate = !strcmp(argv[4], "alternate");
    double budget = 0.0, settle = 100.0;
    size_t prefault_mb = 0;
    for (int a = 5; a + 1 < argc; ++a) {
        if (strcmp(argv[a], "--threads") == 0) threads = atoi(argv[a + 1]);
        if (strcmp(argv[a], "--budget-ms") == 0) budget = atof(argv[a + 1]);
        if (strcmp(argv[a], "--prefault-mb") == 0) prefault_mb = (size_t)atol(argv[a + 1]);
        if (strcmp(argv[a], "--settle-ms") == 0) settle = atof(argv[a + 1]);
    }
    if (level < 1 || level > SS_MAX_LEVEL || threads < 1) {
        fprintf(stderr, "bench_shade: bad level or thread count\n");
        return 2;
    }
    ss_mesh m;
    memset(&m, 0, sizeof m);
    load(argv[1], &m);
    bench_prefault(prefault_mb);
    long base_kb = maxrss_kb(), peak_kb = 0;
    double first = 0.0, best = 1e300, check = 0.0;
    int reps = 0;
    double start = now_ms();
    if (alternate) {
        /* every mode at one thread and (when --threads T > 1) at T, taking
         * turns in rotating order: ratios between modes and speed-ups
         * between thread counts all compare runs of the same process */
        static const char *const names[3] = { "base", "shade", "shade-all" };
        const int tl[2] = { 1, threads }, combos = threads > 1 ? 6 : 3;
        double afirst[6] = { 0 }, abest[6], acheck[6] = { 0 };
        long afaults[6] = { 0 }; /* page faults after the first round: 0 when warm is warm */
        for (int c = 0; c < 6; c++) abest[c] = 1e300;
        int rounds = 0;
        do {
            for (int k = 0; k < combos; k++) {
                int c = (rounds + k) % combos;
                pause_ms(settle);
                long f0 = minor_faults();
                double sum, t = run_once(&m, loop, level, c % 3, tl[c / 3], &sum);
                if (rounds > 0) afaults[c] += minor_faults() - f0;
                if (rounds == 0) afirst[c] = t;
                if (t < abest[c]) abest[c] = t;
                acheck[c] = sum;
            }
            ++rounds;
        } while ((rounds < 4 || now_ms() - start < budget) && rounds < 50);
        for (int c = 0; c < combos; c += 3)
            if (acheck[c + 1] != acheck[c + 2]) fprintf(stderr, "bench_shade: shade and shade-all differ\n");
        for (int c = 0; c < combos; c++)
            printf("RESULT peer=%s threads=%d mesh=%s scheme=%s level=%d first_total_ms=%.3f min_total_ms=%.3f "
                   "peak_kb=%ld base_kb=%ld reps=%d warm_faults=%ld checksum=%.12e\n",
                   names[c % 3], tl[c / 3], argv[1], loop ? "loop" : "catmark", level, afirst[c], abest[c],
                   maxrss_kb(), base_kb, rounds, afaults[c], acheck[c]);
        ss_mesh_free(&m);
        return 0;
    }
    do {
        double c, t = run_once(&m, loop, level, shade, threads, &c);
        if (reps == 0) {
            first = t;
            check = c;
            peak_kb = maxrss_kb();
        } else if (t < best) {
            best = t;
        }
        ++reps;
    } while (budget > 0 && (reps < 4 || now_ms() - start < budget) && reps < 50);
    if (reps == 1) best = first;
    printf("RESULT peer=%s threads=%d mesh=%s scheme=%s level=%d first_total_ms=%.3f min_total_ms=%.3f "
           "peak_kb=%ld base_kb=%ld reps=%d checksum=%.12e\n",
           shade == 2 ? "shade-all" : shade ? "shade" : "base", threads, argv[1], loop ? "loop" : "catmark", level, first, best,
           peak_kb, base_kb, reps, check);
    ss_mesh_free(&m);
    return 0;
}
