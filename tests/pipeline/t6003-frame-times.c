/* pd_frame_times: count, spacing and the exact last frame for grids that do
 * and do not end on tf. */
#include <math.h>
#include <stdlib.h>

#include "pipeline/animate.h"
#include "pd_error.h"
#include "tap.h"

static void check(double t0, double tf, int fps, int want_n, int want_extra)
{
    double* t = NULL;
    int n = 0;
    int r = pd_frame_times(t0, tf, fps, &t, &n);
    ok(r == 0, "t0=%g tf=%g fps=%d: returns 0 (got %d)", t0, tf, fps, r);
    if (r != 0) return;
    ok(n == want_n, "t0=%g tf=%g fps=%d: %d frames (got %d)", t0, tf, fps, want_n, n);
    ok(t[0] == t0, "t0=%g tf=%g fps=%d: first frame at t0 (got %.17g)", t0, tf, fps, t[0]);
    ok(t[n - 1] == tf, "t0=%g tf=%g fps=%d: last frame exactly tf (got %.17g)", t0, tf, fps,
       t[n - 1]);
    double worst = 0;
    int grid = n - (want_extra ? 1 : 0);
    for (int k = 0; k < grid; k++) {
        double d = fabs(t[k] - (t0 + (double)k / fps));
        if (k == grid - 1 && !want_extra) d = fabs(t[k] - tf);
        if (d > worst) worst = d;
    }
    ok(worst <= 1e-9 * (fabs(t0) + fabs(tf) + 1), "t0=%g tf=%g fps=%d: on the k/fps grid (dev %.3g)",
       t0, tf, fps, worst);
    int mono = 1;
    for (int k = 1; k < n; k++)
        if (!(t[k] > t[k - 1])) mono = 0;
    ok(mono, "t0=%g tf=%g fps=%d: strictly increasing", t0, tf, fps);
    if (want_extra) {
        double gap = tf - t[n - 2];
        ok(gap > 0 && gap < 1.0 / fps, "t0=%g tf=%g fps=%d: extra frame %.4g s after the grid",
           t0, tf, fps, gap);
    }
    free(t);
}

int main(void)
{
    check(0, 10, 15, 151, 0);        // the example
    check(0, 10, 30, 301, 0);
    check(0, 1, 24, 25, 0);
    check(0, 0.3, 10, 4, 0);         // 0.3*10 is 2.9999999999999996 in doubles
    check(0, 0.7, 10, 8, 0);         // 0.7*10 = 7.000000000000001
    check(0.1, 0.4, 10, 4, 0);       // (0.4-0.1)*10 = 2.9999999999999996
    check(2.5, 12.5, 15, 151, 0);
    check(0, 10.05, 15, 152, 1);     // tf off the grid: one more frame at tf
    check(0, 1.01, 15, 17, 1);
    check(0, 0.01, 15, 2, 1);
    check(1, 1, 15, 1, 0);           // a single frame
    check(-3, 3, 7, 43, 0);

    double* t = NULL;
    int n = 0;
    ok(pd_frame_times(0, 10, 0, &t, &n) == PD_ERR_INPUT && !t, "fps 0 rejected");
    ok(pd_frame_times(5, 1, 15, &t, &n) == PD_ERR_INPUT && !t, "tf < t0 rejected");
    ok(pd_frame_times(0, NAN, 15, &t, &n) == PD_ERR_INPUT && !t, "NaN rejected");
    ok(pd_frame_times(0, 1e9, 1000, &t, &n) == PD_ERR_INPUT && !t, "too many frames rejected");
    return tap_done();
}
