/* srtVector.h (SRT compatibility layer over srt.h): the original's float srtVector3 (defined
 * in srtCompat.h, which explains the choice), its constants and helpers. */
#ifndef SRT_COMPAT_VECTOR_H
#define SRT_COMPAT_VECTOR_H

#include <stdio.h>
#include "srtReal.h"
#include "srtMath.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const srtVector3 SRT_VECTOR3_ZERO;   /* {0, 0, 0} */
extern const srtVector3 SRT_VECTOR3_UNIT_X; /* {1, 0, 0} */
extern const srtVector3 SRT_VECTOR3_UNIT_Y; /* {0, 1, 0} */
extern const srtVector3 SRT_VECTOR3_UNIT_Z; /* {0, 0, 1} */

/* a + b, a - b, v * s (in float). */
srtVector3 srtVec3_Add(const srtVector3 *a, const srtVector3 *b);
srtVector3 srtVec3_Sub(const srtVector3 *a, const srtVector3 *b);
srtVector3 srtVec3_Mult(const srtVector3 *v, float s);
/* The dot product, in float. */
float srtVec3_Dot(const srtVector3 *u, const srtVector3 *v);
/* 1 if all three components are exactly equal. */
int srtVec3_Equals(const srtVector3 *u, const srtVector3 *v);
/* In place; a squared length <= SRT_REAL_EPSILON leaves the vector as it is. */
void srtVec3_Normalize(srtVector3 *v);
/* v mirrored about the plane with unit normal n: v - 2(v.n)n. */
srtVector3 srtVec3_Reflect(const srtVector3 *v, const srtVector3 *n);
/* Right-handed: X x Y = Z. */
srtVector3 srtVec3_Cross(const srtVector3 *u, const srtVector3 *v);
/* Writes "{ x, y, z }" with %f to stdout, no newline. */
void srtVec3_Print(const srtVector3 *v);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_VECTOR_H */
