/* Test meshes with sharpness (see sharp_shapes.h). */
#include "sharp_shapes.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The base shape of shapes.c by name (aborts when missing). */
static void base(ss_mesh *m, const char *name)
{
    for (size_t i = 0; i < ss_test_num_shapes; i++)
        if (!strcmp(ss_test_shapes[i].name, name)) {
            ss_test_shapes[i].build(m);
            return;
        }
    fprintf(stderr, "sharp_shapes: no shape %s\n", name);
    abort();
}

/* Every edge of face f. */
static void sharp_face(ss_mesh *m, uint32_t f, float s)
{
    for (uint32_t c = m->face_start[f], e = m->face_start[f + 1]; c < e; c++)
        sst_sharp_edge(m, m->face_verts[c], m->face_verts[c + 1 < e ? c + 1 : m->face_start[f]], s);
}

/* Every edge at vertex v. */
static void sharp_star(ss_mesh *m, uint32_t v, float s)
{
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f], e = m->face_start[f + 1]; c < e; c++) {
            uint32_t w = m->face_verts[c + 1 < e ? c + 1 : m->face_start[f]];
            if (m->face_verts[c] == v || w == v) sst_sharp_edge(m, m->face_verts[c], w, s);
        }
}

/* Row j of a grid with nx cells across, edges i = 0 .. nx-1 with sharpness s[i]. */
static void sharp_row(ss_mesh *m, uint32_t nx, uint32_t j, const float *s)
{
    for (uint32_t i = 0; i < nx; i++) sst_sharp_edge(m, j * (nx + 1) + i, j * (nx + 1) + i + 1, s[i]);
}

#define GRID_CREASE(tag, val)                                                                  \
    static void grid_crease_##tag(ss_mesh *m)                                                  \
    {                                                                                          \
        base(m, "quad_grid_5x4");                                                              \
        const float s[5] = { val, val, val, val, val };                                        \
        sharp_row(m, 5, 2, s);                                                                 \
    }
GRID_CREASE(0_2, 0.2f)
GRID_CREASE(0_5, 0.5f)
GRID_CREASE(1, 1.0f)
GRID_CREASE(1_5, 1.5f)
GRID_CREASE(2_7, 2.7f)
GRID_CREASE(3, 3.0f)
GRID_CREASE(inf, 10.0f)
#undef GRID_CREASE

static const float uneven[5] = { 0.5f, 1.5f, 2.5f, 3.5f, 0.8f };

static void grid_uneven_uniform(ss_mesh *m)
{
    base(m, "quad_grid_5x4");
    sharp_row(m, 5, 2, uneven);
}

static void grid_uneven_chaikin(ss_mesh *m)
{
    grid_uneven_uniform(m);
    m->crease_method = SS_CREASE_CHAIKIN;
}

static void grid_dart(ss_mesh *m)
{
    base(m, "quad_grid_8x8_jitter");
    sst_sharp_edge(m, 3 * 9 + 3, 3 * 9 + 4, 2.0f);
    sst_sharp_edge(m, 5 * 9 + 5, 6 * 9 + 5, 0.6f);
}

/* Interior corners of several sharpnesses, and a boundary corner's (which
 * changes the surface only under the edge-only boundary rule). */
static void grid_corners(ss_mesh *m)
{
    base(m, "quad_grid_5x4");
    sst_sharp_vertex(m, 2 * 6 + 2, 0.5f);
    sst_sharp_vertex(m, 1 * 6 + 3, 2.0f);
    sst_sharp_vertex(m, 3 * 6 + 1, 10.0f);
    sst_sharp_vertex(m, 0, 1.5f);
}

static void cube_face_loop(ss_mesh *m)
{
    base(m, "cube");
    sharp_face(m, 0, 2.0f);
}

static void cube_face_loop_chaikin(ss_mesh *m)
{
    base(m, "cube_jitter");
    uint32_t b = m->face_start[0];
    for (uint32_t i = 0; i < 4; i++)
        sst_sharp_edge(m, m->face_verts[b + i], m->face_verts[b + (i + 1) % 4], 1.0f + (float)i);
    m->crease_method = SS_CREASE_CHAIKIN;
}

static void cube_corner_star(ss_mesh *m)
{
    base(m, "cube");
    sharp_star(m, 0, 1.5f);
}

static void cube_all_sharp(ss_mesh *m)
{
    base(m, "cube_jitter");
    for (uint32_t f = 0; f < m->num_faces; f++) sharp_face(m, f, 10.0f);
}

