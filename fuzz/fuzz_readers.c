/* libFuzzer target: the OBJ, PLY and OFF memory readers, the dispatcher,
 * and on success validation (plain, and with orientation repair on a copy,
 * then welded) and topology building.  Anything but a clean error is a bug: crashes,
 * sanitizer reports, leaks, hangs, and broken promises (REQUIRE): a read
 * mesh has sane arrays and finite numbers, a validated mesh builds its
 * topology. */
#include "subshade.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* A broken promise is a bug even without a sanitizer report. */
#define REQUIRE(cond)                                                             \
    do {                                                                          \
        if (!(cond)) {                                                            \
            fprintf(stderr, "fuzz_readers: broken invariant: %s (line %d)\n", #cond, __LINE__); \
            abort();                                                              \
        }                                                                         \
    } while (0)

/* What every reader promises about a mesh it returns (subshade/io.h). */
static void check_read(const ss_mesh *m)
{
    REQUIRE(m->face_start && m->face_start[0] == 0 && m->positions && m->face_verts);
    REQUIRE(m->num_faces == 0 || m->face_line);
    for (uint32_t f = 0; f < m->num_faces; f++) {
        REQUIRE(m->face_start[f] <= m->face_start[f + 1]);
        REQUIRE(m->face_start[f + 1] - m->face_start[f] <= SS_MAX_FACE_SIZE);
    }
    for (size_t i = 0; i < 3 * (size_t)m->num_vertices; i++)
        REQUIRE(isfinite(m->positions[i]) && fabs(m->positions[i]) <= 1e15);
    if (m->edge_sharpness)
        for (uint32_t c = 0; c < m->face_start[m->num_faces]; c++)
            REQUIRE(isfinite(m->edge_sharpness[c]) && m->edge_sharpness[c] >= 0);
    if (m->vertex_sharpness)
        for (uint32_t v = 0; v < m->num_vertices; v++)
            REQUIRE(isfinite(m->vertex_sharpness[v]) && m->vertex_sharpness[v] >= 0);
    REQUIRE(!m->corner_uvs == !m->uvs); /* texture coordinates come with their indices */
    for (size_t i = 0; m->uvs && i < 2 * (size_t)m->num_uvs; i++)
        REQUIRE(isfinite(m->uvs[i]) && fabs(m->uvs[i]) <= 1e15);
    if (m->corner_normals)
        for (uint32_t c = 0; c < m->face_start[m->num_faces]; c++) /* PLY's follow the vertex indices */
            REQUIRE(m->corner_normals[c] < m->num_normals || m->face_verts[c] >= m->num_vertices);
    for (size_t i = 0; m->normals && i < 3 * (size_t)m->num_normals; i++) REQUIRE(isfinite(m->normals[i]));
    const uint32_t *per_face[3] = { m->face_material, m->face_group, m->face_object };
    char *const *names[3] = { m->material_names, m->group_names, m->object_names };
    const uint32_t count[3] = { m->num_materials, m->num_groups, m->num_objects };
    for (int k = 0; k < 3; k++) {
        for (uint32_t f = 0; per_face[k] && f < m->num_faces; f++)
            REQUIRE(per_face[k][f] == SS_NONE || per_face[k][f] < count[k]);
        for (uint32_t i = 0; i < count[k]; i++) REQUIRE(names[k] && names[k][i]);
    }
}

typedef ss_result (*reader)(const char *, size_t, const char *, ss_mesh *, ss_warnings *, ss_error *);

static void check_mesh(ss_mesh *m)
{
    ss_mesh copy = { 0 };
    ss_error err;
    ss_warnings w = { 0 };
    if (ss_mesh_copy(&copy, m, &err) == SS_OK) {
        ss_validate_options fix = { .fix_orientation = 1, .split_nonmanifold = 1 };
        if (ss_mesh_validate(&copy, &fix, &w, &err) == SS_OK) {
            /* a mesh that passed validation (repaired, split) must build (mesh.h) */
            ss_topology t = { 0 };
            REQUIRE(ss_topology_build(&t, &copy, &err) == SS_OK);
            ss_topology_mark_extraordinary(&t, SS_SCHEME_CATMARK);
            ss_topology_mark_extraordinary(&t, SS_SCHEME_LOOP);
            ss_topology_free(&t);
            /* welded, and valid again, it builds too */
            if (ss_mesh_weld(&copy, 1e-6, NULL, &err) == SS_OK && ss_mesh_validate(&copy, &fix, &w, &err) == SS_OK) {
                REQUIRE(ss_topology_build(&t, &copy, &err) == SS_OK);
                ss_topology_free(&t);
            }
        }
    }
    ss_mesh_free(&copy);
    if (ss_mesh_validate(m, NULL, &w, &err) == SS_OK) {
        for (uint32_t c = 0; m->corner_uvs && c < m->face_start[m->num_faces]; c++)
            REQUIRE(m->corner_uvs[c] < m->num_uvs); /* validation checks UV indices */
        ss_topology t = { 0 };
        REQUIRE(ss_topology_build(&t, m, &err) == SS_OK);
        ss_topology_free(&t);
    }
    ss_warnings_free(&w);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const reader readers[] = { ss_read_obj_memory, ss_read_ply_memory, ss_read_off_memory };
    const char *buf = (const char *)data;
    for (size_t i = 0; i < sizeof readers / sizeof readers[0]; i++) {
        ss_mesh m = { 0 };
        ss_warnings w = { 0 };
        ss_error err;
        if (readers[i](buf, size, "fuzz", &m, &w, &err) == SS_OK) {
            check_read(&m);
            check_mesh(&m);
        } else {
            REQUIRE(m.num_vertices == 0 && m.num_faces == 0 && !m.positions); /* left empty */
        }
        ss_mesh_free(&m);
        ss_warnings_free(&w);
    }
    ss_mesh m = { 0 };
    ss_error err;
    if (ss_read_mesh_memory(buf, size, "fuzz.dat", &m, NULL, &err) == SS_OK) ss_mesh_free(&m);
    return 0;
}
