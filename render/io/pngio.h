/* pngio — RGBA PNG files through libpng.
 *
 * Images are RGBA, straight (non-premultiplied) alpha, rows top-down,
 * `stride` bytes apart: 8 bits per channel, or 16 (native-endian uint16)
 * when a reader asks to keep a 16-bit file's depth.  Reading is bounded:
 * the header is checked against a pixel budget before any pixel buffer is
 * allocated, and libpng's chunk and size limits are set.  A file whose image
 * data is complete but which ends before IEND is read (with a warning, as
 * matplotlib and odiff read it); image data cut short is an error.  Writing is atomic (afile.h) and deterministic: no
 * time chunk, fixed filter and compression for a given `fast` flag.
 * Functions return 0 or a negative code and put a message into err.
 */
#ifndef PDR_PNGIO_H
#define PDR_PNGIO_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

typedef struct pdr_image {
    int      width;    // pixels
    int      height;   // pixels
    int      stride;   // bytes per row (>= 4*width)
    uint8_t* data;     // RGBA8 (or RGBA16 if depth == 16), straight alpha (height*stride), owned
    int      depth;    // bits per channel: 8 (also when 0) or 16
} pdr_image;

/* What a PNG's header says, read without decoding any pixel. */
typedef struct pdr_png_header {
    long width;        // px, as stored (may be huge: check before allocating)
    long height;       // px
    int  bit_depth;    // 1, 2, 4, 8, 16
    int  color_type;   // PNG colour type: 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
} pdr_png_header;

typedef struct pdr_png_read_settings {
    long   max_pixels;   // width*height allowed; larger files are refused from the header
    int    keep16;       // 16-bit files stay 16-bit (depth 16), else they are cut to 8
    int    ignore_trns;  // 1: the tRNS chunk is ignored, as matplotlib's compare_images()
                         //   reads (Pillow's convert("RGB")); 0: applied (the PNG spec)
    char*  warning;      // set to a one-line message when a defect was read past (no IEND), or NULL
    size_t warning_len;  // bytes at warning
    int    libpng_only;  // 1: never png_read_fast.h's path (tests and the fuzzer check it against libpng)
} pdr_png_read_settings;

enum pdr_png_flags {
    PDR_PNG_FAST  = 1 << 0,  // zlib level 1 and the Sub filter (frames, figures)
    PDR_PNG_CAIRO = 1 << 1,  // pixels are cairo ARGB32: native-endian, premultiplied
};

/* Optional metadata: a tEXt "Software" chunk and the pHYs resolution. */
typedef struct pdr_png_meta {
    const char* software;  // e.g. "pendulum 1.0", NULL = none
    double      dpi;       // px per inch, <= 0 = no pHYs
} pdr_png_meta;

/* Writes a PNG to an open stream (name is for messages).  Fully opaque
 * images are stored as RGB.  meta may be NULL. */
int  pdr_png_write_stream(FILE* fp, const char* name, const uint8_t* px, int width, int height,
                          int stride, unsigned flags, char* err, size_t errlen);
int  pdr_png_write_stream_meta(FILE* fp, const char* name, const uint8_t* px, int width, int height,
                               int stride, unsigned flags, const pdr_png_meta* meta, char* err,
                               size_t errlen);
/* fast != 0 (and no meta): png_fast.h's run-length deflater, for frames;
 * else libpng (PDR_PNG_FAST for pdr_png_write_stream). */
int  pdr_png_write(const char* path, const uint8_t* rgba, int width, int height,
                   int stride, int fast, char* err, size_t errlen);
int  pdr_png_write_meta(const char* path, const uint8_t* rgba, int width, int height, int stride,
                        int fast, const pdr_png_meta* meta, char* err, size_t errlen);
/* An opaque image made row by row (png_fast.h's pdr_png_fast_write_rows), atomically. */
typedef void (*pdr_png_rows_fn)(void* ctx, int y, uint8_t* rgba);
int  pdr_png_write_rows(const char* path, int width, int height, pdr_png_rows_fn row_fn, void* ctx,
                        char* err, size_t errlen);
/* Reads any PNG into RGBA8 (at most PDR_PNG_MAX_PIXELS). */
int  pdr_png_read(const char* path, pdr_image* img, char* err, size_t errlen);
/* Reads any PNG under the settings (NULL: pdr_png_read's); -EFBIG beyond max_pixels. */
int  pdr_png_read_ex(const char* path, const pdr_png_read_settings* s, pdr_image* img,
                     char* err, size_t errlen);
/* The same from memory (name is for messages); for fuzzing and embedded data. */
int  pdr_png_read_mem(const void* buf, size_t len, const char* name,
                      const pdr_png_read_settings* s, pdr_image* img, char* err, size_t errlen);
/* Reads the signature and IHDR only: -EINVAL if not a PNG or a broken header. */
int  pdr_png_probe(const char* path, pdr_png_header* h, char* err, size_t errlen);

/* Default pixel budget of a read: 2^26 pixels (8192 x 8192), 256 MiB as RGBA8. */
#define PDR_PNG_MAX_PIXELS (1L << 26)
/* Allocates a zeroed width x height RGBA8 image (sides up to 2^15). */
int  pdr_image_alloc(pdr_image* img, int width, int height);
void pdr_image_free(pdr_image* img);

#endif
