/* A second translation unit including the compatibility headers: the program links because
 * they only declare (the original's defined everything in its headers). */
#include "srtScene.h"

srtVector3 second_unit_diagonal(void)
{
    return srtVec3_Add(&SRT_VECTOR3_UNIT_X, &SRT_VECTOR3_UNIT_Y);
}
