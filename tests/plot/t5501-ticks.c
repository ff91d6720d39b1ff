/* Tick positions, labels and number formatting: exact values and strings. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "tap.h"
#include "plot/ticks.h"

#define M "\xe2\x88\x92"  // U+2212, the minus sign of labels

static int close_to(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b)); }

/* Ticks equal `n` values (exactly) and labels, and the corner label. */
static void expect(const char* what, const pdp_ticks* t, int n, const double* v,
                   const char* const* label, const char* corner)
{
    int same = t->n == n;
    for (int i = 0; same && i < n; i++) same = t->v[i] == v[i] && strcmp(t->label[i], label[i]) == 0;
    if (!ok(same, "%s: %d ticks with exact values and labels", what, n)) {
        for (int i = 0; i < t->n; i++) printf("#   %.17g '%s'\n", t->v[i], t->label[i]);
    }
    ok(strcmp(t->corner, corner) == 0, "%s: corner label '%s' (got '%s')", what, corner, t->corner);
}

static void linear_cases(void)
{
    pdp_ticks t;
    int r = pdp_ticks_auto(-1e-5, 2e-5, PDP_SCALE_LINEAR, 5, &t);
    ok(r == 0 && close_to(t.lo, -1.15e-5) && close_to(t.hi, 2.15e-5),
       "[-1e-5, 2e-5]: 5 %% margins give [-1.15e-5, 2.15e-5]");
    expect("[-1e-5, 2e-5] max 5", &t, 4, (const double[]){ -1e-5, 0, 1e-5, 2e-5 },
           (const char* const[]){ M "1", "0", "1", "2" }, "\xc3\x97" "10<sup>" M "5</sup>");
    pdp_ticks_auto(-1e-5, 2e-5, PDP_SCALE_LINEAR, 7, &t);
    expect("[-1e-5, 2e-5] max 7", &t, 7,
           (const double[]){ -1e-5, -5e-6, 0, 5e-6, 1e-5, 1.5e-5, 2e-5 },
           (const char* const[]){ M "1.0", M "0.5", "0.0", "0.5", "1.0", "1.5", "2.0" },
           "\xc3\x97" "10<sup>" M "5</sup>");

    r = pdp_ticks_auto(47.28697, 47.28697, PDP_SCALE_LINEAR, 7, &t);
    ok(r == 0 && close_to(t.lo, 47.28697 * 0.95) && close_to(t.hi, 47.28697 * 1.05),
       "constant 47.28697: padded by 5 %% of its value");
    expect("constant 47.28697", &t, 5, (const double[]){ 45, 46, 47, 48, 49 },
           (const char* const[]){ "45", "46", "47", "48", "49" }, "");

    pdp_ticks_auto(47.28697, 47.28698, PDP_SCALE_LINEAR, 7, &t);
    expect("[47.28697, 47.28698]", &t, 6,
           (const double[]){ 47.28697, 47.286972, 47.286974, 47.286976, 47.286978, 47.28698 },
           (const char* const[]){ "0.0", "0.2", "0.4", "0.6", "0.8", "1.0" },
           "\xc3\x97" "10<sup>" M "5</sup> + 47.28697");

    pdp_ticks_auto(0, 10, PDP_SCALE_LINEAR, 10, &t);
    ok(t.lo == -0.5 && t.hi == 10.5, "[0, 10]: view [-0.5, 10.5]");
    expect("[0, 10] max 10", &t, 6, (const double[]){ 0, 2, 4, 6, 8, 10 },
           (const char* const[]){ "0", "2", "4", "6", "8", "10" }, "");

    pdp_ticks_auto(-3.2, 7.9, PDP_SCALE_LINEAR, 7, &t);
    expect("[-3.2, 7.9] max 7", &t, 6, (const double[]){ -2, 0, 2, 4, 6, 8 },
           (const char* const[]){ M "2", "0", "2", "4", "6", "8" }, "");

    pdp_ticks_make(0, 1, PDP_SCALE_LINEAR, 11, &t);
    expect("[0, 1] max 11", &t, 11,
           (const double[]){ 0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1 },
           (const char* const[]){ "0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8",
                                  "0.9", "1.0" }, "");
    ok(t.v[3] == 0.3 && t.v[3] != 0.1 + 0.2, "0.3 is the double nearest 0.3, not 0.1 + 0.2");

    pdp_ticks_auto(0, 1e6, PDP_SCALE_LINEAR, 7, &t);
    expect("[0, 1e6]", &t, 6, (const double[]){ 0, 2e5, 4e5, 6e5, 8e5, 1e6 },
           (const char* const[]){ "0.0", "0.2", "0.4", "0.6", "0.8", "1.0" },
           "\xc3\x97" "10<sup>6</sup>");

    pdp_ticks_auto(100000, 100010, PDP_SCALE_LINEAR, 7, &t);
    expect("[100000, 100010]", &t, 6,
           (const double[]){ 100000, 100002, 100004, 100006, 100008, 100010 },
           (const char* const[]){ "0", "2", "4", "6", "8", "10" }, "+100000");

    pdp_ticks_auto(-47.28698, -47.28697, PDP_SCALE_LINEAR, 7, &t);
    ok(strcmp(t.corner, "\xc3\x97" "10<sup>" M "5</sup> " M " 47.28698") == 0 &&
       strcmp(t.label[0], "0.0") == 0, "negative narrow range: offset " M "47.28698 (got '%s')",
       t.corner);

    pdp_ticks_auto(0, 0, PDP_SCALE_LINEAR, 5, &t);
    ok(t.lo == -1 && t.hi == 1 && t.n == 5 && t.v[0] == -1 && t.v[4] == 1,
       "constant 0: view [-1, 1], ticks -1 .. 1");
}

