#include "plot/ticks.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MINUS     "\xe2\x88\x92"  // U+2212
#define TIMES     "\xc3\x97"      // U+00D7
#define INFINITY_SIGN "\xe2\x88\x9e"

/* Margins, as fractions of the data span (of its decades on log axes). */
#define MARGIN    0.05
/* Below this relative span a range counts as one value. */
#define SINGULAR  1e-12
/* Offset labels are used when they save at least this many digits. */
#define OFFSET_DIGITS 4
/* Labels switch to mantissa × 10^p outside 10^SCI_LOW .. 10^SCI_HIGH. */
#define SCI_LOW   (-4)
#define SCI_HIGH  5

/* Exact powers of ten that doubles hold. */
static const double p10[23] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
};

/* m * 10^e; for integer m and |e| <= 22 one correctly rounded operation, so
 * the result is the double nearest the decimal number. */
static double scale10(double m, int e)
{
    if (e >= 0) return e <= 22 ? m * p10[e] : m * pow(10.0, e);
    return -e <= 22 ? m / p10[-e] : m / pow(10.0, -e);
}

/* A bounded string builder: appends stop at the end, `over` remembers it. */
typedef struct sbuf {
    char*  s;
    size_t size, len;
    int    over;
} sbuf;

static void sb_init(sbuf* b, char* s, size_t size)
{
    b->s = s;
    b->size = size;
    b->len = 0;
    b->over = size == 0;
    if (size) s[0] = 0;
}

static void sb_add(sbuf* b, const char* str)
{
    size_t n = strlen(str);
    if (b->over || b->len + n >= b->size) {
        b->over = 1;
        return;
    }
    memcpy(b->s + b->len, str, n + 1);
    b->len += n;
}

/* Pango's <sup> is set smaller and raised like a typeset exponent, and reads
 * better than the small Unicode superscript digits. */
static void sb_sup_int(sbuf* b, long k)
{
    char d[24];
    snprintf(d, sizeof d, "%ld", k < 0 ? -k : k);
    sb_add(b, "<sup>");
    if (k < 0) sb_add(b, MINUS);
    sb_add(b, d);
    sb_add(b, "</sup>");
}

/* L * 10^-dec as a decimal with exactly dec decimals (dec >= 0; strip drops
 * trailing zeros), or L * 10^-dec with zeros appended when dec < 0. */
static void sb_fixed(sbuf* b, int64_t L, int dec, int strip)
{
    uint64_t a = L < 0 ? (uint64_t)0 - (uint64_t)L : (uint64_t)L;
    char digits[24];
    snprintf(digits, sizeof digits, "%llu", (unsigned long long)a);
    if (L < 0 && a) sb_add(b, MINUS);
    if (dec <= 0) {
        sb_add(b, digits);
        for (int i = 0; i < -dec && a; i++) sb_add(b, "0");
        return;
    }
    // Left-pad to more than dec digits, then put the point dec from the end.
    char buf[64];
    int n = (int)strlen(digits), pad = dec + 1 - n;
    if (pad < 0) pad = 0;
    if (pad + n + 2 > (int)sizeof buf) {
        b->over = 1;
        return;
    }
    memset(buf, '0', (size_t)pad);
    memcpy(buf + pad, digits, (size_t)n);
    int len = pad + n;
    memmove(buf + len - dec + 1, buf + len - dec, (size_t)dec);
    buf[len - dec] = '.';
    buf[len + 1] = 0;
    if (strip) {
        char* e = buf + len;
        while (*e == '0') *e-- = 0;
        if (*e == '.') *e = 0;
    }
    sb_add(b, buf);
}

int pdp_format_pow10(int k, char* buf, size_t size)
{
    sbuf b;
    sb_init(&b, buf, size);
    sb_add(&b, "10");
    sb_sup_int(&b, k);
    return b.over ? -ENOSPC : 0;
}

