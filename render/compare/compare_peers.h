/* compare_peers — the measures of compare's peers, computed as they compute them.
 *
 * Colour distance (pixelmatch): PDC_COLOR_OKLAB is npm pixelmatch 8.0.0's
 * test — sRGB to OKLab with Ottosson's toe-corrected lightness Lr, HyAB
 * distance |dLr| + sqrt(da^2 + db^2), 0 (equal) .. 1 (black vs white);
 * translucent pixels blended over its per-pixel checkerboard (pixelmatch's
 * default) or, with `composite`, over composite_bg (its checkerboard:false
 * when that is white).  PDC_COLOR_YIQ is releases up to 7.2: the YIQ
 * distance 0.5053 y^2 + 0.299 i^2 + 0.1957 q^2 against 35215 T^2, blended
 * over white (or composite_bg).  The anti-aliasing rule is 8.0.0's for both.
 *
 * SSIM (ffmpeg's `ssim` filter, after x264): 4x4 sums, 8x8 windows stepping
 * by 4 (each window the four 4x4 blocks around a block corner), C1 =
 * (0.01*255)^2 and C2 = (0.03*255)^2 in the filter's integer scaling, the
 * mean over (w/4 - 1)(h/4 - 1) windows.  Luma of an RGB image is what
 * ffmpeg's `format=gray` makes of rgb24 (swscale's BT.601 limited-range
 * intermediate, then expanded to full range), alpha ignored.
 *
 * Regions: 8-connected components of the differing-pixel map.
 */
#ifndef PDC_COMPARE_PEERS_H
#define PDC_COMPARE_PEERS_H

#include <stddef.h>
#include <stdint.h>
#include "compare/compare.h"

enum { PDC_CBRT_N = 4096, PDC_CBRT_EXACT = 8 };   // pixelmatch 8's cube-root table

typedef struct pdc_color {
    int     metric;      // PDC_COLOR_OKLAB / PDC_COLOR_YIQ
    double  threshold;   // pixelmatch's threshold (0..1)
    double  max_yiq;     // 35215 T^2 (YIQ)
    int     fixed_bg;    // 1: translucent pixels over bg; 0: pixelmatch 8's checkerboard (OKLab)
    double  bg[3];       // background R G B (0..255)
    double  lin[257];    // sRGB byte -> linear light (padded for interpolation)
    double  cbrt[PDC_CBRT_N + 2];  // cube roots sampled over 0..1
} pdc_color;

/* Fills c (about 34 KiB: tables included) from s. */
void pdc_color_init(pdc_color* c, const pdc_settings* s);
/* 1 if RGBA8 pixels p1 and p2 (the pixel at index i of the image) are
 * farther apart than the threshold, else 0. */
int  pdc_color_differs(const pdc_color* c, const uint8_t* p1, const uint8_t* p2, size_t i);

/* pixelmatch 8.0.0's antialiased(): (x, y) of im (RGBA8) sits on a
 * brightness ramp whose darkest or brightest neighbour is flat in both im
 * and other. */
int  pdc_antialiased(const pdr_image* im, int x, int y, const pdr_image* other);

/* ffmpeg's rgb24 -> gray luma of w RGBA8 pixels. */
void pdc_luma_row(const uint8_t* rgba, int w, uint8_t* y);
/* ffmpeg's SSIM of two 8-bit planes (w x h, strides sa / sb); NAN below 8x8.
 * Rows outside [r0, r1] are equal in both (windows there count as 1, as
 * computing them gives); r0 > r1: identical planes. */
double pdc_ssim_plane(const uint8_t* a, ptrdiff_t sa, const uint8_t* b, ptrdiff_t sb,
                      int w, int h, int r0, int r1);
/* SSIM of two RGBA8 images on luma, pixels excluded by ex (w*h, may be
 * NULL) taken from e; -ENOMEM. */
int  pdc_image_ssim(const pdr_image* e, const pdr_image* a, const uint8_t* ex, double* ssim);

/* Regions of map (w*h bytes, non-zero = differing) into m (regions,
 * region_area, region_box); -ENOMEM. */
int  pdc_regions(const uint8_t* map, int w, int h, pdc_metrics* m);

/* img composited over bg as an opaque RGBA8 image (16-bit input rounded first). */
int  pdc_composite(const pdr_image* img, const unsigned char bg[3], pdr_image* out);

#endif
