/* srtBuffer.h (SRT compatibility layer over srt.h): the window, the lens, the clear colour and
 * the colour buffer. srtCreateWindow, srtPerspective (fovy in degrees, aspect, and a NEAR
 * CLIPPING distance: see docs/PORTING.md), srtClearColor3/4 (not clamped), srtClear,
 * srtPaintBuffer (which renders an ended, undrawn scene first) and srtFlip are srt.h's.
 * "SDL/SDL.h" is the shim next to this file (the quoted include finds it first), so the
 * program's SDL 1.2 event loop runs over SRT's window. */
#ifndef SRT_COMPAT_BUFFER_H
#define SRT_COMPAT_BUFFER_H

#include "SDL/SDL.h"
#include "srtColor.h"
#include "srtMath.h"
#include "srtAssert.h"

#define SRT_DEFAULT_FOV 45.0
#define SRT_DEFAULT_IMAGE_PLANE_DISTANCE 1.0

#ifdef __cplusplus
extern "C" {
#endif

/* srtClearColor4(c->r, c->g, c->b, c->a) (not clamped; the original clamped to [0, 1]). */
void srtClearColor(const srtColor *color);
/* Stores a colour at (x, y), y counted from the BOTTOM row, in the colour buffer; it reaches
 * the window (and srtSaveImage) at the next srtPaintBuffer. Outside the image:
 * SRT_INVALID_VALUE, nothing written (the original had no check). */
void srtPutPixel(int x, int y, srtColor *color);
/* A writable pointer to that pixel of the colour buffer (stored top row first, as in the
 * original), or NULL outside the image. The buffer follows srtClear, srtDrawScene and
 * srtPaintBuffer; writes through the pointer reach the window at the next srtPaintBuffer. */
srtColor *srtGetPixel(int x, int y);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_BUFFER_H */
