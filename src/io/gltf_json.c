/* The glTF writer's JSON text (see gltf_json.h). */
#include "io/gltf_json.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int reserve(ss_jbuf *b, size_t n)
{
    if (b->failed) return 0;
    if (b->cap - b->len > n) return 1;
    size_t cap = b->cap ? b->cap : 1024;
    while (cap - b->len <= n) {
        if (cap > SIZE_MAX / 2) {
            b->failed = 1;
            return 0;
        }
        cap *= 2;
    }
    char *s = realloc(b->s, cap);
    if (!s) {
        b->failed = 1;
        return 0;
    }
    b->s = s;
    b->cap = cap;
    return 1;
}

static void put_n(ss_jbuf *b, const char *p, size_t n)
{
    if (!reserve(b, n)) return;
    memcpy(b->s + b->len, p, n);
    b->len += n;
    b->s[b->len] = 0;
}

void ss_jbuf_put(ss_jbuf *b, const char *text) { put_n(b, text, strlen(text)); }

void ss_jbuf_printf(ss_jbuf *b, const char *fmt, ...)
{
    char tmp[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof tmp) b->failed = 1; /* the writer's own formats are short */
    else put_n(b, tmp, (size_t)n);
}

/* Length of the well-formed UTF-8 sequence at s (1..4), or 0 (RFC 3629:
 * no overlong forms, no surrogates, nothing past U+10FFFF). */
static size_t utf8_len(const unsigned char *s)
{
    unsigned c = s[0];
    size_t n;
    uint32_t cp;
    if (c < 0x80) return 1;
    if (c >= 0xc2 && c <= 0xdf) n = 2, cp = c & 0x1f;
    else if (c >= 0xe0 && c <= 0xef) n = 3, cp = c & 0x0f;
    else if (c >= 0xf0 && c <= 0xf4) n = 4, cp = c & 0x07;
    else return 0;
    for (size_t i = 1; i < n; i++) {
        if ((s[i] & 0xc0) != 0x80) return 0; /* also stops at the terminator */
        cp = cp << 6 | (s[i] & 0x3f);
    }
    if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)) || (cp >= 0xd800 && cp <= 0xdfff))
        return 0;
    return n;
}

void ss_jbuf_string(ss_jbuf *b, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    put_n(b, "\"", 1);
    while (*p) {
        unsigned c = *p;
        if (c == '"' || c == '\\') {
            char e[2] = { '\\', (char)c };
            put_n(b, e, 2);
            p++;
        } else if (c < 0x20) {
            char e[8];
            snprintf(e, sizeof e, "\\u%04x", c);
            put_n(b, e, 6);
            p++;
        } else {
            size_t n = utf8_len(p);
            if (n) put_n(b, (const char *)p, n), p += n;
            else put_n(b, "\xef\xbf\xbd", 3), p++;
        }
    }
    put_n(b, "\"", 1);
}

void ss_jbuf_free(ss_jbuf *b)
{
    free(b->s);
    b->s = NULL;
    b->len = b->cap = 0;
}
