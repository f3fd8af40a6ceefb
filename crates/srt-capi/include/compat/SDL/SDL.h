/* SDL/SDL.h: SRT's stand-in for SDL 1.2, for the event loop of the original SRT's programs,
 * over the window calls of srt.h. It is found before a system SDL because srtBuffer.h
 * includes it with quotes from the same directory. It gives what those programs use: Uint8,
 * Uint32, SDL_Event with its .type, SDL_PollEvent, SDL_QUIT and SDL_Quit, and the headers the
 * originals got through SDL (stdarg.h, stdio.h, stdlib.h).
 *
 * SDL_PollEvent services SRT's window (paced at 60 frames a second) and returns 0 while it is
 * open. Once the user closed it or pressed Esc, and at once when headless (SRT_HEADLESS set or
 * no display), it stores SDL_QUIT in event->type and returns 1, then returns 0 on the next
 * call (the queue is drained), then SDL_QUIT again, and so on: both the usual
 * `while (SDL_PollEvent(&e))` loop inside a `while (!done)` loop and a single polling loop
 * end. SDL_Quit does nothing, except that when the environment variable SRT_SAVE_ON_QUIT
 * names a .png, .ppm or .pfm file it saves the framebuffer there (as srtSaveImage does). */
#ifndef SRT_COMPAT_SDL_H
#define SRT_COMPAT_SDL_H

#if defined(_SDL_H) || defined(SDL_h_)
#error "the real SDL.h was included before SRT's compatibility headers: its event queue never sees SRT's window (see docs/PORTING.md)"
#endif

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef unsigned char Uint8;
typedef unsigned int Uint32;

typedef enum {
  SDL_NOEVENT = 0,
  SDL_QUIT = 12 /* SDL 1.2's value */
} SDL_EventType;

/* As in SDL 1.2, a union whose first member is the event's type. */
typedef union {
  Uint8 type;
  Uint8 padding[24];
} SDL_Event;

int srtCompat_SDL_PollEvent(SDL_Event *event);
void srtCompat_SDL_Quit(void);

#ifdef __cplusplus
}
#endif

#define SDL_PollEvent srtCompat_SDL_PollEvent
#define SDL_Quit srtCompat_SDL_Quit

#endif /* SRT_COMPAT_SDL_H */
