#include "io/pngio.h"
#include "io/afile.h"
#include "io/png_fast.h"
#include "io/png_read_fast.h"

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
    img->depth = 8;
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
    const volatile int bgra = cairo && cairo_bytes_are_bgra();  // volatile: read after setjmp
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

int pdr_png_write_rows(const char* path, int width, int height, pdr_png_rows_fn row_fn, void* ctx,
                       char* err, size_t errlen)
{
    pdr_afile f;
    int r = pdr_afile_open(&f, path);
    if (r < 0) {
        if (err) snprintf(err, errlen, "%s: cannot create: %s", path, strerror(-r));
        return r;
    }
    r = pdr_png_fast_write_rows(f.fp, width, height, row_fn, ctx);
    if (r < 0) {
        if (err) snprintf(err, errlen, "%s: PNG write failed: %s", path, strerror(-r));
        pdr_afile_abort(&f);
        return r;
    }
    r = pdr_afile_commit(&f);
    if (r < 0 && err) snprintf(err, errlen, "%s: write failed: %s", path, strerror(-r));
    return r;
}

/* Memory source for libpng. */
typedef struct mem_src {
    const uint8_t* p;
    size_t         left;
} mem_src;

static void mem_read(png_structp png, png_bytep out, size_t n)
{
    mem_src* m = png_get_io_ptr(png);
    if (n > m->left) png_error(png, "file truncated");
    memcpy(out, m->p, n);
    m->p += n;
    m->left -= n;
}

static const uint8_t png_sig8[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };

/* Decodes from fp (after its 8-byte signature) or from mem (whole file). */
static int read_png(FILE* fp, mem_src* mem, const char* name, const pdr_png_read_settings* st,
                    pdr_image* img, char* err, size_t errlen)
{
    char msg[256] = "";
    png_err_ctx ectx = { msg, sizeof msg };
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ectx,
                                             on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    uint8_t* volatile data = NULL;
    png_bytep* volatile rows = NULL;
    volatile int code = -EINVAL;
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        if (err) snprintf(err, errlen, "%s: out of memory", name);
        return -ENOMEM;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        free(rows);
        free(data);
        if (err) {
            if (code == -EFBIG) snprintf(err, errlen, "%s: %s", name, msg);
            else snprintf(err, errlen, "%s: corrupt PNG: %s", name, msg);
        }
        return code;
    }
    if (mem) {
        png_set_read_fn(png, mem, mem_read);
    } else {
        png_init_io(png, fp);
        png_set_sig_bytes(png, 8);
    }
    // libpng refuses bigger headers and text/iCCP chunks that inflate past
    // 8 MiB, so a hostile file cannot make it allocate much.
    png_set_user_limits(png, 1u << 15, 1u << 15);
    png_set_chunk_cache_max(png, 1000);
    png_set_chunk_malloc_max(png, 8u << 20);
#ifdef PNG_IGNORE_ADLER32
    // Every IDAT chunk's CRC is still checked; zlib's Adler-32 over the same
    // data again was a fifth of a 700 x 700 comparison's instructions.
    png_set_option(png, PNG_IGNORE_ADLER32, PNG_OPTION_ON);
