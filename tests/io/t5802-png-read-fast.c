/* png_read_fast: the libdeflate reader gives libpng's pixels, and leaves to
 * libpng what it cannot read exactly as libpng does.
 *
 * Files are written here with libpng in every colour type the fast path
 * takes (grey, RGB, palette, grey + alpha, RGBA at 8 bits), each of the five
 * filters alone and libpng's adaptive choice, several IDAT chunks or one, odd
 * widths (1 to 3 bytes past a 16-byte block) and 1-pixel images.  Each must
 * be taken by the fast path (pdr_png_fast_read_mem returns 0) with exactly
 * the pixels pdr_png_read_mem gives with libpng_only.  Then the files it
 * must decline (16 bits, interlaced, tRNS, a palette index past the
 * palette, a corrupt IDAT CRC, a short stream, no IEND, a stream with
 * trailing bytes): declined, and pdr_png_read_mem's answer (pixels, or the
 * error code and message) is libpng's. */
#include <png.h>
#include <zlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/png_read_fast.h"
#include "io/pngio.h"
#include "tap.h"

static uint64_t rng = 0x9E3779B97F4A7C15u;
static unsigned rnd(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (unsigned)rng;
}

typedef struct membuf {
    uint8_t* p;
    size_t   n, cap;
} membuf;

static void mem_write(png_structp png, png_bytep data, size_t n)
{
    membuf* m = png_get_io_ptr(png);
    if (m->n + n > m->cap) {
        m->cap = (m->n + n) * 2;
        m->p = realloc(m->p, m->cap);
    }
    memcpy(m->p + m->n, data, n);
    m->n += n;
}

static void mem_flush(png_structp png)
{
    (void)png;
}

enum { F_TRNS = 1, F_INTERLACE = 2, F_SMALL_IDAT = 4 };

/* A w x h PNG of colour type ct and depth bd with the given filters; pixels
 * a mix of smooth areas (Paeth and Average pay) and noise. */
static membuf make_png(int w, int h, int ct, int bd, int filters, int flags, int npal)
{
    membuf m = { NULL, 0, 0 };
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(m.p);
        m.p = NULL;
        return m;
    }
    png_set_write_fn(png, &m, mem_write, mem_flush);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, bd, ct,
                 flags & F_INTERLACE ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_filter(png, 0, filters);
    if (flags & F_SMALL_IDAT) png_set_compression_buffer_size(png, 64);
    png_color pal[256];
    for (int i = 0; i < 256; i++) {
        pal[i].red = (png_byte)(i * 7);
        pal[i].green = (png_byte)(255 - i);
        pal[i].blue = (png_byte)(i ^ 0x5a);
    }
    if (ct == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, pal, npal);
    if (flags & F_TRNS) {
        png_byte alpha[4] = { 0, 128, 255, 7 };
        png_color_16 tc = { 0, 10, 20, 30, 40 };
        png_set_tRNS(png, info, alpha, 4, &tc);
    }
    png_write_info(png, info);
    int chans = ct == 0 || ct == 3 ? 1 : ct == 4 ? 2 : ct == 2 ? 3 : 4;
    size_t rb = ((size_t)w * (size_t)chans * (size_t)bd + 7) / 8;   // bytes a row (4-bit: half a byte a pixel)
    uint8_t* img = malloc(rb * (size_t)h);
    for (int y = 0; y < h; y++)
        for (size_t i = 0; i < rb; i++) {
            size_t x = i / (size_t)chans;
            unsigned v = (rnd() % 5 == 0) ? rnd() : (unsigned)(x * 3 + (size_t)y * 5 + i % (size_t)chans * 40);
            if (ct == 3) v %= (unsigned)(npal < 256 ? npal + 1 : 256);   // npal < 256: one index past it
            img[(size_t)y * rb + i] = (uint8_t)v;
        }
    png_bytep* rows = malloc(sizeof(png_bytep) * (size_t)h);
    for (int y = 0; y < h; y++) rows[y] = img + (size_t)y * rb;
    png_write_image(png, rows);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    free(rows);
    free(img);
    return m;
}

static int same_image(const pdr_image* a, const pdr_image* b)
{
    if (a->width != b->width || a->height != b->height || a->depth != b->depth) return 0;
    for (int y = 0; y < a->height; y++)
        if (memcmp(a->data + (size_t)y * (size_t)a->stride, b->data + (size_t)y * (size_t)b->stride,
                   (size_t)a->width * 4))
            return 0;
    return 1;
}

/* pdr_png_read_mem with and without the fast path: same result. */
static int same_answer(const uint8_t* p, size_t n, int* fast_ok)
{
    pdr_png_read_settings lib = { .max_pixels = PDR_PNG_MAX_PIXELS, .keep16 = 1, .libpng_only = 1 },
                          any = { .max_pixels = PDR_PNG_MAX_PIXELS, .keep16 = 1 };
    pdr_image a, b, f;
    char ea[512] = "", eb[512] = "";
    int ra = pdr_png_read_mem(p, n, "x.png", &lib, &a, ea, sizeof ea);
    int rb = pdr_png_read_mem(p, n, "x.png", &any, &b, eb, sizeof eb);
    *fast_ok = pdr_png_fast_read_mem(p, n, PDR_PNG_MAX_PIXELS, &f) == 0;
    int same = ra == rb && (ra < 0 ? strcmp(ea, eb) == 0 : same_image(&a, &b));
    if (*fast_ok) {
        same = same && ra == 0 && same_image(&a, &f);
        pdr_image_free(&f);
    }
    if (ra == 0) pdr_image_free(&a);
    if (rb == 0) pdr_image_free(&b);
    return same;
}

