/* src/refine/refiner_internal.h - a refiner whose last level's faces are
 * written later, by the caller, on whichever threads are free then. */
#ifndef SS_REFINER_INTERNAL_H
#define SS_REFINER_INTERNAL_H
#include "subshade/refine.h"

/* ss_refiner_build; with faces_later (and opts->faces_only_last_level,
 * levels >= 1) the last level's face_start and face_verts are allocated but
 * not written: nothing in the refiner or the limit reads them (the limit
 * reads the level before), so a caller may write them beside other work.
 * Write every parent face of level levels - 1 with
 * ss_refiner_write_last_faces before anything reads them. */
ss_result ss_refiner_build_faces_later(ss_refiner *r, const ss_mesh *m, const ss_refine_options *opts,
                                       int faces_later, ss_error *err);

/* The last level's faces born of faces [begin, end) of level levels - 1:
 * disjoint ranges may be written by different threads at once. */
void ss_refiner_write_last_faces(ss_refiner *r, uint32_t begin, uint32_t end);
#endif
