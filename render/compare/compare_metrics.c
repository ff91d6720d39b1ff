/* compare_metrics.c — pixel metrics, the pass rule and the diff image.
 *
 * Two paths: 8-bit images with nothing excluded take the vectorized row
 * measure (the common case, ~1 ms for 700 x 700); 16-bit images, masks and
 * the anti-aliasing test take the per-pixel one, in 16-bit units. */
#include "compare/compare.h"
#include "compare/compare_metrics.h"
#include "compare/compare_peers.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


void pdc_metrics_empty(pdc_metrics* m, int width, int height)
{
    memset(m, 0, sizeof *m);
    m->width = width;
    m->height = height;
    m->depth = 8;
    m->channels = 3;
    m->psnr = INFINITY;
    m->ssim = 1;
    for (int i = 0; i < 4; i++) m->bbox[i] = -1;
    for (int i = 0; i < 4; i++) m->region_box[i] = -1;
}

static void metrics_finish(pdc_metrics* m)
{
    double n = (double)m->width * m->height * m->channels;
    double mse = n > 0 ? m->sse / n : 0;
    m->rms = sqrt(mse);
    m->psnr = mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
    double px = (double)m->width * m->height;
    m->diff_fraction = px > 0 ? (double)m->diff_pixels / px : 0;
}

/* Sums over one row; branch-free so the compiler can vectorize it. */
typedef struct row_sums {
    uint64_t sse_rgb, sse_a;   // squared differences
    uint32_t and_e, and_a;     // AND of all pixels: alpha byte 0xff iff all opaque
    int      max_diff, max_ad; // largest channel / alpha difference
    int      ndiff, nalpha;    // pixels over the threshold / with an alpha change
    int      x0, x1;           // first and last pixel over the threshold (w, -1 if none)
} row_sums;

static int px_maxdiff(const uint8_t* e, const uint8_t* a)
{
    int m = 0;
    for (int c = 0; c < 4; c++) {
        int d = abs(e[c] - a[c]);
        m = d > m ? d : m;
    }
    return m;
}

static void row_measure(const uint8_t* pe, const uint8_t* pa, int w, int threshold, row_sums* s)
{
    uint64_t sse_rgb = 0, sse_a = 0;
    uint32_t and_e = 0xffffffffu, and_a = 0xffffffffu;
    int max_diff = 0, max_ad = 0, ndiff = 0, nalpha = 0, x0 = w, x1 = -1;
    for (int x = 0; x < w; x++) {
        const uint8_t* e = pe + 4 * x;
        const uint8_t* a = pa + 4 * x;
        int dr = abs(e[0] - a[0]), dg = abs(e[1] - a[1]);
        int db = abs(e[2] - a[2]), da = abs(e[3] - a[3]);
        sse_rgb += (uint32_t)(dr * dr + dg * dg + db * db);
        sse_a += (uint32_t)(da * da);
        and_e &= (uint32_t)e[3];
        and_a &= (uint32_t)a[3];
        int md = dr > dg ? dr : dg;
        md = md > db ? md : db;
        md = md > da ? md : da;
        max_diff = md > max_diff ? md : max_diff;
        max_ad = da > max_ad ? da : max_ad;
        nalpha += da != 0;
        ndiff += md > threshold;
    }
    // Found apart from the sums: tracking them inside stops the vectorizer.
    for (int x = 0; ndiff && x < w && x0 == w; x++)
        if (px_maxdiff(pe + 4 * x, pa + 4 * x) > threshold) x0 = x;
    for (int x = w - 1; ndiff && x >= 0 && x1 < 0; x--)
        if (px_maxdiff(pe + 4 * x, pa + 4 * x) > threshold) x1 = x;
    s->sse_rgb = sse_rgb;
    s->sse_a = sse_a;
    s->and_e = and_e;
    s->and_a = and_a;
    s->max_diff = max_diff;
    s->max_ad = max_ad;
    s->ndiff = ndiff;
    s->nalpha = nalpha;
    s->x0 = x0;
    s->x1 = x1;
}

/* AND of the alpha bytes of a row (0xff iff the row is opaque). */
static uint32_t row_alpha_and(const uint8_t* p, int w)
{
    uint32_t acc = 0xffu;
    for (int x = 0; x < w; x++) acc &= p[4 * x + 3];
    return acc;
}

