/* tests/support/shapes.h - test meshes built in code, and a plain OBJ writer.
 *
 * Every shape is an ss_mesh built by a function (no files, nothing read from
 * disk).  Faces are wound counter-clockwise seen from outside.  The table
 * ss_test_shapes lists them with the schemes each suits (Loop needs all
 * triangles; Catmull-Clark takes any polygons).  tests/test_osd.c runs every
 * shape against OpenSubdiv; the builder API is also used by test_masks.c for
 * its regular grids.
 */
#ifndef SS_TEST_SHAPES_H
#define SS_TEST_SHAPES_H

#include <subshade/mesh.h>

/* Bits of ss_test_shape.schemes. */
#define SST_CATMARK (1u << SS_SCHEME_CATMARK)
#define SST_LOOP    (1u << SS_SCHEME_LOOP)

typedef struct ss_test_shape {
    const char *name;
    unsigned    schemes;              /* SST_CATMARK | SST_LOOP bits */
    int         closed;               /* 1: no boundary (used for the orientation check) */
    void      (*build)(ss_mesh *m);   /* fills a zero-initialised mesh; aborts on no memory */
} ss_test_shape;

extern const ss_test_shape ss_test_shapes[];
extern const size_t        ss_test_num_shapes;

/* Write m as "v x y z" / "f a b c ..." lines (1-based, %.17g so the doubles
 * round-trip exactly), its sharpness as "t crease 2/1/0 a b s", "t corner
 * 1/1/0 v s" and "t creasemethod 0/0/1 chaikin" (%.9g: floats round-trip).
 * Returns 0 on success, -1 on any I/O failure. */
int sst_write_obj(const ss_mesh *m, const char *path);

/* Deterministic pseudo-random number in [-1, 1] from (seed, i): a
 * splitmix64 hash, so shapes are identical on every run and platform. */
double sst_noise(uint64_t seed, uint64_t i);

/* ---- a growable mesh builder ------------------------------------------ */
typedef struct sst_builder {
    double   *pos;   uint32_t nv, cap_v;
    uint32_t *fv;    uint32_t nc, cap_c;
    uint32_t *fs;    uint32_t nf, cap_f;   /* face sizes */
} sst_builder;

uint32_t sst_vert(sst_builder *b, double x, double y, double z);
void     sst_face(sst_builder *b, uint32_t n, const uint32_t *idx);
void     sst_quad(sst_builder *b, uint32_t a, uint32_t c1, uint32_t c2, uint32_t c3);
void     sst_tri(sst_builder *b, uint32_t a, uint32_t c1, uint32_t c2);
/* Move the builder's contents into m (zero-initialised) and free b. */
void     sst_finish(sst_builder *b, ss_mesh *m);

/* Regular quad grid of nx*ny cells: vertex (i,j) = index j*(nx+1)+i at
 * (i, j, 0); face (i,j) = (i,j),(i+1,j),(i+1,j+1),(i,j+1).  With triangles
 * set, each cell is split along its (i,j)-(i+1,j+1) diagonal into
 * (i,j),(i+1,j),(i+1,j+1) and (i,j),(i+1,j+1),(i,j+1): the three-direction
 * lattice (directions (1,0), (0,1), (1,1)) of the Loop box spline. */
void sst_grid(ss_mesh *m, int nx, int ny, int triangles);

/* Sharpness on a finished mesh: edge (a, b) on every face corner that runs
 * along it (allocating edge_sharpness; aborts if no face has the edge), and
 * vertex v's corner sharpness. */
void sst_sharp_edge(ss_mesh *m, uint32_t a, uint32_t b, float s);
void sst_sharp_vertex(ss_mesh *m, uint32_t v, float s);

#endif
