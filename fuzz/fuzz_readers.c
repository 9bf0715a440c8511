/* libFuzzer target: the OBJ, PLY and OFF memory readers, the dispatcher,
 * and on success validation (plain, and with orientation repair on a copy)
 * and topology building.  Anything but a clean error is a bug: crashes,
 * sanitizer reports, leaks, hangs. */
#include "subshade.h"

#include <stddef.h>
#include <stdint.h>

typedef ss_result (*reader)(const char *, size_t, const char *, ss_mesh *, ss_warnings *, ss_error *);

static void check_mesh(ss_mesh *m)
{
    ss_mesh copy = { 0 };
    ss_error err;
    ss_warnings w = { 0 };
    if (ss_mesh_copy(&copy, m, &err) == SS_OK) {
        ss_validate_options fix = { 1 };
        if (ss_mesh_validate(&copy, &fix, &w, &err) == SS_OK) {
            ss_topology t = { 0 };
            if (ss_topology_build(&t, &copy, &err) == SS_OK) {
                ss_topology_mark_extraordinary(&t, SS_SCHEME_CATMARK);
                ss_topology_mark_extraordinary(&t, SS_SCHEME_LOOP);
            }
            ss_topology_free(&t);
        }
    }
    ss_mesh_free(&copy);
    if (ss_mesh_validate(m, NULL, &w, &err) == SS_OK) {
        ss_topology t = { 0 };
        (void)ss_topology_build(&t, m, &err);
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
        if (readers[i](buf, size, "fuzz", &m, &w, &err) == SS_OK) check_mesh(&m);
        ss_mesh_free(&m);
        ss_warnings_free(&w);
    }
    ss_mesh m = { 0 };
    ss_error err;
    if (ss_read_mesh_memory(buf, size, "fuzz.dat", &m, NULL, &err) == SS_OK) ss_mesh_free(&m);
    return 0;
}
