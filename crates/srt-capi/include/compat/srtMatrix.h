/* srtMatrix.h (SRT compatibility layer over srt.h): 4x4 matrices. srtMatrix44 is srt.h's:
 * 16 srtReal, m[4*c + r] is row r, column c of a matrix acting on column vectors (OpenGL's
 * layout, translation in m[12..14]). Rotations take radians and are right-handed. */
#ifndef SRT_COMPAT_MATRIX_H
#define SRT_COMPAT_MATRIX_H

#include "srtVector.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const srtMatrix44 SRT_MATRIX44_IDENTITY;

/* Element-wise sum (sum may alias a or b). */
void srtMat44_Add(const srtMatrix44 a, const srtMatrix44 b, srtMatrix44 sum);
/* The row-by-column product of the arrays read row-major: in the column-vector reading it is
 * b.a, a matrix that applies a FIRST, then b (not GL's a.b). product may alias a or b here
 * (it could not in the original). */
void srtMat44_Mult(const srtMatrix44 a, const srtMatrix44 b, srtMatrix44 product);
/* Each overwrites all 16 entries. */
void srtMat44_Identity(srtMatrix44 matrix);
void srtMat44_Translation(srtMatrix44 matrix, srtReal tx, srtReal ty, srtReal tz);
void srtMat44_Scale(srtMatrix44 matrix, srtReal sx, srtReal sy, srtReal sz);
/* Radians, counter-clockwise seen from the positive axis: X turns +y toward +z, Y turns +z
 * toward +x, Z turns +x toward +y. */
void srtMat44_RotationX(srtMatrix44 matrix, srtReal rx);
void srtMat44_RotationY(srtMatrix44 matrix, srtReal ry);
void srtMat44_RotationZ(srtMatrix44 matrix, srtReal rz);
/* 1 and the inverse, or 0 with inverse untouched for a singular matrix (zero or non-finite
 * determinant). FIXED: the original held the determinant in a float (tiny regular matrices
 * failed, results were float-rounded); it is a srtReal here. inverse may alias matrix. */
int srtMat44_Inverse(const srtMatrix44 matrix, srtMatrix44 inverse);
/* The transpose (in place works here; it corrupted the result in the original). */
void srtMat44_Transpose(const srtMatrix44 matrix, srtMatrix44 transpose);
/* M.(x, y, z, 1): the 3x3 part plus the translation, bottom row ignored. Vector first. */
srtVector3 srtMat44_Transform_Point(const srtVector3 *v, const srtMatrix44 xform);
/* The upper-left 3x3 times v: no translation, no inverse transpose, no normalisation (right
 * for normals under rotations and uniform scales only). */
srtVector3 srtMat44_Transform_Normal(const srtVector3 *v, const srtMatrix44 xform);
/* Four lines, one per row of the column-vector matrix: "{ %f, %f, %f, %f }\n". */
void srtMat44_Print(const srtMatrix44 matrix);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_MATRIX_H */
