#include "frames/gl.h"
#include "frames/gl_backend.h"

#include <GL/glcorearb.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The entry points this file uses, looked up once per context. */
#define PDR_GL_FNS(X)                                                   \
    X(PFNGLGETSTRINGPROC, GetString)                                    \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                \
    X(PFNGLGETERRORPROC, GetError)                                      \
    X(PFNGLVIEWPORTPROC, Viewport)                                      \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                  \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                        \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                  \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                        \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)        \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)          \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                      \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                      \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
    X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)

typedef struct gl_fns {
#define X(type, name) type name;
    PDR_GL_FNS(X)
#undef X
} gl_fns;

struct pdr_gl {
    const pdr_gl_backend* be;      // context provider
    void*    ctx;                  // its context
    int      width, height;        // px
    int      samples;              // samples per pixel of the drawing buffer (1 = none)
    GLuint   fbo_draw, rb_draw;    // where drawing goes (multisampled if samples > 1)
    GLuint   fbo_read, rb_read;    // single-sampled resolve target (== draw if samples == 1)
    uint8_t* row;                  // one row of scratch for the vertical flip (4*width)
    char     renderer[256];        // "backend: renderer, version"
    char     gl_renderer[128];     // GL_RENDERER ("llvmpipe (LLVM 15.0.6, 256 bits)")
    char     gl_version[128];      // GL_VERSION ("4.5 (Core Profile) Mesa 22.3.6")
    gl_fns   f;                    // entry points
};

void pdr_gl_default_settings(pdr_gl_settings* s)
{
    s->width = 700;
    s->height = 700;
    s->samples = 4;
}

pdr_gl_fn pdr_gl_proc(const pdr_gl* gl, const char* name)
{
    return gl->be->proc(gl->ctx, name);
}

int pdr_gl_samples(const pdr_gl* gl) { return gl->samples; }

void pdr_gl_size(const pdr_gl* gl, int* width, int* height)
{
    *width = gl->width;
    *height = gl->height;
}

const char* pdr_gl_renderer(const pdr_gl* gl) { return gl->renderer; }

void pdr_gl_info(const pdr_gl* gl, const char** backend, const char** renderer, const char** version)
{
    *backend = gl->be->name;
    *renderer = gl->gl_renderer;
    *version = gl->gl_version;
}

int pdr_gl_make_current(pdr_gl* gl) { return gl->be->make_current(gl->ctx); }

static int make_target(pdr_gl* gl, int samples, GLuint* fbo, GLuint* rb)
{
    gl_fns* f = &gl->f;
    f->GenFramebuffers(1, fbo);
    f->GenRenderbuffers(1, rb);
    f->BindRenderbuffer(GL_RENDERBUFFER, *rb);
    f->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_RGBA8,
                                      gl->width, gl->height);
    // The driver's memory running out is memory (ENOMEM), not an I/O error.
    if (f->GetError() == GL_OUT_OF_MEMORY) return -ENOMEM;
    f->BindFramebuffer(GL_FRAMEBUFFER, *fbo);
    f->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *rb);
    if (f->CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE) return 0;
    return f->GetError() == GL_OUT_OF_MEMORY ? -ENOMEM : -ENOTSUP;
}

