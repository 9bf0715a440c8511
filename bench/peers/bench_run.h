/* bench/peers/bench_run.h - one run of a refinement peer (C and C++).
 * The peers' pipelines live in this folder so that a benchmark program can
 * run one peer per process (bench_refine.c, osd_peer.cpp) or both in turn
 * in one process (pair_refine.c). */
#ifndef BENCH_RUN_H
#define BENCH_RUN_H

#ifdef __cplusplus
extern "C" {
#endif

/* Phase times of one run, in ms, and a checksum of the limit positions
 * (order-independent, so the peers can be compared).  ph[] holds
 *   OpenSubdiv: create, refine, interp, limit;
 *   subshade:   refine, interp, limit-table build (0 unless tables), limit. */
typedef struct bench_run {
    double ph[4];
    double sum, sumsq;
    unsigned long verts_out, faces_out;
} bench_run;

/* Milliseconds of CLOCK_MONOTONIC. */
double bench_now_ms(void);
/* The process's peak resident memory so far (ru_maxrss, KiB). */
long bench_maxrss_kb(void);
/* The process's minor page faults so far: after its first repeat a warm
 * run should take none. */
long bench_minor_faults(void);

#ifdef __cplusplus
}
#endif
#endif