int pdc_image_metrics(const pdr_image* e, const pdr_image* a, int threshold, pdc_metrics* m)
{
    pdc_metrics_empty(m, e->width, e->height);
    if (e->width != a->width || e->height != a->height) return -EINVAL;
    const int w = e->width;
    const size_t rowbytes = (size_t)w * 4;
    double sse_rgb = 0, sse_a = 0;
    uint32_t alpha_e = 0xffu, alpha_a = 0xffu;
    int max_diff = 0, max_ad = 0;
    long ndiff = 0, nalpha = 0;
    int x0 = w, y0 = e->height, x1 = -1, y1 = -1;
    for (int y = 0; y < e->height; y++) {
        const uint8_t* pe = e->data + (size_t)y * (size_t)e->stride;
        const uint8_t* pa = a->data + (size_t)y * (size_t)a->stride;
        // Regressions usually touch a few rows: equal rows cost a memcmp.
        if (memcmp(pe, pa, rowbytes) == 0) {
            uint32_t al = row_alpha_and(pe, w);
            alpha_e &= al;
            alpha_a &= al;
            continue;
        }
        row_sums s;
        row_measure(pe, pa, w, threshold, &s);
        sse_rgb += (double)s.sse_rgb;
        sse_a += (double)s.sse_a;
        alpha_e &= s.and_e;
        alpha_a &= s.and_a;
        if (s.max_diff > max_diff) max_diff = s.max_diff;
        if (s.max_ad > max_ad) max_ad = s.max_ad;
        nalpha += s.nalpha;
        if (s.ndiff) {
            ndiff += s.ndiff;
            if (s.x0 < x0) x0 = s.x0;
            if (s.x1 > x1) x1 = s.x1;
            if (y < y0) y0 = y;
            y1 = y;
        }
    }
    int opaque_e = (alpha_e & 0xffu) == 0xffu, opaque_a = (alpha_a & 0xffu) == 0xffu;
    // matplotlib keeps alpha only for images with some transparency.
    m->channels = opaque_e && opaque_a ? 3 : 4;
    m->sse = sse_rgb + (m->channels == 4 ? sse_a : 0);
    m->max_diff = max_diff;
    m->max_alpha_diff = max_ad;
    m->alpha_pixels = nalpha;
    m->diff_pixels = ndiff;
    m->opacity_mismatch = opaque_e != opaque_a;
    if (ndiff) {
        m->bbox[0] = x0;
        m->bbox[1] = y0;
        m->bbox[2] = x1;
        m->bbox[3] = y1;
    }
    metrics_finish(m);
    return 0;
}

static const char* px_differ(long n)
{
    return n == 1 ? "pixel differs" : "pixels differ";
}

int pdc_metrics_pass(const pdc_metrics* m, const pdc_settings* s, char* why, size_t whylen)
{
    char dummy[8];
    if (!why) {
        why = dummy;
        whylen = sizeof dummy;
    }
    why[0] = 0;
    if (m->opacity_mismatch) {
        // matplotlib compares an RGB array with an RGBA one and fails on the shapes.
        snprintf(why, whylen, "one image is fully opaque, the other has transparent pixels "
                 "(%ld %s in alpha, by up to %d)", m->alpha_pixels, px_differ(m->alpha_pixels),
                 m->max_alpha_diff);
        return 0;
    }
    if (s->tolerance >= 0 && !(m->rms <= s->tolerance)) {
        snprintf(why, whylen, "RMS %.4f > tolerance %g (%ld %s, max channel difference %d)",
                 m->rms, s->tolerance, m->diff_pixels, px_differ(m->diff_pixels), m->max_diff);
        return 0;
    }
    char by[64];
    if (s->color_threshold >= 0)
        snprintf(by, sizeof by, "by a colour distance (%s) over %g",
                 s->color_metric == PDC_COLOR_YIQ ? "YIQ" : "OKLab", s->color_threshold);
    else
        snprintf(by, sizeof by, "by more than %d", s->threshold);
    if (s->max_pixels >= 0 && m->diff_pixels > s->max_pixels) {
        snprintf(why, whylen, "%ld %s %s, over --max-pixels %ld",
                 m->diff_pixels, px_differ(m->diff_pixels), by, s->max_pixels);
        return 0;
    }
    if (s->max_pixels_pct >= 0 && m->diff_fraction * 100 > s->max_pixels_pct) {
        snprintf(why, whylen, "%.4g%% of the pixels differ %s, over --max-pixels %g%%",
                 m->diff_fraction * 100, by, s->max_pixels_pct);
        return 0;
    }
    if (s->max_region >= 0 && m->region_area > s->max_region) {
        snprintf(why, whylen, "a region of %ld differing pixels at %d,%d-%d,%d (of %d regions), "
                 "over --max-region %ld", m->region_area, m->region_box[0], m->region_box[1],
                 m->region_box[2], m->region_box[3], m->regions, s->max_region);
        return 0;
    }
    if (s->min_ssim >= 0 && !(m->ssim >= s->min_ssim)) {
        if (isnan(m->ssim))
            snprintf(why, whylen, "SSIM undefined (the images are under 8x8 pixels), --min-ssim %g",
                     s->min_ssim);
        else
            snprintf(why, whylen, "SSIM %.6f < --min-ssim %g", m->ssim, s->min_ssim);
        return 0;
    }
    return 1;
}

