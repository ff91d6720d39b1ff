/* gl + scene: a synthetic chain drawn off-screen; colours where the masses,
 * bars, pivot and trail are, the background elsewhere, orientation,
 * repeatability, MSAA, and a PNG round trip. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "frames/gl.h"
#include "io/pngio.h"
#include "frames/scene.h"
#include "tap.h"

enum { W = 400, H = 300, BX = 40, BY = 20, BW = 320, BH = 240 };
static const double XMIN = -2, XMAX = 2, YMIN = -1.5, YMAX = 1.5;

/* data coordinates of the centre of pixel (px, py) */
static double dx(int px) { return XMIN + (px + 0.5 - BX) / BW * (XMAX - XMIN); }
static double dy(int py) { return YMAX - (py + 0.5 - BY) / BH * (YMAX - YMIN); }

static const uint8_t* at(const uint8_t* img, int x, int y) { return img + 4 * ((size_t)y * W + x); }

static int near(const uint8_t* p, const float* c, double a, int tol)
{
    // c composited over white with opacity a
    for (int k = 0; k < 3; k++) {
        double want = 255.0 * (c[k] * a + 1.0 * (1 - a));
        if (fabs(p[k] - want) > tol) return 0;
    }
    return p[3] == 255;
}

static int render(int samples, const pdr_chain* c, uint8_t* out, char* err, size_t errlen)
{
    pdr_gl_settings gs = { .width = W, .height = H, .samples = samples };
    pdr_gl* gl = NULL;
    pdr_scene* sc = NULL;
    int r = pdr_gl_create(&gl, &gs, err, errlen);
    if (r == 0) r = pdr_scene_create(&sc, gl, NULL, err, errlen);
    if (r == 0) {
        pdr_scene_set_view(sc, XMIN, XMAX, YMIN, YMAX, BX, BY, BW, BH);
        r = pdr_scene_draw(sc, c, err, errlen);
    }
    if (r == 0) r = pdr_gl_read(gl, out, 4 * W, err, errlen);
    pdr_scene_destroy(sc);
    pdr_gl_destroy(gl);
    return r;
}

