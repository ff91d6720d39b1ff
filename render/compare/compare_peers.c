/* compare_peers.c — pixelmatch's colour distance and anti-aliasing rule,
 * ffmpeg's SSIM and luma, connected regions, compositing (compare_peers.h).
 *
 * The colour tests follow pixelmatch's own arithmetic step for step (same
 * tables, same order of operations in doubles), so a pixel at the threshold
 * falls on the same side as in node. */
#include "compare/compare_peers.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- colour distance ---------------------------------------------------- */

static double lin_lut(const pdc_color* t, double x)
{
    int i = (int)x;
    return t->lin[i] + (t->lin[i + 1] - t->lin[i]) * (x - i);
}

static double cbrt_lut(const pdc_color* t, double x)
{
    double u = x * PDC_CBRT_N;
    int i = (int)u;
    // cbrt bends hardest near zero, where interpolation would over-weight near-black pixels.
    if (i < PDC_CBRT_EXACT) return cbrt(x);
    return t->cbrt[i] + (t->cbrt[i + 1] - t->cbrt[i]) * (u - i);
}

static double lightness(double l, double m, double s)
{
    const double k1 = 0.206, k2 = 0.03, k3 = (1 + k1) / (1 + k2);
    double L = 0.2104542553 * l + 0.7936177850 * m - 0.0040720468 * s;
    double x = k3 * L - k1;
    return 0.5 * (x + sqrt(x * x + 4 * k2 * k3 * L));
}

static int hyab_exceeds(double dLr, double dl, double dm, double ds, double max)
{
    double rest = max - fabs(dLr);
    if (rest >= 0) {
        double da = 1.9779984951 * dl - 2.4285922050 * dm + 0.4505937099 * ds;
        double db = 0.0259040371 * dl + 0.7827717662 * dm - 0.8086757660 * ds;
        if (da * da + db * db <= rest * rest) return 0;
    }
    return 1;
}

/* Linear RGB -> cube-rooted LMS (l, m, s) and Lr. */
static void to_lms(const pdc_color* t, double lr, double lg, double lb, double out[4])
{
    out[0] = cbrt_lut(t, 0.4122214708 * lr + 0.5363325363 * lg + 0.0514459929 * lb);
    out[1] = cbrt_lut(t, 0.2119034982 * lr + 0.6806995451 * lg + 0.1073969566 * lb);
    out[2] = cbrt_lut(t, 0.0883024619 * lr + 0.2817188376 * lg + 0.6299787005 * lb);
    out[3] = lightness(out[0], out[1], out[2]);
}

static int oklab_differs(const pdc_color* c, const uint8_t* p1, const uint8_t* p2, size_t i)
{
    const pdc_color* t = c;
    double q1[4], q2[4];
    if (p1[3] == 255 && p2[3] == 255) {
        // pixelmatch's opaque path: per-channel products summed in this order.
        const double* L = t->lin;
        q1[0] = cbrt_lut(t, 0.4122214708 * L[p1[0]] + 0.5363325363 * L[p1[1]] + 0.0514459929 * L[p1[2]]);
        q1[1] = cbrt_lut(t, 0.2119034982 * L[p1[0]] + 0.6806995451 * L[p1[1]] + 0.1073969566 * L[p1[2]]);
        q1[2] = cbrt_lut(t, 0.0883024619 * L[p1[0]] + 0.2817188376 * L[p1[1]] + 0.6299787005 * L[p1[2]]);
        q2[0] = cbrt_lut(t, 0.4122214708 * L[p2[0]] + 0.5363325363 * L[p2[1]] + 0.0514459929 * L[p2[2]]);
        q2[1] = cbrt_lut(t, 0.2119034982 * L[p2[0]] + 0.6806995451 * L[p2[1]] + 0.1073969566 * L[p2[2]]);
        q2[2] = cbrt_lut(t, 0.0883024619 * L[p2[0]] + 0.2817188376 * L[p2[1]] + 0.6299787005 * L[p2[2]]);
        q1[3] = lightness(q1[0], q1[1], q1[2]);
        q2[3] = lightness(q2[0], q2[1], q2[2]);
    } else {
        double bg[3];
        if (c->fixed_bg) {
            memcpy(bg, c->bg, sizeof bg);
        } else {
            // pixelmatch 8's checkerboard: one of 8 dark/light colours per pixel.
            uint32_t h = (uint32_t)i * 0x9e3779b1u;
            bg[0] = 48 + 159 * (h >> 31);
            bg[1] = 48 + 159 * ((h >> 30) & 1);
            bg[2] = 48 + 159 * ((h >> 29) & 1);
        }
        double a1 = p1[3], a2 = p2[3], v1[3], v2[3];
        for (int k = 0; k < 3; k++) {
            v1[k] = lin_lut(t, (p1[k] * a1 + bg[k] * (255 - a1)) / 255);
            v2[k] = lin_lut(t, (p2[k] * a2 + bg[k] * (255 - a2)) / 255);
        }
        to_lms(t, v1[0], v1[1], v1[2], q1);
        to_lms(t, v2[0], v2[1], v2[2], q2);
    }
    return hyab_exceeds(q1[3] - q2[3], q1[0] - q2[0], q1[1] - q2[1], q1[2] - q2[2], c->threshold);
}

