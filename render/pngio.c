#include "pngio.h"
#include "afile.h"
#include "png_fast.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int pdr_image_alloc(pdr_image* img, int width, int height)
{
    memset(img, 0, sizeof(*img));
    if (width <= 0 || height <= 0 || width > 1 << 15 || height > 1 << 15) return -EINVAL;
    img->data = calloc((size_t)height, (size_t)width * 4);
    if (!img->data) return -ENOMEM;
    img->width = width;
    img->height = height;
    img->stride = width * 4;
    return 0;
}

void pdr_image_free(pdr_image* img)
{
    free(img->data);
    memset(img, 0, sizeof(*img));
}

typedef struct png_err_ctx {
    char*  msg;
    size_t len;
} png_err_ctx;

static void on_png_error(png_structp p, png_const_charp msg)
{
    png_err_ctx* c = png_get_error_ptr(p);
    if (c && c->msg && c->len) snprintf(c->msg, c->len, "%s", msg);
    png_longjmp(p, 1);
}

static void on_png_warning(png_structp p, png_const_charp msg)
{
    (void)p;
    (void)msg;
}

static int all_opaque(const uint8_t* px, int width, int height, int stride, int alpha_at)
{
    for (int y = 0; y < height; y++) {
        const uint8_t* row = px + (size_t)y * (size_t)stride + alpha_at;
        for (int x = 0; x < width; x++)
            if (row[4 * x] != 255) return 0;
    }
    return 1;
}

/* Cairo's ARGB32 is a native-endian 0xAARRGGBB word. */
static int cairo_bytes_are_bgra(void)
{
    const uint32_t probe = 0x01020304u;
    return *(const uint8_t*)&probe == 0x04;
}

int pdr_png_write_stream(FILE* fp, const char* name, const uint8_t* px, int width, int height,
                         int stride, unsigned flags, char* err, size_t errlen)
{
    return pdr_png_write_stream_meta(fp, name, px, width, height, stride, flags, NULL, err, errlen);
}

