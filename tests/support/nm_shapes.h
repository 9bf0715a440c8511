/* tests/support/nm_shapes.h - non-manifold test meshes: a book of pages on
 * one edge, cubes sharing a vertex or an edge, bow-tie vertices, a fin on a
 * surface (Catmull-Clark; triangulated copies for Loop).  Positions carry a
 * little deterministic noise so that no two points coincide by accident. */
#ifndef SS_TEST_NM_SHAPES_H
#define SS_TEST_NM_SHAPES_H

#include "shapes.h"

extern const ss_test_shape ss_nm_shapes[];
extern const size_t        ss_nm_num_shapes;

#endif
