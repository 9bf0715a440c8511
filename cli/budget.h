/* cli/budget.h - the memory budget of a command: --max-memory SIZE, or by
 * default what the process may use (half the physical memory, lowered to
 * what RLIMIT_AS, RLIMIT_DATA and the cgroup's memory limit leave). */
#ifndef SS_CLI_BUDGET_H
#define SS_CLI_BUDGET_H
#include "subshade.h"

#include <stdint.h>

/* "123", "1.5G", "64MiB", "512k" -> bytes (K, M, G, T are powers of 1024;
 * an optional B or iB).  Plain decimal digits only (no exponent, no hex).
 * 0 on success, -1 when malformed, zero or beyond 16 EiB. */
int ss_cli_parse_size(const char *s, uint64_t *out);

/* The default budget in bytes, UINT64_MAX when nothing is known. */
uint64_t ss_cli_default_budget(void);

/* The budget: *explicit_budget if nonzero, else the default. */
uint64_t ss_cli_budget(uint64_t explicit_budget);

/* "512 bytes", "3.4 KiB", "12.0 MiB", "2.50 GiB" into buf (at least 32 bytes). */
const char *ss_cli_format_bytes(uint64_t n, char *buf);

/* Refuse (SS_EXIT_USAGE after a message) when need > budget: "JOB would need
 * about N, above the memory budget of B (where B comes from); hint".
 * Else SS_EXIT_OK. */
int ss_cli_check_budget(const char *cmd, const char *job, uint64_t need, uint64_t explicit_budget,
                        const char *hint);

/* What a job holds at its peak, from the counts of every level (BENCHMARKS.md
 * compares it with the measured peak).  Kinds: */
typedef enum ss_cli_job {
    SS_JOB_SUBDIVIDE,     /* the refined mesh */
    SS_JOB_LIMIT,         /* the refined mesh moved to the limit, with normals */
    SS_JOB_SHADE,         /* one normal field (shade, render, compare) */
    SS_JOB_SHADE_ALL      /* every field (shade --all-fields) */
} ss_cli_job;
typedef struct ss_cli_estimate {
    ss_cli_job job;
    ss_scheme scheme;
    int levels;
    uint64_t file_bytes;      /* size of the mesh file (0 if unknown) */
    int approaches;           /* SS_JOB_SHADE: blends shaded, 0 or 1 for one, up to 4 */
    int extra_results;        /* shading results held besides the first (compare --sweep) */
    int result_doubles;       /* doubles per vertex each of them holds */
    uint64_t image_pixels;    /* pixels rendered (0: no picture) */
    int samples;              /* samples per pixel */
    uint64_t kept_pixels;     /* pixels of images kept while more are drawn (sheet cells, the sheet) */
    int writes_mesh;          /* SS_JOB_SHADE_ALL: the result is written as a mesh file (as
                                 SS_JOB_LIMIT's always is) */
} ss_cli_estimate;
/* The size of the file at path, 0 when unknown. */
uint64_t ss_cli_file_bytes(const char *path);
/* Bytes; UINT64_MAX when beyond 16 EiB. */
uint64_t ss_cli_estimate_bytes(const ss_mesh *m, const ss_cli_estimate *e);

/* The --max-memory help line. */
#define SS_CLI_MAX_MEMORY_HELP                                                                            \
    "  --max-memory SIZE            refuse a job estimated above SIZE bytes (K, M, G suffixes); default\n" \
    "                               half the physical memory, or less under ulimit -v/-d or a cgroup limit\n"
#endif
