/* Non-manifold test meshes (see nm_shapes.h). */
#include "nm_shapes.h"

#include <stdlib.h>

static uint32_t vtx(sst_builder *b, double x, double y, double z)
{
    uint32_t i = b->nv;
    return sst_vert(b, x + 0.02 * sst_noise(7, 3 * (uint64_t)i), y + 0.02 * sst_noise(7, 3 * (uint64_t)i + 1),
                    z + 0.02 * sst_noise(7, 3 * (uint64_t)i + 2));
}

/* Three single quads on the edge (0,0,0)-(0,1,0). */
static void book3(ss_mesh *m)
{
    sst_builder b = { 0 };
    uint32_t s0 = vtx(&b, 0, 0, 0), s1 = vtx(&b, 0, 1, 0);
    const double d[3][2] = { { 1, 0 }, { -0.5, 0.8 }, { -0.5, -0.8 } };
    for (int p = 0; p < 3; p++) {
        uint32_t a = vtx(&b, d[p][0], 0, d[p][1]), c = vtx(&b, d[p][0], 1, d[p][1]);
        sst_quad(&b, s0, a, c, s1);
    }
    sst_finish(&b, m);
}

/* Three pages of 2x2 quads on a spine of two edges: the spine's middle
 * vertex is a non-manifold crease (a fin's line), its ends corners. */
static void book3_grid(ss_mesh *m)
{
    sst_builder b = { 0 };
    uint32_t s[3];
    for (int j = 0; j < 3; j++) s[j] = vtx(&b, 0, j, 0);
    const double d[3][2] = { { 1, 0 }, { -0.5, 0.85 }, { -0.6, -0.8 } };
    for (int p = 0; p < 3; p++) {
        uint32_t g[3][3]; /* g[i][j]: i steps from the spine, row j */
        for (int j = 0; j < 3; j++) {
            g[0][j] = s[j];
            for (int i = 1; i < 3; i++) g[i][j] = vtx(&b, i * d[p][0], j, i * d[p][1]);
        }
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                if (p == 1) sst_quad(&b, g[i][j], g[i][j + 1], g[i + 1][j + 1], g[i + 1][j]);
                else sst_quad(&b, g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1]);
            }
    }
    sst_finish(&b, m);
}

/* A cube of side 1 at (ox, oy, oz), its vertex (i, j, k) = base + 4i + 2j + k;
 * corner (cx, cy, cz) may be a given existing vertex (shared != SS_NONE). */
static void cube_at(sst_builder *b, double ox, double oy, double oz, const uint32_t *given)
{
    uint32_t v[8];
    for (int i = 0; i < 8; i++)
        v[i] = given && given[i] != SS_NONE ? given[i] : vtx(b, ox + (i >> 2), oy + ((i >> 1) & 1), oz + (i & 1));
    sst_quad(b, v[0], v[1], v[3], v[2]); /* x = 0 */
    sst_quad(b, v[4], v[6], v[7], v[5]); /* x = 1 */
    sst_quad(b, v[0], v[4], v[5], v[1]); /* y = 0 */
    sst_quad(b, v[2], v[3], v[7], v[6]); /* y = 1 */
    sst_quad(b, v[0], v[2], v[6], v[4]); /* z = 0 */
    sst_quad(b, v[1], v[5], v[7], v[3]); /* z = 1 */
}

/* Two cubes touching at one vertex: cube A's (1,1,1) is cube B's (0,0,0). */
static void cubes_vertex(ss_mesh *m)
{
    sst_builder b = { 0 };
    cube_at(&b, 0, 0, 0, NULL);
    uint32_t given[8] = { 7, SS_NONE, SS_NONE, SS_NONE, SS_NONE, SS_NONE, SS_NONE, SS_NONE };
    cube_at(&b, 1, 1, 1, given);
    sst_finish(&b, m);
}

/* Two cubes sharing an edge: cube A's edge (1,1,z) is cube B's (0,0,z). */
static void cubes_edge(ss_mesh *m)
{
    sst_builder b = { 0 };
    cube_at(&b, 0, 0, 0, NULL);
    uint32_t given[8] = { 6, 7, SS_NONE, SS_NONE, SS_NONE, SS_NONE, SS_NONE, SS_NONE };
    cube_at(&b, 1, 1, 0, given);
    sst_finish(&b, m);
}

