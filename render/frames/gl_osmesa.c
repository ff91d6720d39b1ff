/* gl_osmesa — the OSMesa (llvmpipe) context provider for gl.c.
 *
 * OSMesa was removed from Mesa 25.1; an EGL surfaceless provider replaces
 * this file then.  Drawing happens in gl.c's framebuffer objects, so the
 * OSMesa colour buffer is only a placeholder the API insists on.
 */
#include "frames/gl_backend.h"

#include <GL/osmesa.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct osm_ctx {
    OSMesaContext ctx;          // the context
    uint32_t      pixel;        // the 1x1 window-system buffer (unused by drawing)
} osm_ctx;

static int osm_create(void** out, int width, int height, char* err, size_t errlen)
{
    (void)width;
    (void)height;
    *out = NULL;
    osm_ctx* c = calloc(1, sizeof(*c));
    if (!c) return -ENOMEM;
    // GL 3.3 core is enough for the shaders; llvmpipe gives 4.5 core.
    const int attribs[] = {
        OSMESA_FORMAT, OSMESA_RGBA,
        OSMESA_DEPTH_BITS, 0,
        OSMESA_STENCIL_BITS, 0,
        OSMESA_ACCUM_BITS, 0,
        OSMESA_PROFILE, OSMESA_CORE_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 3,
        OSMESA_CONTEXT_MINOR_VERSION, 3,
        0,
    };
    c->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!c->ctx) {
        if (err) snprintf(err, errlen, "OSMesa: cannot create a GL 3.3 core context");
        free(c);
        return -ENODEV;
    }
    if (!OSMesaMakeCurrent(c->ctx, &c->pixel, GL_UNSIGNED_BYTE, 1, 1)) {
        if (err) snprintf(err, errlen, "OSMesa: cannot make the context current");
        OSMesaDestroyContext(c->ctx);
        free(c);
        return -ENODEV;
    }
    *out = c;
    return 0;
}

static int osm_make_current(void* ctx)
{
    osm_ctx* c = ctx;
    return OSMesaMakeCurrent(c->ctx, &c->pixel, GL_UNSIGNED_BYTE, 1, 1) ? 0 : -ENODEV;
}

static pdr_gl_fn osm_proc(void* ctx, const char* name)
{
    (void)ctx;
    return (pdr_gl_fn)OSMesaGetProcAddress(name);
}

static void osm_destroy(void* ctx)
{
    osm_ctx* c = ctx;
    if (!c) return;
    if (OSMesaGetCurrentContext() == c->ctx) OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(c->ctx);
    free(c);
}

const pdr_gl_backend pdr_gl_backend_default = {
    .name = "OSMesa",
    .create = osm_create,
    .make_current = osm_make_current,
    .proc = osm_proc,
    .destroy = osm_destroy,
};