/* One row of the diff image.  Straight-line so the compiler vectorizes it
 * (the 4000 x 3000 diff went from 0.21 to ~0.02 s); same bytes as the
 * per-pixel rule spelled out in pdc_diff_image's comment. */
void pdc_diff_row(const uint8_t* pe, const uint8_t* pa, uint8_t* po, int w, int threshold)
{
    for (int x = 0; x < w; x++, pe += 4, pa += 4, po += 4) {
        int d0 = abs(pe[0] - pa[0]), d1 = abs(pe[1] - pa[1]);
        int d2 = abs(pe[2] - pa[2]), d3 = abs(pe[3] - pa[3]);
        int m01 = d0 > d1 ? d0 : d1, m23 = d2 > d3 ? d2 : d3;
        int md = m01 > m23 ? m01 : m23;
        // Expected over white, to grey, at 30 % contrast: the picture
        // stays recognisable but no colour in it competes with the marks.
        unsigned al = pe[3], bg = 255 * (255 - al) + 127;
        unsigned r = (pe[0] * al + bg) / 255, g = (pe[1] * al + bg) / 255, b = (pe[2] * al + bg) / 255;
        unsigned lum = (54 * r + 183 * g + 19 * b + 128) >> 8;
        unsigned v = 255 - ((255 - lum) * 3 + 5) / 10;
        int over = md > threshold, within = md > 0;
        // magenta: beyond the threshold; orange: within it
        po[0] = (uint8_t)(within ? 255 : v);
        po[1] = (uint8_t)(over ? 0 : within ? 165 : v);
        po[2] = (uint8_t)(over ? 255 : within ? 0 : v);
        po[3] = 255;
    }
}

int pdc_diff_image(const pdr_image* e, const pdr_image* a, int threshold, pdr_image* out)
{
    if (e->width != a->width || e->height != a->height) {
        memset(out, 0, sizeof *out);
        return -EINVAL;
    }
    int r = pdr_image_alloc(out, e->width, e->height);
    if (r < 0) return r;
    for (int y = 0; y < e->height; y++)
        pdc_diff_row(e->data + (size_t)y * (size_t)e->stride, a->data + (size_t)y * (size_t)a->stride,
                 out->data + (size_t)y * (size_t)out->stride, e->width, threshold);
    return 0;
}


int pdc_image_to8(const pdr_image* img, pdr_image* out, int* owned)
{
    *owned = 0;
    if (img->depth != 16) {
        *out = *img;
        return 0;
    }
    int r = pdr_image_alloc(out, img->width, img->height);
    if (r < 0) return r;
    for (int y = 0; y < img->height; y++) {
        const uint16_t* s = (const uint16_t*)(img->data + (size_t)y * (size_t)img->stride);
        uint8_t* d = out->data + (size_t)y * (size_t)out->stride;
        for (int i = 0; i < 4 * img->width; i++) d[i] = (uint8_t)((s[i] * 255u + 32767u) / 65535u);
    }
    *owned = 1;
    return 0;
}

/* ---- the general measure ----------------------------------------------- */

static unsigned chan16(const pdr_image* im, const uint8_t* row, int x, int c)
{
    return im->depth == 16 ? ((const uint16_t*)row)[4 * x + c] : row[4 * x + c] * 257u;
}

static const uint8_t* at8(const pdr_image* im, int x, int y)
{
    return im->data + (size_t)y * (size_t)im->stride + 4 * (size_t)x;
}

