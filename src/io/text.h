/* src/io/text.h - a line-aware cursor over a memory buffer, shared by the
 * text readers (OBJ, OFF, ascii PLY).  Never reads past `end`; the buffer
 * need not be NUL-terminated.  '#' starts a comment that runs to the end of
 * the line; '\r' is a blank so CRLF files read as LF files. */
#ifndef SS_IO_TEXT_H
#define SS_IO_TEXT_H

#include "subshade/core.h"

#include <stddef.h>
#include <stdint.h>

/* Coordinates beyond this are "absurd" (same bound as ss_mesh_validate). */
#define SS_IO_MAX_COORD 1e15

typedef struct ss_text {
    const char *p;          /* cursor */
    const char *end;        /* one past the last byte */
    const char *name;       /* for messages; never NULL */
    uint32_t    line;       /* 1-based line of the cursor (saturates) */
    int         continuation; /* 1: backslash-newline is a blank (OBJ) */
} ss_text;

/* Start at buf; skips a UTF-8 byte-order mark. name may be NULL. */
void ss_text_init(ss_text *t, const char *buf, size_t len, const char *name);
/* Skip blanks on the current line; 1 if a word follows on it, 0 at the end
 * of the line (newline, comment or end of buffer). */
int ss_text_more(ss_text *t);
/* Like ss_text_more but crossing newlines and comments; 0 only at the end. */
int ss_text_more_any(ss_text *t);
/* 1 when the cursor is at the end of the buffer. */
int ss_text_eof(const ss_text *t);
/* Move past the end of the current line. */
void ss_text_next_line(ss_text *t);
/* Read the next word of the line (after ss_text_more); returns its length
 * (0 when the line has no more words) and points *w at it. */
size_t ss_text_word(ss_text *t, const char **w);
/* Word equals the NUL-terminated literal. */
int ss_word_is(const char *w, size_t n, const char *lit);

/* Parse a whole word; return 0 on success, -1 when it is not a number
 * (or out of range).  Doubles may come back non-finite: callers check. */
int ss_word_double(const char *w, size_t n, double *out);
int ss_word_i64(const char *w, size_t n, int64_t *out);

/* Next word of the line as a number: 0 ok, -1 no word, -2 not a number. */
int ss_text_double(ss_text *t, double *out);
int ss_text_i64(ss_text *t, int64_t *out);

/* Set err to code with "NAME:LINE: message"; returns code. */
ss_result ss_text_error(const ss_text *t, ss_error *err, ss_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
#endif
