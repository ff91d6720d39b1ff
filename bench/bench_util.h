/* bench_util — the clock and the sort every benchmark uses: wall time in
 * seconds from CLOCK_MONOTONIC, and the comparison for qsort() of doubles
 * (medians).  Header only. */
#ifndef PD_BENCH_UTIL_H
#define PD_BENCH_UTIL_H

#include <time.h>

static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_cmp_double(const void* a, const void* b)
{
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

#endif
