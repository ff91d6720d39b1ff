/* bench_formulations — the work-precision part of bench_run: every
 * formulation and method on the default scenario (see bench_formulations.c).
 * Prints its tables to stdout; returns 0, or 1 if the reference or the
 * default scenario cannot be read. */
#ifndef PD_BENCH_FORMULATIONS_H
#define PD_BENCH_FORMULATIONS_H

int bench_formulations(int repeats, int full);

#endif
