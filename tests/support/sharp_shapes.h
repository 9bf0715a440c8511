/* tests/support/sharp_shapes.h - test meshes with creases and corners: the
 * shapes of shapes.h with OpenSubdiv-style edge and vertex sharpness (single
 * creases of sharpness 0.2 to 10, darts, corners, crease loops meeting at
 * vertices of valence 3 to 8, creases ending at boundaries, extraordinary
 * vertices on creases, Chaikin on uneven sharpness, Loop with creases). */
#ifndef SS_TEST_SHARP_SHAPES_H
#define SS_TEST_SHARP_SHAPES_H

#include "shapes.h"

extern const ss_test_shape ss_sharp_shapes[];
extern const size_t        ss_sharp_num_shapes;

#endif