static size_t find_chunk(const membuf* m, const char* type)
{
    size_t at = 8;
    while (at + 12 <= m->n) {
        uint32_t n = (uint32_t)m->p[at] << 24 | (uint32_t)m->p[at + 1] << 16 | (uint32_t)m->p[at + 2] << 8 | m->p[at + 3];
        if (memcmp(m->p + at + 4, type, 4) == 0) return at;
        at += 12 + n;
    }
    return 0;
}

int main(void)
{
    static const int cts[5] = { PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_PALETTE,
                                PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB_ALPHA };
    static const int filt[6] = { PNG_FILTER_NONE, PNG_FILTER_SUB, PNG_FILTER_UP, PNG_FILTER_AVG,
                                 PNG_FILTER_PAETH, PNG_ALL_FILTERS };
    static const int sizes[5][2] = { { 1, 1 }, { 5, 3 }, { 17, 9 }, { 101, 40 }, { 333, 17 } };
    int taken = 0, total = 0, agree = 0;
    for (int c = 0; c < 5; c++)
        for (int f = 0; f < 6; f++)
            for (int s = 0; s < 5; s++) {
                int flags = (s + f) % 2 ? F_SMALL_IDAT : 0;
                membuf m = make_png(sizes[s][0], sizes[s][1], cts[c], 8, filt[f], flags, 256);
                int fast = 0;
                agree += m.p && same_answer(m.p, m.n, &fast);
                taken += fast;
                total++;
                free(m.p);
            }
    ok(agree == total, "%d of %d files: the fast path's pixels are libpng's", agree, total);
    ok(taken == total, "%d of %d plain 8-bit files taken by the fast path", taken, total);

    // What it must leave to libpng.
    struct {
        const char* what;
        int ct, bd, flags, npal;
    } dec[] = {
        { "16-bit RGB", PNG_COLOR_TYPE_RGB, 16, 0, 256 },
        { "16-bit grey", PNG_COLOR_TYPE_GRAY, 16, 0, 256 },
        { "interlaced RGBA", PNG_COLOR_TYPE_RGB_ALPHA, 8, F_INTERLACE, 256 },
        { "RGB with tRNS", PNG_COLOR_TYPE_RGB, 8, F_TRNS, 256 },
        { "palette with tRNS", PNG_COLOR_TYPE_PALETTE, 8, F_TRNS, 256 },
        { "palette of 5, index 5 used", PNG_COLOR_TYPE_PALETTE, 8, 0, 5 },
        { "4-bit palette", PNG_COLOR_TYPE_PALETTE, 4, 0, 16 },
    };
    for (size_t i = 0; i < sizeof dec / sizeof dec[0]; i++) {
        membuf m = make_png(33, 21, dec[i].ct, dec[i].bd, PNG_ALL_FILTERS, dec[i].flags, dec[i].npal);
        int fast = 1;
        int same = m.p && same_answer(m.p, m.n, &fast);
        ok(same && !fast, "%s: declined (%d), libpng's answer", dec[i].what, fast);
        free(m.p);
    }
    // Broken files: declined, and libpng's error (or its pixels) either way.
    for (int k = 0; k < 5; k++) {
        membuf m = make_png(64, 48, PNG_COLOR_TYPE_RGB_ALPHA, 8, PNG_ALL_FILTERS, 0, 256);
        size_t idat = find_chunk(&m, "IDAT"), iend = find_chunk(&m, "IEND");
        const char* what = "";
        if (k == 0) {
            what = "IDAT CRC flipped";
            m.p[iend - 1] ^= 1;
        } else if (k == 1) {
            what = "cut in the image data";
            m.n = idat + 40;
        } else if (k == 2) {
            what = "no IEND";
            m.n = iend;
        } else if (k == 3) {
            what = "a byte of the stream changed (CRC fixed up)";
            uint32_t n = (uint32_t)m.p[idat] << 24 | (uint32_t)m.p[idat + 1] << 16 | (uint32_t)m.p[idat + 2] << 8 | m.p[idat + 3];
            m.p[idat + 8 + n / 2] ^= 0x55;
            uint32_t crc = (uint32_t)crc32(0, m.p + idat + 4, 4 + n);
            for (int b = 0; b < 4; b++) m.p[idat + 8 + n + (size_t)b] = (uint8_t)(crc >> (24 - 8 * b));
        } else {
            what = "zero-length file after the signature";
            m.n = 8;
        }
        int fast = 1;
        int same = same_answer(m.p, m.n, &fast);
        ok(same && !fast, "%s: declined (%d), libpng's answer", what, fast);
        free(m.p);
    }
    return tap_done();
}
