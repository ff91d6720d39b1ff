/* fuzz_png — libFuzzer target for the PNG loader compare uses.
 *
 * Input: a PNG file's bytes.  It goes through pdr_png_read_mem() at both
 * depths with a pixel budget of 2^20 (tRNS applied at 8 bits, ignored at 16,
 * so both readings run), and a decoded image through the hash, the metrics
 * against itself, and against a copy with a few pixels changed under the
 * peers' rules (pixelmatch's colour distance and anti-aliasing test,
 * compositing, SSIM, regions).  Beyond the sanitizers it checks the
 * contract: a failure, or a warning (a file read past a missing IEND), is
 * one non-empty line naming the input, a success stays within the budget,
 * an image measured against itself is equal, and the changed copy's regions
 * and SSIM are within their bounds.
 */
#include <math.h>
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
        char warn[256] = "";
        pdr_png_read_settings rs = { .max_pixels = 1L << 20, .keep16 = keep16, .ignore_trns = keep16,
                                     .warning = warn, .warning_len = sizeof warn };
        pdr_image img;
        char err[512] = "";
        int r = pdr_png_read_mem(data, size, "fuzz.png", &rs, &img, err, sizeof err);
        if (warn[0] && (strchr(warn, '\n') || !strstr(warn, "fuzz.png"))) {
            fprintf(stderr, "bad warning for %d: '%s'\n", r, warn);
            abort();
        }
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
        if (pdc_measure(&img, &img, &s, NULL, &m) != 0 || m.rms != 0 || m.diff_pixels != 0
            || m.ssim != 1 || m.regions != 0) {
            fprintf(stderr, "an image differs from itself\n");
            abort();
        }
        // A copy with a few pixels changed, under the peers' rules.
        pdr_image other;
        if (img.depth == 8 && pdr_image_alloc(&other, img.width, img.height) == 0) {
            for (int y = 0; y < img.height; y++)
                memcpy(other.data + (size_t)y * (size_t)other.stride,
                       img.data + (size_t)y * (size_t)img.stride, (size_t)img.width * 4);
            long n = (long)img.width * img.height;
            for (long k = 0; k < 5; k++) {
                long i = (long)((k * 2654435761u + size) % (unsigned long)n);
                other.data[(size_t)(i / img.width) * (size_t)other.stride + 4 * (size_t)(i % img.width)] ^= 0x5a;
            }
            s.color_threshold = 0.05;
            s.color_metric = (int)(size & 1);
            s.composite = keep16;
            s.ignore_aa = 1;
            s.max_region = 2;
            s.min_ssim = 0.5;
            if (pdc_measure(&img, &other, &s, NULL, &m) != 0 || m.diff_pixels > 5 || m.region_area > m.diff_pixels
                || m.regions > m.diff_pixels || (m.diff_pixels && m.regions < 1)
                || !(isnan(m.ssim) || (m.ssim >= -1 && m.ssim <= 1))) {
                fprintf(stderr, "out of contract against a changed copy: %ld pixels, %d regions, "
                        "largest %ld, ssim %g\n", m.diff_pixels, m.regions, m.region_area, m.ssim);
                abort();
            }
            pdc_metrics_pass(&m, &s, NULL, 0);
            pdr_image_free(&other);
        }
        pdr_image_free(&img);
    }
    return 0;
}
