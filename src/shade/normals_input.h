/* src/shade/normals_input.h - n_S started from the mesh's authored normals
 * (ss_shade_options.normals_from = SS_NORMALS_FROM_INPUT). */
#ifndef SS_SHADE_NORMALS_INPUT_H
#define SS_SHADE_NORMALS_INPUT_H

#include "subshade/shade.h"

/* SS_ERR_ARG unless the option is a known value and, for input normals, the mesh has them and
 * K_n is 0. */
ss_result ss_shade_check_normals_from(const ss_mesh *m, const ss_shade_options *o, ss_error *err);
/* Overwrite the level-0 area normals an (3 per vertex) with the mesh's authored normals: at
 * each vertex the normalised sum of its corners' unit normals; a vertex where that sum has no
 * direction keeps its area normal.  A no-op unless o asks for input normals.  0, or -1 out of
 * memory. */
int ss_shade_input_normals(const ss_mesh *m, const ss_shade_options *o, double *an);
#endif
