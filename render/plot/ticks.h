/* ticks — axis limits, "nice" tick positions and their labels.
 *
 * Linear axes step by 1, 2 or 5 times a power of ten; log axes put ticks on
 * decades (every k-th decade when there are many, with the other decades or
 * the 2..9 multiples as minor ticks).  Labels are Pango markup (exponents in
 * <sup>) with a real minus sign (U+2212) and the same number of decimals on
 * one axis; tick values are
 * the doubles nearest the decimal numbers they name (0.3, not
 * 0.30000000000000004), and labels are made from integers, never printed
 * from binary fractions.  When ticks are tiny or huge, labels become
 * mantissas and `corner` holds the common factor ("×10<sup>−5</sup>"); when
 * the range is narrow around a large value, the labels are differences and
 * `corner` holds the offset too ("×10<sup>−5</sup> + 47.28697": value =
 * label × 10⁻⁵ + 47.28697).
 */
#ifndef PDP_TICKS_H
#define PDP_TICKS_H

#include <stddef.h>

#define PDP_MAX_TICKS  24   // major ticks on one axis
#define PDP_MAX_MINOR  96   // minor ticks on one axis
#define PDP_LABEL_MAX  64   // bytes of one tick label

typedef enum pdp_scale { PDP_SCALE_LINEAR, PDP_SCALE_LOG } pdp_scale;

typedef struct pdp_ticks {
    pdp_scale scale;
    double    lo, hi;                               // view limits, data units
    int       n;                                    // major ticks
    double    v[PDP_MAX_TICKS];                     // values, ascending (n)
    char      label[PDP_MAX_TICKS][PDP_LABEL_MAX];  // markup labels (n)
    int       nminor;                               // minor ticks
    double    minor[PDP_MAX_MINOR];                 // values (nminor)
    char      corner[96];                           // factor/offset label, "" if none
} pdp_ticks;

/* View limits for data spanning [dmin, dmax]: 5 % margins (of the decades on
 * a log axis).  A constant or a single value is padded (±5 % of it, ±1 at
 * zero; one decade on a log axis); no data (NaN) gives [0, 1] or [1, 10]. */
void pdp_view_limits(double dmin, double dmax, pdp_scale scale, double* lo, double* hi);
/* How many major ticks fit along an axis of `length` px with `font_px` text:
 * vertical axes leave two text heights per tick, horizontal ones three. */
int  pdp_max_ticks(double length, double font_px, int horizontal);
/* Ticks inside [lo, hi], at most max_ticks major ones (at least 2 are
 * attempted).  Returns 0, or -EINVAL for an empty, non-finite or (log)
 * non-positive range, -ERANGE when the range is below double resolution. */
int  pdp_ticks_make(double lo, double hi, pdp_scale scale, int max_ticks, pdp_ticks* t);
/* limits + ticks in one call, for data spanning [dmin, dmax]. */
int  pdp_ticks_auto(double dmin, double dmax, pdp_scale scale, int max_ticks, pdp_ticks* t);

/* Markup for v = m × 10^e: "4.50×10<sup>−3</sup>" with `decimals` digits
 * after the point; "4.50" when the
 * exponent is 0; "0" for zero; "NaN", "∞", "−∞".  Returns 0 or -ENOSPC. */
int  pdp_format_sci(double v, int decimals, char* buf, size_t size);
/* Markup for the shortest decimal that reads back as v, Python-repr style
 * ("0.0", "0.25", "1×10<sup>−5</sup>", "−3.5"), with a real minus sign.
 * Returns 0 or -ENOSPC. */
int  pdp_format_shortest(double v, char* buf, size_t size);
/* "10<sup>−12</sup>": ten to the power k, as markup. */
int  pdp_format_pow10(int k, char* buf, size_t size);

#endif
