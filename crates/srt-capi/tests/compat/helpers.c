/* Every user-facing name of the original SRT, written against the compatibility headers only,
 * in the original's style: the hook, the helpers (each printed result is compared by
 * tests/compat.rs with a value worked out by hand from ORIGINAL_API.md), the pointer forms,
 * the colour buffer, a scene, and the SDL loop. Run headless. */
#include <string.h>
#include "srtAssert.h"
#include "srtBuffer.h"
#include "srtColor.h"
#include "srtDynamicArray.h"
#include "srtEntity.h"
#include "srtLighting.h"
#include "srtMaterial.h"
#include "srtMath.h"
#include "srtMatrix.h"
#include "srtRay.h"
#include "srtReal.h"
#include "srtScene.h"
#include "srtShapes.h"
#include "srtVector.h"

srtVector3 second_unit_diagonal(void);

static int g_failures = 0;
static char g_condition[128];
static char g_extra[128];

static void onAssert(const char *condition, const char *file, int line, const char *msg, ...)
{
    va_list args;
    g_failures++;
    strncpy(g_condition, condition, sizeof g_condition - 1);
    g_extra[0] = '\0';
    if (msg != NULL) {
        va_start(args, msg);
        strncpy(g_extra, va_arg(args, const char *), sizeof g_extra - 1);
        va_end(args);
    }
    (void)file;
    (void)line;
}

static void vec(const char *label, srtVector3 v)
{
    printf("%s ", label);
    srtVec3_Print(&v);
    printf("\n");
}

static void col(const char *label, srtColor c)
{
    printf("%s ", label);
    srtColor_Print(&c);
    printf("\n");
}

