/* Creates and renders 1,000 scenes in a loop and checks that the process does not grow:
 * the resident size after the last scene must be within 4 MiB of that after the 100th.
 * Exits 0 when it holds. */
#include <stdio.h>
#include "srt.h"

static long resident_kib(void)
{
    long pages_total = 0, pages_resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f) return -1;
    if (fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = -1;
    fclose(f);
    return pages_resident < 0 ? -1 : pages_resident * 4;
}

int main(void)
{
    long after_100 = 0, after_all;
    int i;
    srtCreateWindow(32, 24, "many scenes");
    srtThreads(2);
    for (i = 1; i <= 1000; i++) {
        srtBeginScene();
        srtMatrixMode(SRT_PROJECTION);
        srtLoadIdentity();
        srtTranslate(0.0, 0.0, 4.0);
        srtMatrixMode(SRT_MODELVIEW);
        srtMatReflectivity(0.3);
        srtCreateSphere4(0.0, 0.0, 0.0, 1.0 + (i % 7) * 0.05);
        srtCreateSphere4(1.5, 0.0, -1.0, 0.5);
        srtEndScene();
        srtDrawScene();
        srtPaintBuffer();
        srtFlip();
        if (i == 100) after_100 = resident_kib();
    }
    after_all = resident_kib();
    if (srtGetError() != SRT_NO_ERROR) {
        fprintf(stderr, "many_scenes: an SRT call failed\n");
        return 1;
    }
    printf("resident after 100 scenes: %ld KiB, after 1000: %ld KiB\n", after_100, after_all);
    if (after_100 <= 0 || after_all - after_100 > 4096) {
        fprintf(stderr, "many_scenes: the process grew by %ld KiB\n", after_all - after_100);
        return 1;
    }
    return 0;
}
