/* srtReal.h (SRT compatibility layer over srt.h): the scalar type and its limits. srtReal is
 * srt.h's: double, or float with -DSRT_SINGLE (the original fixed it at double). */
#ifndef SRT_COMPAT_REAL_H
#define SRT_COMPAT_REAL_H

#include <float.h>
#include "srtCompat.h"

#define FLOAT_PRECISION 0
#define DOUBLE_PRECISION 1

#ifdef SRT_SINGLE
#define REAL_PRECISION FLOAT_PRECISION
#define SRT_REAL_MAX FLT_MAX
#define SRT_REAL_MIN FLT_MIN
#define SRT_REAL_EPSILON FLT_EPSILON
#else
#define REAL_PRECISION DOUBLE_PRECISION
#define SRT_REAL_MAX DBL_MAX
#define SRT_REAL_MIN DBL_MIN
#define SRT_REAL_EPSILON DBL_EPSILON
#endif

#endif /* SRT_COMPAT_REAL_H */
