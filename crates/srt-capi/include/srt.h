/*
 * srt.h: the C API of SRT, the Simple Ray Tracer. Generated from crates/srt-capi by cbindgen;
 * do not edit (run `SRT_UPDATE_HEADER=1 cargo build -p srt-capi` after changing the API).
 *
 * srtReal is double; it is float when the library is built with `--features single`, and then
 * C code must be compiled with -DSRT_SINGLE (srtRealSize() tells what the library was built
 * with). Calls follow OpenGL's error model: the first error sticks until srtGetError().
 * Unlike OpenGL, SRT_PROJECTION transforms move the camera (the stack is its pose).
 */

#ifndef SRT_H
#define SRT_H
#include <stddef.h> /* size_t, for srtReadnPixels */
#ifdef __cplusplus
extern "C" {
#endif

/*
 Matrix mode: shapes and lights (GL_MODELVIEW).
 */
#define SRT_MODELVIEW 5888

/*
 Matrix mode: the camera's pose, camera to world (unlike GL, not the lens).
 */
#define SRT_PROJECTION 5889

/*
 `srtBegin`: every three vertices make a triangle.
 */
#define SRT_TRIANGLES 4

/*
 `srtBegin`: every four vertices make a quad.
 */
#define SRT_QUADS 7

/*
 `srtBegin`: all vertices make one polygon.
 */
#define SRT_POLYGON 9

/*
 No error.
 */
#define SRT_NO_ERROR 0

/*
 An enum argument is not allowed.
 */
#define SRT_INVALID_ENUM 1280

/*
 A value is out of range, degenerate, NaN, or a null pointer.
 */
#define SRT_INVALID_VALUE 1281

/*
 The call is not allowed now (no window yet, a shape outside a scene, nesting).
 */
#define SRT_INVALID_OPERATION 1282

/*
 A push on a full matrix stack.
 */
#define SRT_STACK_OVERFLOW 1283

/*
 A pop of a stack's last matrix.
 */
#define SRT_STACK_UNDERFLOW 1284

/*
 Memory could not be had (or an internal failure was caught).
 */
#define SRT_OUT_OF_MEMORY 1285

/*
 `srtReadPixels` format: red, green, blue, alpha.
 */
#define SRT_RGBA 6408

/*
 `srtReadPixels` format: red, green, blue.
 */
#define SRT_RGB 6407

/*
 `srtReadPixels` type: one byte per channel, 0 to 255.
 */
#define SRT_UNSIGNED_BYTE 5121

/*
 `srtReadPixels` type: one `float` per channel, 0 to 1.
 */
#define SRT_FLOAT 5126

/*
 `srtTexWrap`: textures tile (the default).
 */
#define SRT_REPEAT 10497

/*
 `srtTexWrap`: the edge texels extend.
 */
#define SRT_CLAMP 33071

/*
 `srtMatSpecularModel`: OpenGL's Blinn–Phong highlight, `(N·H)^shininess` (the default).
 */
#define SRT_BLINN_PHONG 7440

/*
 `srtMatSpecularModel`: Phong's own highlight, `(R·V)^shininess`, with `R` the light
 direction mirrored about the normal (POV-Ray's `phong`, NFF's Shine).
 */
#define SRT_PHONG 7441

#if !defined(SRT_SINGLE)
/*
 The scalar type of every coordinate and colour: `double`, or `float` when the library is
 built with the `single` feature (compile C code against that library with `-DSRT_SINGLE`).
 */
typedef double srtReal;
#endif

#if defined(SRT_SINGLE)
/*
 The scalar type of every coordinate and colour (`float`: built with the `single` feature).
 */
typedef float srtReal;
#endif

/*
 A point or vector.
 */
typedef struct {
  /*
   x
   */
  srtReal x;
  /*
   y
   */
  srtReal y;
  /*
   z
   */
  srtReal z;
} srtVector3;

/*
 A 4×4 matrix, 16 values in column-major order (the translation is in elements 12, 13, 14).
 */
typedef srtReal srtMatrix44[16];

/*
 Creates the context (or resizes it) and opens a `width`×`height` window titled `title`
 (which may be null). With no display, or `SRT_HEADLESS` set, the window is an off-screen
 buffer and everything else works the same. `SRT_INVALID_VALUE` for a size ≤ 0 or over
 2^28 pixels; `SRT_OUT_OF_MEMORY` when the window's and frame buffer's memory (20 bytes a
 pixel) cannot be had, and the context is left as it was.

 # Safety
 `title` is null or a NUL-terminated string.
 */
void srtCreateWindow(int width, int height, const char *title);

/*
 1 while the window is open (0 once the user closed it or pressed Esc, and always 0 when
 headless).
 */
int srtWindowOpen(void);

/*
 Handles window events (keep calling it, or `srtWaitClose`, to keep the window responsive).
 */
void srtPollEvents(void);

/*
 Keeps the window up until the user closes it or presses Esc; returns at once when headless.
 */
void srtWaitClose(void);

/*
 Fills the framebuffer with the clear colour.
 */
void srtClear(void);

/*
 Renders the ended scene into the framebuffer (showing tiles in the window as they finish).
 */
void srtDrawScene(void);

/*
 Shows the framebuffer in the window, rendering the ended scene first if `srtDrawScene` has
 not (so `srtEndScene(); srtPaintBuffer(); srtFlip();` and `srtEndScene(); srtDrawScene();
 srtPaintBuffer(); srtFlip();` both render once).
 */
void srtPaintBuffer(void);

/*
 Presents the window's buffer on screen.
 */
void srtFlip(void);

/*
 Writes the framebuffer (rendering the ended scene first if needed) to a `.png` or `.ppm`
 (or `.pfm`) file, atomically. Returns 1 on success, 0 on failure with
 `SRT_INVALID_VALUE` (null path, unknown extension, or the file cannot be written). The
 path's bytes are the file's name exactly (on Unix they need not be UTF-8).

 # Safety
 `path` is null or a NUL-terminated string.
 */
int srtSaveImage(const char *path);

/*
 Copies a `width`×`height` block of the framebuffer whose lower-left corner is (`x`, `y`)
 into `pixels`, as `glReadPixels` does: rows from the bottom up, `format` `SRT_RGBA` or
 `SRT_RGB`, `type` `SRT_UNSIGNED_BYTE` or `SRT_FLOAT` (values as they are, clamped to 0..1).
 Renders the ended scene first if needed. `SRT_INVALID_ENUM` for another format or type;
 `SRT_INVALID_VALUE` for a null buffer, a negative size or a block outside the image.

 **This call trusts the caller** that `pixels` has room for the block, as `glReadPixels`
 does; `srtReadnPixels` takes the buffer's size and refuses a short one.

 # Safety
 `pixels` is null or has room for `width * height * channels` values of the given type.
 */
void srtReadPixels(int x, int y, int width, int height, int format, int kind, void *pixels);

/*
 `srtReadPixels` with the size of `pixels` in bytes, as `glReadnPixels`: when the block
 (`width * height * channels * (1 or 4)` bytes) does not fit in `bufsize`, nothing is written
 and the error is `SRT_INVALID_OPERATION` (GL's code for it); otherwise as `srtReadPixels`.

 # Safety
 `pixels` is null or has room for `bufsize` bytes.
 */
void srtReadnPixels(int x, int y, int width, int height, int format, int kind, size_t bufsize, void *pixels);

/*
 Takes the first error since the last call (`SRT_NO_ERROR` when there was none).
 */
int srtGetError(void);

/*
 `sizeof(srtReal)` in the library: 8, or 4 when it was built with the `single` feature.
 */
int srtRealSize(void);

/*
 The clear colour (alpha 1).
 */
void srtClearColor3(srtReal r, srtReal g, srtReal b);

/*
 The clear colour with alpha.
 */
void srtClearColor4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 Lighting on (1, the default) or off (0: hits show the material's diffuse colour).
 */
void srtLightingEnabled(int enabled);

/*
 Super sampling on (1) or off (0, the default).
 */
void srtSuperSamplingEnabled(int enabled);

/*
 The super-sampling grid, `n`×`n` samples per pixel (1 to 16; 2 by default).
 */
void srtSuperSampling(int n);

/*
 Jittered super sampling from `seed` (0 goes back to the regular grid).
 */
void srtSuperSamplingJitter(int seed);

/*
 Adaptive super sampling with a POV-Ray threshold (sum of absolute RGB differences; 0.3 is
 POV-Ray's default); a negative threshold goes back to the regular grid.
 */
void srtSuperSamplingAdaptive(srtReal threshold);

/*
 The recursion depth limit (primary rays are depth 1; 6 by default).
 */
void srtMaxDepth(int depth);

/*
 Rendering threads (0: one per core, the default).
 */
void srtThreads(int n);

/*
 A perspective lens: vertical field of view in degrees, aspect, near clipping distance.
 */
void srtPerspective(srtReal fovy, srtReal aspect, srtReal near);

/*
 A `glFrustum` lens.
 */
void srtFrustum(srtReal left, srtReal right, srtReal bottom, srtReal top, srtReal near, srtReal far);

/*
 A `glOrtho` lens (parallel rays).
 */
void srtOrtho(srtReal left, srtReal right, srtReal bottom, srtReal top, srtReal near, srtReal far);

/*
 Sets the camera pose to look from the eye at the centre with the given up direction.
 */
void srtLookAt(srtReal eye_x, srtReal eye_y, srtReal eye_z, srtReal center_x, srtReal center_y, srtReal center_z, srtReal up_x, srtReal up_y, srtReal up_z);

/*
 Chooses the matrix stack: `SRT_MODELVIEW` or `SRT_PROJECTION` (the camera's pose).
 */
void srtMatrixMode(int mode);

/*
 Replaces the current matrix with the identity.
 */
void srtLoadIdentity(void);

/*
 Replaces the current matrix with a column-major one.

 # Safety
 `m` is null or points to 16 `srtReal`s.
 */
void srtLoadMatrix(const srtReal *m);

/*
 Multiplies the current matrix by a column-major one (`C = C · M`).

 # Safety
 `m` is null or points to 16 `srtReal`s.
 */
void srtMultMatrix(const srtReal *m);

/*
 `C = C · T(x, y, z)`.
 */
void srtTranslate(srtReal x, srtReal y, srtReal z);

/*
 `C = C · R(angle in degrees, axis)`.
 */
void srtRotate(srtReal angle, srtReal x, srtReal y, srtReal z);

/*
 `C = C · S(x, y, z)`.
 */
void srtScale(srtReal x, srtReal y, srtReal z);

/*
 Pushes a copy of the current matrix (32 deep).
 */
void srtPushMatrix(void);

/*
 Pops the current matrix.
 */
void srtPopMatrix(void);

/*
 Chooses which light (0 to 31) the light calls edit.
 */
void srtLightIndex(int index);

/*
 Turns light `index` on (light 0 is on at first).
 */
void srtEnableLight(int index);

/*
 Turns light `index` off.
 */
void srtDisableLight(int index);

/*
 The selected light's ambient intensity.
 */
void srtLightAmbient4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 The selected light's diffuse intensity.
 */
void srtLightDiffuse4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 The selected light's specular intensity.
 */
void srtLightSpecular4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 The selected light's position (a point light), transformed by the current modelview.
 */
void srtLightPosition3(srtReal x, srtReal y, srtReal z);

/*
 The selected light's homogeneous position; `w = 0` is a directional light.
 */
void srtLightPosition4(srtReal x, srtReal y, srtReal z, srtReal w);

/*
 The selected light's spot direction, transformed by the current modelview.
 */
void srtLightSpotDirection3(srtReal x, srtReal y, srtReal z);

/*
 The selected light's spot exponent (0 to 128).
 */
void srtLightSpotExponent(srtReal exponent);

/*
 The selected light's spot cutoff in degrees (0 to 90, or 180 for none).
 */
void srtLightSpotCutoff(srtReal degrees);

/*
 The selected light's constant, linear and quadratic attenuation.
 */
void srtLightAttenuation3(srtReal constant, srtReal linear, srtReal quadratic);

/*
 The scene ambient (0 by default; GL's is 0.2).
 */
void srtLightModelAmbient4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 Material ambient reflectance.
 */
void srtMatAmbient4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 Material diffuse reflectance (its alpha is the pixel's).
 */
void srtMatDiffuse4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 Material specular reflectance.
 */
void srtMatSpecular4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 Material emission.
 */
void srtMatEmission4(srtReal r, srtReal g, srtReal b, srtReal a);

/*
 Material shininess (0 to 128, OpenGL's range; `srtMatSpecularExponent` has no upper limit).
 */
void srtMatShininess(srtReal shininess);

/*
 Weight of the reflected ray.
 */
void srtMatReflectivity(srtReal reflectivity);

/*
 Weight of the refracted ray.
 */
void srtMatTransmission(srtReal transmission);

/*
 Index of refraction.
 */
void srtMatRefraction(srtReal index);

/*
 Which highlight the current material has: `SRT_BLINN_PHONG` (the default, OpenGL's) or
 `SRT_PHONG`; `SRT_INVALID_ENUM` for anything else. A program ported from the original SRT
 gets Blinn–Phong highlights (the original's specular term was neither model); the original's
 promise of "Phong illumination" is `srtMatSpecularModel(SRT_PHONG)`. For one exponent Phong's
 highlight is tighter: Blinn–Phong needs about four times the exponent to match it.
 */
void srtMatSpecularModel(int model);

/*
 The specular exponent without `srtMatShininess`'s limit of 128 (any value ≥ 0), for Phong
 highlights and for scenes that ask for more.
 */
void srtMatSpecularExponent(srtReal exponent);

/*
 The filter colour of transmitted light (each channel ≥ 0; white by default): the refracted
 ray is weighted by transmission × filter, and shadow rays through the surface are multiplied
 by it at each crossing (coloured glass; MTL's `Tf`, POV-Ray's `filter`).
 */
void srtMatFilter3(srtReal r, srtReal g, srtReal b);

/*
 Starts a scene.
 */
void srtBeginScene(void);

/*
 Ends the scene and builds its acceleration structure; the next `srtDrawScene`,
 `srtPaintBuffer` or `srtSaveImage` renders it.
 */
void srtEndScene(void);

/*
 A sphere.

 # Safety
 `center` is null or points to a valid `srtVector3`.
 */
void srtCreateSphere(const srtVector3 *center, srtReal radius);

/*
 A sphere from its centre's coordinates and radius.
 */
void srtCreateSphere4(srtReal x, srtReal y, srtReal z, srtReal radius);

/*
 A planar polygon of `count` ≥ 3 vertices (convex or concave, counter-clockwise front).

 # Safety
 `vertices` is null or points to `count` valid `srtVector3`s.
 */
void srtCreatePolygon(const srtVector3 *vertices, int count);

/*
 A box with a centre and half extents, turned about its centre by `orientation` (16
 column-major values, or null for none), placed by the modelview.

 # Safety
 `center` and `half_size` are null or valid; `orientation` is null or points to 16 values.
 */
void srtCreateBox(const srtVector3 *center, const srtVector3 *half_size, const srtReal *orientation);

/*
 Starts a primitive: `SRT_TRIANGLES`, `SRT_QUADS` or `SRT_POLYGON`.
 */
void srtBegin(int primitive);

/*
 Adds a vertex.
 */
void srtVertex3(srtReal x, srtReal y, srtReal z);

/*
 Sets the current normal (vertices after it are smooth shaded).
 */
void srtNormal3(srtReal x, srtReal y, srtReal z);

/*
 Sets the current texture coordinates.
 */
void srtTexCoord2(srtReal s, srtReal t);

/*
 Ends the primitive and creates its shapes.
 */
void srtEnd(void);

/*
 How the next `srtTexImage2D` textures wrap: `SRT_REPEAT` (the default) or `SRT_CLAMP`.
 */
void srtTexWrap(int mode);

/*
 Makes an image texture from `width`×`height` texels, rows from the bottom (t = 0) up, as
 `glTexImage2D`: `format` `SRT_RGBA` or `SRT_RGB`, `type` `SRT_UNSIGNED_BYTE` (0..255) or
 `SRT_FLOAT`. Returns its id (1 or more) for `srtBindTexture`, or 0 on error
 (`SRT_INVALID_ENUM` for a bad format or type, `SRT_INVALID_VALUE` for a null pointer, a
 size ≤ 0 or over 2^28 texels, or a NaN; `SRT_OUT_OF_MEMORY` when its 16 bytes a texel
 cannot be had).

 # Safety
 `pixels` is null or holds `width * height * channels` values of the given type.
 */
int srtTexImage2D(int width, int height, int format, int kind, const void *pixels);

/*
 Makes a checker texture of two colours with `squares` squares per unit of texture
 coordinate; returns its id, or 0 on error.
 */
int srtCheckerTexture(srtReal r0, srtReal g0, srtReal b0, srtReal r1, srtReal g1, srtReal b1, srtReal squares);

/*
 Makes texture `id` modulate the current material's ambient and diffuse colours (GL's
 MODULATE); 0 unbinds. `SRT_INVALID_VALUE` for an id not made.
 */
void srtBindTexture(int id);

#ifdef __cplusplus
}
#endif
#endif /* SRT_H */
