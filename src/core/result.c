/* Result strings, error formatting and warning lists (see subshade/core.h). */
#include "subshade/core.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SS_RESULT_STRING_ITEM(name, msg) msg,
static const char *const result_strings[] = { SS_RESULT_LIST(SS_RESULT_STRING_ITEM) };
#undef SS_RESULT_STRING_ITEM

const char *ss_version(void) { return SS_VERSION_STRING; }

const char *ss_result_string(ss_result r)
{
    if ((unsigned)r >= (unsigned)SS_RESULT_COUNT) return "unknown result";
    return result_strings[r];
}

ss_result ss_error_set(ss_error *err, ss_result code, const char *fmt, ...)
{
    if (err) {
        err->code = code;
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

/* At most SS_MAX_WARNINGS lines are kept (core.h); the rest are counted. */
void ss_warn(ss_warnings *w, const char *fmt, ...)
{
    if (!w) return;
    if (w->count >= SS_MAX_WARNINGS) { w->dropped++; return; }
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    char **lines = realloc(w->lines, (w->count + 1) * sizeof *lines);
    if (!lines) { w->dropped++; return; }
    w->lines = lines;
    size_t n = strlen(buf) + 1;
    char *copy = malloc(n);
    if (!copy) { w->dropped++; return; }
    memcpy(copy, buf, n);
    w->lines[w->count++] = copy;
}

void ss_warnings_free(ss_warnings *w)
{
    if (!w) return;
    for (size_t i = 0; i < w->count; i++) free(w->lines[i]);
    free(w->lines);
    w->lines = NULL;
    w->count = w->dropped = 0;
}

const char *ss_scheme_name(ss_scheme s) { return s == SS_SCHEME_LOOP ? "loop" : "catmark"; }
const char *ss_boundary_name(ss_boundary b) { return b == SS_BOUNDARY_EDGE ? "edge" : "corner"; }
