/* gl_backend — what a context provider (OSMesa, EGL, ...) gives gl.c.
 *
 * A backend only makes a current GL >= 3.3 core context and looks up entry
 * points; gl.c owns the framebuffer objects, multisampling and readback, so a
 * new backend is one file that defines `pdr_gl_backend_default`.
 * Internal to render/; functions return 0 or a negative errno-style code.
 */
#ifndef PDR_GL_BACKEND_H
#define PDR_GL_BACKEND_H

#include <stddef.h>

#include "frames/gl.h"

typedef struct pdr_gl_backend {
    const char* name;                                        // e.g. "OSMesa"
    int       (*create)(void** ctx, int width, int height, char* err, size_t errlen);
    int       (*make_current)(void* ctx);
    pdr_gl_fn (*proc)(void* ctx, const char* name);
    void      (*destroy)(void* ctx);
} pdr_gl_backend;

extern const pdr_gl_backend pdr_gl_backend_default;

#endif
