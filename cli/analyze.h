/* cli/analyze.h - pieces shared by the `subshade analyze` sub-commands
 * (cmd_analyze.c, analyze_smooth.c). */
#ifndef SS_CLI_ANALYZE_H
#define SS_CLI_ANALYZE_H
#include <stdio.h>

/* Print the usage text to f; returns 0 for stdout, 2 otherwise. */
int ss_analyze_usage(FILE *f);
/* Parse a comma-separated list of p > 0 (at most 16) into out; on error
 * prints a message naming cmd and returns 2, else 0. */
int ss_analyze_parse_ps(const char *cmd, const char *s, double *out, int *count);
/* `subshade analyze smoothness MESH ...` (argv[0] is "smoothness"). */
int ss_analyze_smoothness(int argc, char **argv);
#endif
