/* png_fast — a PNG writer for animation frames, 4x faster than libpng +
 * zlib level 1 on them.
 *
 * Frames are mostly flat colour: after PNG's Up filter nearly every byte
 * repeats the one before.  The encoder writes one deflate block with the
 * fixed Huffman codes (RFC 1951), coding each run of a repeated byte as a
 * match at distance 1 and everything else as literals, into a zlib stream
 * (Adler-32) in a single IDAT chunk; both checksums from libdeflate (SIMD:
 * zlib's adler32 was 5 % of the default run).  No search, no
 * tables to build: same pixels, same bytes, any reader decodes it.  Images
 * fully opaque are stored as RGB, else RGBA.
 */
#ifndef PDR_PNG_FAST_H
#define PDR_PNG_FAST_H

#include <stdint.h>
#include <stdio.h>

/* RGBA8 rows top-down, stride bytes apart.  0 or a negative errno. */
int pdr_png_fast_write(FILE* fp, const uint8_t* rgba, int width, int height, int stride);

/* Fills row y (0, 1, ... in order) with width RGBA8 pixels, all opaque. */
typedef void (*pdr_png_row_fn)(void* ctx, int y, uint8_t* rgba);
/* An opaque image made row by row (diff images), as RGB in IDAT chunks of
 * 1 MiB: memory for a few rows, not the image.  0 or a negative errno. */
int pdr_png_fast_write_rows(FILE* fp, int width, int height, pdr_png_row_fn row_fn, void* ctx);

#endif
