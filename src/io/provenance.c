/* Provenance lines of the OBJ and PLY headers (see provenance.h). */
#include "io/provenance.h"

static void line(FILE *f, const char *prefix, const char *key, const char *text)
{
    fprintf(f, "%s %s: ", prefix, key);
    for (const unsigned char *c = (const unsigned char *)text; *c; c++)
        fputc(*c < 0x20 || *c == 0x7f ? ' ' : *c, f);
    fputc('\n', f);
}

void ss_write_provenance(FILE *f, const char *prefix, const ss_write_options *o)
{
    if (!o) return;
    if (o->generator) line(f, prefix, "generator", o->generator);
    if (o->command_line) line(f, prefix, "command", o->command_line);
}
