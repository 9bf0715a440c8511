/* pair_refine - both peers of the refinement benchmark in one warm process.
 *
 *   pair_refine MESH.obj catmark|loop LEVEL [--budget-ms MS] [--prefault-mb MB] [--no-pin]
 *
 * Separate warm processes (bench_refine, osd_peer) compare two processes
 * that can meet different conditions on a shared VM: other work in a slow
 * spell, and how much of each process's heap the host backs with huge
 * pages.  Here OpenSubdiv (peers/osd_refine.h), subshade on one thread and
 * subshade on two threads (peers/ours_refine.h, the default limit path) take
 * turns in one process, the order rotating each round, so all three meet
 * the same interference and the same heap.  Each peer's first run warms up
 * and is not counted; then at least 4 rounds, and more until the budget
 * (default 4000 ms) is spent, at most 1000.  Reported per peer: each phase's
 * minimum (the same keys as the standalone programs' "min_" fields).
 *
 * The processors of a shared VM need not run at the same speed (one can
 * have slow spells while the host is busy), and a lone thread stays on
 * whichever it started on.  So each round also runs subshade on one
 * thread pinned to each processor the process may use (at most
 * MAX_PINNED; none with --no-pin, as bench/run.sh runs it); the two-thread
 * speed-up can then be taken over the fastest of them, and the pinned
 * times say how much two processors can give at all (1 + fastest /
 * slowest).  A pinned run
 * may find the data in the other processor's cache and share its
 * processor with a pool worker that still polls (for 2 ms after a pass):
 * both only make it slower, so the speed-up over it errs low, on small
 * rows only.  Run
 * as bench/run.sh does, with glibc keeping freed memory resident
 * (MALLOC_MMAP_MAX_=0, a huge MALLOC_TRIM_THRESHOLD_) and --prefault-mb 3x
 * the row's largest cold peak.  Prints a "RESULT" line per peer (peer=osd,
 * peer=ours threads=1 and threads=2, then peer=ours threads=1 cpu=C for
 * each pinned processor C). */
#define _GNU_SOURCE /* sched_setaffinity and CPU_SET; madvise in prefault.h */
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "peers/osd_refine.h"
#include "peers/ours_refine.h"
#include "prefault.h"

