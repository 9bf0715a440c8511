/* subshade - command-line front end: dispatches to the sub-commands listed
 * in cli/commands.h. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

typedef struct command {
    const char *name;
    const char *summary;
    int (*run)(int argc, char **argv);
} command;

#define SS_CMD_ENTRY(name, summary) { #name, summary, ss_cmd_##name },
static const command commands[] = { SS_COMMAND_LIST(SS_CMD_ENTRY) };
#undef SS_CMD_ENTRY

static void usage(FILE *f)
{
    fprintf(f, "usage: subshade COMMAND [options]\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n'subshade COMMAND --help' describes a command's options; 'subshade --version'\n"
               "prints the version.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) { usage(stderr); return SS_EXIT_USAGE; }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return SS_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version")) {
        printf("subshade %s\n", SS_VERSION_STRING);
        return SS_EXIT_OK;
    }
    ss_cli_save_command_line(argc, argv);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name)) {
            ss_cli_command = commands[i].name;
            return commands[i].run(argc - 1, argv + 1);
        }
    fprintf(stderr, "subshade: error: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return SS_EXIT_USAGE;
}
