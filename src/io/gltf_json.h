/* src/io/gltf_json.h - a growing text buffer for the glTF writer's JSON, with
 * JSON string escaping.  An allocation failure sets failed and makes every
 * later call do nothing; the caller checks failed once at the end. */
#ifndef SS_IO_GLTF_JSON_H
#define SS_IO_GLTF_JSON_H

#include <stddef.h>

typedef struct ss_jbuf {
    char  *s;   /* heap, len bytes (NUL-terminated when not failed) */
    size_t len;
    size_t cap;
    int    failed;
} ss_jbuf;

void ss_jbuf_put(ss_jbuf *b, const char *text);
void ss_jbuf_printf(ss_jbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* s as a JSON string: quotes, backslashes and control characters escaped,
 * bytes that are not well-formed UTF-8 as U+FFFD (glTF's JSON is UTF-8). */
void ss_jbuf_string(ss_jbuf *b, const char *s);
void ss_jbuf_free(ss_jbuf *b);
#endif
