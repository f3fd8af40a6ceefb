/* srtScene.h (SRT compatibility layer over srt.h): scenes, matrix modes and shapes.
 * srtBeginScene, srtEndScene (which freezes camera, lights and clear colour: see
 * docs/PORTING.md), srtSuperSamplingEnabled, srtLoadIdentity, srtLoadMatrix, srtMultMatrix,
 * srtTranslate, srtScale, srtRotate (degrees), srtCreateSphere4 and srtDrawScene are srt.h's;
 * srtMatrixMode, srtCreateSphere, srtCreatePolygon and srtCreateBox are mapped in
 * srtCompat.h onto versions taking the original's modes and float vectors. The matrix calls
 * compose as OpenGL does (C = C.M), unlike the original's. */
#ifndef SRT_COMPAT_SCENE_H
#define SRT_COMPAT_SCENE_H

#include "srtEntity.h"
#include "srtLighting.h"
#include "srtAssert.h"
#include "srtMatrix.h"
#include "srtMaterial.h"
#include "srtBuffer.h"
#include "srtRay.h"

#define SRT_DEFAULT_RECURSIVE_DEPTH 6

#ifdef __cplusplus
extern "C" {
#endif

/* The original's modifiable ints: 0 and 1 (see srtCompat.h). srtMatrixMode takes them. */
extern int SRT_MODELVIEW;
extern int SRT_PROJECTION;

/* srt.h's srtMaxDepth: primary rays are depth 1, 6 by default, 1 to 64. As its message
 * promises, it calls g_srtOnAssertFailure when a scene is begun (FIXED: the original's check
 * was inverted) and for a depth <= 0, and sets the depth regardless. */
void srtRecursiveDepth(int depth);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_SCENE_H */
