#include "frames/scene.h"

#include <GL/glcorearb.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PDR_SCENE_FNS(X)                                                \
    X(PFNGLGETERRORPROC, GetError)                                      \
    X(PFNGLCLEARCOLORPROC, ClearColor)                                  \
    X(PFNGLCLEARPROC, Clear)                                            \
    X(PFNGLENABLEPROC, Enable)                                          \
    X(PFNGLDISABLEPROC, Disable)                                        \
    X(PFNGLSCISSORPROC, Scissor)                                        \
    X(PFNGLBLENDFUNCPROC, BlendFunc)                                    \
    X(PFNGLBLENDEQUATIONPROC, BlendEquation)                            \
    X(PFNGLCREATESHADERPROC, CreateShader)                              \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                              \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                            \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                      \
    X(PFNGLDELETESHADERPROC, DeleteShader)                              \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                            \
    X(PFNGLATTACHSHADERPROC, AttachShader)                              \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                              \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                    \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                            \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                  \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                  \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                    \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                                    \
    X(PFNGLUNIFORM3FPROC, Uniform3f)                                    \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                        \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                  \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                        \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                  \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                            \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                  \
    X(PFNGLBUFFERDATAPROC, BufferData)                                  \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)        \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                \
    X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)                \
    X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)               \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)

typedef struct scene_fns {
#define X(type, name) type name;
    PDR_SCENE_FNS(X)
#undef X
} scene_fns;

/* One capsule (a == b: a disc) per instance; the vertex shader makes its quad. */
typedef struct shape {
    float seg[4];     // a.x, a.y, b.x, b.y, px (top-left origin)
    float form[4];    // radius px, outline width px, opacity at a, opacity at b
    float fill[4];    // RGBA
    float edge[4];    // RGBA
} shape;

struct pdr_scene {
    pdr_gl*         gl;            // context (not owned)
    pdr_scene_style st;            // style
    int             width, height; // frame, px
    double          xmin, xmax, ymin, ymax;  // data window
    int             bx, by, bw, bh;          // its box, px, top-left origin
    GLuint          prog, vao, vbo;
    GLint           u_frame, u_over, u_background, u_expanded;
    shape*          buf;           // instances of one draw (cap)
    int             cap;
    shape*          xbuf;          // the same, six vertices each (6 xcap)
    int             xcap;
    double*         px;            // chain points in pixels (2*pxcap)
    int             pxcap;
    scene_fns       f;
};

static const char* vs_src =
    "#version 330 core\n"
    "layout(location = 0) in vec4 seg;\n"
    "layout(location = 1) in vec4 form;\n"
    "layout(location = 2) in vec4 fill;\n"
    "layout(location = 3) in vec4 edge;\n"
    "uniform vec2 frame;\n"
    "uniform int expanded;\n"
    "out vec2 px;\n"
    "flat out vec4 v_seg, v_form, v_fill, v_edge;\n"
    "void main() {\n"
    /* instanced: a strip of 4 corners; expanded: two triangles of 6 */
    "    int v = expanded != 0 ? int[6](0, 1, 2, 2, 1, 3)[gl_VertexID % 6] : gl_VertexID;\n"
    "    vec2 c = vec2((v & 1) != 0 ? 1.0 : -1.0, (v & 2) != 0 ? 1.0 : -1.0);\n"
    "    vec2 d = seg.zw - seg.xy;\n"
    "    float l = length(d);\n"
    "    vec2 u = l > 1e-4 ? d / l : vec2(1.0, 0.0);\n"
    "    vec2 n = vec2(-u.y, u.x);\n"
    /* one and a half pixels beyond the radius hold the antialiased rim */
    "    float ext = form.x + 1.5;\n"
    "    vec2 p = (c.x < 0.0 ? seg.xy : seg.zw) + u * (c.x * ext) + n * (c.y * ext);\n"
    "    px = p;\n"
    "    v_seg = seg; v_form = form; v_fill = fill; v_edge = edge;\n"
    "    gl_Position = vec4(p.x / frame.x * 2.0 - 1.0, 1.0 - p.y / frame.y * 2.0, 0.0, 1.0);\n"
    "}\n";

