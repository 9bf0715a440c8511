/* Output buffer of the mesh writers (see out_buffer.h). */
#include "io/out_buffer.h"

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
