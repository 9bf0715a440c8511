/* Output buffer of the mesh writers (see out_buffer.h). */
#include "io/out_buffer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define OUT_CAP ((size_t)4 << 20) /* at least SS_OUT_MAX_ROOM */

ss_result ss_out_open(ss_out *o, FILE *f, const char *path, ss_error *err)
{
    memset(o, 0, sizeof *o);
    o->f = f;
    o->cap = OUT_CAP;
    if (!(o->buf = malloc(o->cap))) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path);
    return SS_OK;
}

void ss_out_flush(ss_out *o)
{
    if (!o->failed && o->len && fwrite(o->buf, 1, o->len, o->f) != o->len) o->failed = 1;
    o->len = 0;
}

void ss_out_bytes(ss_out *o, const void *p, size_t n)
{
    const char *s = p;
    while (n) {
        size_t k = o->cap - o->len < n ? o->cap - o->len : n;
        memcpy(o->buf + o->len, s, k);
        o->len += k, s += k, n -= k;
        if (n) ss_out_flush(o);
    }
}

int ss_out_close(ss_out *o)
{
    if (o->buf) ss_out_flush(o);
    free(o->buf);
    o->buf = NULL;
    return o->failed || ferror(o->f) ? -1 : 0;
}

size_t ss_out_u32(char *q, uint32_t v)
{
    char tmp[10];
    size_t n = 0;
    do tmp[n++] = (char)('0' + v % 10); while (v /= 10);
    for (size_t i = 0; i < n; i++) q[i] = tmp[n - 1 - i];
    return n;
}

#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 u128;

/* "%.17g" of a in [1e-4, 1e15) in exact integer arithmetic: a = m 2^e with
 * e < 0, so D = round(a 10^s) = round(m 10^s / 2^-e) (ties to even, as
 * printf rounds), s = 16 - X for the decimal exponent X of a rounded to 17
 * digits.  Then %g's fixed style: 16 - X decimals, trailing zeros dropped.
 * Returns 0 when it cannot decide (the caller uses snprintf). */
static size_t g17_fixed(char *q, double a)
{
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    uint64_t m = (bits & (((uint64_t)1 << 52) - 1)) | ((uint64_t)1 << 52);
    int sh = 1075 - (int)((bits >> 52) & 0x7ff); /* a = m / 2^sh */
    if (sh <= 0 || sh >= 120) return 0;
    static const uint64_t e16 = 10000000000000000ull, e17 = 100000000000000000ull;
    static const uint64_t pow10[20] = { 1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull,
                                        10000000ull, 100000000ull, 1000000000ull, 10000000000ull,
                                        100000000000ull, 1000000000000ull, 10000000000000ull,
                                        100000000000000ull, 1000000000000000ull, e16, e17,
                                        1000000000000000000ull, 10000000000000000000ull };
    /* floor(log10 a) is floor(e2 log10 2) or one more, e2 the binary exponent */
    int e2 = (int)((bits >> 52) & 0x7ff) - 1023;
    int x = (int)floor(e2 * 0.30102999566398120);
    uint64_t d = 0;
    for (int tries = 0;; tries++) {
        int s = 16 - x;
        if (tries == 4 || s < 0 || s > 21) return 0;
        u128 n = (u128)m * pow10[s < 19 ? s : 19];
        if (s > 19) n *= pow10[s - 19];
        u128 qt = n >> sh, r = n & ((((u128)1) << sh) - 1), half = ((u128)1) << (sh - 1);
        if (r > half || (r == half && (qt & 1))) qt++;
        if (qt >= e17) x++;
        else if (qt < e16) x--;
        else { d = (uint64_t)qt; break; }
    }
    if (x < -4 || x >= 17) return 0;
    char dig[17];
    for (int i = 16; i >= 0; i--, d /= 10) dig[i] = (char)('0' + d % 10);
    int last = 16; /* last significant digit kept after dropping trailing zeros */
    while (last > 0 && dig[last] == '0' && last > x) last--;
    size_t n = 0;
    if (x >= 0) {
        for (int i = 0; i <= x; i++) q[n++] = dig[i];
        if (last > x) {
            q[n++] = '.';
            for (int i = x + 1; i <= last; i++) q[n++] = dig[i];
        }
    } else {
        q[n++] = '0', q[n++] = '.';
        for (int i = -1; i > x; i--) q[n++] = '0';
        for (int i = 0; i <= last; i++) q[n++] = dig[i];
    }
    return n;
}
#endif

size_t ss_out_g17(char *q, double v)
{
#if defined(__SIZEOF_INT128__)
    double a = fabs(v);
    if (a >= 1e-4 && a < 1e15) {
        size_t n = g17_fixed(q + (v < 0), a);
        if (n) {
            if (v < 0) q[0] = '-';
            return n + (v < 0);
        }
    }
#endif
    char tmp[32];
    int n = snprintf(tmp, sizeof tmp, "%.17g", v);
    memcpy(q, tmp, (size_t)n);
    return (size_t)n;
}

size_t ss_out_real(char *q, double v, int digits)
{
    if (digits >= 17) return ss_out_g17(q, v);
    char tmp[32];
    int n = snprintf(tmp, sizeof tmp, "%.*g", digits, v);
    memcpy(q, tmp, (size_t)n);
    return (size_t)n;
}