void pdp_view_limits(double dmin, double dmax, pdp_scale scale, double* lo, double* hi)
{
    if (scale == PDP_SCALE_LOG) {
        if (!(dmin > 0) || !(dmax >= dmin) || !isfinite(dmax)) {
            *lo = 1;
            *hi = 10;
            return;
        }
        double l0 = log10(dmin), l1 = log10(dmax), span = l1 - l0;
        if (dmax - dmin <= SINGULAR * dmax) {
            l0 -= 1;
            l1 += 1;
        } else {
            l0 -= MARGIN * span;
            l1 += MARGIN * span;
        }
        *lo = pow(10.0, l0);
        *hi = pow(10.0, l1);
        if (!(*lo > 0) || !isfinite(*hi)) {
            *lo = dmin;
            *hi = dmax;
        }
        return;
    }
    if (!isfinite(dmin) || !isfinite(dmax) || dmin > dmax) {
        *lo = 0;
        *hi = 1;
        return;
    }
    double mag = fmax(fabs(dmin), fabs(dmax));
    double span = dmax - dmin;
    if (span <= SINGULAR * mag) {
        double c = dmin + 0.5 * span;
        double d = c == 0 ? 1 : MARGIN * fabs(c);
        *lo = c - d;
        *hi = c + d;
    } else {
        *lo = dmin - MARGIN * span;
        *hi = dmax + MARGIN * span;
    }
    if (!isfinite(*lo) || !isfinite(*hi)) {
        *lo = dmin;
        *hi = dmax;
    }
}

int pdp_max_ticks(double length, double font_px, int horizontal)
{
    if (!(font_px > 0) || !(length > 0)) return 2;
    double n = floor(length / ((horizontal ? 3.0 : 2.0) * font_px)) + 1;
    if (n < 2) n = 2;
    if (n > 10) n = 10;
    return (int)n;
}

static int clamp_max(int max_ticks)
{
    if (max_ticks < 2) return 2;
    if (max_ticks > PDP_MAX_TICKS) return PDP_MAX_TICKS;
    return max_ticks;
}

/* Number of integers k with k*step in [lo, hi], and the first one. */
static int64_t count_steps(double lo, double hi, double step, int64_t* kmin)
{
    double a = ceil(lo / step - 1e-9), b = floor(hi / step + 1e-9);
    *kmin = (int64_t)a;
    return (int64_t)b - (int64_t)a + 1;
}

static int ticks_linear(double lo, double hi, int max_ticks, pdp_ticks* t)
{
    double span = hi - lo, mag = fmax(fabs(lo), fabs(hi));
    if (!isfinite(span)) return -ERANGE;
    if (span < 1e-13 * mag) return -ERANGE;
    static const int mult[3] = { 1, 2, 5 };
    int e = (int)floor(log10(span / max_ticks)) - 1;
    int m = 1;
    int64_t kmin = 0, count = 0;
    for (int found = 0; !found; e++) {
        for (int i = 0; i < 3 && !found; i++) {
            count = count_steps(lo, hi, scale10(mult[i], e), &kmin);
            if (count <= max_ticks) {
                m = mult[i];
                found = 1;
            }
        }
        if (found) break;
    }
    if (count < 1) count = 0;
    t->n = (int)count;
    int64_t L[PDP_MAX_TICKS];
    for (int i = 0; i < t->n; i++) {
        L[i] = (kmin + i) * m;  // the tick in units of 10^e
        t->v[i] = scale10((double)L[i], e);
    }
    if (t->n == 0) return 0;

    // Offset: when the ticks sit close together far from zero, label their
    // differences from a round number: the first tick, truncated to the power
    // of ten above the ticks' spread.
    int64_t off = 0;
    int use_off = 0;
    double amax = fmax(fabs(t->v[0]), fabs(t->v[t->n - 1]));
    if ((lo > 0 || hi < 0) && amax > 0 && t->n > 1) {
        int64_t spread = L[t->n - 1] - L[0], q = 1;
        int j = 0;
        while (q < spread) {
            q *= 10;
            j++;
        }
        int oom = (int)floor(log10(amax));
        if (oom - (e + j) + 1 >= OFFSET_DIGITS) {
            int64_t f = L[0] / q;
            if (L[0] % q && L[0] < 0) f--;  // floor, also for negative ticks
            off = f * q;
            use_off = 1;
        }
    }
    int64_t lmax = 0;
    for (int i = 0; i < t->n; i++) {
        L[i] -= off;
        int64_t a = L[i] < 0 ? -L[i] : L[i];
        if (a > lmax) lmax = a;
    }
    int p = 0;
    if (lmax > 0) {
        int digits = 0;
        for (int64_t a = lmax; a; a /= 10) digits++;
        int oom = digits - 1 + e;
        if (oom <= SCI_LOW || oom >= SCI_HIGH) p = oom;
    }
    for (int i = 0; i < t->n; i++) {
        sbuf b;
        sb_init(&b, t->label[i], PDP_LABEL_MAX);
        sb_fixed(&b, L[i], p - e, 0);
    }
    sbuf c;
    sb_init(&c, t->corner, sizeof t->corner);
    if (p != 0) {
        sb_add(&c, TIMES "10");
        sb_sup_int(&c, p);
    }
    if (use_off) {
        sb_add(&c, p != 0 ? (off < 0 ? " " MINUS " " : " + ") : (off < 0 ? MINUS : "+"));
        sb_fixed(&c, off < 0 ? -off : off, -e, 1);
    }
    return 0;
}