static void cube_vertex_corners(ss_mesh *m)
{
    base(m, "cube_jitter");
    sst_sharp_vertex(m, 0, 0.5f);
    sst_sharp_vertex(m, 3, 2.0f);
    sst_sharp_vertex(m, 6, 10.0f);
}

/* Quad bipyramid: pole 0 of valence n, ring S(i) = 2 + 2i, M(i) = 3 + 2i.
 * Two pole edges (a crease through the extraordinary pole) and the zigzag
 * equator loop, which they meet at corners. */
static void bipyramid_creases(ss_mesh *m, int n, const char *name)
{
    base(m, name);
    uint32_t h = (uint32_t)n / 2;
    sst_sharp_edge(m, 0, 2, 3.0f);
    sst_sharp_edge(m, 0, 2 + 2 * h, 3.0f);
    for (uint32_t i = 0; i < (uint32_t)n; i++) {
        sst_sharp_edge(m, 2 + 2 * i, 3 + 2 * i, 10.0f);
        sst_sharp_edge(m, 3 + 2 * i, 2 + 2 * ((i + 1) % (uint32_t)n), 10.0f);
    }
}
#define QB(n) static void quad_bipyramid_creases_##n(ss_mesh *m) { bipyramid_creases(m, n, "quad_bipyramid_" #n); }
QB(3)
QB(5)
QB(6)
QB(8)
#undef QB

