/* cli/level_sharp.h - the level-L edges still sharp on a shading result's
 * surface, shared by `view` (its sharp-edge overlay) and the renderer's
 * `--wire refined` (those edges in the sharp colour).  The shading result
 * carries no level-L sharpness, so a refiner of the same mesh, scheme,
 * boundary and levels gives it. */
#ifndef SS_CLI_LEVEL_SHARP_H
#define SS_CLI_LEVEL_SHARP_H

#include "subshade/shade.h"

/* n edges as vertex pairs of level L (pairs: 2n) with their sharpness
 * (value: n); both malloc'ed, freed by ss_cli_level_sharp_free. */
typedef struct ss_cli_level_sharp {
    uint32_t n, *pairs;
    float *value;
} ss_cli_level_sharp;

/* Fill ls (zeroed) with the level-L edges of r whose sharpness after the
 * decay is > 0, boundary edges aside; none when m has no tags.  m is the
 * mesh r was shaded from.  SS_OK, or an error in err (ls left empty). */
ss_result ss_cli_level_sharp_edges(ss_cli_level_sharp *ls, const ss_mesh *m, const ss_shade_result *r,
                                   int threads, ss_error *err);
void ss_cli_level_sharp_free(ss_cli_level_sharp *ls);

#endif
