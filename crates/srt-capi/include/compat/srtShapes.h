/* srtShapes.h (SRT compatibility layer over srt.h): the shape structs the ray helpers take,
 * and the triangle and polygon helpers. */
#ifndef SRT_COMPAT_SHAPES_H
#define SRT_COMPAT_SHAPES_H

#include "srtVector.h"
#include "srtDynamicArray.h"
#include "srtMatrix.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Centre and radius. */
typedef struct {
  srtVector3 c;
  srtReal r;
} srtSphere;

/* N vertices and the plane planeNormal.x = planeDistance (planeNormal unit). */
typedef struct {
  srtVector3 *v;
  int N;
  srtVector3 planeNormal;
  srtReal planeDistance;
} srtPolygon;

/* Centre, half extents, the box's rotation (xform) and the matrix taking centre-relative
 * world points into box space (invTranspose: an inverse, despite its name). */
typedef struct {
  srtVector3 c;
  srtVector3 r;
  srtMatrix44 xform;
  srtMatrix44 invTranspose;
} srtBox;

extern const srtReal SRT_ONE_THIRD;

/* *pn = the unit normal of (v[1] - v[0]) x (v[N-1] - v[0]) (counter-clockwise vertices face
 * the viewer), *pd = pn . centroid. */
void srtPoly_Plane(srtVector3 *v, int N, srtVector3 *centroid, srtVector3 *pn, srtReal *pd);
/* IGNORES y: 1 when a -> b -> c turns counter-clockwise seen from +y looking down (the
 * right-hand normal has a positive y); 0 for collinear or vertical triangles. */
int srtTri_IsCCW(srtVector3 *a, srtVector3 *b, srtVector3 *c);
/* Half the length of the cross product of two edges. */
srtReal srtTri_Area(srtVector3 *v0, srtVector3 *v1, srtVector3 *v2);
/* The mean of the three vertices. */
srtVector3 srtTri_Centroid(srtVector3 *v0, srtVector3 *v1, srtVector3 *v2);
/* The area-weighted centroid of the fan from v[0] (the vertex mean for a zero area, where
 * the original divided by zero). */
srtVector3 srtPoly_Centroid(srtVector3 *v, int N);
/* 1 when pt, on the polygon's plane, is inside it. FIXED: the original worked in the xz
 * plane only and was right only for convex polygons counter-clockwise seen from +y (0 for
 * every other); this agrees with it there and is right for any planar polygon. */
int srtPoly_ContainsPt(srtPolygon *p, srtVector3 *pt);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_SHAPES_H */
