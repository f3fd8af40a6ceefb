/* The seed program of SRT, as written, plus what a program needs to show or save the result:
 * `seed [OUT.png]` renders one red reflective sphere, saves it when a file is named, and keeps
 * the window up until it is closed (at once when headless). */
#include <stdio.h>
#include "srt.h"

int main(int argc, char **argv)
{
    srtCreateWindow(800, 600, "SRT: SDL Ray Tracer");
    srtPerspective(45.0, 800.0 / 600.0, 1.0);
    srtClearColor3(0.05f, 0.05f, 0.05f);
    srtClear();
    srtBeginScene();
    srtMatrixMode(SRT_PROJECTION);
    srtTranslate(0.0, 0.0, 4.5);          /* move camera 4.5 units back */
    srtMatrixMode(SRT_MODELVIEW);
    srtLoadIdentity();
    srtLightAmbient4(0.065f, 0.065f, 0.065f, 0.15f);
    srtLightDiffuse4(0.35, 0.35, 0.35, 0.35);
    srtLightSpecular4(0.25, 0.25, 0.25, 0.85);
    srtLightPosition3(-1.0, 1.1, -0.75);
    srtMatAmbient4(1.0, 0.0, 0.0, 1.0);
    srtMatDiffuse4(0.45, 0.45, 0.45, 0.75);
    srtMatSpecular4(0.3, 0.3, 0.3, 0.35);
    srtMatShininess(2.8);
    srtMatReflectivity(0.45);
    srtCreateSphere4(1.1, -0.85, -4.5, 0.65);   /* x, y, z, radius */
    srtEndScene();
    srtPaintBuffer();
    srtFlip();

    if (argc > 1 && !srtSaveImage(argv[1])) {
        fprintf(stderr, "seed: cannot save %s (error 0x%x)\n", argv[1], srtGetError());
        return 1;
    }
    if (srtGetError() != SRT_NO_ERROR) {
        fprintf(stderr, "seed: an SRT call failed\n");
        return 1;
    }
    srtWaitClose();
    return 0;
}
