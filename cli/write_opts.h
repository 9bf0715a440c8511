/* cli/write_opts.h - output options shared by the commands that write meshes (shade,
 * subdivide): --precision, --triangles and --weight-name, into an ss_write_options. */
#ifndef SS_CLI_WRITE_OPTS_H
#define SS_CLI_WRITE_OPTS_H
#include "cli.h"

typedef struct ss_cli_write {
    ss_write_options *opts;  /* where --precision and --triangles go */
    const char *weight_name; /* --weight-name (default "weight"); NULL for commands without it */
} ss_cli_write;

/* The option lines, for --help: subdivide's columns, and shade's (with --weight-name). */
extern const char ss_cli_write_help[];
extern const char ss_cli_write_shade_help[];

/* Consume argv[*i] (and its value) when it is one of the options: 1; 0 when it is not one;
 * -1 after printing an error. */
int ss_cli_write_option(ss_cli_write *w, const char *cmd, int argc, char **argv, int *i);

/* The control mesh's materials, groups, objects and mtllib on the refined faces of w
 * (w->num_faces of them; parent[f] is face f's control face, ss_refiner_face_parents).
 * Allocates the per-face arrays into *owned (free it; NULL when m has none).  0, or -1 after
 * printing "out of memory". */
int ss_cli_write_tables(const char *cmd, ss_write_mesh *w, const ss_mesh *m, const uint32_t *parent, uint32_t **owned);
/* Whether m has materials, groups, objects or an mtllib (the refined faces need parents). */
int ss_cli_has_tables(const ss_mesh *m);
#endif