int main(void)
{
    pdr_scene_style st;
    pdr_scene_default_style(&st);
    // pivot, a bar to the right, a bar down (y up in data, so down in the image)
    int p0x = 200, p0y = 140, p1x = 280, p1y = 140, p2x = 280, p2y = 220;
    double xy[6] = { dx(p0x), dy(p0y), dx(p1x), dy(p1y), dx(p2x), dy(p2y) };
    // a vertical trail at x = 100 px: age 2 s at the top, 0 at the bottom
    int tx = 100, ty0 = 40, ty1 = 120, ty2 = 200;
    double txy[6] = { dx(tx), dy(ty0), dx(tx), dy(ty1), dx(tx), dy(ty2) };
    double tage[3] = { 2.0, 1.0, 0.0 };
    pdr_chain c = { .npoint = 3, .xy = xy, .ntrail = 3, .trail_xy = txy, .trail_age = tage,
                    .trail_fade = 2.0 };
    size_t bytes = (size_t)W * H * 4;
    uint8_t* a = malloc(bytes);
    uint8_t* b = malloc(bytes);
    uint8_t* m = malloc(bytes);
    char err[512] = "";

    int r = render(1, &c, a, err, sizeof err);
    ok(r == 0, "single-sampled render (%d: %s)", r, err);
    const float white[4] = { 1, 1, 1, 1 };
    ok(near(at(a, 5, 5), white, 1, 0), "outside the box: background");
    ok(near(at(a, 60, 280), white, 1, 0), "inside the box, away from the chain: background");
    ok(near(at(a, p2x, p2y), st.mass, 1, 1), "mass at P2 (%d,%d): mass colour (%d,%d,%d)", p2x,
       p2y, at(a, p2x, p2y)[0], at(a, p2x, p2y)[1], at(a, p2x, p2y)[2]);
    ok(near(at(a, p1x, p1y), st.mass, 1, 1), "mass at P1: mass colour");
    ok(near(at(a, 240, 140), st.bar, 1, 1), "middle of bar 1: bar colour (%d,%d,%d)",
       at(a, 240, 140)[0], at(a, 240, 140)[1], at(a, 240, 140)[2]);
    ok(near(at(a, 280, 180), st.bar, 1, 1), "middle of bar 2 (below P1 in the image): bar colour");
    ok(near(at(a, 280, 100), white, 1, 0), "mirror position above P1: background (rows top-down)");
    ok(near(at(a, p0x, p0y), st.pivot_hole, 1, 1), "pivot centre: the ring's hole");
    int ring = (int)lround(0.8 * st.pivot_radius * BH);
    ok(near(at(a, p0x - ring, p0y), st.pivot, 1, 2), "pivot ring %d px left of centre: ring colour",
       ring);
    ok(near(at(a, tx, ty2), st.trail, st.trail[3], 2), "trail head (age 0): full trail colour");
    ok(near(at(a, tx, ty1), st.trail, st.trail[3] * 0.5, 3),
       "trail at age 1 of 2 s: half opacity (%d,%d,%d)", at(a, tx, ty1)[0], at(a, tx, ty1)[1],
       at(a, tx, ty1)[2]);
    ok(near(at(a, tx, ty0 + 1), white, 1, 2), "trail tail (age 2 s): faded out");
    int opaque = 1, colours = 0;
    uint32_t seen[64];
    for (size_t i = 0; i < (size_t)W * H; i++) {
        if (a[4 * i + 3] != 255) opaque = 0;
        uint32_t v;
        memcpy(&v, a + 4 * i, 4);
        int j = 0;
        while (j < colours && seen[j] != v) j++;
        if (j == colours && colours < 64) seen[colours++] = v;
    }
    ok(opaque, "every pixel opaque");
    ok(colours >= 32, "antialiased edges: at least 32 distinct colours (%d)", colours);

    r = render(1, &c, b, err, sizeof err);
    ok(r == 0 && memcmp(a, b, bytes) == 0, "a second context renders identical bytes");

    r = render(4, &c, m, err, sizeof err);
    ok(r == 0, "4x MSAA render (%d: %s)", r, err);
    ok(near(at(m, p2x, p2y), st.mass, 1, 1) && near(at(m, 240, 140), st.bar, 1, 1)
           && near(at(m, 5, 5), white, 1, 0),
       "MSAA: mass, bar and background colours");
    r = render(4, &c, b, err, sizeof err);
    ok(r == 0 && memcmp(m, b, bytes) == 0, "MSAA renders are repeatable");
    // every shape covers its quad with analytic coverage, so extra samples
    // see the same colour: why the pipeline defaults to no MSAA
    ok(memcmp(m, a, bytes) == 0, "distance-shaded scene: 4x MSAA gives the same bytes as none");

    // a trail running back over itself keeps a single layer's opacity
    double back[6] = { dx(tx), dy(ty0), dx(tx), dy(ty2), dx(tx), dy(ty0) };
    double age0[3] = { 0, 0, 0 };
    pdr_chain c2 = { .npoint = 1, .xy = xy, .ntrail = 3, .trail_xy = back, .trail_age = age0,
                     .trail_fade = 2.0 };
    r = render(1, &c2, b, err, sizeof err);
    ok(r == 0 && near(at(b, tx, ty1), st.trail, st.trail[3], 1),
       "self-overlapping trail: one layer of opacity (%d,%d,%d)", at(b, tx, ty1)[0],
       at(b, tx, ty1)[1], at(b, tx, ty1)[2]);

    char path[] = "/tmp/pd_test_scene.XXXXXX";
    int fd = mkstemp(path);
    if (fd >= 0) close(fd);
    r = pdr_png_write(path, a, W, H, 4 * W, 1, err, sizeof err);
    pdr_image img;
    int rr = r == 0 ? pdr_png_read(path, &img, err, sizeof err) : r;
    ok(rr == 0 && img.width == W && img.height == H, "PNG is %dx%d", W, H);
    ok(rr == 0 && memcmp(img.data, a, bytes) == 0, "PNG round trip keeps the bytes");
    if (rr == 0) pdr_image_free(&img);
    unlink(path);

    pdr_gl_settings bad = { .width = 1 << 20, .height = 4, .samples = 1 };
    pdr_gl* gl = NULL;
    err[0] = '\0';
    r = pdr_gl_create(&gl, &bad, err, sizeof err);
    ok(r < 0 && !gl && strlen(err) > 0, "oversized framebuffer refused: %s", err);

    free(a);
    free(b);
    free(m);
    return tap_done();
}
