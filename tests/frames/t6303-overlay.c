/* The animation overlay: box placement, static axes and the per-frame title
 * composited over an RGBA frame. */
#include <errno.h>
#include <string.h>

#include "pd_config.h"
#include "figtest.h"
#include "frames/overlay.h"
#include "tap.h"

static int differs(const uint8_t* a, const uint8_t* b, int stride, int y0, int y1)
{
    int n = 0;
    for (int y = y0; y < y1; y++) n += memcmp(a + (size_t)y * stride, b + (size_t)y * stride, (size_t)stride) != 0;
    return n;
}

int main(void)
{
    const int W = 700, H = 700, stride = 4 * W;
    pdr_overlay_settings s = { W, H, -4.25, 4.25, -4.25, 4.25, "x", "y", 0, PD_FONT_FILE };
    pdr_overlay* ov;
    ok(pdr_overlay_create(&ov, &s) == 0, "overlay for a 700x700 frame");
    int x, y, w, h;
    pdr_overlay_box(ov, &x, &y, &w, &h);
    ok(x > 0 && y > 0 && x + w < W && y + h < H, "box %d,%d %dx%d inside the frame", x, y, w, h);
    ok(w == h, "square window: square box (equal scales)");
    ok(w > W * 3 / 4, "box uses most of the frame (%d px)", w);

    uint8_t* frame = malloc((size_t)stride * H);
    uint8_t* orig = malloc((size_t)stride * H);
    memset(frame, 255, (size_t)stride * H);
    // Something GL might have drawn inside the box.
    for (int i = 0; i < w; i++) {
        uint8_t* p = frame + (size_t)(y + i) * stride + 4 * (size_t)(x + i);
        p[0] = 200, p[1] = 10, p[2] = 20;
    }
    memcpy(orig, frame, (size_t)stride * H);
    ok(pdr_overlay_draw(ov, frame, stride, "Running time: 5.00 sec") == 0, "title drawn");
    ok(differs(frame, orig, stride, 0, y - 1) > 0, "title rows above the box changed");
    const uint8_t* spine = frame + (size_t)(y + h / 2) * stride + 4 * (size_t)(x - 1);
    ok(spine[0] < 80 && spine[1] < 80 && spine[2] < 80 && spine[3] == 255,
       "frame line just left of the box is dark and opaque");
    int inner = 0;
    for (int yy = y; yy < y + h; yy++)
        inner += memcmp(frame + (size_t)yy * stride + 4 * (size_t)x,
                        orig + (size_t)yy * stride + 4 * (size_t)x, 4 * (size_t)w) != 0;
    ok(inner == 0, "pixels inside the box are left to GL");
    ok(differs(frame, orig, stride, y + h + 1, H) > 0, "tick labels below the box");

    uint8_t* second = malloc((size_t)stride * H);
    memcpy(second, orig, (size_t)stride * H);
    pdr_overlay_draw(ov, second, stride, "Running time: 6.00 sec");
    ok(differs(frame, second, stride, 0, y - 1) > 0, "another title changes the title rows");
    ok(differs(frame, second, stride, y, H) == 0, "and nothing else");
    memcpy(second, orig, (size_t)stride * H);
    pdr_overlay_draw(ov, second, stride, "Running time: 5.00 sec");
    ok(memcmp(frame, second, (size_t)stride * H) == 0, "same title, same pixels");
    ok(pdr_overlay_draw(ov, frame, 4 * W - 4, "t") == -EINVAL, "short stride: -EINVAL");
    pdr_overlay_destroy(ov);

    pdr_overlay_settings wide = { 800, 400, 0, 4, -1, 1, NULL, NULL, 0, PD_FONT_FILE };
    ok(pdr_overlay_create(&ov, &wide) == 0, "wide window without axis labels");
    pdr_overlay_box(ov, &x, &y, &w, &h);
    ok(abs(w - 2 * h) <= 1, "2:1 window: 2:1 box (%dx%d)", w, h);
    pdr_overlay_destroy(ov);
    pdr_overlay_settings bad = { 700, 700, 1, 1, 0, 1, NULL, NULL, 0, PD_FONT_FILE };
    ok(pdr_overlay_create(&ov, &bad) == -EINVAL && ov == NULL, "empty window: -EINVAL");
    free(frame);
    free(orig);
    free(second);
    ft_font_teardown();
    return tap_done();
}
