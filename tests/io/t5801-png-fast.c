/* png_fast: images written by the run-length deflater read back through
 * libpng pixel for pixel: flat, noisy (all literals), stripes with runs of
 * every length around the 258-byte match limit, odd sizes, one translucent
 * pixel (RGBA), a 1x1 image; and a flat frame compresses well. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/png_fast.h"
#include "io/pngio.h"
#include "tap.h"

static uint64_t rng = 88172645463325252u;
static unsigned rnd(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (unsigned)rng;
}

static void check(const char* what, int w, int h, int kind)
{
    int stride = 4 * w + 12;  // padded rows: the stride is honoured
    uint8_t* px = malloc((size_t)stride * (size_t)h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t* p = px + (size_t)y * (size_t)stride + 4 * (size_t)x;
            if (kind == 0) {
                p[0] = p[1] = p[2] = 255;
            } else if (kind == 1) {
                p[0] = (uint8_t)rnd();
                p[1] = (uint8_t)rnd();
                p[2] = (uint8_t)rnd();
            } else {
                int run = 1 + (y * 37) % 600;  // runs of 1..600 bytes
                uint8_t v = (uint8_t)((x * 4 / run) * 53);
                p[0] = v;
                p[1] = (uint8_t)(v + (y & 1));
                p[2] = v;
            }
            p[3] = 255;
        }
    if (kind == 3) px[(size_t)(h / 2) * (size_t)stride + 4 * (size_t)(w / 2) + 3] = 100;
    char path[] = "/tmp/pd_pngfast_XXXXXX";
    int fd = mkstemp(path);
    FILE* fp = fdopen(fd, "wb");
    int r = pdr_png_fast_write(fp, px, w, h, stride);
    long size = ftell(fp);
    fclose(fp);
    pdr_image img;
    char err[256] = "";
    int rr = pdr_png_read(path, &img, err, sizeof err);
    int same = r == 0 && rr == 0 && img.width == w && img.height == h;
    for (int y = 0; same && y < h; y++)
        same = memcmp(img.data + (size_t)y * (size_t)img.stride, px + (size_t)y * (size_t)stride, (size_t)w * 4) == 0;
    ok(same, "%s (%dx%d): written (%d), read back by libpng (%s), pixels equal", what, w, h, r, err);
    if (kind == 0 && w > 100) ok(size < (long)w * h * 3 / 100, "%s: %ld bytes for %d raw (runs of 258 at 13 bits)", what, size, w * h * 3);
    if (rr == 0) pdr_image_free(&img);
    unlink(path);
    free(px);
}

int main(void)
{
    check("flat white", 700, 700, 0);
    check("noise", 301, 203, 1);
    check("runs of every length", 999, 400, 2);
    check("one translucent pixel", 257, 129, 3);
    check("1x1", 1, 1, 0);
    check("one row", 5000, 1, 2);
    return tap_done();
}
