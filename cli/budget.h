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

/* Vertices of level `levels` refined from m (Euler's count, edges taken as
 * corners / 2: exact for closed meshes, a little low with boundaries). */
double ss_cli_level_vertices(const ss_mesh *m, ss_scheme scheme, int levels);

/* The --max-memory help line. */
#define SS_CLI_MAX_MEMORY_HELP                                                                            \
    "  --max-memory SIZE            refuse a job estimated above SIZE bytes (K, M, G suffixes); default\n" \
    "                               half the physical memory, or less under ulimit -v/-d or a cgroup limit\n"
#endif