static const char* fs_src =
    "#version 330 core\n"
    "in vec2 px;\n"
    "flat in vec4 v_seg, v_form, v_fill, v_edge;\n"
    "uniform int over;\n"
    "uniform vec3 background;\n"
    "out vec4 color;\n"
    "void main() {\n"
    "    vec2 pa = px - v_seg.xy, ba = v_seg.zw - v_seg.xy;\n"
    "    float bb = dot(ba, ba);\n"
    "    float h = bb > 0.0 ? clamp(dot(pa, ba) / bb, 0.0, 1.0) : 0.0;\n"
    "    float d = length(pa - ba * h) - v_form.x;\n"
    "    float cover = clamp(0.5 - d, 0.0, 1.0);\n"
    "    float rim = clamp(d + v_form.y + 0.5, 0.0, 1.0);\n"
    "    vec4 c = mix(v_fill, v_edge, rim);\n"
    "    float a = c.a * cover * mix(v_form.z, v_form.w, h);\n"
    /* 'over': the colour already composited on the background, for MIN/MAX
       blending, which keeps the most opaque of overlapping fragments */
    "    if (over != 0) color = vec4(mix(background, c.rgb, a), 1.0);\n"
    "    else color = vec4(c.rgb * a, a);\n"
    "}\n";

void pdr_scene_default_style(pdr_scene_style* st)
{
    const pdr_scene_style d = {
        .background = { 1.0f, 1.0f, 1.0f, 1.0f },
        .bar = { 0.200f, 0.290f, 0.369f, 1.0f },
        .bar_edge = { 0.110f, 0.165f, 0.216f, 1.0f },
        .mass = { 0.894f, 0.341f, 0.180f, 1.0f },
        .mass_edge = { 0.560f, 0.180f, 0.090f, 1.0f },
        .pivot = { 0.110f, 0.110f, 0.120f, 1.0f },
        .pivot_hole = { 1.0f, 1.0f, 1.0f, 1.0f },
        .trail = { 0.122f, 0.467f, 0.706f, 0.85f },
        .bar_width = 0.018,
        .mass_radius = 0.030,
        .pivot_radius = 0.020,
        .trail_width = 0.008,
        .edge_width = 0.005,
        .trail_smooth = 6,
    };
    *st = d;
}

static GLuint compile(scene_fns* f, GLenum type, const char* src, char* err, size_t errlen)
{
    GLuint s = f->CreateShader(type);
    f->ShaderSource(s, 1, &src, NULL);
    f->CompileShader(s);
    GLint okc = 0;
    f->GetShaderiv(s, GL_COMPILE_STATUS, &okc);
    if (!okc) {
        char log[512] = "";
        f->GetShaderInfoLog(s, sizeof log, NULL, log);
        if (err) snprintf(err, errlen, "GL: shader does not compile: %s", log);
        f->DeleteShader(s);
        return 0;
    }
    return s;
}

