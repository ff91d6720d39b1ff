/* Benchmark of `pendulum sweep` on the flip map (assets/scenarios/
 * flip_map.ini, 100 x 100 starts, stop at the first flip): wall and CPU
 * time, runs/s, the per-run time outside the integrator (scenario build and
 * pipeline around pd_run), the up-front check, and the scaling from 1 to 2
 * workers.  Rows go to /dev/null; no figures.  PD_BENCH_SWEEP_N sets the
 * grid side (default 100); PD_BENCH_SWEEP_FILE another sweep over
 * initial.theta1 and theta2 in assets/scenarios (ftle_map.ini: the FTLE map
 * of issue 19, every run with its tangent dynamics).  Prints a table;
 * asserts nothing about speed. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "bench_util.h"
#include "sweep/sweep.h"

static double cpu_s(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return (double)u.ru_utime.tv_sec + 1e-6 * (double)u.ru_utime.tv_usec + (double)u.ru_stime.tv_sec +
           1e-6 * (double)u.ru_stime.tv_usec;
}

int main(void)
{
    const char* root = getenv("PD_SOURCE_ROOT");
    char path[4096], s1[128], s2[128];
    const char* file = getenv("PD_BENCH_SWEEP_FILE") ? getenv("PD_BENCH_SWEEP_FILE") : "flip_map.ini";
    snprintf(path, sizeof path, "%s/assets/scenarios/%s", root ? root : ".", file);
    int side = getenv("PD_BENCH_SWEEP_N") ? atoi(getenv("PD_BENCH_SWEEP_N")) : 100;
    double h = 360.0 / side;
    snprintf(s1, sizeof s1, "sweep.initial.theta1=%.17g:%.17g:%d", -180 + h / 2, 180 - h / 2, side);
    snprintf(s2, sizeof s2, "sweep.initial.theta2=%.17g:%.17g:%d", -180 + h / 2, 180 - h / 2, side);
    const char* set[2] = { s1, s2 };
    char err[1024];
    pd_sweep_def d;
    if (pd_sweep_def_load(&d, path, 2, set, err, sizeof err) < 0) {
        fprintf(stderr, "bench_sweep: %s\n", err);
        return 1;
    }
    double t0 = bench_now();
    if (pd_sweep_check(&d, 0, 0, NULL, err, sizeof err) < 0) {
        fprintf(stderr, "bench_sweep: %s\n", err);
        return 1;
    }
    double tcheck = bench_now() - t0;
    printf("%s %d x %d = %ld runs (%s), up-front check %.2f s (%.1f us per run)\n", file, side, side,
           d.count, path, tcheck, 1e6 * tcheck / d.count);
    printf("%5s %9s %9s %9s %12s %14s %14s\n", "jobs", "wall_s", "cpu_s", "runs/s", "run_ms", "integr_ms", "overhead_ms");
    double wall1 = 0;
    for (int jobs = 1; jobs <= 2; jobs++) {
        int sink = open("/dev/null", O_WRONLY | O_APPEND);
        pd_sweep_pool_settings ps = { .jobs = jobs, .rundir = "/nonexistent" };
        pd_sweep_pool_stats st;
        double c0 = cpu_s();
        int r = pd_sweep_pool_run(&d, NULL, 0, 0, d.count, sink, &ps, &st, err, sizeof err);
        double cpu = cpu_s() - c0;
        close(sink);
        if (r < 0) {
            fprintf(stderr, "bench_sweep: pool failed (%d): %s\n", r, err);
            return 1;
        }
        if (jobs == 1) wall1 = st.wall;
        printf("%5d %9.2f %9.2f %9.0f %12.3f %14.3f %14.3f\n", jobs, st.wall, cpu, st.done / st.wall,
               1e3 * st.total / st.done, 1e3 * st.integration / st.done, 1e3 * (st.total - st.integration) / st.done);
        if (jobs == 2) printf("scaling -j 1 -> -j 2: %.2fx (wall), %ld failed runs\n", wall1 / st.wall, st.failed);
    }
    pd_sweep_def_free(&d);
    return 0;
}
