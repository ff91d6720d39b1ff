/* compare_metrics — internal: metrics helpers shared with the driver. */
#ifndef PDC_COMPARE_METRICS_H
#define PDC_COMPARE_METRICS_H

#include "compare/compare.h"

/* No difference measured yet: size set, PSNR +inf, bbox -1. */
void pdc_metrics_empty(pdc_metrics* m, int width, int height);
/* A copy of img as RGBA8 (16-bit to its high bytes, rounded); img itself if 8-bit. */
int  pdc_image_to8(const pdr_image* img, pdr_image* out, int* owned);

/* One row of pdc_diff_image: w RGBA8 pixels of expected and actual to out. */
void pdc_diff_row(const uint8_t* e, const uint8_t* a, uint8_t* out, int w, int threshold);

#endif