static int yiq_differs(const pdc_color* c, const uint8_t* p1, const uint8_t* p2, size_t i)
{
    double dr = p1[0] - p2[0], dg = p1[1] - p2[1], db = p1[2] - p2[2];
    double a1 = p1[3], a2 = p2[3], da = a1 - a2;
    if (!dr && !dg && !db && !da) return 0;
    if (a1 < 255 || a2 < 255) {
        double bg[3];
        if (c->fixed_bg) {
            memcpy(bg, c->bg, sizeof bg);
        } else {
            // 7.x's background from the byte offset k (a multiple of 4, so red is always 48).
            double k = (double)i * 4;
            bg[0] = 48 + 159 * fmod(k, 2);
            bg[1] = 48 + 159 * (double)((long long)(k / 1.618033988749895) % 2);
            bg[2] = 48 + 159 * (double)((long long)(k / 2.618033988749895) % 2);
        }
        dr = (p1[0] * a1 - p2[0] * a2 - bg[0] * da) / 255;
        dg = (p1[1] * a1 - p2[1] * a2 - bg[1] * da) / 255;
        db = (p1[2] * a1 - p2[2] * a2 - bg[2] * da) / 255;
    }
    double y = dr * 0.29889531 + dg * 0.58662247 + db * 0.11448223;
    double q_i = dr * 0.59597799 - dg * 0.27417610 - db * 0.32180189;
    double q_q = dr * 0.21147017 - dg * 0.52261711 + db * 0.31114694;
    double delta = 0.5053 * y * y + 0.299 * q_i * q_i + 0.1957 * q_q * q_q;
    return fabs(delta) > c->max_yiq;
}

int pdc_color_differs(const pdc_color* c, const uint8_t* p1, const uint8_t* p2, size_t i)
{
    if (memcmp(p1, p2, 4) == 0) return 0;
    return c->metric == PDC_COLOR_YIQ ? yiq_differs(c, p1, p2, i) : oklab_differs(c, p1, p2, i);
}

void pdc_color_init(pdc_color* c, const pdc_settings* s)
{
    memset(c, 0, sizeof *c);
    c->metric = s->color_metric;
    c->threshold = s->color_threshold;
    c->max_yiq = 35215 * s->color_threshold * s->color_threshold;
    c->fixed_bg = s->composite;
    for (int k = 0; k < 3; k++) c->bg[k] = s->composite ? s->composite_bg[k] : 255;
    for (int i = 0; i < 256; i++) {
        double v = i / 255.0;
        c->lin[i] = v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
    }
    c->lin[256] = c->lin[255];
    for (int i = 0; i <= PDC_CBRT_N + 1; i++) c->cbrt[i] = cbrt((double)i / PDC_CBRT_N);
}

/* ---- pixelmatch 8.0.0's anti-aliasing rule ------------------------------ */

static const uint8_t* px_at(const pdr_image* im, int x, int y)
{
    return im->data + (size_t)y * (size_t)im->stride + 4 * (size_t)x;
}

/* Brightness step from centre c to neighbour n: Rec.601 luma of the two over
 * white; equal luma but different alpha gives the alpha step. */
static double brightness_delta(const uint8_t* c, const uint8_t* n)
{
    double dr = c[0] - n[0], dg = c[1] - n[1], db = c[2] - n[2];
    double da = c[3] - n[3];
    if (!dr && !dg && !db && !da) return 0;
    if (c[3] < 255 || n[3] < 255) {
        dr = (c[0] * (double)c[3] - n[0] * (double)n[3] - 255 * da) / 255;
        dg = (c[1] * (double)c[3] - n[1] * (double)n[3] - 255 * da) / 255;
        db = (c[2] * (double)c[3] - n[2] * (double)n[3] - 255 * da) / 255;
        double d = dr * 0.29889531 + dg * 0.58662247 + db * 0.11448223;
        return d == 0 && da ? da / 2 : d;
    }
    return dr * 0.29889531 + dg * 0.58662247 + db * 0.11448223;
}

