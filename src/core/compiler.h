/* src/core/compiler.h - the two compiler hints the hot loops use, with
 * plain C11 fallbacks for other compilers. */
#ifndef SS_CORE_COMPILER_H
#define SS_CORE_COMPILER_H

#if defined(__GNUC__)
/* for helpers whose callers pass constants (a width) that must fold */
#define SS_ALWAYS_INLINE inline __attribute__((always_inline))
/* start loading the cache line at p; no effect on results */
#define SS_PREFETCH(p) __builtin_prefetch(p)
#else
#define SS_ALWAYS_INLINE inline
#define SS_PREFETCH(p) ((void)(p))
#endif

#endif