static void add_minor(pdp_ticks* t, double v)
{
    if (t->nminor < PDP_MAX_MINOR) t->minor[t->nminor++] = v;
}

/* Labels of m × 10^k on a log axis: decimals where they are short. */
static void log_label(char* s, int m, int k)
{
    sbuf b;
    sb_init(&b, s, PDP_LABEL_MAX);
    if (m == 1) {
        sb_add(&b, "10");
        sb_sup_int(&b, k);
    } else if (k >= SCI_LOW + 1 && k <= SCI_HIGH - 1) {
        sb_fixed(&b, m, -k, 1);
    } else {
        char d[4] = { (char)('0' + m), 0, 0, 0 };
        sb_add(&b, d);
        sb_add(&b, TIMES "10");
        sb_sup_int(&b, k);
    }
}

static int ticks_log(double lo, double hi, int max_ticks, pdp_ticks* t)
{
    double l0 = log10(lo), l1 = log10(hi);
    int d0 = (int)ceil(l0 - 1e-10), d1 = (int)floor(l1 + 1e-10);
    int ndec = d1 - d0 + 1;
    if (ndec >= 2) {
        int stride = 1;
        for (;; stride++) {
            int a = (int)ceil((double)d0 / stride), b = (int)floor((double)d1 / stride);
            if (b - a + 1 <= max_ticks) break;
        }
        for (int k = d0; k <= d1; k++) {
            if (k % stride == 0) {
                t->v[t->n] = scale10(1, k);
                log_label(t->label[t->n], 1, k);
                t->n++;
            } else {
                add_minor(t, scale10(1, k));
            }
        }
        if (stride == 1) {
            for (int k = d0 - 1; k <= d1; k++)
                for (int m = 2; m <= 9; m++) {
                    double v = scale10(m, k);
                    if (v >= lo && v <= hi) add_minor(t, v);
                }
        }
        return 0;
    }
    // Less than two decades in view: multiples of decades, fine first.
    static const int sets[2][10] = { { 1, 2, 3, 4, 5, 6, 7, 8, 9, 0 }, { 1, 2, 5, 0 } };
    int k0 = (int)floor(l0) - 1, k1 = (int)ceil(l1);
    for (int s = 0; s < 2; s++) {
        int n = 0;
        for (int k = k0; k <= k1; k++)
            for (const int* m = sets[s]; *m; m++) {
                double v = scale10(*m, k);
                if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) n++;
            }
        if (n < 2 || n > max_ticks) continue;
        for (int k = k0; k <= k1; k++)
            for (int m = 1; m <= 9; m++) {
                double v = scale10(m, k);
                if (!(v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12))) continue;
                int major = 0;
                for (const int* q = sets[s]; *q; q++) major |= *q == m;
                if (major) {
                    t->v[t->n] = v;
                    log_label(t->label[t->n], m, k);
                    t->n++;
                } else {
                    add_minor(t, v);
                }
            }
        return 0;
    }
    // Narrower still: linear steps read better than any decade.
    return ticks_linear(lo, hi, max_ticks, t);
}

