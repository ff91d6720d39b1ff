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

#endif