int pdr_gl_create(pdr_gl** out, const pdr_gl_settings* s, char* err, size_t errlen)
{
    *out = NULL;
    if (s->width <= 0 || s->height <= 0) {
        if (err) snprintf(err, errlen, "GL: frame size %dx%d out of range", s->width, s->height);
        return -EINVAL;
    }
    pdr_gl* gl = calloc(1, sizeof(*gl));
    if (!gl) return -ENOMEM;
    gl->be = &pdr_gl_backend_default;
    gl->width = s->width;
    gl->height = s->height;
    int r = gl->be->create(&gl->ctx, s->width, s->height, err, errlen);
    if (r < 0) goto fail;
    const char* missing = NULL;
#define X(type, name)                                                    \
    gl->f.name = (type)gl->be->proc(gl->ctx, "gl" #name);               \
    if (!gl->f.name && !missing) missing = "gl" #name;
    PDR_GL_FNS(X)
#undef X
    if (missing) {
        if (err) snprintf(err, errlen, "GL: %s: entry point %s missing", gl->be->name, missing);
        r = -ENOSYS;
        goto fail;
    }
    GLint max_samples = 1, max_size = 0;
    gl->f.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    gl->f.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (s->width > max_size || s->height > max_size) {
        if (err) snprintf(err, errlen, "GL: frame size %dx%d exceeds the driver's limit %d",
                          s->width, s->height, max_size);
        r = -EINVAL;
        goto fail;
    }
    gl->samples = s->samples > 1 ? s->samples : 1;
    if (gl->samples > max_samples) gl->samples = max_samples > 1 ? max_samples : 1;
    gl->row = malloc((size_t)gl->width * 4);
    if (!gl->row) { r = -ENOMEM; goto fail; }
    r = make_target(gl, 1, &gl->fbo_read, &gl->rb_read);
    if (r == 0 && gl->samples > 1) r = make_target(gl, gl->samples, &gl->fbo_draw, &gl->rb_draw);
    if (r < 0) {
        if (err) snprintf(err, errlen, "GL: cannot make a %dx%d framebuffer with %d samples%s",
                          gl->width, gl->height, gl->samples, r == -ENOMEM ? ": out of memory" : "");
        goto fail;
    }
    if (gl->samples == 1) gl->fbo_draw = gl->fbo_read;
    const GLubyte* rend = gl->f.GetString(GL_RENDERER);
    const GLubyte* ver = gl->f.GetString(GL_VERSION);
    snprintf(gl->gl_renderer, sizeof gl->gl_renderer, "%s", rend ? (const char*)rend : "?");
    snprintf(gl->gl_version, sizeof gl->gl_version, "%s", ver ? (const char*)ver : "?");
    // a long renderer string is cut, not an error: it only labels the run
    if (snprintf(gl->renderer, sizeof gl->renderer, "%s: %s, %s", gl->be->name, gl->gl_renderer,
                 gl->gl_version) >= (int)sizeof gl->renderer)
        gl->renderer[sizeof gl->renderer - 1] = '\0';
    r = pdr_gl_begin(gl);
    if (r < 0) {
        if (err) snprintf(err, errlen, "GL: error 0x%x while setting up", (unsigned)-r);
        goto fail;
    }
    *out = gl;
    return 0;
fail:
    pdr_gl_destroy(gl);
    return r;
}

int pdr_gl_begin(pdr_gl* gl)
{
    gl->f.BindFramebuffer(GL_FRAMEBUFFER, gl->fbo_draw);
    gl->f.Viewport(0, 0, gl->width, gl->height);
    GLenum e = gl->f.GetError();
    return e == GL_NO_ERROR ? 0 : -(int)e;
}

int pdr_gl_read(pdr_gl* gl, uint8_t* rgba, int stride, char* err, size_t errlen)
{
    gl_fns* f = &gl->f;
    if (stride % 4 != 0 || stride < 4 * gl->width) {
        if (err) snprintf(err, errlen, "GL: readback stride %d unusable for width %d", stride,
                          gl->width);
        return -EINVAL;
    }
    if (gl->samples > 1) {
        f->BindFramebuffer(GL_READ_FRAMEBUFFER, gl->fbo_draw);
        f->BindFramebuffer(GL_DRAW_FRAMEBUFFER, gl->fbo_read);
        f->BlitFramebuffer(0, 0, gl->width, gl->height, 0, 0, gl->width, gl->height,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    // glReadPixels into client memory is synchronous, so no glFinish is
    // needed (OSMesa's own buffer is never read).
    f->BindFramebuffer(GL_READ_FRAMEBUFFER, gl->fbo_read);
    f->PixelStorei(GL_PACK_ALIGNMENT, 4);
    f->PixelStorei(GL_PACK_ROW_LENGTH, stride / 4);
    f->ReadPixels(0, 0, gl->width, gl->height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    f->PixelStorei(GL_PACK_ROW_LENGTH, 0);
    f->BindFramebuffer(GL_FRAMEBUFFER, gl->fbo_draw);
    GLenum e = f->GetError();
    if (e != GL_NO_ERROR) {
        if (err) snprintf(err, errlen, "GL: readback failed (error 0x%x)", (unsigned)e);
        return -EIO;
    }
    // GL rows run bottom-up.
    size_t n = (size_t)gl->width * 4;
    for (int y = 0; y < gl->height / 2; y++) {
        uint8_t* a = rgba + (size_t)y * (size_t)stride;
        uint8_t* b = rgba + (size_t)(gl->height - 1 - y) * (size_t)stride;
        memcpy(gl->row, a, n);
        memcpy(a, b, n);
        memcpy(b, gl->row, n);
    }
    return 0;
}

void pdr_gl_destroy(pdr_gl* gl)
{
    if (!gl) return;
    if (gl->ctx && gl->f.DeleteFramebuffers && gl->be->make_current(gl->ctx) == 0) {
        if (gl->fbo_draw && gl->fbo_draw != gl->fbo_read) gl->f.DeleteFramebuffers(1, &gl->fbo_draw);
        if (gl->fbo_read) gl->f.DeleteFramebuffers(1, &gl->fbo_read);
        if (gl->rb_draw) gl->f.DeleteRenderbuffers(1, &gl->rb_draw);
        if (gl->rb_read) gl->f.DeleteRenderbuffers(1, &gl->rb_read);
    }
    if (gl->ctx) gl->be->destroy(gl->ctx);
    free(gl->row);
    free(gl);
}