static void log_cases(void)
{
    pdp_ticks t;
    int r = pdp_ticks_auto(1e-13, 1e-3, PDP_SCALE_LOG, 7, &t);
    ok(r == 0 && close_to(t.lo, pow(10, -13.5)) && close_to(t.hi, pow(10, -2.5)),
       "[1e-13, 1e-3] log: half a decade of margin each side");
    expect("[1e-13, 1e-3] log max 7", &t, 5, (const double[]){ 1e-12, 1e-10, 1e-8, 1e-6, 1e-4 },
           (const char* const[]){ "10<sup>" M "12</sup>", "10<sup>" M "10</sup>", "10<sup>" M "8</sup>",
                                  "10<sup>" M "6</sup>", "10<sup>" M "4</sup>" }, "");
    ok(t.nminor == 6 && t.minor[0] == 1e-13 && t.minor[5] == 1e-3,
       "every other decade ticked: the 6 others are minor ticks");

    pdp_ticks_auto(1e-13, 1e-3, PDP_SCALE_LOG, 12, &t);
    ok(t.n == 11 && t.v[0] == 1e-13 && t.v[10] == 1e-3, "log max 12: all 11 decades");
    ok(t.nminor == 8 * 11, "log max 12: 2..9 multiples as minor ticks (%d)", t.nminor);

    pdp_ticks_auto(2, 8, PDP_SCALE_LOG, 7, &t);
    expect("[2, 8] log", &t, 7, (const double[]){ 2, 3, 4, 5, 6, 7, 8 },
           (const char* const[]){ "2", "3", "4", "5", "6", "7", "8" }, "");

    pdp_ticks_make(0.002, 0.09, PDP_SCALE_LOG, 5, &t);
    expect("[0.002, 0.09] log max 5", &t, 5, (const double[]){ 0.002, 0.005, 0.01, 0.02, 0.05 },
           (const char* const[]){ "0.002", "0.005", "10<sup>" M "2</sup>", "0.02", "0.05" }, "");

    double lo, hi;
    pdp_view_limits(0.3, 0.3, PDP_SCALE_LOG, &lo, &hi);
    ok(close_to(lo, 0.03) && close_to(hi, 3), "log constant 0.3: one decade each side");
    pdp_view_limits(NAN, NAN, PDP_SCALE_LOG, &lo, &hi);
    ok(lo == 1 && hi == 10, "log without data: [1, 10]");
    pdp_view_limits(NAN, NAN, PDP_SCALE_LINEAR, &lo, &hi);
    ok(lo == 0 && hi == 1, "linear without data: [0, 1]");
}

