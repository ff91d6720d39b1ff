/* Times writing 10^6 samples of the default model (2 links, 33 columns):
 * trajectory.csv with pd_fmt17 against the former fprintf("%.17g"), and
 * trajectory.npz (target <= 1 s), each into a temporary file (fsync not
 * included).  Best and median of REPS. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench_util.h"
#include "data/npz.h"
#include "data/trajectory.h"

#define N    1000000
#define REPS 3

static int printf_csv(const void* arg, FILE* fp)
{
    const pd_traj* tr = arg;
    for (int r = 0; r < tr->nrow; r++) {
        for (int c = 0; c < tr->ncol; c++) fprintf(fp, c ? ",%.17g" : "%.17g", tr->col[c][r]);
        fputc('\n', fp);
    }
    return 0;
}
static int fmt17_csv(const void* arg, FILE* fp) { return pd_traj_write_csv(arg, fp); }
static int npz(const void* arg, FILE* fp)
{
    const pd_traj* tr = arg;
    return pd_npz_write(fp, tr->ncol, (const char* const*)tr->name, (const double* const*)tr->col, tr->nrow);
}

static void time_it(const char* what, int (*fn)(const void*, FILE*), const pd_traj* tr, const char* path)
{
    double t[REPS];
    long size = 0;
    for (int k = 0; k < REPS; k++) {
        FILE* fp = fopen(path, "wb");
        double t0 = bench_now();
        fn(tr, fp);
        fflush(fp);
        t[k] = bench_now() - t0;
        size = ftell(fp);
        fclose(fp);
    }
    qsort(t, REPS, sizeof *t, bench_cmp_double);
    printf("| %-34s | %7.3f s | %7.3f s | %6.1f MB |\n", what, t[0], t[REPS / 2], size / 1e6);
}

int main(void)
{
    pd_traj tr;
    if (pd_traj_init(&tr, 2, N) < 0) return 1;
    // Values like a run's: smooth signals of different magnitudes, roundoff-sized noise.
    for (int r = 0; r < N; r++) {
        double t = 10.0 * r / (N - 1);
        for (int c = 0; c < tr.ncol; c++) {
            double scale = pow(10.0, (c % 7) - 3) * (c % 5 == 4 ? 1e-9 : 1.0);
            tr.col[c][r] = c == 0 ? t : scale * sin(0.7 * c + t * (1 + 0.1 * c));
        }
    }
    tr.nrow = N;
    char path[] = "/tmp/pd_bench_data_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0) return 1;
    close(fd);
    printf("10^6 samples, %d columns\n| %-34s | %9s | %9s | %9s |\n|---|---|---|---|\n", tr.ncol, "writer",
           "best", "median", "size");
    time_it("trajectory.csv, fprintf %.17g", printf_csv, &tr, path);
    time_it("trajectory.csv, pd_fmt17 (same bytes)", fmt17_csv, &tr, path);
    time_it("trajectory.npz", npz, &tr, path);
    unlink(path);
    pd_traj_free(&tr);
    return 0;
}
