/* gl_egl — the EGL surfaceless (EGL_MESA_platform_surfaceless) context
 * provider for gl.c, for Mesa >= 25.1 where OSMesa is gone.  No window
 * system and no surface: gl.c draws into its own framebuffer objects.
 */
#include "frames/gl_backend.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct egl_ctx {
    EGLDisplay dpy;   // the surfaceless display
    EGLContext ctx;   // GL >= 3.3 core
} egl_ctx;

static int egl_create(void** out, int width, int height, char* err, size_t errlen)
{
    (void)width;
    (void)height;
    *out = NULL;
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display) {
        if (err) snprintf(err, errlen, "EGL: eglGetPlatformDisplayEXT missing");
        return -ENODEV;
    }
    egl_ctx* c = calloc(1, sizeof(*c));
    if (!c) return -ENOMEM;
    c->dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major = 0, minor = 0;
    if (c->dpy == EGL_NO_DISPLAY || !eglInitialize(c->dpy, &major, &minor)) {
        if (err) snprintf(err, errlen, "EGL: no surfaceless display (0x%x)", eglGetError());
        free(c);
        return -ENODEV;
    }
    const EGLint attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION, 3,
        EGL_CONTEXT_MINOR_VERSION, 3,
        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
        EGL_NONE,
    };
    if (!eglBindAPI(EGL_OPENGL_API)
        || (c->ctx = eglCreateContext(c->dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs))
               == EGL_NO_CONTEXT
        || !eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx)) {
        if (err) snprintf(err, errlen, "EGL: cannot make a GL 3.3 core context (0x%x)",
                          eglGetError());
        if (c->ctx != EGL_NO_CONTEXT) eglDestroyContext(c->dpy, c->ctx);
        eglTerminate(c->dpy);
        free(c);
        return -ENODEV;
    }
    *out = c;
    return 0;
}

static int egl_make_current(void* ctx)
{
    egl_ctx* c = ctx;
    return eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx) ? 0 : -ENODEV;
}

static pdr_gl_fn egl_proc(void* ctx, const char* name)
{
    (void)ctx;
    return (pdr_gl_fn)eglGetProcAddress(name);
}

static void egl_destroy(void* ctx)
{
    egl_ctx* c = ctx;
    if (!c) return;
    if (eglGetCurrentContext() == c->ctx)
        eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(c->dpy, c->ctx);
    // No eglTerminate: the display is one per process and shared by every
    // context on it, so terminating it would pull the driver from under
    // any other live pdr_gl.
    free(c);
}

const pdr_gl_backend pdr_gl_backend_default = {
    .name = "EGL",
    .create = egl_create,
    .make_current = egl_make_current,
    .proc = egl_proc,
    .destroy = egl_destroy,
};
