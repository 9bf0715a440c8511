/* tests/support/cli_run.h - run build/subshade from a test and capture its
 * exit status and output.  The build directory comes from the SS_BUILD
 * environment variable (set by tests/run_tests.sh), default "build". */
#ifndef SS_TEST_CLI_RUN_H
#define SS_TEST_CLI_RUN_H

typedef struct cli_result {
    int  status;        /* exit status, or -1 if it could not run or was killed */
    char out[8192];     /* start of stdout */
    char err[8192];     /* start of stderr */
} cli_result;

/* Run `subshade ARGS` (args is a shell-quoted string). */
int cli_run(cli_result *r, const char *args);

/* A fresh temporary directory (static buffer, valid until the next call). */
const char *cli_tmpdir(void);

/* Write text to dir/name; returns the full path (static buffer). */
const char *cli_write_file(const char *dir, const char *name, const char *text);
#endif
