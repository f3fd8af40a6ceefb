/* Hostile use of the C API, run by the tests with the address space limited to 1 GiB
 * (ulimit -v): sizes whose memory cannot be had set SRT_OUT_OF_MEMORY and the program lives on;
 * srtReadnPixels refuses a short buffer; srtSaveImage writes the file name it was given, bytes
 * that are not UTF-8 included; a render in one thread does not block srtGetError in another.
 * Usage: hostile DIR (a folder for the image files). Exits 0 when all checks pass. */
#define _POSIX_C_SOURCE 200112L
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "srt.h"

static int failures = 0;

static void expect(int got, int want, const char *what, int line)
{
    if (got != want) {
        fprintf(stderr, "hostile.c:%d: %s: got 0x%x, want 0x%x\n", line, what, got, want);
        failures++;
    }
}

#define EXPECT(call, code) do { call; expect(srtGetError(), (code), #call, __LINE__); } while (0)

static volatile int started = 0, finished = 0;

static void *render(void *unused)
{
    (void)unused;
    started = 1;
    srtDrawScene();
    finished = 1;
    return NULL;
}

static void scene(int size, int samples)
{
    int i;
    srtCreateWindow(size, size, "hostile");
    srtSuperSamplingEnabled(samples > 1);
    srtSuperSampling(samples);
    srtBeginScene();
    srtMatrixMode(SRT_PROJECTION);
    srtTranslate(0, 0, 6);
    srtMatrixMode(SRT_MODELVIEW);
    srtMatReflectivity(0.5);
    for (i = 0; i < 5; i++)
        srtCreateSphere4(-2.0 + i, 0, -1.0 * i, 0.7);
    srtEndScene();
}

int main(int argc, char **argv)
{
    char path[4096];
    unsigned char *big, small[4 * 4 * 4], sentinel[sizeof small];
    pthread_t thread;
    struct timespec pause;
    FILE *f;
    int id;

    if (argc != 2 || strlen(argv[1]) > 4000) {
        fprintf(stderr, "usage: hostile DIR\n");
        return 2;
    }

    /* A window and frame buffer of 20 bytes a pixel for 2.4e8 pixels: 4.8 GB. */
    EXPECT(srtCreateWindow(30000, 8000, "too big"), SRT_OUT_OF_MEMORY);
    EXPECT(srtCreateWindow(16, 16, "fits"), SRT_NO_ERROR);

    /* A texture of 8192x8192 texels: the caller's 256 MiB of bytes fit, SRT's 1 GiB of floats
     * does not. */
    big = calloc((size_t)8192 * 8192, 4);
    if (big == NULL) {
        fprintf(stderr, "hostile.c: cannot allocate the test's own texture bytes\n");
        return 2;
    }
    id = srtTexImage2D(8192, 8192, SRT_RGBA, SRT_UNSIGNED_BYTE, big);
    expect(id, 0, "srtTexImage2D(8192x8192) returns no texture", __LINE__);
    expect(srtGetError(), SRT_OUT_OF_MEMORY, "srtTexImage2D(8192x8192)", __LINE__);
    free(big);
    EXPECT(id = srtTexImage2D(1, 1, SRT_RGB, SRT_UNSIGNED_BYTE, small), SRT_NO_ERROR);
    expect(id > 0, 1, "a small texture still works", __LINE__);

    /* srtReadnPixels: a short buffer is refused and left alone; the exact size is enough. */
    scene(16, 1);
    memset(small, 0xAB, sizeof small);
    memcpy(sentinel, small, sizeof small);
    EXPECT(srtReadnPixels(0, 0, 4, 4, SRT_RGBA, SRT_UNSIGNED_BYTE, sizeof small - 1, small),
           SRT_INVALID_OPERATION);
    expect(memcmp(small, sentinel, sizeof small), 0, "a refused read writes nothing", __LINE__);
    EXPECT(srtReadnPixels(0, 0, 2, 2, SRT_RGBA, SRT_FLOAT, 2 * 2 * 4 * sizeof(float) - 1, small),
           SRT_INVALID_OPERATION);
    EXPECT(srtReadnPixels(0, 0, 4, 4, SRT_RGBA, SRT_UNSIGNED_BYTE, sizeof small, small),
           SRT_NO_ERROR);
    EXPECT(srtReadnPixels(0, 0, 4, 4, SRT_RGBA, SRT_UNSIGNED_BYTE, sizeof small, NULL),
           SRT_INVALID_VALUE);

    /* srtSaveImage writes exactly the name given: "caf\xE9.png" is Latin-1, not UTF-8. */
    sprintf(path, "%s/caf\xE9.png", argv[1]);
    expect(srtSaveImage(path), 1, "srtSaveImage(non-UTF-8 name)", __LINE__);
    expect(srtGetError(), SRT_NO_ERROR, "srtSaveImage(non-UTF-8 name) error", __LINE__);
    f = fopen(path, "rb");
    expect(f != NULL, 1, "the file has the very name given", __LINE__);
    if (f)
        fclose(f);
    sprintf(path, "%s/caf\xEF\xBF\xBD.png", argv[1]);
    expect(access(path, F_OK), -1, "no file under a replaced name", __LINE__);

    /* A long render in another thread: srtGetError answers at once meanwhile. */
    scene(400, 8);
    if (pthread_create(&thread, NULL, render, NULL) != 0) {
        fprintf(stderr, "hostile.c: cannot start a thread\n");
        return 2;
    }
    while (!started) {
        pause.tv_sec = 0;
        pause.tv_nsec = 1000000;
        nanosleep(&pause, NULL);
    }
    pause.tv_sec = 0;
    pause.tv_nsec = 100000000;
    nanosleep(&pause, NULL);
    expect(srtGetError(), SRT_NO_ERROR, "srtGetError during a render", __LINE__);
    expect(finished, 0, "srtGetError returned while the render was still going", __LINE__);
    pthread_join(thread, NULL);
    expect(srtGetError(), SRT_NO_ERROR, "the threaded render", __LINE__);

    if (failures == 0)
        printf("all hostile checks passed\n");
    return failures == 0 ? 0 : 1;
}