static srtVector3 v3(float x, float y, float z)
{
    srtVector3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static srtColor argb(srtReal a, srtReal r, srtReal g, srtReal b)
{
    srtColor c;
    c.a = a;
    c.r = r;
    c.g = g;
    c.b = b;
    return c;
}

static void errors(const char *label)
{
    printf("%s error 0x%x\n", label, srtGetError());
}

static void reals_and_math(void)
{
    volatile srtReal zero = 0.0;
    srtReal nan = zero / zero;
    printf("precision %d %d %d\n", REAL_PRECISION == DOUBLE_PRECISION,
           REAL_PRECISION == FLOAT_PRECISION, (int)sizeof(srtReal));
    printf("limits %d %d %g\n", SRT_REAL_MAX > 1e37, SRT_REAL_MIN > 0.0 && SRT_REAL_MIN < 1e-37,
           (double)SRT_REAL_EPSILON);
    printf("pi %.6f\n", (double)SRT_PI);
    printf("trig %f %f %f %f\n", (double)srtCos(0.0), (double)srtSin(SRT_PI / 2),
           (double)srtTan(SRT_PI / 4), (double)srtSqrt(2.0));
    printf("minmax %g %g %g %g %g\n", (double)srtMin(1, 2), (double)srtMax(1, 2),
           (double)srtMax(3, 1), (double)srtMin(nan, 2), (double)srtMax(nan, 2));
    printf("clamp %g %g %g\n", (double)srtClamp(-1, 0, 1), (double)srtClamp(2, 0, 1),
           (double)srtClamp(0.25, 0, 1));
    printf("angles %f %f\n", (double)degreesToRadians(90.0), (double)radiansToDegrees(SRT_PI / 4));
}

static void vectors(void)
{
    srtVector3 a = v3(1, 2, 3), b = v3(0.5f, -1, 4), n = v3(3, 0, 4), z = SRT_VECTOR3_ZERO;
    printf("sizeof srtVector3 %d\n", (int)sizeof(srtVector3));
    vec("add", srtVec3_Add(&a, &b));
    vec("sub", srtVec3_Sub(&a, &b));
    vec("mult", srtVec3_Mult(&a, 2.0f));
    printf("dot %f\n", (double)srtVec3_Dot(&a, &b));
    printf("equals %d %d\n", srtVec3_Equals(&a, &a), srtVec3_Equals(&a, &b));
    vec("cross", srtVec3_Cross(&a, &b));
    vec("cross x y", srtVec3_Cross(&SRT_VECTOR3_UNIT_X, &SRT_VECTOR3_UNIT_Y));
    srtVec3_Normalize(&n);
    srtVec3_Normalize(&z);
    vec("normalize", n);
    vec("normalize zero", z);
    a = v3(1, -1, 0);
    vec("reflect", srtVec3_Reflect(&a, &SRT_VECTOR3_UNIT_Y));
    vec("unit z", SRT_VECTOR3_UNIT_Z);
    vec("second unit", second_unit_diagonal());
}

static void colors(void)
{
    srtColor c = argb(0.5, 1.0, 0.25, 0.0), s = argb(-0.5, 2.0, 0.5, 1.0);
    const srtColor *all[8];
    int i;
    all[0] = &SRT_RED; all[1] = &SRT_GREEN; all[2] = &SRT_BLUE; all[3] = &SRT_WHITE;
    all[4] = &SRT_BLACK; all[5] = &SRT_ZERO; all[6] = &SRT_YELLOW; all[7] = &SRT_PURPLE;
    printf("map");
    for (i = 0; i < 8; i++)
        printf(" %08X", srtColor_MapRGBA(all[i]));
    printf(" %08X\n", srtColor_MapRGBA(&c));
    col("purple", SRT_PURPLE);
    col("cmult", srtColor_Mult(&c, &c));
    col("cscale", srtColor_Mult_Scalar(&c, 2.0));
    col("cadd", srtColor_Add(&c, &SRT_WHITE));
    srtColor_Saturate(&s);
    col("saturate", s);
    printf("cequals %d %d\n", srtColor_Equals(&c, &c), srtColor_Equals(&c, &SRT_RED));
}

static void matrices(void)
{
    srtMatrix44 t, r, p, q, s, inv;
    srtVector3 v = v3(1, 2, 3), ones = v3(1, 1, 1);
    int i;
    srtMat44_Translation(t, 10, 0, 0);
    srtMat44_RotationY(r, SRT_PI / 2);
    srtMat44_Mult(t, r, p);
    srtMat44_Mult(r, t, q);
    vec("translate then turn", srtMat44_Transform_Point(&v, p));
    vec("turn then translate", srtMat44_Transform_Point(&v, q));
    srtMat44_Scale(s, 2, 3, 4);
    vec("scaled normal", srtMat44_Transform_Normal(&ones, s));
    srtMat44_RotationX(r, SRT_PI / 6);
    vec("rot x", srtMat44_Transform_Normal(&SRT_VECTOR3_UNIT_Y, r));
    srtMat44_RotationY(r, SRT_PI / 6);
    vec("rot y", srtMat44_Transform_Normal(&SRT_VECTOR3_UNIT_Z, r));
    srtMat44_RotationZ(r, SRT_PI / 6);
    vec("rot z", srtMat44_Transform_Normal(&SRT_VECTOR3_UNIT_X, r));
    srtMat44_Print(t);
    srtMat44_Identity(p);
    srtMat44_Add(p, SRT_MATRIX44_IDENTITY, q);
    printf("add %g %g\n", (double)q[0], (double)q[1]);
    srtMat44_Scale(s, 3, 3, 3);
    i = srtMat44_Inverse(s, inv);
    printf("inverse %d %f\n", i, (double)inv[0]);
    memset(p, 0, sizeof p);
    inv[0] = 7;
    i = srtMat44_Inverse(p, inv);
    printf("singular %d %g\n", i, (double)inv[0]);
    i = srtMat44_Inverse(t, t);
    printf("inverse in place %d %g\n", i, (double)t[12]);
    srtMat44_Transpose(t, t);
    printf("transpose in place %g %d\n", (double)t[3], t[12] == 0.0);
}

static void shapes_and_rays(void)
{
    srtVector3 sq[4], rev[4], c, n, pt, nrm, in = v3(1, 1, -1), out = v3(3, 1, -1);
    srtVector3 bmin = v3(-1, -1, -1), bmax = v3(1, 1, 1), ceiling[4];
    srtReal d, t;
    srtPolygon poly, back, roof;
    srtSphere sphere;
    srtBox box;
    srtRay ray;
    int i;
    sq[0] = v3(0, 1, 0); sq[1] = v3(2, 1, 0); sq[2] = v3(2, 1, -2); sq[3] = v3(0, 1, -2);
    for (i = 0; i < 4; i++)
        rev[i] = sq[3 - i];
    c = srtPoly_Centroid(sq, 4);
    vec("centroid", c);
    srtPoly_Plane(sq, 4, &c, &n, &d);
    /* n.x is (2, 0, 0) x (0, 0, -2) = 0 * -2 - 0 * 0, a negative zero: + 0.0 makes it 0. */
    printf("plane %f %f %f %f\n", n.x + 0.0, (double)n.y, (double)n.z, (double)d);
    printf("ccw %d %d\n", srtTri_IsCCW(&sq[0], &sq[1], &sq[2]), srtTri_IsCCW(&sq[0], &sq[2], &sq[1]));
    printf("area %f\n", (double)srtTri_Area(&sq[0], &sq[1], &sq[2]));
    vec("tri centroid", srtTri_Centroid(&sq[0], &sq[1], &sq[2]));
    printf("one third %f\n", (double)SRT_ONE_THIRD);
    poly.v = sq; poly.N = 4; poly.planeNormal = n; poly.planeDistance = d;
    back = poly;
    back.v = rev;
    printf("contains %d %d %d\n", srtPoly_ContainsPt(&poly, &in), srtPoly_ContainsPt(&poly, &out),
           srtPoly_ContainsPt(&back, &in));

    sphere.c = v3(0, 0, -5);
    sphere.r = 1;
    ray.origin = SRT_VECTOR3_ZERO;
    ray.direction = v3(0, 0, -1);
    i = srtRay_Sphere(&ray, &sphere, &t, &pt, &nrm);
    printf("sphere %d %f ", i, (double)t);
    srtVec3_Print(&pt);
    printf(" ");
    srtVec3_Print(&nrm);
    printf("\n");
    ray.direction = v3(0, 0, 1);
    printf("sphere away %d\n", srtRay_Sphere(&ray, &sphere, &t, &pt, &nrm));
    ray.origin = v3(0, 0.5f, -5);
    i = srtRay_Sphere(&ray, &sphere, &t, &pt, &nrm);
    printf("sphere inside %d %f ", i, (double)t);
    srtVec3_Print(&nrm);
    printf("\n");

    ray.origin = v3(0, 5, 0);
    ray.direction = v3(0, -1, 0);
    n = SRT_VECTOR3_UNIT_Y;
    i = srtRay_Plane(&ray, &n, 2.0, &t);
    printf("plane hit %d %f\n", i, (double)t);
    ray.direction = v3(0, 1, 0);
    i = srtRay_Plane(&ray, &n, 2.0, &t);
    printf("plane behind %d %f\n", i, (double)t);
    ray.direction = v3(1, 0, 0);
    t = 99;
    i = srtRay_Plane(&ray, &n, 2.0, &t);
    printf("plane parallel %d %f\n", i, (double)t);

    ceiling[0] = v3(-1, 2.6f, 1); ceiling[1] = v3(1, 2.6f, 1);
    ceiling[2] = v3(1, 2.6f, -1); ceiling[3] = v3(-1, 2.6f, -1);
    roof.v = ceiling; roof.N = 4; roof.planeNormal = SRT_VECTOR3_UNIT_Y; roof.planeDistance = 2.6f;
    ray.origin = v3(0, -2, 0);
    ray.direction = v3(0, 1, 0);
    i = srtRay_Polygon(&ray, &roof, &t, &pt, &nrm);
    printf("polygon %d %f ", i, (double)t);
    srtVec3_Print(&nrm);
    printf("\n");

    ray.origin = v3(0, 0, 3);
    ray.direction = v3(0, 0, -4);
    i = srtRay_AABB(&ray, &bmin, &bmax, &t, &pt, &nrm);
    printf("aabb %d %f ", i, (double)t);
    srtVec3_Print(&pt);
    printf(" ");
    srtVec3_Print(&nrm);
    printf("\n");
    ray.origin = v3(0, 0, 4);
    ray.direction = v3(0, 0, -1);
    printf("aabb too short %d\n", srtRay_AABB(&ray, &bmin, &bmax, &t, &pt, &nrm));

    box.c = v3(0, 0, -5);
    box.r = v3(2, 0.5f, 0.5f);
    srtMat44_RotationY(box.xform, SRT_PI / 2);
    srtMat44_Inverse(box.xform, box.invTranspose);
    ray.origin = SRT_VECTOR3_ZERO;
    ray.direction = v3(0, 0, -1);
    i = srtRay_Box(&ray, &box, &t, &pt, &nrm);
    printf("box %d %f %f %f\n", i, (double)t, (double)pt.z, (double)nrm.z);
}

/* Renders the small scene and returns the colour buffer's centre pixel. */
static srtColor render_small_scene(int pointer_forms)
{
    srtVector3 center = v3(0, 0, -3), light = v3(2, 2, 0);
    srtColor ambient = argb(0.25, 0.5, 0.25, 0.75);
    srtBeginScene();
    srtMatrixMode(SRT_MODELVIEW);
    srtLoadIdentity();
    srtLightingEnabled(1);
    if (pointer_forms) {
        srtLightAmbient(&ambient);
        srtLightPosition(&light);
    } else {
        srtLightAmbient4(0.5, 0.25, 0.75, 0.25);
        srtLightPosition3(2, 2, 0);
    }
    srtLightDiffuse4(1, 1, 1, 1);
    srtLightSpecular4(0, 0, 0, 1);
    srtMatReset();
    srtMatAmbient4(1, 1, 1, 1);
    srtMatDiffuse4(0.5, 0.5, 0.5, 1);
    srtCreateSphere(&center, 1.0);
    srtEndScene();
    srtDrawScene();
    return *srtGetPixel(4, 3);
}

static void state_calls(void)
{
    srtColor clear = argb(1.0, 0.25, 0.5, 0.75), red = SRT_RED, a, b;
    srtColor *p;
    srtMatrix44 m;
    srtVector3 quad[4], boxc = v3(0, 0, -6), boxr = v3(0.5f, 0.5f, 0.5f);
    unsigned char rgba[4];

    srtCreateWindow(8, 6, "helpers");
    srtPerspective(SRT_DEFAULT_FOV, 8.0 / 6.0, SRT_DEFAULT_IMAGE_PLANE_DISTANCE);
    printf("defaults %g %g %d\n", SRT_DEFAULT_FOV, SRT_DEFAULT_IMAGE_PLANE_DISTANCE,
           SRT_DEFAULT_RECURSIVE_DEPTH);
    srtClearColor(&clear);
    srtClear();
    col("clear", *srtGetPixel(0, 0));
    srtClearColor4(0, 0, 0, 1);
    srtClearColor3(0, 0, 0);
    srtPutPixel(1, 0, &red);
    p = srtGetPixel(2, 5);
    p->g = 1.0;
    p->a = 1.0;
    srtPaintBuffer();
    srtFlip();
    srtReadPixels(1, 0, 1, 1, SRT_RGBA, SRT_UNSIGNED_BYTE, rgba);
    printf("put pixel read back %d %d %d %d\n", rgba[0], rgba[1], rgba[2], rgba[3]);
    col("pointer write after paint", *srtGetPixel(2, 5));
    printf("outside %d\n", srtGetPixel(8, 0) == NULL);
    errors("outside");
    errors("buffer");

    printf("lights %d %d %d %d %d\n", SRT_LIGHT0, SRT_LIGHT1, SRT_LIGHT2, SRT_LIGHT3, SRT_LIGHT4);
    srtLightIndex(SRT_LIGHT4);
    srtEnableLight(SRT_LIGHT4);
    srtDisableLight(SRT_LIGHT4);
    srtLightIndex(SRT_LIGHT0);
    errors("lights");

    printf("modes %d %d\n", SRT_MODELVIEW, SRT_PROJECTION);
    srtMatrixMode(1);
    srtLoadIdentity();
    srtMatrixMode(0);
    srtLoadIdentity();
    errors("literal modes");
    srtMatrixMode(7);
    printf("bad mode hook %d %s\n", g_failures, g_condition);
    errors("bad mode");

    srtRecursiveDepth(3);
    printf("depth outside a scene hook %d\n", g_failures);
    srtSuperSamplingEnabled(0);

    a = render_small_scene(0);
    b = render_small_scene(1);
    printf("pointer forms agree %d\n", srtColor_Equals(&a, &b));
    printf("sphere lit %d\n", a.r > 0.05 && a.r < 1.0);
    errors("small scene");

    srtBeginScene();
    srtRecursiveDepth(2);
    printf("depth inside a scene hook %d %s\n", g_failures, g_condition);
    srtMatrixMode(SRT_MODELVIEW);
    srtLoadIdentity();
    srtMat44_Translation(m, 0, 0, -1);
    srtLoadMatrix(m);
    srtMultMatrix(SRT_MATRIX44_IDENTITY);
    srtTranslate(0, 0, 0);
    srtScale(1, 1, 1);
    srtRotate(0, 0, 1, 0);
    srtMatShininess(10);
    srtMatSpecular4(0.5, 0.5, 0.5, 1);
    srtMatReflectivity(0.5);
    srtMatTransmission(0);
    srtMatRefraction(1.5);
    srtCreateSphere4(0, 0, -3, 0.5);
    quad[0] = v3(-5, -1, 0); quad[1] = v3(5, -1, 0); quad[2] = v3(5, -1, -10); quad[3] = v3(-5, -1, -10);
    srtCreatePolygon(quad, 4);
    srtMat44_RotationY(m, SRT_PI / 4);
    srtCreateBox(&boxc, &boxr, m);
    srtEndScene();
    srtDrawScene();
    srtRecursiveDepth(0);
    printf("depth zero hook %d\n", g_failures);
    errors("depth zero");
    errors("scene");
}

static void assertions(void)
{
    srtAssertionFailureFunc handler = onAssert;
    int evaluated = 0;
#ifdef SRT_ASSERTIONS_ENABLED
    printf("assertions enabled\n");
#endif
    g_srtOnAssertFailure = NULL;
    SRT_ASSERT(1 == 2);
    printf("silent without a hook %d\n", g_failures);
    g_srtOnAssertFailure = handler;
    SRT_ASSERT(2 + 2 == 5);
    printf("assert %d %s\n", g_failures, g_condition);
    SRT_ASSERT(1 == 1);
    SRT_ASSERT_MSG(evaluated > 0, "nothing evaluated", 1+2, evaluated);
    printf("assert msg %d %s [%s]\n", g_failures, g_condition, g_extra);
    SRT_UNUSED(evaluated++);
    printf("unused %d\n", evaluated);
}

int main(void)
{
    SDL_Event event;
    Uint8 *keys = NULL;
    Uint32 polls = 0;
    int running = 1;

    reals_and_math();
    vectors();
    colors();
    matrices();
    shapes_and_rays();
    assertions();
    state_calls();

    while (running) {
        polls++;
        while (SDL_PollEvent(&event)) {
            if (event.type == SDL_QUIT)
                running = 0;
        }
    }
    printf("quit after %u polls\n", polls);
    printf("again %d", SDL_PollEvent(&event));
    printf(" %d", event.type == SDL_QUIT);
    printf(" then %d", SDL_PollEvent(&event));
    printf(" null %d\n", SDL_PollEvent(NULL));
    SDL_Quit();
    (void)keys;
    return 0;
}