/* More than two of the 8 neighbours (the border counting as one) equal to (x1, y1). */
static int many_siblings(const pdr_image* im, int x1, int y1)
{
    int x0 = x1 > 0 ? x1 - 1 : 0, y0 = y1 > 0 ? y1 - 1 : 0;
    int x2 = x1 < im->width - 1 ? x1 + 1 : im->width - 1;
    int y2 = y1 < im->height - 1 ? y1 + 1 : im->height - 1;
    int zeroes = x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2;
    const uint8_t* c = px_at(im, x1, y1);
    for (int x = x0; x <= x2; x++)
        for (int y = y0; y <= y2; y++) {
            if (x == x1 && y == y1) continue;
            zeroes += memcmp(c, px_at(im, x, y), 4) == 0;
            if (zeroes > 2) return 1;
        }
    return 0;
}

int pdc_antialiased(const pdr_image* im, int x1, int y1, const pdr_image* other)
{
    int x0 = x1 > 0 ? x1 - 1 : 0, y0 = y1 > 0 ? y1 - 1 : 0;
    int x2 = x1 < im->width - 1 ? x1 + 1 : im->width - 1;
    int y2 = y1 < im->height - 1 ? y1 + 1 : im->height - 1;
    int zeroes = x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2;
    double lmin = 0, lmax = 0;
    int minx = 0, miny = 0, maxx = 0, maxy = 0;
    const uint8_t* c = px_at(im, x1, y1);
    for (int x = x0; x <= x2; x++)
        for (int y = y0; y <= y2; y++) {
            if (x == x1 && y == y1) continue;
            double d = brightness_delta(c, px_at(im, x, y));
            if (d == 0) {
                if (++zeroes > 2) return 0;
            } else if (d < lmin) {
                lmin = d, minx = x, miny = y;
            } else if (d > lmax) {
                lmax = d, maxx = x, maxy = y;
            }
        }
    if (lmin == 0 || lmax == 0) return 0;
    return (many_siblings(im, minx, miny) && many_siblings(other, minx, miny))
           || (many_siblings(im, maxx, maxy) && many_siblings(other, maxx, maxy));
}

/* ---- ffmpeg's luma and SSIM --------------------------------------------- */

void pdc_luma_row(const uint8_t* p, int w, uint8_t* out)
{
    // swscale's rgb24ToY: BT.601 limited range at 14 bits (0.299 * 219/255
    // * 2^15 rounded, and so on), its 15-bit range expansion to full-range
    // gray (lumRangeToJpeg), then (v + 64) >> 7.
    for (int x = 0; x < w; x++, p += 4) {
        int32_t v = (8414 * p[0] + 16519 * p[1] + 3208 * p[2] + (32 << 14) + (1 << 8)) >> 9;
        v *= 2;
        if (v > 30189) v = 30189;
        v = (v * 19077 - 39057361) >> 14;
        v = (v + 64) >> 7;
        out[x] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
    }
}

/* The 4x4 block sums of one block row: column sums over the 4 pixel rows
 * first (a loop the compiler vectorizes), then 4 columns a block — the same
 * integers as summing each block directly. */
static void ssim_4x4(const uint8_t* a, ptrdiff_t sa, const uint8_t* b, ptrdiff_t sb,
                     int (*sums)[4], int n, uint32_t* col)
{
    int w = 4 * n;
    uint32_t* c1 = col;
    uint32_t* c2 = col + w;
    uint32_t* css = col + 2 * w;
    uint32_t* c12 = col + 3 * w;
    memset(col, 0, sizeof *col * 4 * (size_t)w);
    for (int y = 0; y < 4; y++) {
        const uint8_t* pa = a + y * sa;
        const uint8_t* pb = b + y * sb;
        for (int x = 0; x < w; x++) {
            uint32_t u = pa[x], v = pb[x];
            c1[x] += u;
            c2[x] += v;
            css[x] += u * u + v * v;
            c12[x] += u * v;
        }
    }
    for (int z = 0; z < n; z++) {
        const int x = 4 * z;
        sums[z][0] = (int)(c1[x] + c1[x + 1] + c1[x + 2] + c1[x + 3]);
        sums[z][1] = (int)(c2[x] + c2[x + 1] + c2[x + 2] + c2[x + 3]);
        sums[z][2] = (int)(css[x] + css[x + 1] + css[x + 2] + css[x + 3]);
        sums[z][3] = (int)(c12[x] + c12[x + 1] + c12[x + 2] + c12[x + 3]);
    }
}