int pdr_scene_create(pdr_scene** out, pdr_gl* gl, const pdr_scene_style* st,
                     char* err, size_t errlen)
{
    *out = NULL;
    pdr_scene* sc = calloc(1, sizeof(*sc));
    if (!sc) return -ENOMEM;
    int r = -EIO;
    sc->gl = gl;
    if (st) sc->st = *st;
    else pdr_scene_default_style(&sc->st);
    if (sc->st.trail_smooth < 1) sc->st.trail_smooth = 1;
    pdr_gl_size(gl, &sc->width, &sc->height);
    pdr_scene_set_view(sc, -1, 1, -1, 1, 0, 0, sc->width, sc->height);
    scene_fns* f = &sc->f;
    const char* missing = NULL;
#define X(type, name)                                                    \
    f->name = (type)pdr_gl_proc(gl, "gl" #name);                         \
    if (!f->name && !missing) missing = "gl" #name;
    PDR_SCENE_FNS(X)
#undef X
    if (missing) {
        if (err) snprintf(err, errlen, "GL: entry point %s missing", missing);
        r = -ENOSYS;
        goto fail;
    }
    GLuint vs = compile(f, GL_VERTEX_SHADER, vs_src, err, errlen);
    GLuint fs = vs ? compile(f, GL_FRAGMENT_SHADER, fs_src, err, errlen) : 0;
    if (!fs) {
        if (vs) f->DeleteShader(vs);
        goto fail;
    }
    sc->prog = f->CreateProgram();
    f->AttachShader(sc->prog, vs);
    f->AttachShader(sc->prog, fs);
    f->LinkProgram(sc->prog);
    f->DeleteShader(vs);
    f->DeleteShader(fs);
    GLint linked = 0;
    f->GetProgramiv(sc->prog, GL_LINK_STATUS, &linked);
    if (!linked) {
        char log[512] = "";
        f->GetProgramInfoLog(sc->prog, sizeof log, NULL, log);
        if (err) snprintf(err, errlen, "GL: shaders do not link: %s", log);
        goto fail;
    }
    sc->u_frame = f->GetUniformLocation(sc->prog, "frame");
    sc->u_over = f->GetUniformLocation(sc->prog, "over");
    sc->u_background = f->GetUniformLocation(sc->prog, "background");
    sc->u_expanded = f->GetUniformLocation(sc->prog, "expanded");
    f->GenVertexArrays(1, &sc->vao);
    f->GenBuffers(1, &sc->vbo);
    f->BindVertexArray(sc->vao);
    f->BindBuffer(GL_ARRAY_BUFFER, sc->vbo);
    for (GLuint i = 0; i < 4; i++) {
        f->EnableVertexAttribArray(i);
        f->VertexAttribPointer(i, 4, GL_FLOAT, GL_FALSE, sizeof(shape),
                               (const void*)(i * 4 * sizeof(float)));
        f->VertexAttribDivisor(i, 1);
    }
    GLenum e = f->GetError();
    if (e != GL_NO_ERROR) {
        if (err) snprintf(err, errlen, "GL: error 0x%x while setting up the scene", (unsigned)e);
        goto fail;
    }
    *out = sc;
    return 0;
fail:
    pdr_scene_destroy(sc);
    return r;
}

void pdr_scene_set_view(pdr_scene* sc, double xmin, double xmax, double ymin, double ymax,
                        int bx, int by, int bw, int bh)
{
    sc->xmin = xmin;
    sc->xmax = xmax;
    sc->ymin = ymin;
    sc->ymax = ymax;
    sc->bx = bx;
    sc->by = by;
    sc->bw = bw > 0 ? bw : 1;
    sc->bh = bh > 0 ? bh : 1;
}

static void to_px(const pdr_scene* sc, double x, double y, double* px, double* py)
{
    *px = sc->bx + (x - sc->xmin) / (sc->xmax - sc->xmin) * sc->bw;
    *py = sc->by + (sc->ymax - y) / (sc->ymax - sc->ymin) * sc->bh;
}

static int reserve(pdr_scene* sc, int n)
{
    if (n <= sc->cap) return 0;
    int cap = sc->cap ? sc->cap : 16;
    while (cap < n) cap *= 2;
    shape* b = realloc(sc->buf, sizeof(shape) * (size_t)cap);
    if (!b) return -ENOMEM;
    sc->buf = b;
    sc->cap = cap;
    return 0;
}

static void put(shape* s, double ax, double ay, double bx, double by, double radius,
                double edge_w, double alpha_a, double alpha_b, const float* fill,
                const float* edge)
{
    s->seg[0] = (float)ax;
    s->seg[1] = (float)ay;
    s->seg[2] = (float)bx;
    s->seg[3] = (float)by;
    s->form[0] = (float)radius;
    s->form[1] = (float)edge_w;
    s->form[2] = (float)alpha_a;
    s->form[3] = (float)alpha_b;
    memcpy(s->fill, fill, sizeof s->fill);
    memcpy(s->edge, edge, sizeof s->edge);
}

/* Centripetal Catmull-Rom (Barry-Goldman) through p1..p2 at u in [0,1];
 * centripetal knots never loop or cusp, unlike the uniform spline. */
static void catmull_rom(const double* p0, const double* p1, const double* p2,
                        const double* p3, double u, double* out)
{
    double d01 = sqrt(hypot(p1[0] - p0[0], p1[1] - p0[1]));
    double d12 = sqrt(hypot(p2[0] - p1[0], p2[1] - p1[1]));
    double d23 = sqrt(hypot(p3[0] - p2[0], p3[1] - p2[1]));
    // Coincident neighbours (a chain at rest, the ends of the trail) would
    // divide by zero; a tiny knot spacing degrades gracefully to a line.
    double eps = 1e-6;
    if (d12 < eps) {
        out[0] = p1[0] + (p2[0] - p1[0]) * u;
        out[1] = p1[1] + (p2[1] - p1[1]) * u;
        return;
    }
    if (d01 < eps) d01 = d12;
    if (d23 < eps) d23 = d12;
    double t0 = 0, t1 = d01, t2 = t1 + d12, t3 = t2 + d23;
    double t = t1 + (t2 - t1) * u;
    for (int k = 0; k < 2; k++) {
        double a1 = (t1 - t) / (t1 - t0) * p0[k] + (t - t0) / (t1 - t0) * p1[k];
        double a2 = (t2 - t) / (t2 - t1) * p1[k] + (t - t1) / (t2 - t1) * p2[k];
        double a3 = (t3 - t) / (t3 - t2) * p2[k] + (t - t2) / (t3 - t2) * p3[k];
        double b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
        double b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
        out[k] = (t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2;
    }
}

static double fade(double age, double len)
{
    double a = 1.0 - age / len;
    return a < 0 ? 0 : a > 1 ? 1 : a;
}

/* A chain's own colour (RGBA, or NULL: the style's) at alpha a, and a
 * darker shade of it for outlines. */
static void tint(const float* c, float a, float shade, float* out)
{
    for (int k = 0; k < 3; k++) out[k] = c[k] * shade;
    out[3] = a;
}

/* Trail segments of chain c appended to sc->buf from index n0; returns the
 * new count or a negative code. */
static int build_trail(pdr_scene* sc, const pdr_chain* c, double side, int n0)
{
    int nseg = c->ntrail - 1, sub = sc->st.trail_smooth, ntr = c->ntrails > 1 ? c->ntrails : 1;
    if (nseg < 1 || !(c->trail_fade > 0)) return n0;
    if (nseg > (1 << 30) / sub / ntr || n0 > (1 << 30) - nseg * sub * ntr) return -EINVAL;
    int r = reserve(sc, n0 + nseg * sub * ntr);
    if (r < 0) return r;
    const pdr_scene_style* st = &sc->st;
    float col[4];
    if (c->color) tint(c->color, st->trail[3], 1.0f, col);
    else memcpy(col, st->trail, sizeof col);
    double radius = 0.5 * st->trail_width * side;
    int n = n0;
    for (int tr = 0; tr < ntr; tr++)
    for (int i = 0; i < nseg; i++) {
        const double* xy = c->trail_xy + 2 * (size_t)tr * (size_t)c->ntrail;
        double p[4][2];
        for (int j = 0; j < 4; j++) {
            int k = i - 1 + j;
            k = k < 0 ? 0 : k > nseg ? nseg : k;
            to_px(sc, xy[2 * k], xy[2 * k + 1], &p[j][0], &p[j][1]);
        }
        double age0 = c->trail_age[i], age1 = c->trail_age[i + 1];
        double prev[2] = { p[1][0], p[1][1] };
        for (int s = 1; s <= sub; s++) {
            double u = (double)s / sub, q[2];
            if (s == sub) {
                q[0] = p[2][0];
                q[1] = p[2][1];
            } else {
                catmull_rom(p[0], p[1], p[2], p[3], u, q);
            }
            double aa = fade(age0 + (age1 - age0) * (s - 1) / sub, c->trail_fade);
            double ab = fade(age0 + (age1 - age0) * u, c->trail_fade);
            if (aa > 0 || ab > 0)
                put(&sc->buf[n++], prev[0], prev[1], q[0], q[1], radius, 0, aa, ab, col, col);
            prev[0] = q[0];
            prev[1] = q[1];
        }
    }
    return n;
}

/* Bars and discs of chain c appended from index n0 (its pivot ring too
 * when pivot is set); returns the new count or a negative code. */
static int build_chain(pdr_scene* sc, const pdr_chain* c, double side, int n0, int pivot)
{
    int np = c->npoint;
    int r = reserve(sc, n0 + 2 * np);
    if (r < 0) return r;
    const pdr_scene_style* st = &sc->st;
    float bar[4], bar_edge[4], mass[4], mass_edge[4];
    if (c->color) {
        tint(c->color, 1.0f, 1.0f, bar);
        tint(c->color, 1.0f, 0.55f, bar_edge);
        tint(c->color, 1.0f, 1.0f, mass);
        tint(c->color, 1.0f, 0.55f, mass_edge);
    } else {
        memcpy(bar, st->bar, sizeof bar);
        memcpy(bar_edge, st->bar_edge, sizeof bar_edge);
        memcpy(mass, st->mass, sizeof mass);
        memcpy(mass_edge, st->mass_edge, sizeof mass_edge);
    }
    double bar_r = 0.5 * st->bar_width * side, mass_r = st->mass_radius * side;
    double piv_r = st->pivot_radius * side, edge = st->edge_width * side;
    if (np > sc->pxcap) {
        double* p = realloc(sc->px, sizeof(double) * 2 * (size_t)np);
        if (!p) return -ENOMEM;
        sc->px = p;
        sc->pxcap = np;
    }
    double (*pt)[2] = (double (*)[2])sc->px;
    for (int i = 0; i < np; i++) to_px(sc, c->xy[2 * i], c->xy[2 * i + 1], &pt[i][0], &pt[i][1]);
    int n = n0;
    for (int i = 1; i < np; i++)
        put(&sc->buf[n++], pt[i - 1][0], pt[i - 1][1], pt[i][0], pt[i][1], bar_r,
            edge < bar_r ? edge * 0.6 : 0, 1, 1, bar, bar_edge);
    // The pivot ring: its outline is the ring, its fill the hole.
    if (pivot)
        put(&sc->buf[n++], pt[0][0], pt[0][1], pt[0][0], pt[0][1], piv_r, 0.45 * piv_r, 1, 1,
            st->pivot_hole, st->pivot);
    for (int i = 1; i < np; i++) {
        double ri = c->radius ? mass_r * c->radius[i - 1] : mass_r;
        put(&sc->buf[n++], pt[i][0], pt[i][1], pt[i][0], pt[i][1], ri, edge < 0.5 * ri ? edge : 0.5 * ri,
            1, 1, mass, mass_edge);
    }
    return n;
}

/* -1: every trail channel darker than the background (MIN keeps the most
 * opaque fragment), +1: every one lighter (MAX), 0: neither. */
static int trail_order(const pdr_scene_style* st)
{
    int below = 1, above = 1;
    for (int k = 0; k < 3; k++) {
        if (st->trail[k] > st->background[k]) below = 0;
        if (st->trail[k] < st->background[k]) above = 0;
    }
    return below ? -1 : above ? 1 : 0;
}

/* Many small shapes (an ensemble's trails) are drawn as plain triangles,
 * each shape's attributes repeated on its six vertices: Mesa's software
 * rasterisers set up an instanced draw per instance, which costs more than
 * the pixels of a short trail segment.  One chain keeps the instanced
 * strip (the same pixels either way; its frames stay byte for byte). */
static int draw_buf(pdr_scene* sc, int n, int expanded)
{
    scene_fns* f = &sc->f;
    if (!expanded) {
        f->Uniform1i(sc->u_expanded, 0);
        for (GLuint i = 0; i < 4; i++) f->VertexAttribDivisor(i, 1);
        f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(shape) * (size_t)n), sc->buf,
                      GL_STREAM_DRAW);
        f->DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, n);
        return 0;
    }
    if (n > sc->xcap) {
        if ((size_t)n > ((size_t)1 << 28)) return -ENOMEM;
        shape* b = realloc(sc->xbuf, sizeof(shape) * 6 * (size_t)n);
        if (!b) return -ENOMEM;
        sc->xbuf = b;
        sc->xcap = n;
    }
    for (int i = 0; i < n; i++)
        for (int v = 0; v < 6; v++) sc->xbuf[6 * (size_t)i + (size_t)v] = sc->buf[i];
    f->Uniform1i(sc->u_expanded, 1);
    for (GLuint i = 0; i < 4; i++) f->VertexAttribDivisor(i, 0);
    f->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(shape) * 6 * (size_t)n), sc->xbuf, GL_STREAM_DRAW);
    f->DrawArrays(GL_TRIANGLES, 0, 6 * n);
    return 0;
}