static int excluded_map(const pdr_image* e, const pdc_settings* s, const pdr_image* mask,
                        uint8_t** out)
{
    *out = NULL;
    if (!s->nrect && !mask) return 0;
    if (mask && (mask->width != e->width || mask->height != e->height)) return -EDOM;
    uint8_t* ex = calloc((size_t)e->width, (size_t)e->height);
    if (!ex) return -ENOMEM;
    for (int i = 0; i < s->nrect; i++) {
        const pdc_rect* q = &s->rect[i];
        for (int y = q->y; y < e->height && y < (long)q->y + q->h; y++)
            for (int x = q->x; x < e->width && x < (long)q->x + q->w; x++)
                ex[(size_t)y * (size_t)e->width + (size_t)x] = 1;
    }
    for (int y = 0; mask && y < mask->height; y++) {
        const uint8_t* row = mask->data + (size_t)y * (size_t)mask->stride;
        for (int x = 0; x < mask->width; x++) {
            unsigned r = chan16(mask, row, x, 0), g = chan16(mask, row, x, 1);
            unsigned b = chan16(mask, row, x, 2), a = chan16(mask, row, x, 3);
            unsigned mx = r > g ? r : g;
            mx = mx > b ? mx : b;
            // Non-black and at least half opaque: a white-on-black or
            // drawn-on-transparent mask both work.
            if (a >= 32768 && mx >= 32768) ex[(size_t)y * (size_t)e->width + (size_t)x] = 1;
        }
    }
    *out = ex;
    return 0;
}

/* The per-pixel measure; the differing pixels into dmap (w*h), the
 * exclusions into *exmap (owned by the caller), e8/a8 the 8-bit images. */
static int measure_general(const pdr_image* e, const pdr_image* a, const pdr_image* e8,
                           const pdr_image* a8, const pdc_settings* s, const pdr_image* mask,
                           uint8_t* dmap, uint8_t** exmap, pdc_metrics* m)
{
    int d16 = e->depth == 16 || a->depth == 16;
    pdc_metrics_empty(m, e->width, e->height);
    m->depth = d16 ? 16 : 8;
    uint8_t* ex = NULL;
    pdc_color* col = NULL;
    int r = excluded_map(e, s, mask, &ex);
    *exmap = ex;
    if (r == 0 && s->color_threshold >= 0) {
        col = malloc(sizeof *col);
        if (!col) r = -ENOMEM;
        else pdc_color_init(col, s);
    }
    if (r < 0) goto done;
    const unsigned unit = d16 ? 257 : 1;   // one 8-bit step in the units summed
    const unsigned thr = (unsigned)s->threshold * unit;
    const unsigned opaque = 255 * unit;
    uint64_t sse_rgb = 0, sse_a = 0;
    int op_e = 1, op_a = 1;
    unsigned max_diff = 0, max_ad = 0;
    long ndiff = 0, nalpha = 0, nmask = 0, naa = 0;
    int x0 = e->width, y0 = e->height, x1 = -1, y1 = -1;
    for (int y = 0; y < e->height; y++) {
        const uint8_t* pe = e->data + (size_t)y * (size_t)e->stride;
        const uint8_t* pa = a->data + (size_t)y * (size_t)a->stride;
        for (int x = 0; x < e->width; x++) {
            if (ex && ex[(size_t)y * (size_t)e->width + (size_t)x]) {
                nmask++;
                continue;
            }
            unsigned ve[4], va[4], d[4], md = 0;
            for (int c = 0; c < 4; c++) {
                // 8-bit images stay in 8-bit units so their sums are exact.
                ve[c] = d16 ? chan16(e, pe, x, c) : pe[4 * x + c];
                va[c] = d16 ? chan16(a, pa, x, c) : pa[4 * x + c];
                d[c] = ve[c] > va[c] ? ve[c] - va[c] : va[c] - ve[c];
                md = d[c] > md ? d[c] : md;
            }
            if (ve[3] != opaque) op_e = 0;
            if (va[3] != opaque) op_a = 0;
            if (md == 0) continue;
            // The pixel test: pixelmatch's colour distance, or the largest channel step.
            size_t i8 = (size_t)y * (size_t)e->width + (size_t)x;
            int differs = col ? pdc_color_differs(col, at8(e8, x, y), at8(a8, x, y), i8) : md > thr;
            if (s->ignore_aa && differs
                && (pdc_antialiased(e8, x, y, a8) || pdc_antialiased(a8, x, y, e8))) {
                naa++;
                continue;
            }
            sse_rgb += (uint64_t)d[0] * d[0] + (uint64_t)d[1] * d[1] + (uint64_t)d[2] * d[2];
            sse_a += (uint64_t)d[3] * d[3];
            max_diff = md > max_diff ? md : max_diff;
            max_ad = d[3] > max_ad ? d[3] : max_ad;
            nalpha += d[3] != 0;
            if (differs) {
                dmap[i8] = 1;
                ndiff++;
                if (x < x0) x0 = x;
                if (x > x1) x1 = x;
                if (y < y0) y0 = y;
                y1 = y;
            }
        }
    }
    m->channels = op_e && op_a ? 3 : 4;
    double u2 = (double)unit * unit;
    m->sse = ((double)sse_rgb + (m->channels == 4 ? (double)sse_a : 0)) / u2;
    m->max_diff = (int)((max_diff + unit - 1) / unit);
    m->max_alpha_diff = (int)((max_ad + unit - 1) / unit);
    m->alpha_pixels = nalpha;
    m->diff_pixels = ndiff;
    m->masked_pixels = nmask;
    m->aa_pixels = naa;
    m->opacity_mismatch = op_e != op_a;
    if (ndiff) {
        m->bbox[0] = x0;
        m->bbox[1] = y0;
        m->bbox[2] = x1;
        m->bbox[3] = y1;
    }
    metrics_finish(m);
done:
    free(col);
    return r;
}