int pdr_png_write_stream_meta(FILE* fp, const char* name, const uint8_t* px, int width, int height,
                              int stride, unsigned flags, const pdr_png_meta* meta, char* err,
                              size_t errlen)
{
    png_err_ctx ectx = { err, errlen };
    const int cairo = (flags & PDR_PNG_CAIRO) != 0;
    const int bgra = cairo && cairo_bytes_are_bgra();
    const int alpha_at = cairo && !bgra ? 0 : 3;
    // Opaque images (figures, frames) are stored as RGB: a quarter less data
    // to filter and compress, and premultiplication does not matter.
    const volatile int opaque = all_opaque(px, width, height, stride, alpha_at);
    uint8_t* volatile row = NULL;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ectx,
                                              on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        if (err) snprintf(err, errlen, "%s: out of memory", name);
        return -ENOMEM;
    }
    errno = 0;
    if (setjmp(png_jmpbuf(png))) {
        int e = errno;  // libpng's "Write Error" hides the cause (ENOSPC, EFBIG)
        png_destroy_write_struct(&png, &info);
        free(row);
        // libpng's message alone does not say which file failed.
        if (err && errlen) {
            char why[256];
            snprintf(why, sizeof why, "%s", err);
            snprintf(err, errlen, "%s: PNG write failed: %s%s%s", name, why, e ? ": " : "",
                     e ? strerror(e) : "");
        }
        return e ? -e : -EIO;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // Fixed settings keep the bytes identical run to run; level 1 + Sub is
    // about 3x faster than the defaults for flat-coloured pictures.
    const int fast = (flags & PDR_PNG_FAST) != 0;
    png_set_compression_level(png, fast ? 1 : 6);
    png_set_filter(png, 0, fast ? PNG_FILTER_SUB : PNG_ALL_FILTERS);
    png_text text;
    if (meta && meta->software && *meta->software) {
        memset(&text, 0, sizeof text);
        text.compression = PNG_TEXT_COMPRESSION_NONE;
        text.key = (png_charp) "Software";
        text.text = (png_charp)meta->software;
        png_set_text(png, info, &text, 1);
    }
    if (meta && meta->dpi > 0)  // pHYs counts pixels per metre
        png_set_pHYs(png, info, (png_uint_32)(meta->dpi / 0.0254 + 0.5),
                     (png_uint_32)(meta->dpi / 0.0254 + 0.5), PNG_RESOLUTION_METER);
    png_write_info(png, info);
    if (opaque) {
        png_set_filler(png, 0, cairo && !bgra ? PNG_FILLER_BEFORE : PNG_FILLER_AFTER);
        if (bgra) png_set_bgr(png);
        for (int y = 0; y < height; y++) png_write_row(png, px + (size_t)y * (size_t)stride);
    } else if (!cairo) {
        for (int y = 0; y < height; y++) png_write_row(png, px + (size_t)y * (size_t)stride);
    } else {
        // Translucent cairo pixels: un-premultiply into straight RGBA.
        row = malloc((size_t)width * 4);
        if (!row) png_error(png, "out of memory");
        for (int y = 0; y < height; y++) {
            const uint8_t* s = px + (size_t)y * (size_t)stride;
            for (int x = 0; x < width; x++, s += 4) {
                uint32_t v;
                memcpy(&v, s, 4);
                unsigned a = v >> 24, r = (v >> 16) & 255, g = (v >> 8) & 255, b = v & 255;
                uint8_t* d = row + 4 * x;
                d[0] = a ? (uint8_t)((r * 255 + a / 2) / a) : 0;
                d[1] = a ? (uint8_t)((g * 255 + a / 2) / a) : 0;
                d[2] = a ? (uint8_t)((b * 255 + a / 2) / a) : 0;
                d[3] = (uint8_t)a;
            }
            png_write_row(png, row);
        }
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    free(row);
    return 0;
}

int pdr_png_write(const char* path, const uint8_t* rgba, int width, int height,
                  int stride, int fast, char* err, size_t errlen)
{
    return pdr_png_write_meta(path, rgba, width, height, stride, fast, NULL, err, errlen);
}

int pdr_png_write_meta(const char* path, const uint8_t* rgba, int width, int height, int stride,
                       int fast, const pdr_png_meta* meta, char* err, size_t errlen)
{
    pdr_afile f;
    int r = pdr_afile_open(&f, path);
    if (r < 0) {
        if (err) snprintf(err, errlen, "%s: cannot create: %s", path, strerror(-r));
        return r;
    }
    if (fast && !meta) {
        // Frames: the run-length deflater (png_fast.h), no libpng.
        r = pdr_png_fast_write(f.fp, rgba, width, height, stride);
        if (r < 0 && err) snprintf(err, errlen, "%s: PNG write failed: %s", path, strerror(-r));
    } else {
        r = pdr_png_write_stream_meta(f.fp, path, rgba, width, height, stride, fast ? PDR_PNG_FAST : 0,
                                      meta, err, errlen);
    }
    if (r < 0) {
        pdr_afile_abort(&f);
        return r;
    }
    r = pdr_afile_commit(&f);
    if (r < 0 && err) snprintf(err, errlen, "%s: write failed: %s", path, strerror(-r));
    return r;
}

int pdr_png_read(const char* path, pdr_image* img, char* err, size_t errlen)
{
    memset(img, 0, sizeof(*img));
    FILE* fp = fopen(path, "rb");
    if (!fp) {
        int e = errno;
        if (err) snprintf(err, errlen, "%s: cannot open: %s", path, strerror(e));
        return -e;
    }
    uint8_t sig[8];
    if (fread(sig, 1, 8, fp) != 8 || png_sig_cmp(sig, 0, 8)) {
        fclose(fp);
        if (err) snprintf(err, errlen, "%s: not a PNG file", path);
        return -EINVAL;
    }
    char msg[256] = "";
    png_err_ctx ectx = { msg, sizeof msg };
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ectx,
                                             on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    uint8_t* volatile data = NULL;
    png_bytep* volatile rows = NULL;
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        fclose(fp);
        if (err) snprintf(err, errlen, "%s: out of memory", path);
        return -ENOMEM;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(fp);
        free(rows);
        free(data);
        if (err) snprintf(err, errlen, "%s: corrupt PNG: %s", path, msg);
        return -EINVAL;
    }
    png_init_io(png, fp);
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    if (w == 0 || h == 0 || w > 1 << 15 || h > 1 << 15)
        png_error(png, "image size out of range");
    int ct = png_get_color_type(png, info);
    int bd = png_get_bit_depth(png, info);
    if (bd == 16) png_set_strip_16(png);
    if (ct == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (ct == PNG_COLOR_TYPE_GRAY && bd < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (ct == PNG_COLOR_TYPE_GRAY || ct == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (!(ct & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_filler(png, 0xff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    data = malloc((size_t)w * h * 4);
    if (!data) png_error(png, "out of memory");
    rows = malloc(sizeof(png_bytep) * h);
    if (!rows) png_error(png, "out of memory");
    for (png_uint_32 y = 0; y < h; y++) rows[y] = data + (size_t)y * w * 4;
    png_read_image(png, rows);
    free(rows);
    rows = NULL;
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(fp);
    img->width = (int)w;
    img->height = (int)h;
    img->stride = (int)w * 4;
    img->data = data;
    return 0;
}
