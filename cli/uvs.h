/* cli/uvs.h - a mesh's texture coordinates carried to a refiner's last
 * level for the writers (`subshade subdivide`). */
#ifndef SS_CLI_UVS_H
#define SS_CLI_UVS_H
#include "subshade/limit.h"

typedef struct ss_cli_uvs {
    uint32_t  num;     /* values; 0 when the mesh has no UVs */
    double   *uvs;     /* 2 * num */
    uint32_t *corner;  /* per corner of the last level */
} ss_cli_uvs;

/* m's UVs refined to ref's last level under `linear`, and with limit their
 * limit (ref's last level must then keep its rings).  Returns SS_EXIT_OK,
 * or the exit status after printing why. */
int  ss_cli_level_uvs(const char *cmd, const ss_mesh *m, const ss_refiner *ref, ss_fvar_linear linear, int limit,
                      ss_cli_uvs *out);
void ss_cli_uvs_free(ss_cli_uvs *u);
#endif