int pdr_scene_draw(pdr_scene* sc, const pdr_chain* c, char* err, size_t errlen)
{
    return pdr_scene_draw_chains(sc, c, 1, err, errlen);
}

int pdr_scene_draw_chains(pdr_scene* sc, const pdr_chain* chains, int nchain, char* err, size_t errlen)
{
    scene_fns* f = &sc->f;
    const pdr_scene_style* st = &sc->st;
    for (int k = 0; k < nchain; k++) {
        const pdr_chain* c = &chains[k];
        if (c->npoint < 1 || !c->xy || (c->ntrail > 0 && (!c->trail_xy || !c->trail_age))) {
            if (err) snprintf(err, errlen, "scene: empty chain");
            return -EINVAL;
        }
    }
    if (nchain < 1) {
        if (err) snprintf(err, errlen, "scene: no chain");
        return -EINVAL;
    }
    int r = pdr_gl_begin(sc->gl);
    if (r < 0) {
        if (err) snprintf(err, errlen, "GL: cannot bind the frame (error 0x%x)", (unsigned)-r);
        return -EIO;
    }
    double side = sc->bw < sc->bh ? sc->bw : sc->bh;
    f->Disable(GL_SCISSOR_TEST);
    f->ClearColor(st->background[0], st->background[1], st->background[2], st->background[3]);
    f->Clear(GL_COLOR_BUFFER_BIT);
    f->Enable(GL_SCISSOR_TEST);
    f->Scissor(sc->bx, sc->height - (sc->by + sc->bh), sc->bw, sc->bh);
    f->UseProgram(sc->prog);
    f->BindVertexArray(sc->vao);
    f->BindBuffer(GL_ARRAY_BUFFER, sc->vbo);
    f->Uniform2f(sc->u_frame, (float)sc->width, (float)sc->height);
    f->Uniform3f(sc->u_background, st->background[0], st->background[1], st->background[2]);
    f->Enable(GL_BLEND);

    // Every trail under every chain; chains in order, the last on top.
    int n = 0;
    for (int k = 0; k < nchain && n >= 0; k++) n = build_trail(sc, &chains[k], side, n);
    if (n < 0) goto fail_build;
    if (n > 0) {
        int order = trail_order(st);
        f->Uniform1i(sc->u_over, order != 0);
        if (order != 0) {
            f->BlendEquation(order < 0 ? GL_MIN : GL_MAX);
        } else {
            f->BlendEquation(GL_FUNC_ADD);
            f->BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
        }
        if ((n = draw_buf(sc, n, nchain > 1)) < 0) goto fail_build;
    }
    n = 0;
    for (int k = 0; k < nchain && n >= 0; k++) n = build_chain(sc, &chains[k], side, n, k == nchain - 1);
    if (n < 0) goto fail_build;
    f->Uniform1i(sc->u_over, 0);
    f->BlendEquation(GL_FUNC_ADD);
    f->BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    if ((n = draw_buf(sc, n, nchain > 1)) < 0) goto fail_build;
    f->Disable(GL_SCISSOR_TEST);
    GLenum e = f->GetError();
    if (e != GL_NO_ERROR) {
        if (err) snprintf(err, errlen, "GL: drawing failed (error 0x%x)", (unsigned)e);
        return -EIO;
    }
    return 0;
fail_build:
    if (err) snprintf(err, errlen, "scene: out of memory for %d chain%s of %d points", nchain,
                      nchain == 1 ? "" : "s", chains[0].npoint + chains[0].ntrail);
    return n;
}

void pdr_scene_destroy(pdr_scene* sc)
{
    if (!sc) return;
    scene_fns* f = &sc->f;
    if (f->DeleteProgram && sc->prog) f->DeleteProgram(sc->prog);
    if (f->DeleteBuffers && sc->vbo) f->DeleteBuffers(1, &sc->vbo);
    if (f->DeleteVertexArrays && sc->vao) f->DeleteVertexArrays(1, &sc->vao);
    free(sc->buf);
    free(sc->xbuf);
    free(sc->px);
    free(sc);
}