#endif
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    if (w == 0 || h == 0 || w > 1 << 15 || h > 1 << 15)
        png_error(png, "image size out of range");
    if ((double)w * (double)h > (double)st->max_pixels) {
        code = -EFBIG;
        snprintf(msg, sizeof msg, "%lux%lu pixels is more than the limit of %ld pixels",
                 (unsigned long)w, (unsigned long)h, st->max_pixels);
        png_longjmp(png, 1);
    }
    int ct = png_get_color_type(png, info);
    int bd = png_get_bit_depth(png, info);
    volatile int depth = bd == 16 && st->keep16 ? 16 : 8;  // read after the IEND setjmp
    if (bd == 16 && depth == 8) png_set_strip_16(png);
    if (depth == 16) {
        const uint16_t probe = 1;
        if (*(const uint8_t*)&probe == 1) png_set_swap(png);  // PNG is big-endian
    }
    if (ct == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (ct == PNG_COLOR_TYPE_GRAY && bd < 8) png_set_expand_gray_1_2_4_to_8(png);
    int trns = png_get_valid(png, info, PNG_INFO_tRNS) && !st->ignore_trns;
    // libpng's palette expansion applies tRNS on its own: opaque it again after.
    const volatile int pal_opaque = st->ignore_trns && ct == PNG_COLOR_TYPE_PALETTE
                                    && png_get_valid(png, info, PNG_INFO_tRNS);
    if (trns) png_set_tRNS_to_alpha(png);
    if (ct == PNG_COLOR_TYPE_GRAY || ct == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (!(ct & PNG_COLOR_MASK_ALPHA) && !trns)
        png_set_filler(png, 0xffff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    size_t rowbytes = (size_t)w * (depth / 2);   // 4 channels of depth/8 bytes
    if (png_get_rowbytes(png, info) != rowbytes) png_error(png, "unexpected row layout");
    code = -ENOMEM;
    data = malloc(rowbytes * h);
    if (!data) png_error(png, "out of memory");
    rows = malloc(sizeof(png_bytep) * h);
    if (!rows) png_error(png, "out of memory");
    code = -EINVAL;
    for (png_uint_32 y = 0; y < h; y++) rows[y] = data + (size_t)y * rowbytes;
    png_read_image(png, rows);
    free(rows);
    rows = NULL;
    for (png_uint_32 y = 0; pal_opaque && y < h; y++)
        for (png_uint_32 x = 0; x < w; x++) data[(size_t)y * rowbytes + 4 * x + 3] = 255;
    // Every row is in: a file that ends before IEND (or breaks after the
    // image data) is read with a warning, as matplotlib and odiff read it.
    if (setjmp(png_jmpbuf(png)) == 0) png_read_end(png, NULL);
    else if (st->warning && st->warning_len)
        snprintf(st->warning, st->warning_len, "%s: no complete IEND chunk after the image data (%s); read anyway",
                 name, msg);
    png_destroy_read_struct(&png, &info, NULL);
    img->width = (int)w;
    img->height = (int)h;
    img->stride = (int)rowbytes;
    img->data = data;
    img->depth = depth;
    return 0;
}

static void default_read_settings(pdr_png_read_settings* s)
{
    memset(s, 0, sizeof *s);
    s->max_pixels = PDR_PNG_MAX_PIXELS;
    s->keep16 = 0;
    s->libpng_only = 0;
}

int pdr_png_read_ex(const char* path, const pdr_png_read_settings* s, pdr_image* img,
                    char* err, size_t errlen)
{
    pdr_png_read_settings def;
    if (!s) {
        default_read_settings(&def);
        s = &def;
    }
    memset(img, 0, sizeof(*img));
    FILE* fp = fopen(path, "rb");
    if (!fp) {
        int e = errno;
        if (err) snprintf(err, errlen, "%s: cannot open: %s", path, strerror(e));
        return -e;
    }
    uint8_t sig[8];
    if (fread(sig, 1, 8, fp) != 8 || memcmp(sig, png_sig8, 8) != 0) {
        fclose(fp);
        if (err) snprintf(err, errlen, "%s: not a PNG file", path);
        return -EINVAL;
    }
    // The common files take libdeflate's fast path; the rest, libpng.
    if (!s->libpng_only && pdr_png_fast_read_fd(fileno(fp), s->max_pixels, img) == 0) {
        fclose(fp);
        return 0;
    }
    int r = read_png(fp, NULL, path, s, img, err, errlen);
    fclose(fp);
    return r;
}

int pdr_png_read(const char* path, pdr_image* img, char* err, size_t errlen)
{
    return pdr_png_read_ex(path, NULL, img, err, errlen);
}

int pdr_png_read_mem(const void* buf, size_t len, const char* name,
                     const pdr_png_read_settings* s, pdr_image* img, char* err, size_t errlen)
{
    pdr_png_read_settings def;
    if (!s) {
        default_read_settings(&def);
        s = &def;
    }
    memset(img, 0, sizeof(*img));
    if (len < 8 || memcmp(buf, png_sig8, 8) != 0) {
        if (err) snprintf(err, errlen, "%s: not a PNG file", name);
        return -EINVAL;
    }
    if (!s->libpng_only && pdr_png_fast_read_mem(buf, len, s->max_pixels, img) == 0) return 0;
    mem_src m = { buf, len };
    return read_png(NULL, &m, name, s, img, err, errlen);
}

static uint32_t be32(const uint8_t* p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

int pdr_png_probe(const char* path, pdr_png_header* h, char* err, size_t errlen)
{
    memset(h, 0, sizeof *h);
    FILE* fp = fopen(path, "rb");
    if (!fp) {
        int e = errno;
        if (err) snprintf(err, errlen, "%s: cannot open: %s", path, strerror(e));
        return -e;
    }
    // Signature, then the IHDR chunk: length 13, type, width, height, depth, colour type.
    uint8_t b[8 + 8 + 13];
    size_t n = fread(b, 1, sizeof b, fp);
    fclose(fp);
    if (n < 8 || memcmp(b, png_sig8, 8) != 0) {
        if (err) snprintf(err, errlen, "%s: not a PNG file", path);
        return -EINVAL;
    }
    if (n < sizeof b || be32(b + 8) != 13 || memcmp(b + 12, "IHDR", 4) != 0) {
        if (err) snprintf(err, errlen, "%s: corrupt PNG: no IHDR header", path);
        return -EINVAL;
    }
    h->width = (long)be32(b + 16);
    h->height = (long)be32(b + 20);
    h->bit_depth = b[24];
    h->color_type = b[25];
    return 0;
}