static float ssim_end1(int s1, int s2, int ss, int s12)
{
    // The filter's constants: C1, C2 scaled by its 64-sample sums.
    const int c1 = (int)(.01 * .01 * 255 * 255 * 64 + .5);
    const int c2 = (int)(.03 * .03 * 255 * 255 * 64 * 63 + .5);
    int vars = ss * 64 - s1 * s1 - s2 * s2;
    int covar = s12 * 64 - s1 * s2;
    return (float)(2 * s1 * s2 + c1) * (float)(2 * covar + c2)
           / ((float)(s1 * s1 + s2 * s2 + c1) * (float)(vars + c2));
}

double pdc_ssim_plane(const uint8_t* a, ptrdiff_t sa, const uint8_t* b, ptrdiff_t sb,
                      int width, int height, int r0, int r1)
{
    int w4 = width >> 2, h4 = height >> 2;
    if (w4 < 2 || h4 < 2) return NAN;
    int (*buf)[4] = malloc(sizeof *buf * (size_t)(2 * w4 + 6));
    uint32_t* col = malloc(sizeof *col * 16 * (size_t)w4);
    if (!buf || !col) {
        free(buf);
        free(col);
        return NAN;
    }
    int (*sum0)[4] = buf;            // 4x4 sums of block row y
    int (*sum1)[4] = buf + w4 + 3;   // and of block row y - 1
    double ssim = 0;
    int have = -1;                   // block row in sum0
    for (int y = 1; y < h4; y++) {
        // Window row y covers pixel rows 4(y-1) .. 4y+3; outside [r0, r1] both
        // planes are equal and every window gives exactly 1.
        if (4 * (y - 1) > r1 || 4 * y + 3 < r0) {
            ssim += (float)(w4 - 1);
            continue;
        }
        if (have == y - 1) {
            int (*t)[4] = sum0;
            sum0 = sum1;
            sum1 = t;
        } else {
            ssim_4x4(a + 4 * (ptrdiff_t)(y - 1) * sa, sa, b + 4 * (ptrdiff_t)(y - 1) * sb, sb, sum1, w4, col);
        }
        ssim_4x4(a + 4 * (ptrdiff_t)y * sa, sa, b + 4 * (ptrdiff_t)y * sb, sb, sum0, w4, col);
        have = y;
        float row = 0;
        for (int i = 0; i < w4 - 1; i++)
            row += ssim_end1(sum0[i][0] + sum0[i + 1][0] + sum1[i][0] + sum1[i + 1][0],
                             sum0[i][1] + sum0[i + 1][1] + sum1[i][1] + sum1[i + 1][1],
                             sum0[i][2] + sum0[i + 1][2] + sum1[i][2] + sum1[i + 1][2],
                             sum0[i][3] + sum0[i + 1][3] + sum1[i][3] + sum1[i + 1][3]);
        ssim += row;
    }
    free(buf);
    free(col);
    return ssim / ((double)(h4 - 1) * (w4 - 1));
}

int pdc_image_ssim(const pdr_image* e, const pdr_image* a, const uint8_t* ex, double* ssim)
{
    int w = e->width, h = e->height, r0 = h, r1 = -1;
    for (int y = 0; y < h; y++)
        if (memcmp(e->data + (size_t)y * (size_t)e->stride, a->data + (size_t)y * (size_t)a->stride,
                   (size_t)w * 4) != 0) {
            if (r0 == h) r0 = y;
            r1 = y;
        }
    if (r1 < 0) {
        *ssim = 1;
        return 0;
    }
    uint8_t* ye = malloc((size_t)w * (size_t)h * 2);
    if (!ye) return -ENOMEM;
    uint8_t* ya = ye + (size_t)w * (size_t)h;
    // Only the rows of windows that reach a changed row are read.
    int lo = r0 - 8 < 0 ? 0 : r0 - 8, hi = r1 + 8 >= h ? h - 1 : r1 + 8;
    for (int y = lo; y <= hi; y++) {
        uint8_t* le = ye + (size_t)y * (size_t)w;
        uint8_t* la = ya + (size_t)y * (size_t)w;
        pdc_luma_row(e->data + (size_t)y * (size_t)e->stride, w, le);
        pdc_luma_row(a->data + (size_t)y * (size_t)a->stride, w, la);
        for (int x = 0; ex && x < w; x++)
            if (ex[(size_t)y * (size_t)w + (size_t)x]) la[x] = le[x];
    }
    *ssim = pdc_ssim_plane(ye, w, ya, w, w, h, r0, r1);
    free(ye);
    return 0;
}