/* Two 2x2 quad grids crossing at their centres (one flat, one tilted): a
 * vertex with two closed fans. */
static void bowtie_centres(ss_mesh *m)
{
    sst_builder b = { 0 };
    uint32_t g[2][3][3];
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                if (s == 1 && i == 1 && j == 1) { g[1][1][1] = g[0][1][1]; continue; }
                double x = i - 1.0, y = j - 1.0;
                g[s][i][j] = s ? vtx(&b, 0.8 * x, 0.3 * y, 0.6 * y + 0.2 * x) : vtx(&b, x, y, 0.1 * x * y);
            }
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) sst_quad(&b, g[s][i][j], g[s][i + 1][j], g[s][i + 1][j + 1], g[s][i][j + 1]);
    sst_finish(&b, m);
}

/* Two 2x2 quad grids touching at a corner each: a bow-tie of two open fans. */
static void bowtie_corners(ss_mesh *m)
{
    sst_builder b = { 0 };
    uint32_t g[2][3][3];
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                if (s == 1 && i == 0 && j == 0) { g[1][0][0] = g[0][2][2]; continue; }
                g[s][i][j] = s ? vtx(&b, 2 + i, 2 + j, 0.3 * i) : vtx(&b, i, j, 0);
            }
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) sst_quad(&b, g[s][i][j], g[s][i + 1][j], g[s][i + 1][j + 1], g[s][i][j + 1]);
    sst_finish(&b, m);
}

/* A 4x4 grid with a fin of 2x2 quads standing on its row y = 2 from x = 1 to
 * x = 3: the fin's line is a non-manifold crease between two corners. */
static void fin(ss_mesh *m)
{
    sst_builder b = { 0 };
    uint32_t g[5][5], f[3][3];
    for (int j = 0; j < 5; j++)
        for (int i = 0; i < 5; i++) g[i][j] = vtx(&b, i, j, 0);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) sst_quad(&b, g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1]);
    for (int i = 0; i < 3; i++) {
        f[i][0] = g[1 + i][2];
        for (int k = 1; k < 3; k++) f[i][k] = vtx(&b, 1 + i, 2, 0.7 * k);
    }
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++) sst_quad(&b, f[i][k], f[i + 1][k], f[i + 1][k + 1], f[i][k + 1]);
    sst_finish(&b, m);
}

/* Loop copies: the same meshes split into triangles. */
#define TRI(name)                                                                                    \
    static void name##_tri(ss_mesh *m)                                                               \
    {                                                                                                \
        ss_mesh q = { 0 };                                                                           \
        ss_error err = { 0 };                                                                        \
        name(&q);                                                                                    \
        if (ss_mesh_triangulate(m, &q, &err) != SS_OK) abort();                                      \
        ss_mesh_free(&q);                                                                            \
    }
TRI(book3_grid)
TRI(cubes_vertex)
TRI(cubes_edge)
TRI(bowtie_centres)
TRI(bowtie_corners)
TRI(fin)
#undef TRI

const ss_test_shape ss_nm_shapes[] = {
    { "nm_book3", SST_CATMARK, 0, book3 },
    { "nm_book3_grid", SST_CATMARK, 0, book3_grid },
    { "nm_cubes_vertex", SST_CATMARK, 1, cubes_vertex },
    { "nm_cubes_edge", SST_CATMARK, 1, cubes_edge },
    { "nm_bowtie_centres", SST_CATMARK, 0, bowtie_centres },
    { "nm_bowtie_corners", SST_CATMARK, 0, bowtie_corners },
    { "nm_fin", SST_CATMARK, 0, fin },
    { "nm_book3_grid_tri", SST_LOOP, 0, book3_grid_tri },
    { "nm_cubes_vertex_tri", SST_LOOP, 1, cubes_vertex_tri },
    { "nm_cubes_edge_tri", SST_LOOP, 1, cubes_edge_tri },
    { "nm_bowtie_centres_tri", SST_LOOP, 0, bowtie_centres_tri },
    { "nm_bowtie_corners_tri", SST_LOOP, 0, bowtie_corners_tri },
    { "nm_fin_tri", SST_LOOP, 0, fin_tri },
};
const size_t ss_nm_num_shapes = sizeof ss_nm_shapes / sizeof ss_nm_shapes[0];
