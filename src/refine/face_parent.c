/* The control face each refined face comes from (see ss_refiner_face_parents in refine.h). */
#include "subshade/refine.h"

#include <stdlib.h>
#include <string.h>

ss_result ss_refiner_face_parents(const ss_refiner *r, int level, uint32_t **out, ss_error *err)
{
    *out = NULL;
    if (!r || level < 0 || level > r->levels)
        return ss_error_set(err, SS_ERR_ARG, "face parents: level %d out of range", level);
    uint32_t nf = r->level[level].num_faces;
    uint32_t *cur = malloc(((size_t)nf + 1) * sizeof *cur), *next = malloc(((size_t)nf + 1) * sizeof *next);
    if (!cur || !next) {
        free(cur), free(next);
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for the parents of %u faces", nf);
    }
    for (uint32_t f = 0; f < r->level[0].num_faces; f++) cur[f] = f;
    for (int l = 0; l < level; l++) {
        /* children are consecutive in parent order: k quads of a k-gon, or 4 triangles */
        const ss_topology *t = &r->level[l];
        uint32_t c = 0;
        for (uint32_t f = 0; f < t->num_faces; f++) {
            uint32_t k = r->opts.scheme == SS_SCHEME_LOOP ? 4 : t->face_start[f + 1] - t->face_start[f];
            for (uint32_t i = 0; i < k; i++) next[c++] = cur[f];
        }
        uint32_t *s = cur;
        cur = next, next = s;
    }
    free(next);
    *out = cur;
    return SS_OK;
}