enum { PEER_OSD, PEER_OURS1, PEER_OURS2, PEER_PINNED0, MAX_PINNED = 4, MAX_PEERS = PEER_PINNED0 + MAX_PINNED };

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: pair_refine MESH.obj catmark|loop LEVEL [--budget-ms MS] [--prefault-mb MB] [--no-pin]\n");
        return 2;
    }
    const char *path = argv[1];
    int loop = strcmp(argv[2], "loop") == 0;
    int level = atoi(argv[3]);
    double budget = 4000.0;
    size_t prefault_mb = 0;
    int pin = 1;
    for (int a = 4; a < argc; ++a)
        if (strcmp(argv[a], "--no-pin") == 0) pin = 0;
    for (int a = 4; a + 1 < argc; ++a) {
        if (strcmp(argv[a], "--budget-ms") == 0) budget = atof(argv[a + 1]);
        if (strcmp(argv[a], "--prefault-mb") == 0) prefault_mb = (size_t)atol(argv[a + 1]);
    }
    if (level < 1 || level > SS_MAX_LEVEL) {
        fprintf(stderr, "pair_refine: bad level\n");
        return 2;
    }

    ss_mesh m;
    memset(&m, 0, sizeof m);
    bench_read_obj(path, &m);
    int *sizes = malloc((m.num_faces ? m.num_faces : 1) * sizeof *sizes);
    if (!sizes) return 1;
    for (uint32_t f = 0; f < m.num_faces; f++) sizes[f] = (int)(m.face_start[f + 1] - m.face_start[f]);
    /* ss_mesh's corner indices are uint32_t, OpenSubdiv's int: same bits
     * for any mesh below 2^31 vertices */
    bench_osd *osd = bench_osd_create((int)m.num_vertices, m.positions, (int)m.num_faces, sizes,
                                      (const int *)m.face_verts, loop);
    free(sizes);
    if (!osd) return 1;
    bench_prefault(prefault_mb);

    /* the processors this process may run on, for the pinned peers */
    cpu_set_t all;
    int cpus[MAX_PINNED], npinned = 0;
    if (sched_getaffinity(0, sizeof all, &all) == 0)
        for (int c = 0; c < CPU_SETSIZE && npinned < MAX_PINNED; c++)
            if (CPU_ISSET(c, &all)) cpus[npinned++] = c;
    if (npinned < 2 || !pin) npinned = 0; /* one processor: nothing to compare */
    const int num_peers = PEER_PINNED0 + npinned;

    double best[MAX_PEERS][4];
    bench_run last[MAX_PEERS];
    memset(last, 0, sizeof last);
    int counted[MAX_PEERS] = { 0 };
    for (int p = 0; p < MAX_PEERS; p++)
        for (int k = 0; k < 4; k++) best[p][k] = 1e300;
    long faults0 = 0;
    int rounds = 0;
    double start = bench_now_ms();
    for (;; rounds++) {
        if (rounds == 1) faults0 = bench_minor_faults();
        for (int i = 0; i < num_peers; i++) {
            int p = (i + rounds) % num_peers;
            bench_run run;
            if (p == PEER_OSD) {
                bench_osd_run(osd, level, &run);
            } else if (p >= PEER_PINNED0) {
                /* only this thread moves; the pool's workers were started
                 * unpinned (round 0 runs PEER_OURS2 before any pinned peer) */
                cpu_set_t one;
                CPU_ZERO(&one);
                CPU_SET(cpus[p - PEER_PINNED0], &one);
                if (sched_setaffinity(0, sizeof one, &one) != 0) {
                    perror("pair_refine: sched_setaffinity");
                    return 1;
                }
                bench_ours_run(&m, loop, level, 1, BENCH_LIMIT_FACES, &run);
                if (sched_setaffinity(0, sizeof all, &all) != 0) {
                    perror("pair_refine: sched_setaffinity");
                    return 1;
                }
            } else {
                bench_ours_run(&m, loop, level, p == PEER_OURS1 ? 1 : 2, BENCH_LIMIT_FACES, &run);
            }
            last[p] = run;
            if (rounds == 0) continue; /* warm-up */
            counted[p]++;
            for (int k = 0; k < 4; k++)
                if (run.ph[k] < best[p][k]) best[p][k] = run.ph[k];
        }
        if (rounds >= 4 && (bench_now_ms() - start >= budget || rounds >= 1000)) break;
    }
    long warm_faults = bench_minor_faults() - faults0;
    bench_osd_free(osd);

    const char *scheme = loop ? "loop" : "catmark";
    const double *b = best[PEER_OSD];
    printf("RESULT peer=osd threads=1 mesh=%s scheme=%s level=%d verts_out=%lu faces_out=%lu "
           "min_create_ms=%.3f min_refine_ms=%.3f min_interp_ms=%.3f min_limit_ms=%.3f min_total_ms=%.3f "
           "reps=%d warm_faults=%ld checksum=%.12e sumsq=%.12e\n",
           path, scheme, level, last[PEER_OSD].verts_out, last[PEER_OSD].faces_out, b[0], b[1], b[2], b[3],
           b[0] + b[1] + b[2] + b[3], counted[PEER_OSD], warm_faults, last[PEER_OSD].sum, last[PEER_OSD].sumsq);
    for (int p = PEER_OURS1; p < num_peers; p++) {
        b = best[p];
        char cpu[24] = "";
        if (p >= PEER_PINNED0) snprintf(cpu, sizeof cpu, " cpu=%d", cpus[p - PEER_PINNED0]);
        printf("RESULT peer=ours limit_path=faces threads=%d%s mesh=%s scheme=%s level=%d verts_out=%lu "
               "faces_out=%lu min_refine_ms=%.3f min_interp_ms=%.3f min_lbuild_ms=%.3f min_leval_ms=%.3f "
               "min_limit_ms=%.3f min_total_ms=%.3f reps=%d warm_faults=%ld checksum=%.12e sumsq=%.12e\n",
               p == PEER_OURS2 ? 2 : 1, cpu, path, scheme, level, last[p].verts_out, last[p].faces_out, b[0], b[1],
               b[2], b[3], b[2] + b[3], b[0] + b[1] + b[2] + b[3], counted[p], warm_faults, last[p].sum,
               last[p].sumsq);
    }
    ss_mesh_free(&m);
    return 0;
}
