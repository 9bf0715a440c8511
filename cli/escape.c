/* Printing text that came from input files or the command line: JSON
 * strings that are valid UTF-8 JSON whatever the bytes, and terminal text
 * without raw control or escape sequences (see cli.h). */
#include "cli.h"

#include <stdio.h>

/* Length of the valid UTF-8 sequence at s (1..4), 0 when invalid; *cp gets
 * the code point. */
static int utf8_seq(const unsigned char *s, uint32_t *cp)
{
    if (s[0] < 0x80) return *cp = s[0], 1;
    int n = s[0] >= 0xF0 && s[0] <= 0xF4 ? 4 : s[0] >= 0xE0 ? 3 : s[0] >= 0xC2 && s[0] < 0xE0 ? 2 : 0;
    if (!n || s[0] > 0xF4) return 0;
    uint32_t c = s[0] & (0x7F >> n);
    for (int i = 1; i < n; i++) {
        if ((s[i] & 0xC0) != 0x80) return 0;
        c = c << 6 | (s[i] & 0x3F);
    }
    /* overlong forms, surrogates and beyond U+10FFFF are not UTF-8 */
    if ((n == 3 && c < 0x800) || (n == 4 && (c < 0x10000 || c > 0x10FFFF)) || (c >= 0xD800 && c <= 0xDFFF)) return 0;
    *cp = c;
    return n;
}

void ss_cli_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        uint32_t c;
        int n = utf8_seq(p, &c);
        if (!n) { /* not UTF-8: the replacement character, as a JSON reader would show it */
            fputs("\\ufffd", f);
            p++;
        } else if (c == '"' || c == '\\') {
            fprintf(f, "\\%c", (int)c);
            p++;
        } else if (c < 0x20 || c == 0x7F || (c >= 0x80 && c < 0xA0)) {
            fprintf(f, "\\u%04x", (unsigned)c);
            p += n;
        } else {
            fwrite(p, 1, (size_t)n, f);
            p += n;
        }
    }
    fputc('"', f);
}

void ss_cli_text_string(FILE *f, const char *s)
{
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        uint32_t c;
        int n = utf8_seq(p, &c);
        if (!n || c < 0x20 || c == 0x7F || (c >= 0x80 && c < 0xA0)) {
            /* an escape, control or stray byte is shown, never sent to the terminal */
            for (int i = 0; i < (n ? n : 1); i++) fprintf(f, "\\x%02x", p[i]);
            p += n ? n : 1;
        } else {
            fwrite(p, 1, (size_t)n, f);
            p += n;
        }
    }
}
