/* pngio — RGBA8 PNG files through libpng.
 *
 * Images are 8-bit RGBA, straight (non-premultiplied) alpha, rows top-down,
 * `stride` bytes apart.  Writing is atomic (afile.h) and deterministic: no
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
    uint8_t* data;     // RGBA8, straight alpha (height*stride), owned
} pdr_image;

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
/* Reads any PNG into RGBA8. */
int  pdr_png_read(const char* path, pdr_image* img, char* err, size_t errlen);
/* Allocates a zeroed width x height image. */
int  pdr_image_alloc(pdr_image* img, int width, int height);
void pdr_image_free(pdr_image* img);

#endif
