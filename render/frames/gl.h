/* gl — an off-screen OpenGL context that draws into a framebuffer of its own.
 *
 * pdr_gl_create() makes a context of at least OpenGL 3.3 core (GLSL 330) and
 * a width x height RGBA8 framebuffer object, 'samples'-times multisampled
 * when samples > 1.  pdr_gl_begin() binds that framebuffer with a full-frame
 * viewport; pdr_gl_read() resolves it and copies the pixels out as RGBA8 rows
 * top-down.  Drawing code gets its entry points from pdr_gl_proc() and never
 * sees the backend: OSMesa (gl_osmesa.c) now, an EGL surfaceless backend
 * later, behind gl_backend.h.  A context belongs to one thread at a time.
 * Functions return 0 or a negative errno-style code, with a message in err.
 */
#ifndef PDR_GL_H
#define PDR_GL_H

#include <stddef.h>
#include <stdint.h>

typedef struct pdr_gl pdr_gl;

typedef struct pdr_gl_settings {
    int width, height;   // framebuffer size, px
    int samples;         // MSAA samples per pixel; <= 1 draws single-sampled
} pdr_gl_settings;

typedef void (*pdr_gl_fn)(void);

void pdr_gl_default_settings(pdr_gl_settings* s);
/* Creates the context, makes it current in the calling thread and binds the
 * framebuffer.  Asking for more samples than the driver has clamps to its
 * maximum (pdr_gl_samples() tells). */
int  pdr_gl_create(pdr_gl** gl, const pdr_gl_settings* s, char* err, size_t errlen);
int  pdr_gl_make_current(pdr_gl* gl);
/* Binds the drawing framebuffer and sets a full-frame viewport. */
int  pdr_gl_begin(pdr_gl* gl);
/* Waits for drawing, resolves and copies width x height pixels into rgba,
 * rows top-down, `stride` bytes apart (a multiple of 4, >= 4*width). */
int  pdr_gl_read(pdr_gl* gl, uint8_t* rgba, int stride, char* err, size_t errlen);
/* A GL entry point of the current context, NULL if absent. */
pdr_gl_fn   pdr_gl_proc(const pdr_gl* gl, const char* name);
int         pdr_gl_samples(const pdr_gl* gl);
void        pdr_gl_size(const pdr_gl* gl, int* width, int* height);
const char* pdr_gl_renderer(const pdr_gl* gl);   // "backend: GL_RENDERER, GL_VERSION"
/* The three apart, for the environment fingerprint: "OSMesa" or "EGL", and
 * the driver's GL_RENDERER and GL_VERSION strings (owned by gl). */
void pdr_gl_info(const pdr_gl* gl, const char** backend, const char** renderer, const char** version);
void pdr_gl_destroy(pdr_gl* gl);

#endif
