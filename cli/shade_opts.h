/* cli/shade_opts.h - the shading options shared by `subshade shade`,
 * `render` and `analyze`: parsed from argv into an ss_shade_options.
 *
 * Use:
 *     ss_shade_cli sc;
 *     ss_shade_cli_init(&sc);
 *     for (i = 1; i < argc; i++) {
 *         int k = ss_shade_cli_parse(&sc, cmd, argc, argv, &i);
 *         if (k < 0) return SS_EXIT_USAGE;   (message printed)
 *         if (k > 0) continue;               (a shading option, consumed)
 *         ... the command's own options ...
 *     }
 *     ss_cli_load_mesh(cmd, path, &sc.mesh, &mesh), then
 *     if ((st = ss_shade_cli_finish(&sc, cmd, &mesh)) != SS_EXIT_OK) ...;
 *     ss_shade(&mesh, &sc.opts, &result, &warnings, &err);
 *     ... ss_shade_cli_normals(&sc, &result) is the field --normals chose ...
 *     ss_shade_cli_free(&sc);
 *
 * Options (defaults are the paper's recommendation):
 *   --scheme auto|catmark|loop   default auto: Loop for all-triangle meshes, else Catmull-Clark
 *   --levels L                   0..12, default 3
 *   --boundary edge|corner       default corner, or the file's 't interpolateboundary'
 *   --normals nL|nS|A1|A2|A3|A4  the normal field to use, default A4
 *   --p P                        blend exponent, P > 0 and finite, default 1
 *   --p-file F                   per-control-vertex p: lines "vertex_index p" (0-based index,
 *                                p > 0), '#' starts a comment, blank lines allowed; vertices not
 *                                listed get --p.  Errors name F:LINE.
 *   --normals-level K            K_n in 0..L, default 0
 *   --weights-level K|auto       K_w in 0..L or auto, default 0
 *   --average linear|spherical   default linear
 *   --uv-linear MODE             opts.uv_linear (ss_fvar_linear_parse names), default all
 *   --threads N                  1..64, default 1
 *   --fix-orientation, --triangulate   how the mesh is loaded (ss_cli_mesh_options)
 *   --max-memory SIZE            the job's memory budget (cli/budget.h), also for reading
 */
#ifndef SS_CLI_SHADE_OPTS_H
#define SS_CLI_SHADE_OPTS_H
#include "budget.h"
#include "cli.h"

/* The range of p for --p and the p-file: the smallest positive normal
 * double up to a large bound (0, negatives, nan and inf are refused). */
#define SS_CLI_P_MIN 2.2250738585072014e-308
#define SS_CLI_P_MAX 1e300

/* --normals choices besides the approaches SS_APPROACH_A1..A4. */
enum { SS_SHADE_CLI_NL = -2, SS_SHADE_CLI_NS = -1 };

typedef struct ss_shade_cli {
    ss_shade_options opts;  /* what ss_shade gets; complete after ss_shade_cli_finish */
    int scheme_auto;        /* 1 (default) until --scheme catmark|loop */
    long levels;            /* --levels, default 3 */
    int normals;            /* --normals: SS_SHADE_CLI_NL, SS_SHADE_CLI_NS or an ss_approach;
                               default SS_APPROACH_A4 */
    int weights_level_set;  /* 1 when --weights-level was given */
    int boundary_set;       /* 1 when --boundary was given (else the file's request) */
    const char *p_file;     /* --p-file, or NULL */
    double *p_vertex;       /* loaded by ss_shade_cli_finish; owned, freed by ss_shade_cli_free */
    ss_cli_mesh_options mesh; /* --fix-orientation, --triangulate: pass to ss_cli_load_mesh */
} ss_shade_cli;

/* The option lines above, for a command's --help text. */
extern const char ss_shade_cli_help[];

void ss_shade_cli_init(ss_shade_cli *c);

/* If argv[*i] is a shading option, consume it and its value (advancing *i)
 * and return 1; return 0 if it is not one; -1 on a bad value (a message
 * naming cmd was printed). */
int ss_shade_cli_parse(ss_shade_cli *c, const char *cmd, int argc, char **argv, int *i);

/* After the mesh is read and validated: resolve --scheme auto, check
 * --normals-level / --weights-level against --levels, load the p-file, and
 * set opts.fields to the --normals field (add more with
 * c->opts.fields |= ...).  Returns SS_EXIT_OK or SS_EXIT_USAGE
 * (message printed). */
int ss_shade_cli_finish(ss_shade_cli *c, const char *cmd, const ss_mesh *m);

void ss_shade_cli_free(ss_shade_cli *c);

/* Refuse (message, SS_EXIT_USAGE) a job whose estimate (cli/budget.h; the
 * caller fills e's job, results and pictures, the scheme and levels come
 * from c) exceeds the budget (--max-memory or the default); else
 * SS_EXIT_OK.  After ss_shade_cli_finish. */
int ss_shade_cli_check_memory(const ss_shade_cli *c, const char *cmd, const ss_mesh *m, ss_cli_estimate *e);

/* "nL", "nS", "A1".."A4" for a --normals value. */
const char *ss_shade_cli_normals_name(int normals);

/* The --normals field of r (3 doubles per vertex; NULL if not computed). */
const double *ss_shade_cli_normals(const ss_shade_cli *c, const ss_shade_result *r);
/* Its blend factor b^p per vertex: the approach's weight for A1..A4; NULL
 * for nL (b^p = 0 throughout) and nS (1 throughout). */
const double *ss_shade_cli_weight(const ss_shade_cli *c, const ss_shade_result *r);

/* Read a p-file for a mesh of nv vertices into p (nv doubles, filled with
 * the global p first).  Returns 0, or -1 after printing "cmd: FILE:LINE: ...". */
int ss_shade_cli_read_p_file(const char *cmd, const char *path, uint32_t nv, double global_p, double *p);

/* A progress callback for ss_shade_options.progress: on a terminal
 * (isatty(stderr)) and once a run has taken over a second, draws
 * "subshade CMD: STAGE NN%" on one line; user is the command name. */
void ss_shade_cli_progress(void *user, const char *stage, double fraction);
/* End the progress line if one was drawn. */
void ss_shade_cli_progress_end(void);

/* After ss_shade: for each approach in r, the share of level-L vertices with
 * b > 0 (and b^p = 1, where n_B is n_S), the largest angle between n_L and
 * n_S when both are in r, and, when an approach's support covers nearly the
 * whole surface or n_L and n_S are far apart, which of --weights-level and
 * --normals-level would help: indented lines on f. */
void ss_shade_cli_report(const ss_shade_result *r, FILE *f);
#endif
