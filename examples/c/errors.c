/* Every error case of the C API: calls before srtCreateWindow, null pointers, negative counts,
 * NaN arguments, bad enums, stack limits, calls out of order. Each must set the documented
 * error and change nothing; none may crash. Exits 0 when all checks pass. */
#include <stdio.h>
#include <string.h>
#include "srt.h"

static int failures = 0;

static void expect(int got, int want, const char *what, int line)
{
    if (got != want) {
        fprintf(stderr, "errors.c:%d: %s: got 0x%x, want 0x%x\n", line, what, got, want);
        failures++;
    }
}

#define EXPECT(call, code) do { call; expect(srtGetError(), (code), #call, __LINE__); } while (0)

int main(void)
{
    srtVector3 v[3], c, h;
    srtReal m[16];
    float px[4 * 4];
    unsigned char bytes[4];
    volatile double zero = 0.0;
    double nan = zero / zero;
    int i;

    /* Before srtCreateWindow there is no context: every call is an invalid operation. */
    EXPECT(srtBeginScene(), SRT_INVALID_OPERATION);
    EXPECT(srtTranslate(1, 2, 3), SRT_INVALID_OPERATION);
    EXPECT(srtCreateSphere4(0, 0, 0, 1), SRT_INVALID_OPERATION);
    EXPECT(srtPaintBuffer(), SRT_INVALID_OPERATION);
    EXPECT(srtFlip(), SRT_INVALID_OPERATION);
    EXPECT(srtDrawScene(), SRT_INVALID_OPERATION);
    EXPECT(srtReadPixels(0, 0, 1, 1, SRT_RGBA, SRT_UNSIGNED_BYTE, bytes), SRT_INVALID_OPERATION);
    expect(srtWindowOpen(), 0, "srtWindowOpen before a window", __LINE__);
    srtWaitClose(); /* returns at once */
    /* The first error sticks: a second one is not recorded. */
    srtTranslate(1, 2, 3);
    srtCreateWindow(-1, 10, "x");
    expect(srtGetError(), SRT_INVALID_OPERATION, "first error sticks", __LINE__);
    expect(srtGetError(), SRT_NO_ERROR, "get_error clears", __LINE__);
    EXPECT(srtCreateWindow(0, 10, "x"), SRT_INVALID_VALUE);
    EXPECT(srtCreateWindow(16, 12, NULL), SRT_NO_ERROR); /* a null title is allowed */
    expect(srtRealSize(), (int)sizeof(srtReal), "srtRealSize matches the header", __LINE__);

    /* Bad enums. */
    EXPECT(srtMatrixMode(12345), SRT_INVALID_ENUM);
    EXPECT(srtReadPixels(0, 0, 1, 1, 77, SRT_FLOAT, px), SRT_INVALID_ENUM);
    EXPECT(srtReadPixels(0, 0, 1, 1, SRT_RGBA, 77, px), SRT_INVALID_ENUM);

    /* NaN and out-of-range values. */
    EXPECT(srtTranslate(nan, 0, 0), SRT_INVALID_VALUE);
    EXPECT(srtRotate(30, nan, 0, 1), SRT_INVALID_VALUE);
    EXPECT(srtPerspective(nan, 1, 1), SRT_INVALID_VALUE);
    EXPECT(srtPerspective(45, 1, -1), SRT_INVALID_VALUE);
    EXPECT(srtMatShininess(200), SRT_INVALID_VALUE);
    EXPECT(srtMatDiffuse4(nan, 0, 0, 1), SRT_INVALID_VALUE);
    EXPECT(srtLightSpotCutoff(120), SRT_INVALID_VALUE);
    EXPECT(srtLightIndex(32), SRT_INVALID_VALUE); /* 32 lights: 0 to 31 */
    EXPECT(srtLightIndex(-1), SRT_INVALID_VALUE);
    EXPECT(srtEnableLight(99), SRT_INVALID_VALUE);
    EXPECT(srtSuperSampling(-2), SRT_INVALID_VALUE);
    EXPECT(srtMaxDepth(-1), SRT_INVALID_VALUE);
    EXPECT(srtThreads(-3), SRT_INVALID_VALUE);

    /* Null pointers. */
    EXPECT(srtLoadMatrix(NULL), SRT_INVALID_VALUE);
    EXPECT(srtMultMatrix(NULL), SRT_INVALID_VALUE);
    EXPECT(srtSaveImage(NULL), SRT_INVALID_VALUE);
    EXPECT(srtReadPixels(0, 0, 1, 1, SRT_RGBA, SRT_FLOAT, NULL), SRT_INVALID_VALUE);

    /* Stacks: 32 deep, and a failing push or pop changes nothing. */
    EXPECT(srtPopMatrix(), SRT_STACK_UNDERFLOW);
    for (i = 1; i < 32; i++) srtPushMatrix();
    expect(srtGetError(), SRT_NO_ERROR, "31 pushes", __LINE__);
    EXPECT(srtPushMatrix(), SRT_STACK_OVERFLOW);
    for (i = 1; i < 32; i++) srtPopMatrix();
    EXPECT(srtPopMatrix(), SRT_STACK_UNDERFLOW);

    /* Shapes outside a scene, nesting, ends without begins. */
    EXPECT(srtCreateSphere4(0, 0, 0, 1), SRT_INVALID_OPERATION);
    EXPECT(srtEndScene(), SRT_INVALID_OPERATION);
    EXPECT(srtEnd(), SRT_INVALID_OPERATION);
    EXPECT(srtVertex3(0, 0, 0), SRT_INVALID_OPERATION);
    EXPECT(srtDrawScene(), SRT_INVALID_OPERATION); /* nothing to draw yet */
    EXPECT(srtBeginScene(), SRT_NO_ERROR);
    EXPECT(srtBeginScene(), SRT_INVALID_OPERATION);
    EXPECT(srtDrawScene(), SRT_INVALID_OPERATION); /* drawing while a scene is begun */

    /* Degenerate shapes and bad pointers inside a scene. */
    EXPECT(srtCreateSphere(NULL, 1), SRT_INVALID_VALUE);
    EXPECT(srtCreateSphere4(0, 0, 0, 0), SRT_INVALID_VALUE);
    EXPECT(srtCreateSphere4(0, 0, nan, 1), SRT_INVALID_VALUE);
    EXPECT(srtCreatePolygon(NULL, 3), SRT_INVALID_VALUE);
    memset(v, 0, sizeof v);
    v[1].x = 1; v[2].x = 2; /* collinear */
    EXPECT(srtCreatePolygon(v, -1), SRT_INVALID_VALUE);
    EXPECT(srtCreatePolygon(v, 2), SRT_INVALID_VALUE);
    EXPECT(srtCreatePolygon(v, 3), SRT_INVALID_VALUE);
    c.x = c.y = c.z = 0; h.x = 1; h.y = 0; h.z = 1;
    EXPECT(srtCreateBox(&c, &h, NULL), SRT_INVALID_VALUE);
    EXPECT(srtCreateBox(NULL, &h, NULL), SRT_INVALID_VALUE);
    memset(m, 0, sizeof m);
    h.y = 1;
    EXPECT(srtCreateBox(&c, &h, m), SRT_INVALID_VALUE); /* singular orientation */
    EXPECT(srtBegin(42), SRT_INVALID_ENUM);
    EXPECT(srtBegin(SRT_TRIANGLES), SRT_NO_ERROR);
    EXPECT(srtTranslate(1, 0, 0), SRT_INVALID_OPERATION); /* matrices inside begin/end */
    EXPECT(srtEndScene(), SRT_INVALID_OPERATION);
    EXPECT(srtMatReflectivity(0.5), SRT_NO_ERROR); /* materials are allowed */
    srtVertex3(0, 0, -3); srtVertex3(1, 0, -3); srtVertex3(0, 1, -3);
    EXPECT(srtEnd(), SRT_NO_ERROR);
    EXPECT(srtCreateSphere4(0, 0, -5, 1), SRT_NO_ERROR);
    EXPECT(srtEndScene(), SRT_NO_ERROR);

    /* Reading pixels: outside the image, then a real read (bottom-left first, like GL). */
    EXPECT(srtReadPixels(10, 10, 10, 10, SRT_RGBA, SRT_FLOAT, px), SRT_INVALID_VALUE);
    EXPECT(srtReadPixels(-1, 0, 1, 1, SRT_RGBA, SRT_FLOAT, px), SRT_INVALID_VALUE);
    EXPECT(srtReadPixels(0, 0, 2, 2, SRT_RGBA, SRT_FLOAT, px), SRT_NO_ERROR);
    for (i = 0; i < 16; i++) {
        if (!(px[i] >= 0.0f && px[i] <= 1.0f)) { fprintf(stderr, "pixel value out of range\n"); failures++; }
    }
    EXPECT(srtReadPixels(8, 6, 1, 1, SRT_RGBA, SRT_UNSIGNED_BYTE, bytes), SRT_NO_ERROR);
    if (bytes[0] == 0 && bytes[1] == 0 && bytes[2] == 0) { fprintf(stderr, "the sphere is not at the centre\n"); failures++; }
    EXPECT(srtSaveImage("/nonexistent-dir/x.png"), SRT_INVALID_VALUE);
    EXPECT(srtSaveImage("image.unknown"), SRT_INVALID_VALUE);

    /* Textures: bad arguments give errors and id 0; a good one gives an id to bind. */
    expect(srtTexImage2D(2, 2, 77, SRT_UNSIGNED_BYTE, bytes), 0, "bad texture format", __LINE__);
    expect(srtGetError(), SRT_INVALID_ENUM, "bad texture format", __LINE__);
    expect(srtTexImage2D(0, 2, SRT_RGBA, SRT_FLOAT, px), 0, "zero texture size", __LINE__);
    expect(srtGetError(), SRT_INVALID_VALUE, "zero texture size", __LINE__);
    expect(srtTexImage2D(1, 1, SRT_RGBA, SRT_FLOAT, NULL), 0, "null texels", __LINE__);
    expect(srtGetError(), SRT_INVALID_VALUE, "null texels", __LINE__);
    EXPECT(srtTexWrap(5), SRT_INVALID_ENUM);
    EXPECT(srtBindTexture(7), SRT_INVALID_VALUE);
    EXPECT(srtBindTexture(-1), SRT_INVALID_VALUE);
    i = srtTexImage2D(1, 1, SRT_RGBA, SRT_UNSIGNED_BYTE, bytes);
    if (i <= 0) { fprintf(stderr, "srtTexImage2D failed\n"); failures++; }
    EXPECT(srtBindTexture(i), SRT_NO_ERROR);
    EXPECT(srtBindTexture(0), SRT_NO_ERROR);
    expect(srtCheckerTexture(1, 1, 1, 0, 0, 0, 0), 0, "checker with no squares", __LINE__);
    expect(srtGetError(), SRT_INVALID_VALUE, "checker with no squares", __LINE__);

    /* Any order of the frame calls is fine once a scene exists. */
    EXPECT(srtFlip(), SRT_NO_ERROR);
    EXPECT(srtPaintBuffer(), SRT_NO_ERROR);
    EXPECT(srtClear(), SRT_NO_ERROR);
    EXPECT(srtDrawScene(), SRT_NO_ERROR);
    EXPECT(srtPollEvents(), SRT_NO_ERROR);

    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("all error checks passed\n");
    return 0;
}