/* ---- regions ------------------------------------------------------------- */

/* Runs of differing pixels, one row at a time, joined by union-find: a
 * photo-like pair that differs everywhere is one run a row, not a label a
 * pixel. */
typedef struct run {
    int     x0, x1, y;   // px, inclusive
    int32_t parent;      // union-find over run indices (the root is the region's first run)
} run;

static int32_t run_root(run* r, int32_t i)
{
    while (r[i].parent != i) {
        r[i].parent = r[r[i].parent].parent;
        i = r[i].parent;
    }
    return i;
}

int pdc_regions(const uint8_t* map, int w, int h, pdc_metrics* m)
{
    m->regions = 0;
    m->region_area = 0;
    for (int k = 0; k < 4; k++) m->region_box[k] = -1;
    run* r = NULL;
    size_t n = 0, cap = 0;
    size_t prev0 = 0, prev1 = 0;   // runs of the row above: [prev0, prev1)
    for (int y = 0; y < h; y++) {
        const uint8_t* row = map + (size_t)y * (size_t)w;
        size_t cur0 = n;
        for (int x = 0; x < w;) {
            if (!row[x]) {
                x++;
                continue;
            }
            int x0 = x;
            while (x < w && row[x]) x++;
            if (n == cap) {
                size_t nc = cap ? 2 * cap : 1024;
                run* v = realloc(r, nc * sizeof *v);
                if (!v) goto fail;
                r = v;
                cap = nc;
            }
            r[n] = (run){ x0, x - 1, y, (int32_t)n };
            // 8-connected: a run above touches when the x ranges overlap or meet diagonally.
            for (size_t j = prev0; j < prev1; j++) {
                if (r[j].x1 < x0 - 1) {
                    prev0 = j + 1;   // it ends left of every later run too
                    continue;
                }
                if (r[j].x0 > x) break;
                int32_t ra = run_root(r, (int32_t)n), rb = run_root(r, (int32_t)j);
                if (ra != rb) r[ra > rb ? ra : rb].parent = ra < rb ? ra : rb;
            }
            n++;
        }
        prev0 = cur0;
        prev1 = n;
    }
    if (n) {
        int64_t* area = calloc(n, sizeof *area);
        if (!area) goto fail;
        int32_t best = -1;
        for (size_t i = 0; i < n; i++) {
            int32_t q = run_root(r, (int32_t)i);
            if (q == (int32_t)i) m->regions++;
            area[q] += r[i].x1 - r[i].x0 + 1;
        }
        // The largest region; of equal ones the first in reading order.
        for (size_t i = 0; i < n; i++)
            if (r[i].parent == (int32_t)i && (best < 0 || area[i] > area[best])) best = (int32_t)i;
        int x0 = w, y0 = h, x1 = -1, y1 = -1;
        for (size_t i = 0; i < n; i++) {
            if (run_root(r, (int32_t)i) != best) continue;
            if (r[i].x0 < x0) x0 = r[i].x0;
            if (r[i].x1 > x1) x1 = r[i].x1;
            if (r[i].y < y0) y0 = r[i].y;
            if (r[i].y > y1) y1 = r[i].y;
        }
        m->region_area = (long)area[best];
        m->region_box[0] = x0;
        m->region_box[1] = y0;
        m->region_box[2] = x1;
        m->region_box[3] = y1;
        free(area);
    }
    free(r);
    return 0;
fail:
    free(r);
    return -ENOMEM;
}

/* ---- compositing ---------------------------------------------------------- */

int pdc_composite(const pdr_image* img, const unsigned char bg[3], pdr_image* out)
{
    int r = pdr_image_alloc(out, img->width, img->height);
    if (r < 0) return r;
    for (int y = 0; y < img->height; y++) {
        const uint8_t* s = img->data + (size_t)y * (size_t)img->stride;
        uint8_t* d = out->data + (size_t)y * (size_t)out->stride;
        for (int x = 0; x < img->width; x++, d += 4) {
            unsigned v[4];
            for (int c = 0; c < 4; c++)
                v[c] = img->depth == 16 ? (((const uint16_t*)s)[4 * x + c] * 255u + 32767u) / 65535u
                                        : s[4 * x + c];
            // Rounded to 8 bits: what a viewer shows; fully transparent pixels become bg.
            for (int c = 0; c < 3; c++) d[c] = (uint8_t)((v[c] * v[3] + bg[c] * (255 - v[3]) + 127) / 255);
            d[3] = 255;
        }
    }
    return 0;
}
