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
 *           faces only (faces_only_last_level) and ss_limit_evaluate_refined
 *           reads its rings off the parent level; --limit direct builds the
 *           full last level (as OpenSubdiv is asked to) and evaluates with
 *           ss_limit_evaluate_direct; --limit tables builds the full level,
 *           then ss_limit_stencils_build + ss_limit_evaluate, shown split as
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
#include <sys/resource.h>
#include <time.h>

#include "prefault.h"
#include "subshade.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static long maxrss_kb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

/* page faults so far: after the first repeat a warm run should take none */
static long minor_faults(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_minflt;
}

static void die(const char *what, const ss_error *err)
{
    fprintf(stderr, "bench_refine: %s: %s\n", what, err ? err->message : "failed");
    exit(1);
}

/* Minimal reader for the benchmark's own OBJ files ("v x y z", "f i j k ..."
 * with a/b/c and negative indices accepted): two passes, count then fill.
 * Kept here, not the library's reader, so both peers parse the same way and
 * the benchmark does not depend on the io layer. */
static void read_obj(const char *path, ss_mesh *m)
{
    FILE *fp = fopen(path, "r");
    char line[4096];
    uint32_t nv = 0, nf = 0, nc = 0;
    if (!fp) {
        fprintf(stderr, "bench_refine: cannot read %s\n", path);
        exit(2);
    }
    for (int pass = 0; pass < 2; ++pass) {
        uint32_t v = 0, f = 0, c = 0;
        rewind(fp);
        while (fgets(line, sizeof line, fp)) {
            if (line[0] == 'v' && line[1] == ' ') {
                if (pass == 1 &&
                    sscanf(line + 2, "%lf %lf %lf", &m->positions[3 * (size_t)v],
                           &m->positions[3 * (size_t)v + 1], &m->positions[3 * (size_t)v + 2]) != 3) {
                    fprintf(stderr, "bench_refine: %s: bad vertex line\n", path);
                    exit(2);
                }
                ++v;
            } else if (line[0] == 'f' && line[1] == ' ') {
                char *p = line + 2;
                if (pass == 1) m->face_start[f] = c;
                for (;;) {
                    char *end;
                    long i = strtol(p, &end, 10);
                    if (end == p) break;
                    if (i < 0) i += (long)v + 1;
                    if (pass == 1) {
                        if (i < 1 || i > (long)nv) {
                            fprintf(stderr, "bench_refine: %s: index out of range\n", path);
                            exit(2);
                        }
                        m->face_verts[c] = (uint32_t)(i - 1);
                    }
                    ++c;
                    p = end;
                    while (*p && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') ++p;
                }
                ++f;
            }
        }
        if (pass == 0) {
            ss_error err;
            nv = v;
            nf = f;
            nc = c;
            if (ss_mesh_alloc(m, nv, nf, nc, &err) != SS_OK) die("ss_mesh_alloc", &err);
        } else {
            m->face_start[nf] = nc;
        }
    }
    fclose(fp);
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
    read_obj(path, &m);
    bench_prefault(prefault_mb);
    long base_kb = maxrss_kb();

    ss_refine_options ro;
    memset(&ro, 0, sizeof ro);
    ro.scheme = loop ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
    ro.boundary = SS_BOUNDARY_CORNER;
    ro.levels = level;
    ro.threads = threads;
    ro.faces_only_last_level = faces_only;

    /* phases: refine, interp, lbuild, leval */
    double first[4] = {0, 0, 0, 0}, best[4] = {1e300, 1e300, 1e300, 1e300};
    double sum = 0.0, sumsq = 0.0;
    unsigned long nverts = 0, nfaces = 0;
    long peak_kb = 0;
    int reps = 0;
    long faults0 = 0;
    double start = now_ms();
    do {
        if (reps == 1) faults0 = minor_faults();
        ss_error err;
        ss_refiner r;
        ss_limit_stencils ls;
        double *pts = NULL;
        memset(&r, 0, sizeof r);
        memset(&ls, 0, sizeof ls);

        double t0 = now_ms();
        if (ss_refiner_build(&r, &m, &ro, &err) != SS_OK) die("ss_refiner_build", &err);
        double t1 = now_ms();
        if (ss_refine_data(&r, 0, level, m.positions, 3, &pts, &err) != SS_OK) die("ss_refine_data", &err);
        double t2 = now_ms();
        const ss_topology *top = &r.level[level];
        if (tables && ss_limit_stencils_build(&ls, top, ro.scheme, ro.boundary, &err) != SS_OK)
            die("ss_limit_stencils_build", &err);
        double t3 = now_ms();
        size_t n = top->num_vertices;
        /* outputs allocated as the manual recommends (core.h) */
        double *lp = ss_alloc_array(3 * n, sizeof(double)), *tu = ss_alloc_array(3 * n, sizeof(double)),
               *tv = ss_alloc_array(3 * n, sizeof(double));
        if (!lp || !tu || !tv) die("malloc", NULL);
        if (tables)
            ss_limit_evaluate(&ls, pts, lp, tu, tv, NULL, NULL, threads);
        else if (faces_only) {
            if (ss_limit_evaluate_refined(&r, pts, lp, tu, tv, NULL, NULL, threads, &err) != SS_OK)
                die("ss_limit_evaluate_refined", &err);
        } else if (ss_limit_evaluate_direct(top, ro.scheme, ro.boundary, pts, lp, tu, tv, NULL, NULL, threads,
                                            &err) != SS_OK)
            die("ss_limit_evaluate_direct", &err);
        double t4 = now_ms();

        double ph[4] = {t1 - t0, t2 - t1, t3 - t2, t4 - t3};
        for (int k = 0; k < 4; ++k) {
            if (reps == 0) first[k] = ph[k];
            else if (ph[k] < best[k]) best[k] = ph[k];
        }
        if (reps == 0) {
            for (size_t i = 0; i < n; ++i) {
                const double *q = lp + 3 * i;
                sum += q[0] + q[1] + q[2];
                sumsq += q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
            }
            nverts = (unsigned long)n;
            nfaces = top->num_faces;
        }
        free(lp);
        free(tu);
        free(tv);
        free(pts);
        ss_limit_stencils_free(&ls);
        ss_refiner_free(&r);
        if (reps == 0) peak_kb = maxrss_kb();
        ++reps;
    } while (budget > 0 && (reps < 4 || now_ms() - start < budget) && reps < 50);
    long warm_faults = reps > 1 ? minor_faults() - faults0 : 0;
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
        double t0 = now_ms();
        if (ss_mesh_validate(&m, NULL, &w, &err) != SS_OK) die("ss_mesh_validate", &err);
        double t1 = now_ms();
        if (ss_topology_build(&t, &m, &err) != SS_OK) die("ss_topology_build", &err);
        double t2 = now_ms();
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
           tables ? "tables" : faces_only ? "faces" : "direct", threads, path, loop ? "loop" : "catmark", level, nverts, nfaces, first[0], first[1],
           first[2], first[3], first[2] + first[3], first[0] + first[1] + first[2] + first[3],
           best[0], best[1], best[2], best[3], best[2] + best[3], best[0] + best[1] + best[2] + best[3],
           validate_ms, topo0_ms, peak_kb, base_kb, reps, warm_faults, sum, sumsq);
    ss_mesh_free(&m);
    return 0;
}