int pdp_ticks_make(double lo, double hi, pdp_scale scale, int max_ticks, pdp_ticks* t)
{
    memset(t, 0, sizeof(*t));
    t->scale = scale;
    t->lo = lo;
    t->hi = hi;
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi)) return -EINVAL;
    max_ticks = clamp_max(max_ticks);
    if (scale == PDP_SCALE_LOG) {
        if (!(lo > 0)) return -EINVAL;
        return ticks_log(lo, hi, max_ticks, t);
    }
    return ticks_linear(lo, hi, max_ticks, t);
}

int pdp_ticks_auto(double dmin, double dmax, pdp_scale scale, int max_ticks, pdp_ticks* t)
{
    double lo, hi;
    pdp_view_limits(dmin, dmax, scale, &lo, &hi);
    return pdp_ticks_make(lo, hi, scale, max_ticks, t);
}

int pdp_format_sci(double v, int decimals, char* buf, size_t size)
{
    sbuf b;
    sb_init(&b, buf, size);
    if (decimals < 0) decimals = 0;
    if (decimals > 15) decimals = 15;
    if (isnan(v)) {
        sb_add(&b, "NaN");
    } else if (isinf(v)) {
        sb_add(&b, v < 0 ? MINUS INFINITY_SIGN : INFINITY_SIGN);
    } else if (v == 0) {
        sb_add(&b, "0");
    } else {
        double a = fabs(v);
        int e = (int)floor(log10(a));
        char m[32];
        snprintf(m, sizeof m, "%.*f", decimals, scale10(a, -e));
        if (m[0] == '1' && m[1] == '0') {  // rounding carried into a new digit
            e++;
            snprintf(m, sizeof m, "%.*f", decimals, scale10(a, -e));
        } else if (m[0] == '0') {  // 10^e itself came out a hair low
            e--;
            snprintf(m, sizeof m, "%.*f", decimals, scale10(a, -e));
        }
        if (v < 0) sb_add(&b, MINUS);
        sb_add(&b, m);
        if (e != 0) {
            sb_add(&b, TIMES "10");
            sb_sup_int(&b, e);
        }
    }
    return b.over ? -ENOSPC : 0;
}

int pdp_format_shortest(double v, char* buf, size_t size)
{
    sbuf b;
    sb_init(&b, buf, size);
    if (!isfinite(v)) return pdp_format_sci(v, 0, buf, size);
    char s[48];
    int prec = 1;
    for (; prec < 17; prec++) {
        snprintf(s, sizeof s, "%.*e", prec - 1, v);
        if (strtod(s, NULL) == v) break;
    }
    snprintf(s, sizeof s, "%.*e", prec - 1, v);
    char* e = strchr(s, 'e');
    int x = (int)strtol(e + 1, NULL, 10);
    *e = 0;
    if (v < 0) sb_add(&b, MINUS);
    if (v == 0 || (x > -5 && x < 16)) {
        // Positional notation with just the digits that round-trip.
        int dec = prec - 1 - x;
        snprintf(s, sizeof s, "%.*f", dec > 0 ? dec : 0, fabs(v));
        sb_add(&b, s);
        if (!strchr(s, '.')) sb_add(&b, ".0");
    } else {
        sb_add(&b, v < 0 ? s + 1 : s);
        sb_add(&b, TIMES "10");
        sb_sup_int(&b, x);
    }
    return b.over ? -ENOSPC : 0;
}
