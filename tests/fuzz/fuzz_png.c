/* fuzz_png — libFuzzer target for the PNG loader compare uses.
 *
 * Input: a PNG file's bytes.  It goes through pdr_png_read_mem() at both
 * depths with a pixel budget of 2^20, and a decoded image through the
 * hash and the metrics against itself.  Beyond the sanitizers it checks the
 * contract: a failure leaves one non-empty line naming the input, a success
 * stays within the budget, and an image measured against itself is equal.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare.h"
#include "compare/compare_priv.h"
#include "io/pngio.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    for (int keep16 = 0; keep16 < 2; keep16++) {
        pdr_png_read_settings rs = { 1L << 20, keep16, 0 };
        pdr_image img;
        char err[512] = "";
        int r = pdr_png_read_mem(data, size, "fuzz.png", &rs, &img, err, sizeof err);
        if (r < 0) {
            if (!err[0] || strchr(err, '\n') || !strstr(err, "fuzz.png")) {
                fprintf(stderr, "bad message for %d: '%s'\n", r, err);
                abort();
            }
            continue;
        }
        if (img.width <= 0 || img.height <= 0 || (long)img.width * img.height > rs.max_pixels
            || (img.depth != 8 && img.depth != 16) || (img.depth == 16 && !keep16)) {
            fprintf(stderr, "out of contract: %dx%d depth %d\n", img.width, img.height, img.depth);
            abort();
        }
        char hex[65];
        pdc_image_hash(&img, hex);
        pdc_settings s;
        pdc_default_settings(&s);
        s.ignore_aa = keep16;   // the per-pixel path, with the anti-aliasing test
        pdc_metrics m;
        if (pdc_measure(&img, &img, &s, NULL, &m) != 0 || m.rms != 0 || m.diff_pixels != 0) {
            fprintf(stderr, "an image differs from itself\n");
            abort();
        }
        pdr_image_free(&img);
    }
    return 0;
}
