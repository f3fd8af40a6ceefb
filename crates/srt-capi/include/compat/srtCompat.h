/*
 * srtCompat.h: the base of SRT's compatibility headers, which let a program written for the
 * original C SRT (2011) compile unchanged: `cc prog.c $(pkg-config --cflags --libs srt-compat)`.
 * Every header here includes this one; it includes srt.h and adapts the few names that srt.h
 * declares differently. New programs use srt.h alone. See docs/PORTING.md for what renders
 * differently, and ORIGINAL_API.md for the original's names.
 *
 * Decisions, in ORIGINAL_API.md's terms (section 3, the incompatible names):
 *
 * srtVector3 is the original's: `typedef struct { float x, y, z; } srtVector3;`, 12 bytes,
 *   every stored point rounded to float, so `float *` aliasing of its components, casts from
 *   `float[][3]`, `sizeof`-based I/O and binary files behave as before. srt.h's vector (three
 *   srtReal) is still there under the name srtNativeVector3. The three srt.h calls that take
 *   vectors (srtCreateSphere, srtCreatePolygon, srtCreateBox) are mapped by macros below onto
 *   srtCompat_ entry points that take the float vector, so they are called exactly as in the
 *   original; programs written for srt.h, which do not include these headers, are unaffected.
 *
 * SRT_MODELVIEW and SRT_PROJECTION are the original's modifiable `int` variables, 0 and 1
 *   (declared by srtScene.h; their address can be taken and `extern int SRT_MODELVIEW;`
 *   compiles, but as in the original they cannot be `case` labels). srt.h's macros (5888 and
 *   5889) are undefined here. srtMatrixMode is mapped onto srtCompat_MatrixMode, which accepts
 *   0 and 1 (so literal 0 and 1 work as they did) as well as srt.h's 5888 and 5889.
 *
 * Everything is declared, nothing defined, in these headers (unlike the original's), so a
 * program may include them from several .c files. srtReal is srt.h's: double, or float when
 * compiled with -DSRT_SINGLE against a single-precision libsrt.
 */
#ifndef SRT_COMPAT_H
#define SRT_COMPAT_H

#ifdef SRT_H
#error "srt.h was included before the SRT compatibility headers: a file that uses the original's headers must not include srt.h first"
#endif

#define srtVector3 srtNativeVector3
#include "../srt.h"
#undef srtVector3

/* The original's vector: three floats (see the decision above). */
typedef struct {
  float x, y, z;
} srtVector3;

#undef SRT_MODELVIEW
#undef SRT_PROJECTION

#ifdef __cplusplus
extern "C" {
#endif

/* srtCreateSphere with the float vector (srt.h's takes srtNativeVector3). */
void srtCompat_CreateSphere(const srtVector3 *center, srtReal radius);
/* srtCreatePolygon with float vectors. */
void srtCompat_CreatePolygon(const srtVector3 *vertices, int count);
/* srtCreateBox with float vectors; `orientation` is an srtMatrix44 (or NULL). */
void srtCompat_CreateBox(const srtVector3 *center, const srtVector3 *half_size, const srtReal *orientation);
/* srtMatrixMode accepting the original's 0 and 1; another value calls g_srtOnAssertFailure
 * and is SRT_INVALID_ENUM. */
void srtCompat_MatrixMode(int mode);
/* srtCreateWindow, srtClear, srtDrawScene and srtPaintBuffer, keeping the colour buffer of
 * srtGetPixel / srtPutPixel (srtBuffer.h) in step with the framebuffer. */
void srtCompat_CreateWindow(int width, int height, const char *title);
void srtCompat_Clear(void);
void srtCompat_DrawScene(void);
void srtCompat_PaintBuffer(void);

#ifdef __cplusplus
}
#endif

#define srtCreateSphere srtCompat_CreateSphere
#define srtCreatePolygon srtCompat_CreatePolygon
#define srtCreateBox srtCompat_CreateBox
#define srtMatrixMode srtCompat_MatrixMode
#define srtCreateWindow srtCompat_CreateWindow
#define srtClear srtCompat_Clear
#define srtDrawScene srtCompat_DrawScene
#define srtPaintBuffer srtCompat_PaintBuffer

#endif /* SRT_COMPAT_H */
