/* fmt17 — printf("%.17g") for doubles, byte for byte, without printf.
 *
 * Seventeen significant digits always read back as the same double, and
 * glibc's "%.17g" rounds the exact binary value half-to-even; so does this,
 * with exact integer arithmetic: for 1e-39 <= |v| < 1e16 (the range of the
 * trajectory's values) the digits come from m * 5^p held in 192 bits and
 * shifted by the binary exponent; anything else (zero aside: NaN, Inf,
 * subnormals, larger or smaller magnitudes) goes to snprintf.  About ten
 * times faster than snprintf on the trajectory's columns.
 */
#ifndef PD_FMT17_H
#define PD_FMT17_H

/* Writes v as "%.17g" into out (at least 32 bytes) and returns the length. */
int pd_fmt17(double v, char* out);

#endif
