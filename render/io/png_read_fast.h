/* png_read_fast — pngio.c's fast path for reading the common PNGs: 8 bits a
 * channel, not interlaced, grey, grey + alpha, RGB, RGBA or palette without
 * tRNS.  The IDAT chunks are inflated in one call by libdeflate and
 * unfiltered here, to the RGBA8 rows libpng's reader gives (same pixels).
 *
 * It only takes files it can read exactly as libpng does: every chunk's
 * length, type and order checked, critical chunks' CRC-32 checked, the image
 * data exactly the size the header says, IEND present.  Anything else (a
 * broken or unusual file, 16 bits, interlacing, tRNS, a palette index past
 * the palette, over the pixel budget) returns PDR_PNG_FAST_DECLINED with
 * nothing allocated, and libpng reads it, with its messages.  Memory is
 * bounded by the pixel budget and the input's size.
 */
#ifndef PDR_PNG_READ_FAST_H
#define PDR_PNG_READ_FAST_H

#include <stddef.h>
#include <stdint.h>

#include "io/pngio.h"

enum { PDR_PNG_FAST_DECLINED = 1 };

/* The whole file in buf (signature included).  0 with img set (RGBA8, depth 8),
 * or PDR_PNG_FAST_DECLINED (img zeroed). */
int pdr_png_fast_read_mem(const uint8_t* buf, size_t len, long max_pixels, pdr_image* img);
/* The same for an open file (read with pread); its position is left as it was. */
int pdr_png_fast_read_fd(int fd, long max_pixels, pdr_image* img);

#endif
