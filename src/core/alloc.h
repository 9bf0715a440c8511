/* src/core/alloc.h - allocation of large arrays.  First touch of fresh
 * memory costs more than the arithmetic done on it for most of the library's
 * passes, so arrays of 2 MiB and more are aligned to 2 MiB and marked for
 * transparent huge pages (512 times fewer page faults where the kernel
 * allows it).  The result is released with free(). */
#ifndef SS_ALLOC_H
#define SS_ALLOC_H
#include <stddef.h>

/* Declared in subshade/core.h (public: callers allocate outputs with them). */
#include "subshade/core.h"

/* For a large array that will be written only in scattered places (the
 * shading bundle on the weights' support): small pages from here on, so
 * that the parts never written are never faulted in.  Pages already touched
 * stay as they are; advice only, nothing changes where it is refused. */
void ss_alloc_prefer_small_pages(void *p, size_t bytes);
#endif