/* Every pole edge semi-sharp: a corner of valence n. */
#define QS(n)                                                                                   \
    static void quad_bipyramid_star_##n(ss_mesh *m)                                             \
    {                                                                                           \
        base(m, "quad_bipyramid_" #n);                                                          \
        sharp_star(m, 0, 1.5f);                                                                 \
    }
QS(4)
QS(7)
#undef QS

static void prism_cap_crease(ss_mesh *m)
{
    base(m, "prism_5");
    sharp_face(m, 0, 2.5f);
}

static void half_fan_boundary_crease(ss_mesh *m)
{
    base(m, "half_fan_quad_4");
    sharp_face(m, 0, 1.0f);
}

static void cube_tri_loop(ss_mesh *m)
{
    base(m, "cube_tri4");
    sharp_face(m, 0, 2.0f);
    sharp_face(m, 1, 0.7f);
}

/* Loop: triangle grid vertex (i, j) = 7 j + i, 6 cells across. */
static void tri_grid_crease(ss_mesh *m, float s, int chaikin)
{
    base(m, "tri_grid_6x5");
    float v[6] = { s, s, s, s, s, s };
    if (chaikin)
        for (int i = 0; i < 6; i++) v[i] = 0.5f + 0.75f * (float)i;
    for (uint32_t i = 0; i < 6; i++) sst_sharp_edge(m, 2 * 7 + i, 2 * 7 + i + 1, v[i]);
    if (chaikin) m->crease_method = SS_CREASE_CHAIKIN;
}
static void tri_grid_crease_0_3(ss_mesh *m) { tri_grid_crease(m, 0.3f, 0); }
static void tri_grid_crease_1_5(ss_mesh *m) { tri_grid_crease(m, 1.5f, 0); }
static void tri_grid_crease_inf(ss_mesh *m) { tri_grid_crease(m, 10.0f, 0); }
static void tri_grid_chaikin(ss_mesh *m) { tri_grid_crease(m, 0.0f, 1); }

static void tri_grid_corners(ss_mesh *m)
{
    base(m, "tri_grid_6x5");
    sst_sharp_vertex(m, 2 * 7 + 2, 0.4f);
    sst_sharp_vertex(m, 3 * 7 + 4, 3.0f);
    sst_sharp_vertex(m, 6, 2.0f);
}

/* Triangle bipyramid: poles 0 and 1 of valence n, ring 2 .. n+1.  The
 * equator loop, and a meridian through both poles meeting it at corners. */
static void tri_bipyramid_creases(ss_mesh *m, int n, const char *name)
{
    base(m, name);
    uint32_t h = 2 + (uint32_t)n / 2;
    for (uint32_t i = 0; i < (uint32_t)n; i++) sst_sharp_edge(m, 2 + i, 2 + (i + 1) % (uint32_t)n, 10.0f);
    sst_sharp_edge(m, 0, 2, 2.0f);
    sst_sharp_edge(m, 1, 2, 2.0f);
    sst_sharp_edge(m, 0, h, 2.0f);
    sst_sharp_edge(m, 1, h, 2.0f);
}
#define TB(n) static void tri_bipyramid_creases_##n(ss_mesh *m) { tri_bipyramid_creases(m, n, "tri_bipyramid_" #n); }
TB(5)
TB(6)
TB(8)
#undef TB

static void tetrahedron_corner(ss_mesh *m)
{
    base(m, "tetrahedron");
    sharp_star(m, 0, 2.0f);
}

static void icosahedron_face_loop(ss_mesh *m)
{
    base(m, "icosahedron");
    sharp_face(m, 0, 3.0f);
}

static void octahedron_dart(ss_mesh *m)
{
    base(m, "octahedron");
    uint32_t b = m->face_start[0];
    sst_sharp_edge(m, m->face_verts[b], m->face_verts[b + 1], 1.0f);
}

#define BOTH (SST_CATMARK | SST_LOOP)
const ss_test_shape ss_sharp_shapes[] = {
    {"grid_crease_0.2", SST_CATMARK, 0, grid_crease_0_2},
    {"grid_crease_0.5", SST_CATMARK, 0, grid_crease_0_5},
    {"grid_crease_1", SST_CATMARK, 0, grid_crease_1},
    {"grid_crease_1.5", SST_CATMARK, 0, grid_crease_1_5},
    {"grid_crease_2.7", SST_CATMARK, 0, grid_crease_2_7},
    {"grid_crease_3", SST_CATMARK, 0, grid_crease_3},
    {"grid_crease_inf", SST_CATMARK, 0, grid_crease_inf},
    {"grid_uneven_uniform", SST_CATMARK, 0, grid_uneven_uniform},
    {"grid_uneven_chaikin", SST_CATMARK, 0, grid_uneven_chaikin},
    {"grid_dart", SST_CATMARK, 0, grid_dart},
    {"grid_corners", SST_CATMARK, 0, grid_corners},
    {"cube_face_loop", SST_CATMARK, 1, cube_face_loop},
    {"cube_face_loop_chaikin", SST_CATMARK, 1, cube_face_loop_chaikin},
    {"cube_corner_star", SST_CATMARK, 1, cube_corner_star},
    {"cube_all_sharp", SST_CATMARK, 1, cube_all_sharp},
    {"cube_vertex_corners", SST_CATMARK, 1, cube_vertex_corners},
    {"quad_bipyramid_creases_3", SST_CATMARK, 1, quad_bipyramid_creases_3},
    {"quad_bipyramid_creases_5", SST_CATMARK, 1, quad_bipyramid_creases_5},
    {"quad_bipyramid_creases_6", SST_CATMARK, 1, quad_bipyramid_creases_6},
    {"quad_bipyramid_creases_8", SST_CATMARK, 1, quad_bipyramid_creases_8},
    {"quad_bipyramid_star_4", SST_CATMARK, 1, quad_bipyramid_star_4},
    {"quad_bipyramid_star_7", SST_CATMARK, 1, quad_bipyramid_star_7},
    {"prism_cap_crease", SST_CATMARK, 1, prism_cap_crease},
    {"half_fan_boundary_crease", SST_CATMARK, 0, half_fan_boundary_crease},
    {"cube_tri_loop", BOTH, 1, cube_tri_loop},
    {"tri_grid_crease_0.3", BOTH, 0, tri_grid_crease_0_3},
    {"tri_grid_crease_1.5", BOTH, 0, tri_grid_crease_1_5},
    {"tri_grid_crease_inf", BOTH, 0, tri_grid_crease_inf},
    {"tri_grid_chaikin", BOTH, 0, tri_grid_chaikin},
    {"tri_grid_corners", BOTH, 0, tri_grid_corners},
    {"tri_bipyramid_creases_5", BOTH, 1, tri_bipyramid_creases_5},
    {"tri_bipyramid_creases_6", BOTH, 1, tri_bipyramid_creases_6},
    {"tri_bipyramid_creases_8", BOTH, 1, tri_bipyramid_creases_8},
    {"tetrahedron_corner", BOTH, 1, tetrahedron_corner},
    {"icosahedron_face_loop", BOTH, 1, icosahedron_face_loop},
    {"octahedron_dart", BOTH, 1, octahedron_dart},
};
const size_t ss_sharp_num_shapes = sizeof ss_sharp_shapes / sizeof ss_sharp_shapes[0];
