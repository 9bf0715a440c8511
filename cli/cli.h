/* cli/cli.h - helpers shared by the subshade sub-commands. */
#ifndef SS_CLI_H
#define SS_CLI_H
#include "subshade.h"
#include "commands.h"

#include <stdio.h>

#define SS_CMD_DECLARE(name, summary) int ss_cmd_##name(int argc, char **argv);
SS_COMMAND_LIST(SS_CMD_DECLARE)
#undef SS_CMD_DECLARE

/* Exit statuses: 0 done, 2 refused (bad input, usage, a limit, out of
 * memory, an output that cannot be written); a message was printed. */
enum { SS_EXIT_OK = 0, SS_EXIT_USAGE = 2 };

/* Print "subshade CMD: error: message" to stderr; returns SS_EXIT_USAGE. */
int ss_cli_fail(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Print an ss_error (or the result's default string when err->message is
 * empty); returns SS_EXIT_USAGE (every refusal, out of memory included). */
int ss_cli_report(const char *cmd, ss_result r, const ss_error *err);

/* Strict number parsing: the whole string must be a number in [lo, hi].
 * Return 0 on success, -1 otherwise (nothing printed). */
int ss_cli_parse_int(const char *s, long lo, long hi, long *out);
int ss_cli_parse_double(const char *s, double lo, double hi, double *out);

/* Fetch the value of option argv[*i] (advancing *i); prints an error and
 * returns NULL when it is missing. */
const char *ss_cli_value(const char *cmd, int argc, char **argv, int *i);

/* The running command's name for messages ("render", "analyze smoothness");
 * set by main and by commands with sub-commands. */
extern const char *ss_cli_command;

/* Print "subshade CMD: warning: message" to stderr (CMD: ss_cli_command). */
void ss_cli_warn(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/* Print warnings to stderr as "subshade CMD: warning: ..." lines. */
void ss_cli_print_warnings(const ss_warnings *w);

/* Read, validate and (optionally) repair or triangulate the mesh at path
 * into *mesh (zero-initialised by the caller), printing warnings.  Returns
 * SS_EXIT_OK, or the exit status after printing the error. */
typedef struct ss_cli_mesh_options {
    int fix_orientation; /* --fix-orientation: flip faces so orientation agrees */
    int triangulate;     /* --triangulate: fan-split polygons into triangles */
    int ignore_sharpness; /* --ignore-sharpness: drop every sharpness tag */
    int weld;             /* --weld [TOL] given: merge vertices within */
    double weld_tolerance; /* TOL times the bounding box diagonal (ss_mesh_weld) */
    int sharpen;          /* --sharpen-angle given: */
    double sharpen_degrees; /* edges with a larger dihedral angle become infinitely sharp */
    uint64_t max_memory; /* --max-memory in bytes, 0: the default budget (cli/budget.h); the file
                            read is held to it */
} ss_cli_mesh_options;
int ss_cli_load_mesh(const char *cmd, const char *path, const ss_cli_mesh_options *o, ss_mesh *mesh);

/* s (from a file or the command line) as a JSON string: quotes, backslashes
 * and control characters escaped, bytes that are not UTF-8 as U+FFFD. */
void ss_cli_json_string(FILE *f, const char *s);
/* s as terminal text: control characters (ESC included), C1 controls and
 * bytes that are not UTF-8 printed as \xNN, the rest as is. */
void ss_cli_text_string(FILE *f, const char *s);

/* Refuse, before any work, an output path that cannot be written: its name
 * must end in one of exts (NULL-terminated, e.g. ".obj", ".ply"; any case)
 * with something before the extension, and ss_output_check must accept it
 * (not a directory, its directory writable).  SS_EXIT_OK, or SS_EXIT_USAGE
 * after printing why. */
int ss_cli_check_output(const char *cmd, const char *path, const char *const *exts);

/* The boundary mode: b where --boundary was given, else the file's "t
 * interpolateboundary" (OpenSubdiv's meaning), else corner; a request for
 * none, which subshade does not support, is warned about and taken as corner. */
ss_boundary ss_cli_boundary(const ss_mesh *m, int given, ss_boundary b);

/* The sharpness options of commands that refine: consumes argv[*i] (and its
 * value) when it is --sharpen-angle DEG or --ignore-sharpness and returns
 * 1, 0 when it is neither, -1 after printing an error. */
int ss_cli_sharpness_option(const char *cmd, int argc, char **argv, int *i, ss_cli_mesh_options *o);

/* Provenance: main saves its argv; ss_cli_command_line gives it back as one shell-quoted
 * line "subshade ARGS..." (heap, the caller frees; NULL when out of memory) for
 * ss_write_options.command_line.  SS_CLI_GENERATOR is for ss_write_options.generator. */
#define SS_CLI_GENERATOR "subshade " SS_VERSION_STRING
void ss_cli_save_command_line(int argc, char **argv);
char *ss_cli_command_line(void);

/* Physical memory in bytes (0 if unknown). */
unsigned long long ss_cli_physical_memory(void);
#endif
