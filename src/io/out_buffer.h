/* src/io/out_buffer.h - a large output buffer for the mesh writers: values
 * are formatted into memory and reach the FILE in big blocks, since a stdio
 * call per value costs far more than the bytes it writes. */
#ifndef SS_IO_OUT_BUFFER_H
#define SS_IO_OUT_BUFFER_H

#include "subshade/core.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Bytes one ss_out_room call may ask for: a face of SS_MAX_FACE_SIZE corners
 * as binary PLY (a count and 4-byte indices) or as OBJ ("v/vt/vn" each). */
#define SS_OUT_MAX_ROOM ((size_t)SS_MAX_FACE_SIZE * 34 + 64)

typedef struct ss_out {
    FILE  *f;      /* borrowed: the writer's file */
    char  *buf;    /* malloc'd, cap bytes */
    size_t len;    /* bytes waiting in buf */
    size_t cap;
    int    failed; /* a write to f failed: later calls do nothing */
} ss_out;

/* Allocate the buffer for f; SS_ERR_NOMEM naming path when that fails. */
ss_result ss_out_open(ss_out *o, FILE *f, const char *path, ss_error *err);
/* Hand what is waiting to the FILE. */
void ss_out_flush(ss_out *o);
/* Room for n <= SS_OUT_MAX_ROOM bytes at the returned pointer; the caller
 * writes up to n there and says how many with ss_out_commit. */
static inline char *ss_out_room(ss_out *o, size_t n)
{
    if (o->cap - o->len < n) ss_out_flush(o);
    return o->buf + o->len;
}
static inline void ss_out_commit(ss_out *o, size_t n) { o->len += n; }
/* Copy n bytes (any length). */
void ss_out_bytes(ss_out *o, const void *p, size_t n);
/* Write what is left and free the buffer; 0, or -1 if any write failed
 * (the FILE's error flag is set then). */
int ss_out_close(ss_out *o);

/* Decimal digits of v at q (no terminator); returns their count (<= 10). */
size_t ss_out_u32(char *q, uint32_t v);
/* v as printf's "%.17g" would print it, at q (no terminator, at most 24
 * bytes); returns the length. */
size_t ss_out_g17(char *q, double v);
/* v as "%.DIGITSg" (1 <= digits <= 17; 17 is ss_out_g17), at most 24 bytes. */
size_t ss_out_real(char *q, double v, int digits);
#endif
