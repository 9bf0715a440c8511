/* Line-aware text cursor shared by the text readers (see text.h). */
#include "io/text.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ss_text_init(ss_text *t, const char *buf, size_t len, const char *name)
{
    t->p = buf ? buf : "";
    t->end = t->p + (buf ? len : 0);
    t->name = name ? name : "<memory>";
    t->line = 1;
    t->continuation = 0;
    if (t->end - t->p >= 3 && !memcmp(t->p, "\xEF\xBB\xBF", 3)) t->p += 3;
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

static void newline(ss_text *t)
{
    if (t->line < UINT32_MAX) t->line++;
}

/* Backslash followed by optional blanks/CR and a newline: a continuation. */
static int at_continuation(const ss_text *t)
{
    if (!t->continuation || t->p >= t->end || *t->p != '\\') return 0;
    const char *q = t->p + 1;
    while (q < t->end && (*q == '\r' || *q == ' ' || *q == '\t')) q++;
    return q < t->end && *q == '\n';
}

int ss_text_more(ss_text *t)
{
    for (;;) {
        while (t->p < t->end && is_blank(*t->p)) t->p++;
        if (at_continuation(t)) {
            while (*t->p != '\n') t->p++;
            t->p++;
            newline(t);
            continue;
        }
        break;
    }
    return t->p < t->end && *t->p != '\n' && *t->p != '#';
}

int ss_text_eof(const ss_text *t) { return t->p >= t->end; }

void ss_text_next_line(ss_text *t)
{
    const char *nl = t->p < t->end ? memchr(t->p, '\n', (size_t)(t->end - t->p)) : NULL;
    if (!nl) { t->p = t->end; return; }
    t->p = nl + 1;
    newline(t);
}

int ss_text_more_any(ss_text *t)
{
    while (!ss_text_more(t)) {
        if (t->p >= t->end) return 0;
        ss_text_next_line(t);
    }
    return 1;
}

size_t ss_text_word(ss_text *t, const char **w)
{
    if (!ss_text_more(t)) { *w = t->p; return 0; }
    const char *s = t->p;
    while (t->p < t->end && !is_blank(*t->p) && *t->p != '\n' && *t->p != '#') t->p++;
    *w = s;
    return (size_t)(t->p - s);
}

int ss_word_is(const char *w, size_t n, const char *lit)
{
    return strlen(lit) == n && !memcmp(w, lit, n);
}

/* Clinger's fast path: a decimal significand m <= 2^53 and a power of ten
 * 10^k with |k| <= 22 are both exact doubles, so one IEEE multiplication or
 * division gives the correctly rounded result - the same double strtod
 * returns.  Anything else (long significands, big exponents, inf, nan,
 * hex) goes to strtod. */
static int fast_double(const char *w, size_t n, double *out)
{
    static const double p10[23] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
                                    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };
    size_t i = 0;
    int neg = 0, digits = 0;
    uint64_t m = 0;
    long exp10 = 0;
    if (i < n && (w[i] == '-' || w[i] == '+')) neg = w[i++] == '-';
    for (; i < n && w[i] >= '0' && w[i] <= '9'; i++, digits++) {
        if (m > (UINT64_C(1) << 53)) return -1;
        m = m * 10 + (uint64_t)(w[i] - '0');
    }
    if (i < n && w[i] == '.')
        for (i++; i < n && w[i] >= '0' && w[i] <= '9'; i++, digits++) {
            if (m > (UINT64_C(1) << 53)) return -1;
            m = m * 10 + (uint64_t)(w[i] - '0');
            exp10--;
        }
    if (!digits || m > (UINT64_C(1) << 53)) return -1;
    if (i < n && (w[i] == 'e' || w[i] == 'E')) {
        int eneg = 0;
        long e = 0;
        i++;
        if (i < n && (w[i] == '-' || w[i] == '+')) eneg = w[i++] == '-';
        if (i == n) return -1;
        for (; i < n && w[i] >= '0' && w[i] <= '9'; i++) {
            if (e > 10000) return -1;
            e = e * 10 + (w[i] - '0');
        }
        exp10 += eneg ? -e : e;
    }
    if (i != n || exp10 < -22 || exp10 > 22) return -1;
    double v = (double)m;
    v = exp10 >= 0 ? v * p10[exp10] : v / p10[-exp10];
    *out = neg ? -v : v;
    return 0;
}

/* Longest number word accepted (exported digits of a double run to about
 * 770); longer words are errors, not truncated. */
#define MAX_NUMBER_CHARS 4096

int ss_word_double(const char *w, size_t n, double *out)
{
    if (fast_double(w, n, out) == 0) return 0;
    char buf[MAX_NUMBER_CHARS + 1];
    if (n == 0 || n > MAX_NUMBER_CHARS) return -1;
    memcpy(buf, w, n);
    buf[n] = 0;
    char *e;
    double v = strtod(buf, &e);
    if (e != buf + n) return -1;
    *out = v;
    return 0;
}

int ss_word_i64(const char *w, size_t n, int64_t *out)
{
    size_t i = 0;
    int neg = 0;
    if (i < n && (w[i] == '+' || w[i] == '-')) neg = w[i++] == '-';
    if (i == n) return -1;
    uint64_t v = 0;
    for (; i < n; i++) {
        if (w[i] < '0' || w[i] > '9') return -1;
        unsigned d = (unsigned)(w[i] - '0');
        if (v > ((uint64_t)INT64_MAX - d) / 10) return -1; /* would overflow */
        v = v * 10 + d;
    }
    *out = neg ? -(int64_t)v : (int64_t)v;
    return 0;
}

int ss_text_double(ss_text *t, double *out)
{
    const char *w;
    size_t n = ss_text_word(t, &w);
    if (!n) return -1;
    return ss_word_double(w, n, out) ? -2 : 0;
}

int ss_text_i64(ss_text *t, int64_t *out)
{
    const char *w;
    size_t n = ss_text_word(t, &w);
    if (!n) return -1;
    return ss_word_i64(w, n, out) ? -2 : 0;
}

ss_result ss_text_error(const ss_text *t, ss_error *err, ss_result code, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return ss_error_set(err, code, "%s:%u: %s", t->name, (unsigned)t->line, msg);
}
