/* Running the subshade command from tests (see cli_run.h). */
#include "cli_run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static void slurp(const char *path, char *buf, size_t cap)
{
    buf[0] = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return;
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = 0;
    fclose(f);
}

int cli_run(cli_result *r, const char *args)
{
    const char *build = getenv("SS_BUILD");
    if (!build || !*build) build = "build";
    char dir[] = "/tmp/ss_cli_XXXXXX";
    if (!mkdtemp(dir)) return r->status = -1;
    char cmd[8192], out[64], err[64];
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(err, sizeof err, "%s/err", dir);
    snprintf(cmd, sizeof cmd, "timeout 300 %s/subshade %s >%s 2>%s </dev/null", build, args, out, err);
    int s = system(cmd);
    r->status = (s != -1 && WIFEXITED(s)) ? WEXITSTATUS(s) : -1;
    slurp(out, r->out, sizeof r->out);
    slurp(err, r->err, sizeof r->err);
    remove(out);
    remove(err);
    remove(dir);
    return r->status;
}

const char *cli_tmpdir(void)
{
    static char dir[64];
    snprintf(dir, sizeof dir, "/tmp/ss_test_XXXXXX");
    return mkdtemp(dir);
}

const char *cli_write_file(const char *dir, const char *name, const char *text)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) return NULL;
    fputs(text, f);
    fclose(f);
    return path;
}
