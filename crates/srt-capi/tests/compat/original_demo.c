/* A program in the shape of the original SRT's demo main.c, written only against the
 * compatibility headers and unchanged from how the original was written: its four includes,
 * the assertion hook, the scene (a reflective floor, red, blue and glass spheres, and a green
 * box turned -20 degrees about y with srtMat44_RotationY), srtMat44_Translation /
 * srtMat44_Transform_Point / srtMat44_Transform_Normal and srtVec3_Print for the printed box
 * placement, and the SDL 1.2 event loop. Build: cc original_demo.c $(pkg-config --cflags
 * --libs srt-compat). Headless it renders and exits at once (SRT_SAVE_ON_QUIT=file.png keeps
 * the picture). */
#include "srtAssert.h"
#include "srtBuffer.h"
#include "srtRay.h"
#include "srtScene.h"

#define SCREEN_WIDTH 800
#define SCREEN_HEIGHT 600

void handleAssertFailure(const char *condition, const char *file, int line, const char *msg, ...)
{
    va_list args;
    printf("Assertion failed: %s (%s:%d)\n", condition, file, line);
    if (msg != NULL) {
        va_start(args, msg);
        vprintf(msg, args);
        va_end(args);
        printf("\n");
    }
    exit(EXIT_FAILURE);
}

void shutdown_ray_tracer(void)
{
    SDL_Quit();
}

void draw_raytracer(void)
{
    srtDrawScene();
    srtPaintBuffer();
    srtFlip();
}

void run_raytracer(void)
{
    SDL_Event event;
    Uint8 *keys = NULL;
    int done = 0;

    while (!done) {
        while (SDL_PollEvent(&event)) {
            switch (event.type) {
            case SDL_QUIT:
                done = 1;
                break;
            default:
                break;
            }
        }
    }
    (void)keys;
}

int main(void)
{
    srtVector3 floorQuad[4];
    srtVector3 boxCenter, boxHalfSize, boxFront;
    srtVector3 up = SRT_VECTOR3_UNIT_Y;
    srtVector3 right = SRT_VECTOR3_UNIT_X;
    srtMatrix44 boxRotation, boxPlacement;

    g_srtOnAssertFailure = handleAssertFailure;

    srtCreateWindow(SCREEN_WIDTH, SCREEN_HEIGHT, "SRT: SDL Ray Tracer");
    srtSuperSamplingEnabled(1);
    srtPerspective(45.0, (srtReal)SCREEN_WIDTH / SCREEN_HEIGHT, 1.0);
    srtClearColor3(0.05f, 0.05f, 0.05f);
    srtClear();
    srtBeginScene();

    srtMatrixMode(SRT_PROJECTION);
    srtTranslate(0.0, 0.0, 4.5); /* move camera 4.5 units back */
    srtMatrixMode(SRT_MODELVIEW);
    srtLoadIdentity();

    srtLightAmbient4(0.065f, 0.065f, 0.065f, 0.15f);
    srtLightDiffuse4(0.35, 0.35, 0.35, 0.35);
    srtLightSpecular4(0.25, 0.25, 0.25, 0.85);
    srtLightPosition3(-1.0, 1.1, -0.75);

    /* floor */
    floorQuad[0].x = -4.0f; floorQuad[0].y = -1.5f; floorQuad[0].z = 1.0f;
    floorQuad[1].x = 4.0f;  floorQuad[1].y = -1.5f; floorQuad[1].z = 1.0f;
    floorQuad[2].x = 4.0f;  floorQuad[2].y = -1.5f; floorQuad[2].z = -18.0f;
    floorQuad[3].x = -4.0f; floorQuad[3].y = -1.5f; floorQuad[3].z = -18.0f;
    srtMatAmbient4(0.85, 0.85, 0.85, 0.85);
    srtMatDiffuse4(0.65, 0.575, 0.525, 0.65);
    srtMatSpecular4(0.1, 0.1, 0.1, 0.3);
    srtMatShininess(0.25);
    srtMatReflectivity(0.3);
    srtCreatePolygon(floorQuad, 4);

    /* Red sphere */
    srtMatAmbient4(1.0, 0.0, 0.0, 1.0);
    srtMatDiffuse4(0.45, 0.45, 0.45, 0.75);
    srtMatSpecular4(0.3, 0.3, 0.3, 0.35);
    srtMatShininess(2.8);
    srtMatReflectivity(0.45);
    srtCreateSphere4(1.1, -0.85, -4.5, 0.65);

    /* blue sphere */
    srtMatAmbient4(0.05, 0.025, 0.9, 1.0);
    srtMatDiffuse4(0.2, 0.15, 0.6, 0.7);
    srtMatSpecular4(0.2, 0.125, 0.085, 0.35);
    srtMatShininess(2.0);
    srtCreateSphere4(-1.65, -0.75, -5.25, 0.75);

    /* glass sphere */
    srtMatAmbient4(0.23, 0.21, 0.25, 0.4);
    srtMatDiffuse4(0.195, 0.183, 0.22, 0.35);
    srtMatSpecular4(0.2, 0.2, 0.2, 0.15);
    srtMatReflectivity(0.02);
    srtMatTransmission(0.895);
    srtMatShininess(5.46);
    srtMatRefraction(1.15);
    srtCreateSphere4(-0.05, -0.55, -2.5, 0.95);

    /* green box, turned -20 degrees about y */
    srtMatAmbient4(0.2, 0.35, 0.15, 0.2);
    srtMatDiffuse4(0.1, 0.35, 0.1, 0.325);
    srtMatSpecular4(0.15, 0.15, 0.15, 0.35);
    srtMatShininess(2.3);
    srtMatTransmission(0.0);
    srtMatReflectivity(0.0);
    srtMat44_RotationY(boxRotation, -20.0 * SRT_PI / 180.0);
    srtMat44_Translation(boxPlacement, 0.65, -1.15, -1.05);
    boxCenter = srtMat44_Transform_Point(&SRT_VECTOR3_ZERO, boxPlacement);
    boxHalfSize = srtVec3_Mult(&SRT_VECTOR3_UNIT_Z, 0.35f);
    boxHalfSize.x = boxHalfSize.y = boxHalfSize.z;
    boxFront = srtMat44_Transform_Normal(&SRT_VECTOR3_UNIT_Z, boxRotation);
    printf("box at ");
    srtVec3_Print(&boxCenter);
    printf(", facing ");
    srtVec3_Print(&boxFront);
    printf("\n");
    srtCreateBox(&boxCenter, &boxHalfSize, boxRotation);
    (void)up;
    (void)right;

    srtEndScene();

    draw_raytracer();
    run_raytracer();
    shutdown_ray_tracer();
}
