/* The original SRT demo: a reflective floor, red, blue and glass spheres and a green box.
 * `demo [OUT.png]` renders it (super sampled) in the window as it goes, saves it when a file
 * is named, prints "rendered", and keeps the window up until it is closed. */
#include <stdio.h>
#include "srt.h"

int main(int argc, char **argv)
{
    srtVector3 floor_quad[4];
    srtVector3 box_center, box_half;

    floor_quad[0].x = -4.0; floor_quad[0].y = -1.5; floor_quad[0].z = 1.0;
    floor_quad[1].x = 4.0;  floor_quad[1].y = -1.5; floor_quad[1].z = 1.0;
    floor_quad[2].x = 4.0;  floor_quad[2].y = -1.5; floor_quad[2].z = -18.0;
    floor_quad[3].x = -4.0; floor_quad[3].y = -1.5; floor_quad[3].z = -18.0;

    srtCreateWindow(800, 600, "SRT: SDL Ray Tracer");
    srtSuperSamplingEnabled(1);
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

    /* floor */
    srtMatAmbient4(0.85, 0.85, 0.85, 0.85);
    srtMatDiffuse4(0.65, 0.575, 0.525, 0.65);
    srtMatSpecular4(0.1, 0.1, 0.1, 0.3);
    srtMatShininess(0.25);
    srtMatReflectivity(0.3);
    srtCreatePolygon(floor_quad, 4);

    /* red sphere */
    srtMatAmbient4(1.0, 0.0, 0.0, 1.0);
    srtMatDiffuse4(0.45, 0.45, 0.45, 0.75);
    srtMatSpecular4(0.3, 0.3, 0.3, 0.35);
    srtMatShininess(2.8);
    srtMatReflectivity(0.45);
    srtCreateSphere4(1.1, -0.85, -4.5, 0.65);

    /* blue sphere (reflectivity carries over) */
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

    /* green box, turned -20 degrees about y (about its centre) */
    srtMatAmbient4(0.2, 0.35, 0.15, 0.2);
    srtMatDiffuse4(0.1, 0.35, 0.1, 0.325);
    srtMatSpecular4(0.15, 0.15, 0.15, 0.35);
    srtMatShininess(2.3);
    srtMatTransmission(0.0);
    srtMatReflectivity(0.0);
    box_center.x = 0.0; box_center.y = 0.0; box_center.z = 0.0;
    box_half.x = 0.35;  box_half.y = 0.35;  box_half.z = 0.35;
    srtPushMatrix();
    srtTranslate(0.65, -1.15, -1.05);
    srtRotate(-20.0, 0.0, 1.0, 0.0);
    srtCreateBox(&box_center, &box_half, NULL);
    srtPopMatrix();

    srtEndScene();
    srtDrawScene();
    srtPaintBuffer();
    srtFlip();

    if (argc > 1 && !srtSaveImage(argv[1])) {
        fprintf(stderr, "demo: cannot save %s (error 0x%x)\n", argv[1], srtGetError());
        return 1;
    }
    if (srtGetError() != SRT_NO_ERROR) {
        fprintf(stderr, "demo: an SRT call failed\n");
        return 1;
    }
    printf("rendered\n");
    fflush(stdout);
    srtWaitClose();
    return 0;
}
