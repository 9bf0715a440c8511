/* cli/weld_cli.h - --weld [TOL] for the commands that read meshes, and info's warning when a
 * mesh looks split at seams. */
#ifndef SS_CLI_WELD_CLI_H
#define SS_CLI_WELD_CLI_H
#include "cli.h"

/* Default --weld tolerance, relative to the bounding box diagonal. */
#define SS_CLI_WELD_DEFAULT 1e-6

/* Consume argv[*i] when it is --weld, with the next argument as its tolerance when that is a
 * number: 1; 0 when it is not --weld; -1 after printing an error. */
int ss_cli_weld_option(const char *cmd, int argc, char **argv, int *i, ss_cli_mesh_options *o);
/* After validation, when o asks for it: weld m and validate it again (v), with a warning
 * saying how many vertices were merged. */
ss_result ss_cli_weld(ss_mesh *m, const ss_cli_mesh_options *o, const ss_validate_options *v, ss_warnings *w,
                      ss_error *err);
/* Warn when open boundaries run along coincident vertices (t: m's topology); -1 out of memory. */
int ss_cli_warn_split(ss_warnings *w, const ss_mesh *m, const ss_topology *t);
#endif