/* The differing pixels of the fast path (largest channel step > threshold), inside its box. */
static void fast_diff_map(const pdr_image* e, const pdr_image* a, int threshold,
                          const pdc_metrics* m, uint8_t* dmap)
{
    for (int y = m->bbox[1]; m->bbox[0] >= 0 && y <= m->bbox[3]; y++) {
        const uint8_t* pe = at8(e, 0, y);
        const uint8_t* pa = at8(a, 0, y);
        uint8_t* d = dmap + (size_t)y * (size_t)e->width;
        // Branch-free, like row_measure, so it vectorizes.
        for (int x = m->bbox[0]; x <= m->bbox[2]; x++) {
            int dr = abs(pe[4 * x] - pa[4 * x]), dg = abs(pe[4 * x + 1] - pa[4 * x + 1]);
            int db = abs(pe[4 * x + 2] - pa[4 * x + 2]), da = abs(pe[4 * x + 3] - pa[4 * x + 3]);
            int md = dr > dg ? dr : dg;
            md = md > db ? md : db;
            md = md > da ? md : da;
            d[x] = md > threshold;
        }
    }
}

int pdc_measure(const pdr_image* e0, const pdr_image* a0, const pdc_settings* s,
                const pdr_image* mask, pdc_metrics* m)
{
    pdc_metrics_empty(m, e0->width, e0->height);
    if (e0->width != a0->width || e0->height != a0->height) return -EINVAL;
    pdr_image ce = { 0 }, ca = { 0 }, e8 = { 0 }, a8 = { 0 };
    int own_e = 0, own_a = 0, r = 0;
    uint8_t* dmap = NULL;
    uint8_t* ex = NULL;
    const pdr_image* e = e0;
    const pdr_image* a = a0;
    if (s->composite) {
        // What a viewer shows: over the background, invisible bytes gone.
        r = pdc_composite(e0, s->composite_bg, &ce);
        if (r == 0) r = pdc_composite(a0, s->composite_bg, &ca);
        if (r < 0) goto done;
        e = &ce;
        a = &ca;
    }
    int d16 = e->depth == 16 || a->depth == 16;
    int fast = !d16 && !s->nrect && !mask && !s->ignore_aa && s->color_threshold < 0;
    if (fast) {
        r = pdc_image_metrics(e, a, s->threshold, m);
        if (r < 0 || (m->max_diff == 0 && m->sse == 0)) goto done;
        e8 = *e;
        a8 = *a;
    } else {
        r = pdc_image_to8(e, &e8, &own_e);
        if (r == 0) r = pdc_image_to8(a, &a8, &own_a);
        if (r < 0) goto done;
    }
    dmap = calloc((size_t)e->width, (size_t)e->height);
    if (!dmap) {
        r = -ENOMEM;
        goto done;
    }
    if (fast) fast_diff_map(e, a, s->threshold, m, dmap);
    else r = measure_general(e, a, &e8, &a8, s, mask, dmap, &ex, m);
    if (r < 0) goto done;
    if (m->diff_pixels) r = pdc_regions(dmap, e->width, e->height, m);
    if (r == 0) r = pdc_image_ssim(&e8, &a8, ex, &m->ssim);
done:
    free(dmap);
    free(ex);
    if (own_e) pdr_image_free(&e8);
    if (own_a) pdr_image_free(&a8);
    pdr_image_free(&ce);
    pdr_image_free(&ca);
    return r;
}
