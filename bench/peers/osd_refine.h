/* bench/peers/osd_refine.h - OpenSubdiv 3.5 Far's side of the refinement
 * benchmark, callable from C (the implementation is C++, osd_refine.cpp). */
#ifndef BENCH_OSD_REFINE_H
#define BENCH_OSD_REFINE_H

#include "bench_run.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bench_osd bench_osd;

/* The level-0 description (copied): xyz positions, and for each face its
 * size and its vertices.  Returns NULL when out of memory. */
bench_osd *bench_osd_create(int num_vertices, const double *xyz, int num_faces, const int *face_sizes,
                            const int *face_verts, int loop);

/* One run, one thread:
 *   create  TopologyRefinerFactory<TopologyDescriptor>::Create (level 0)
 *   refine  RefineUniform(level, fullTopologyInLastLevel = true; its
 *           Limit needs the full last level)
 *   interp  PrimvarRefinerReal<double>::Interpolate of xyz, level by level
 *           (two buffers, the coarser freed once the finer one is done)
 *   limit   PrimvarRefinerReal<double>::Limit: position and two tangents
 * Every block is freed before it returns.  Exits with status 1 on failure. */
void bench_osd_run(const bench_osd *o, int level, bench_run *out);

void bench_osd_free(bench_osd *o);

#ifdef __cplusplus
}
#endif
#endif
