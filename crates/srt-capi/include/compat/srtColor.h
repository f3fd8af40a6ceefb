/* srtColor.h (SRT compatibility layer over srt.h): the original's colour, stored ALPHA FIRST
 * (brace initialisers are {a, r, g, b}), its constants and helpers. */
#ifndef SRT_COMPAT_COLOR_H
#define SRT_COMPAT_COLOR_H

#include <stdio.h>
#include "srtReal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  srtReal a, r, g, b;
} srtColor;

/* As {a, r, g, b}. */
extern const srtColor SRT_RED;    /* {1, 1, 0, 0} */
extern const srtColor SRT_GREEN;  /* {1, 0, 1, 0} */
extern const srtColor SRT_BLUE;   /* {1, 0, 0, 1} */
extern const srtColor SRT_WHITE;  /* {1, 1, 1, 1} */
extern const srtColor SRT_BLACK;  /* {1, 0, 0, 0} */
extern const srtColor SRT_ZERO;   /* {0, 0, 0, 0} */
extern const srtColor SRT_YELLOW; /* {1, 1, 1, 0} */
extern const srtColor SRT_PURPLE; /* {1, 1, 0, 1} */

/* Component-wise product, alpha included. */
srtColor srtColor_Mult(const srtColor *a, const srtColor *b);
/* All four components times s. */
srtColor srtColor_Mult_Scalar(const srtColor *a, srtReal s);
/* All four summed (alpha too). */
srtColor srtColor_Add(const srtColor *a, const srtColor *b);
/* Clamps each of the four to [0, 1] in place (a NaN is left). */
void srtColor_Saturate(srtColor *c);
/* Exact, on all four. */
int srtColor_Equals(const srtColor *a, const srtColor *b);
/* Writes "{ a, r, g, b }" with %f to stdout, no newline. */
void srtColor_Print(const srtColor *c);
/* 0xAARRGGBB (ARGB despite the name), each channel * 255 truncated: a = 0.5, r = 1, g = 0.25,
 * b = 0 gives 0x7FFF3F00. Channels outside [0, 1] are clamped (the original: undefined). */
unsigned int srtColor_MapRGBA(const srtColor *c);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_COLOR_H */
