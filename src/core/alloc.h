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
#endif
