/* The command line recorded in output files (see cli.h). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static int saved_argc;
static char **saved_argv;

void ss_cli_save_command_line(int argc, char **argv)
{
    saved_argc = argc;
    saved_argv = argv;
}

/* Characters a shell leaves alone outside quotes. */
static int plain(const char *s)
{
    if (!*s) return 0;
    for (; *s; s++)
        if (!strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_@%+=:,./-", *s)) return 0;
    return 1;
}

char *ss_cli_command_line(void)
{
    size_t n = sizeof "subshade";
    for (int i = 1; i < saved_argc; i++) {
        size_t len = strlen(saved_argv[i]);
        if (len > (SIZE_MAX - n) / 4 - 4) return NULL;
        n += 4 * len + 3; /* a space, quotes, and at most 4 bytes ('\'') per quote */
    }
    char *s = malloc(n), *q = s;
    if (!s) return NULL;
    memcpy(q, "subshade", 8);
    q += 8;
    for (int i = 1; i < saved_argc; i++) {
        const char *a = saved_argv[i];
        *q++ = ' ';
        if (plain(a)) {
            size_t len = strlen(a);
            memcpy(q, a, len);
            q += len;
            continue;
        }
        *q++ = '\'';
        for (; *a; a++) {
            if (*a == '\'') memcpy(q, "'\\''", 4), q += 4;
            else *q++ = *a;
        }
        *q++ = '\'';
    }
    *q = 0;
    return s;
}
