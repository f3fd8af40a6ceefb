/* srtMath.h (SRT compatibility layer over srt.h): SRT_PI and the scalar helpers, computed by
 * libsrt as the original computed them. */
#ifndef SRT_COMPAT_MATH_H
#define SRT_COMPAT_MATH_H

#include <math.h>
#include "srtReal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 3.1415926536: the original's ten decimals, a const object (not a constant expression). */
extern const srtReal SRT_PI;

/* The C library's functions, in radians. */
srtReal srtCos(srtReal x);
srtReal srtSin(srtReal x);
srtReal srtTan(srtReal x);
srtReal srtSqrt(srtReal x);
/* The smaller / larger; the second argument when the comparison is false (equal, NaN). */
srtReal srtMin(srtReal a, srtReal b);
srtReal srtMax(srtReal a, srtReal b);
/* min if value <= min, max if value >= max, else value (a NaN passes through). */
srtReal srtClamp(srtReal value, srtReal min, srtReal max);
/* Conversions through SRT_PI. */
srtReal degreesToRadians(srtReal degrees);
srtReal radiansToDegrees(srtReal radians);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_MATH_H */
