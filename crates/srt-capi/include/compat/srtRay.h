/* srtRay.h (SRT compatibility layer over srt.h): rays and the ray-shape helpers. Each returns
 * 1 for a hit and 0 for a miss, and writes its results through the out-pointers (NULL ones
 * are skipped). */
#ifndef SRT_COMPAT_RAY_H
#define SRT_COMPAT_RAY_H

#include "srtShapes.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  srtVector3 origin;
  srtVector3 direction;
} srtRay;

/* A miss when the line misses, or the origin is outside and the ray points away. On a hit
 * *t is the nearer root CLAMPED TO 0 (from inside or on the surface the hit is the origin),
 * *normal the unit outward (pt - centre). t is in units of the direction's length (the
 * original needed a unit direction). */
int srtRay_Sphere(srtRay *r, srtSphere *s, srtReal *t, srtVector3 *pt, srtVector3 *normal);
/* The plane pn.x = pd: 0 without writing *t for an exactly parallel direction; otherwise
 * writes *t = (pd - pn.origin)/(pn.direction), even on a miss, and returns *t >= 0. */
int srtRay_Plane(srtRay *r, srtVector3 *pn, srtReal pd, srtReal *t);
/* The plane hit inside the polygon (srtPoly_ContainsPt). The normal is the plane normal or
 * its negation, whichever faces the ray's origin (FIXED: the original chose by the sign of
 * n.origin + d, right only for planes through the origin). */
int srtRay_Polygon(srtRay *r, srtPolygon *p, srtReal *t, srtVector3 *pt, srtVector3 *normal);
/* Treats the ray as the SEGMENT origin -> origin + direction: *t in [0, 1] is a fraction of
 * it, a box beyond is a miss, and an origin inside is a miss. Normal: the outward axis
 * normal of the entry face. */
int srtRay_AABB(srtRay *r, srtVector3 *min, srtVector3 *max, srtReal *t, srtVector3 *pt, srtVector3 *normal);
/* The ray in box space (minus the centre, then invTranspose) against [-r, r], any distance.
 * FIXED: the original returned t / 5000 and the point and normal in box space, and printed
 * debug lines; here *t is the ray's parameter, *pt and the unit *normal are in world space. */
int srtRay_Box(srtRay *r, srtBox *b, srtReal *t, srtVector3 *pt, srtVector3 *normal);

#ifdef __cplusplus
}
#endif

#endif /* SRT_COMPAT_RAY_H */
