/* srtDynamicArray.h (SRT compatibility layer over srt.h). The original's growable pointer
 * array (srtDynamicArray and its srtDynamicArray_* functions) was internal to its renderer
 * (ORIGINAL_API.md section 1.7, all names (b)); SRT keeps its scenes itself, so this header
 * only brings in what the original's brought in. */
#ifndef SRT_COMPAT_DYNAMIC_ARRAY_H
#define SRT_COMPAT_DYNAMIC_ARRAY_H

#include <stdlib.h>
#include "srtAssert.h"

#endif /* SRT_COMPAT_DYNAMIC_ARRAY_H */
