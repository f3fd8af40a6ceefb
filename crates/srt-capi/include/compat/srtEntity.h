/* srtEntity.h (SRT compatibility layer over srt.h). The original's entity list, shape-type
 * codes and raycast dispatch table were internal to its renderer (ORIGINAL_API.md section
 * 1.10, all names (b)); this header brings in what the original's used, srtRay.h included
 * (the original's needed it but did not include it). */
#ifndef SRT_COMPAT_ENTITY_H
#define SRT_COMPAT_ENTITY_H

#include "srtMaterial.h"
#include "srtShapes.h"
#include "srtDynamicArray.h"
#include "srtRay.h"

#endif /* SRT_COMPAT_ENTITY_H */
