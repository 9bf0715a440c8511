/* subshade/core.h - results, error reports and hard limits shared by every layer.
 *
 * Every fallible subshade function returns an ss_result and, when the caller
 * passes a non-NULL ss_error, fills it with a message that names the place
 * (file:line, face, edge or vertex index).  ss_error is caller-allocated
 * (usually on the stack); passing NULL is always allowed.
 *
 * Threads: functions given a thread count above 1 (the threads fields of
 * the option structs, the threads arguments) split their passes over a
 * pool of worker threads shared by the whole process.  It starts on first
 * use with as many workers as asked for (threads - 1, at most 63) and keeps
 * them between calls; after each pass a worker polls for about 2 ms for the
 * next one, then sleeps until woken (no polling while a call asks for more
 * threads than there are processors).  Several application threads may call
 * at once: one of them uses the pool, the others start threads of their own
 * for that call.  After fork() the child starts a pool of its own.  Results
 * never depend on the thread count.  (ss_render has threads of its own for
 * each call.)
 */
#ifndef SUBSHADE_CORE_H
#define SUBSHADE_CORE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* subshade's version: the one definition (the Makefile reads it for the pkg-config files;
 * `subshade --version` and the writers' provenance print it). */
#define SS_VERSION_STRING "0.1.0"
/* The version of the library linked at run time (SS_VERSION_STRING when it was built). */
const char *ss_version(void);

/* The single list of result codes and their default messages (X-macro). */
#define SS_RESULT_LIST(X)                                                     \
    X(SS_OK,             "ok")                                                \
    X(SS_ERR_NOMEM,      "out of memory")                                     \
    X(SS_ERR_IO,         "cannot read or write the file")                     \
    X(SS_ERR_PARSE,      "malformed input file")                              \
    X(SS_ERR_TOPOLOGY,   "invalid mesh topology")                             \
    X(SS_ERR_LIMIT,      "a size limit would be exceeded")                    \
    X(SS_ERR_ARG,        "invalid argument")                                  \
    X(SS_ERR_SCHEME,     "the mesh does not suit the subdivision scheme")     \
    X(SS_ERR_UNSUPPORTED,"unsupported feature")

#define SS_RESULT_ENUM_ITEM(name, msg) name,
typedef enum ss_result { SS_RESULT_LIST(SS_RESULT_ENUM_ITEM) SS_RESULT_COUNT } ss_result;
#undef SS_RESULT_ENUM_ITEM

/* Static string for a result code; never NULL. */
const char *ss_result_string(ss_result r);

/* A detailed error: code plus a message naming the place. */
typedef struct ss_error {
    ss_result code;
    char message[512];
} ss_error;

/* Fill err (may be NULL) with code and a printf-style message; returns code.
 * Used by every layer so messages are formatted one way. */
ss_result ss_error_set(ss_error *err, ss_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Warnings: a caller-owned list of text lines (e.g. "vertex 12 is unused").
 * Functions that can warn take an ss_warnings* which may be NULL (warnings
 * are then dropped).  Zero-initialise before first use, free with
 * ss_warnings_free. */
typedef struct ss_warnings {
    size_t count;      /* number of stored lines */
    size_t dropped;    /* lines not stored because max was reached */
    char **lines;      /* count heap strings */
} ss_warnings;
#define SS_MAX_WARNINGS 1000 /* lines an ss_warnings keeps; later ones (and any that find no
                                memory) only count in dropped */
void ss_warn(ss_warnings *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void ss_warnings_free(ss_warnings *w);

/* Allocation of arrays (outputs for the limit or refined data, say): plain
 * malloc memory (release with free()); ss_alloc_array checks count * size
 * for overflow.  NULL when out of memory or on overflow; a zero size gives
 * a valid one-byte block. */
void *ss_alloc_array(size_t count, size_t size);
void *ss_alloc_bytes(size_t bytes);

/* Hard limits, checked before they are exceeded. */
#define SS_NONE            UINT32_MAX      /* "no index" marker in index arrays */
#define SS_MAX_INDEX       (UINT32_MAX - 1u) /* largest count of vertices, faces, edges or corners */
#define SS_MAX_FACE_SIZE   65535u          /* corners of one polygon */
#define SS_MAX_VALENCE     65535u          /* edges at one vertex */
#define SS_MAX_LEVEL       12              /* uniform refinement depth */

/* Subdivision scheme and boundary interpolation (OpenSubdiv's
 * VTX_BOUNDARY_EDGE_ONLY / VTX_BOUNDARY_EDGE_AND_CORNER). */
typedef enum ss_scheme { SS_SCHEME_CATMARK = 0, SS_SCHEME_LOOP = 1 } ss_scheme;
typedef enum ss_boundary {
    SS_BOUNDARY_CORNER = 0, /* default: boundary vertices with one face stay sharp */
    SS_BOUNDARY_EDGE   = 1  /* boundary curves smooth everywhere, corners rounded */
} ss_boundary;

const char *ss_scheme_name(ss_scheme s);     /* "catmark" / "loop" */
const char *ss_boundary_name(ss_boundary b); /* "corner" / "edge" */

#ifdef __cplusplus
}
#endif
#endif
