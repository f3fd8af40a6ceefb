/* srtMaterial.h (SRT compatibility layer over srt.h): the material calls. The setters
 * (srtMatAmbient4, srtMatDiffuse4, srtMatSpecular4 taking r, g, b, a; srtMatShininess, 0 to
 * 128; srtMatReflectivity, srtMatTransmission, srtMatRefraction) are srt.h's. The original's
 * material storage (srtMaterial, SRT_DEFAULT_MATERIAL, srtMatPtr) was internal. */
#ifndef SRT_COMPAT_MATERIAL_H
#define SRT_COMPAT_MATERIAL_H

#include "srtColor.h"
#include "srtDynamicArray.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The current material goes back to the default: ambient (0.2, 0.2, 0.2, 1), diffuse
 * (0.8, 0.8, 0.8, 1), no specular, emission, reflection or transmission, index 1. The
 * original's srtBeginScene did this; srt.h's keeps the material (docs/PORTING.md). */
void srtMatReset(void);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_MATERIAL_H */
