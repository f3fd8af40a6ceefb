/* srtLighting.h (SRT compatibility layer over srt.h): the light calls. srtLightingEnabled,
 * srtLightPosition3 and srtLightAmbient4 / srtLightDiffuse4 / srtLightSpecular4 (r, g, b, a)
 * are srt.h's and edit light 0 unless srtLightIndex chose another. Unlike the original,
 * lighting starts on, light 0 starts as OpenGL's (white, directional from +z) and positions
 * are transformed by the modelview: see docs/PORTING.md. */
#ifndef SRT_COMPAT_LIGHTING_H
#define SRT_COMPAT_LIGHTING_H

#include "srtVector.h"
#include "srtColor.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The original's modifiable ints 0 to 4 ("implement later"); here they are light indices for
 * srt.h's srtLightIndex, srtEnableLight and srtDisableLight. */
extern int SRT_LIGHT0;
extern int SRT_LIGHT1;
extern int SRT_LIGHT2;
extern int SRT_LIGHT3;
extern int SRT_LIGHT4;

/* srtLightPosition3 of the vector's components. */
void srtLightPosition(const srtVector3 *position);
/* srtLightAmbient4(c->r, c->g, c->b, c->a). FIXED: the original copied alpha into blue. */
void srtLightAmbient(const srtColor *color);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_LIGHTING_H */