static void errors(void)
{
    pdp_ticks t;
    ok(pdp_ticks_make(1, 1, PDP_SCALE_LINEAR, 5, &t) == -EINVAL, "empty range: -EINVAL");
    ok(pdp_ticks_make(NAN, 1, PDP_SCALE_LINEAR, 5, &t) == -EINVAL, "NaN limit: -EINVAL");
    ok(pdp_ticks_make(0, 1, PDP_SCALE_LOG, 5, &t) == -EINVAL, "log from 0: -EINVAL");
    ok(pdp_ticks_make(1, 1 + 1e-15, PDP_SCALE_LINEAR, 5, &t) == -ERANGE,
       "range below double resolution: -ERANGE");
    ok(pdp_ticks_make(0, 1, PDP_SCALE_LINEAR, 1000, &t) == 0 && t.n <= PDP_MAX_TICKS,
       "absurd max_ticks is capped at PDP_MAX_TICKS (%d)", t.n);
    ok(pdp_max_ticks(170, 13.9, 0) == 7 && pdp_max_ticks(700, 13.9, 1) == 10 &&
       pdp_max_ticks(10, 13.9, 0) == 2, "tick counts from axis length and font");
}

/* Out of line: inlined into the table loops, GCC's -Wformat-overflow under
 * the sanitizers believes the table strings may be NULL. */
__attribute__((noinline)) static void same_str(const char* got, const char* want, const char* what)
{
    ok(strcmp(got, want) == 0, "%s: '%s' (got '%s')", what, want, got);
}

static void formats(void)
{
    char b[64];
    static const struct { double v; int dec; const char* want; } sci[] = {
        { 4.5e-3, 2, "4.50\xc3\x97" "10<sup>" M "3</sup>" },
        { 9.999e-3, 2, "1.00\xc3\x97" "10<sup>" M "2</sup>" },
        { -1, 2, M "1.00" },
        { 0, 2, "0" },
        { 123456, 1, "1.2\xc3\x97" "10<sup>5</sup>" },
        { NAN, 2, "NaN" },
        { -INFINITY, 2, M "\xe2\x88\x9e" },
    };
    for (size_t i = 0; i < sizeof sci / sizeof sci[0]; i++) {
        pdp_format_sci(sci[i].v, sci[i].dec, b, sizeof b);
        same_str(b, sci[i].want, "sci");
    }
    static const struct { double v; const char* want; } sh[] = {
        { 0.0, "0.0" }, { 0.1, "0.1" }, { 0.25, "0.25" }, { -3.5, M "3.5" },
        { 0.1 + 0.2, "0.30000000000000004" }, { 1e-5, "1\xc3\x97" "10<sup>" M "5</sup>" },
        { 100000.0, "100000.0" }, { 1e22, "1\xc3\x97" "10<sup>22</sup>" },
    };
    for (size_t i = 0; i < sizeof sh / sizeof sh[0]; i++) {
        pdp_format_shortest(sh[i].v, b, sizeof b);
        same_str(b, sh[i].want, "shortest");
    }
    pdp_format_pow10(-12, b, sizeof b);
    ok(strcmp(b, "10<sup>" M "12</sup>") == 0, "10^-12 as markup");
    ok(pdp_format_sci(4.5e-3, 2, b, 4) == -ENOSPC, "small buffer: -ENOSPC");
}

int main(void)
{
    linear_cases();
    log_cases();
    errors();
    formats();
    return tap_done();
}
