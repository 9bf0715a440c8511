/* bench/peers/ours_refine.h - subshade's side of the refinement benchmark:
 * the benchmark's OBJ reader and one run of the pipeline. */
#ifndef BENCH_OURS_REFINE_H
#define BENCH_OURS_REFINE_H

#include "bench_run.h"
#include "subshade.h"

/* Where the limit is evaluated from:
 *   FACES   the last level built with faces only, rings read off the
 *           parent (ss_limit_eval; what `subshade subdivide
 *           --limit` does);
 *   DIRECT  the full last level, as OpenSubdiv is asked to build it
 *           (ss_limit_eval);
 *   TABLES  the full last level, then ss_limit_stencils_build +
 *           ss_limit_eval through them (ph[2] is the build). */
typedef enum bench_limit_path { BENCH_LIMIT_FACES, BENCH_LIMIT_DIRECT, BENCH_LIMIT_TABLES } bench_limit_path;

/* Reads the benchmark's own OBJ files ("v x y z", "f i j k ..." with a/b/c
 * and negative indices accepted) into m (allocated by ss_mesh_alloc).  Not
 * the library's reader, so that the peers parse the same way and the
 * benchmark does not depend on the io layer.  Exits with status 2 on a
 * file it cannot read. */
void bench_read_obj(const char *path, ss_mesh *m);

/* One run: ss_refiner_build, ss_refine_data of xyz from level 0 to
 * `level`, then the limit position and both tangents at `level` (no
 * normals: what OpenSubdiv's Limit computes).  Every block is freed before
 * it returns.  Exits with status 1 on a library error. */
void bench_ours_run(const ss_mesh *m, int loop, int level, int threads, bench_limit_path path, bench_run *out);

#endif
