/* tests/support/shade_shapes.h - meshes for the shading tests, built in
 * code: fans around one extraordinary vertex (Catmull-Clark quads or Loop
 * triangles, closed or open), a triangle-ringed pole, and sphere-like closed
 * meshes whose extraordinary vertices share faces.  All faces are wound
 * counter-clockwise seen from outside (+z for the fans).  Each builder fills
 * a zero-initialised ss_mesh (free with ss_mesh_free) and aborts on no
 * memory. */
#ifndef SS_TEST_SHADE_SHAPES_H
#define SS_TEST_SHADE_SHAPES_H

#include <subshade/mesh.h>

/* A fan of `sectors` sectors around vertex 0, each an R x R grid of quads
 * (catmark) or an R-triangle-side grid of triangles (loop), spanning the
 * angle 2 pi (closed = 1: vertex 0 is interior with valence `sectors`) or
 * `open_angle` radians (closed = 0: vertex 0 is on the boundary, valence
 * sectors + 1).  Heights z = wobble * a generic smooth function of (x, y)
 * with no rotational symmetry. */
void shs_fan(ss_mesh *m, ss_scheme scheme, int sectors, int closed, double open_angle, int rings,
             double wobble);

/* Catmull-Clark pole: vertex 0 of valence n surrounded by n triangles, then
 * `rings` rings of quads (open outer boundary); z as shs_fan. */
void shs_pole(ss_mesh *m, int n, int rings, double wobble);

/* Closed sphere-like meshes: the cube's surface grid of k x k quads per side
 * (8 valence-3 EVs) or the octahedron's of k-triangle sides (6 valence-4
 * EVs), pushed to radius-1 sphere with weight `round` in [0, 1] (0: the
 * polyhedron, 1: on the sphere).  k = 1 gives faces holding several EVs. */
void shs_cube(ss_mesh *m, int k, double round);
void shs_octahedron(ss_mesh *m, int k, double round);

/* Write m as an OBJ file (1-based, %.17g).  0 on success, -1 on failure. */
int shs_write_obj(const ss_mesh *m, const char *path);

#endif
