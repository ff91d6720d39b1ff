/* pd_fmt17 against snprintf("%.17g"): byte-identical text for special
 * values, powers of ten and their neighbours, halfway cases, integers, and
 * 3 million doubles of random bits and of random magnitudes 1e-45..1e20;
 * every text reads back (strtod) as the same double. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "data/fmt17.h"
#include "tap.h"

static uint64_t rng = 0x9E3779B97F4A7C15u;
static uint64_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static long bad, roundtrip_bad;
static char first_bad[160];

static void check(double v)
{
    char a[40], b[40];
    int n = pd_fmt17(v, a);
    snprintf(b, sizeof b, "%.17g", v);
    if (strcmp(a, b) != 0 || n != (int)strlen(a)) {
        if (!bad++) snprintf(first_bad, sizeof first_bad, "%a: '%s' vs '%s'", v, a, b);
    }
    if (!isnan(v) && strtod(a, NULL) != v) roundtrip_bad++;
}

int main(void)
{
    double special[] = { 0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1e16, 1e17, 9.999999999999999e15, 1e-39, 1e-40, 5e-324,
                         2.2250738585072014e-308, 1.7976931348623157e308, INFINITY, -INFINITY, NAN, 47.286971807306855,
                         9.81, 1.4142135623730951, 123456789012345678.0, 0.3, 2.0 / 3, 1e-5, 1e-4, 9.9999e-5 };
    for (size_t i = 0; i < sizeof special / sizeof *special; i++) check(special[i]);
    ok(bad == 0, "special values (%ld differ; %s)", bad, first_bad);
    for (int k = -45; k <= 22; k++) {
        double p = pow(10, k);
        check(p);
        check(nextafter(p, 0));
        check(nextafter(p, INFINITY));
        check(-p);
    }
    ok(bad == 0, "powers of ten and neighbours (%ld differ; %s)", bad, first_bad);
    for (long i = 0; i < 200000; i++) check((double)(long)(next() >> (next() % 64)));
    for (long i = 1; i < 100000; i++) check(i + 0.5);
    ok(bad == 0, "integers and halves (%ld differ; %s)", bad, first_bad);
    for (long i = 0; i < 1500000; i++) {
        uint64_t b = next();
        double v;
        memcpy(&v, &b, sizeof v);
        check(v);
    }
    ok(bad == 0, "1.5e6 random bit patterns (%ld differ; %s)", bad, first_bad);
    for (long i = 0; i < 1500000; i++) {
        double u = (double)(next() >> 11) / 9007199254740992.0;
        double v = pow(10, -45 + 65 * u) * ((next() & 1) ? -1 : 1);
        check(v);
    }
    ok(bad == 0, "1.5e6 random magnitudes 1e-45..1e20 (%ld differ; %s)", bad, first_bad);
    ok(roundtrip_bad == 0, "every text reads back as its double (%ld do not)", roundtrip_bad);
    return tap_done();
}
