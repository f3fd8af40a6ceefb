/* srtAssert.h (SRT compatibility layer over srt.h): the original's assertion hook and macros.
 * Assertions never abort by themselves: a failed one calls g_srtOnAssertFailure when it is
 * set. SRT's own calls report misuse through srtGetError (srt.h), not through this hook; the
 * only library calls that also call it are srtRecursiveDepth and srtMatrixMode. */
#ifndef SRT_COMPAT_ASSERT_H
#define SRT_COMPAT_ASSERT_H

#include <stdlib.h>
#include "srtReal.h"

#define SRT_ASSERTIONS_ENABLED

#ifdef __cplusplus
extern "C" {
#endif

/* The handler: the condition's text, __FILE__, __LINE__, the message (NULL from SRT_ASSERT)
 * and, from SRT_ASSERT_MSG, one more argument: the text of its extra arguments. */
typedef void (*srtAssertionFailureFunc)(const char *condition, const char *file, int line, const char *msg, ...);

/* One object in libsrt, NULL at first: while it is NULL, failed assertions are silent. */
extern srtAssertionFailureFunc g_srtOnAssertFailure;

#ifdef __cplusplus
}
#endif

/* Names expr inside sizeof only: expr is never evaluated. */
#define SRT_UNUSED(expr) do { (void)sizeof(expr); } while (0)

#define SRT_ASSERT(expr) \
  do { \
    if (!(expr) && g_srtOnAssertFailure != NULL) \
      g_srtOnAssertFailure(#expr, __FILE__, __LINE__, NULL); \
  } while (0)

#if (defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L) || \
    (defined(__cplusplus) && __cplusplus >= 201103L)
/* Passes msg and the text of the extra arguments as one string ("" when there are none;
 * calling it with no extra argument needs C23, C++20 or GNU C, as in the original). */
#define SRT_ASSERT_MSG(expr, msg, ...) \
  do { \
    if (!(expr) && g_srtOnAssertFailure != NULL) \
      g_srtOnAssertFailure(#expr, __FILE__, __LINE__, msg, #__VA_ARGS__); \
  } while (0)
#else
/* C89 and C++98 have no variadic macros: the message only. */
#define SRT_ASSERT_MSG(expr, msg) \
  do { \
    if (!(expr) && g_srtOnAssertFailure != NULL) \
      g_srtOnAssertFailure(#expr, __FILE__, __LINE__, msg, ""); \
  } while (0)
#endif

#endif /* SRT_COMPAT_ASSERT_H */
