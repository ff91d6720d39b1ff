/* bench_compare_big — `pendulum compare` against odiff (npm odiff-bin) on two
 * 4000 x 3000 PNG pairs with a diff image written, each program run as a
 * process in the same run: a plot-like pair (white, grid, anti-aliased
 * curves, one curve moved) and a photo-like pair (smooth colour field with
 * per-pixel grain, a patch retouched).  Both pairs are made here,
 * deterministically, and written with libpng's default settings (zlib 6, all
 * filters) as a plotting library would.  Then the stages of one comparison
 * in this process (decode of one file, the two at once, metrics, diff image,
 * its encode).  Prints a table: median of the runs, wall and CPU (user +
 * system) time; asserts nothing.
 * argv[1]: the pendulum executable; argv[2] (or $PD_NPM_PEERS/.bin/odiff):
 * odiff.  $PD_BENCH_DIR: a directory to keep the pairs in between runs. */
#include "bench_util.h"
#include "compare/compare.h"
#include "io/pngio.h"

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

enum { REPS = 5, W = 4000, H = 3000 };

static double median(double* v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return v[n / 2];
}

/* Median wall and CPU of REPS runs. */
static int run_median(char* const* argv, double* wall, double* cpu)
{
    double w[REPS], c[REPS];
    int code = 0;
    for (int i = 0; i < REPS; i++) code = bench_run_child(argv, &w[i], &c[i]);
    *wall = median(w, REPS);
    *cpu = median(c, REPS);
    return code;
}

static uint32_t hash32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

static uint8_t clamp8(double v)
{
    return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v + 0.5);
}

/* White, a grey grid, three 3-px anti-aliased curves; `moved` shifts the second. */
static void make_plot(pdr_image* img, int moved)
{
    pdr_image_alloc(img, W, H);
    memset(img->data, 255, (size_t)img->stride * H);
    static const double col[3][3] = { { 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 } };
    for (int y = 0; y < H; y++) {
        uint8_t* row = img->data + (size_t)y * (size_t)img->stride;
        for (int x = 0; x < W; x++) {
            uint8_t* p = row + 4 * x;
            if (x % 400 == 200 || y % 300 == 150) p[0] = p[1] = p[2] = 220;
            if (x < 300 || y > H - 250) p[0] = p[1] = p[2] = 255;
            if (x == 300 || y == H - 250) p[0] = p[1] = p[2] = 0;
        }
    }
    for (int k = 0; k < 3; k++) {
        for (int x = 301; x < W; x++) {
            double t = (x - 300) / (double)(W - 300);
            double phase = k == 1 && moved ? 0.004 : 0;
            double yc = H / 2.0 + (H / 3.0) * sin(2 * M_PI * (t * (k + 1) + phase) + k)
                        * exp(-t * (k + 0.5));
            for (int y = (int)yc - 4; y <= (int)yc + 4; y++) {
                if (y < 0 || y >= H - 250) continue;
                double cov = 2.5 - fabs(y - yc);   // 3 px wide, 1 px soft edges
                cov = cov < 0 ? 0 : cov > 1 ? 1 : cov;
                uint8_t* p = img->data + (size_t)y * (size_t)img->stride + 4 * (size_t)x;
                for (int c = 0; c < 3; c++) p[c] = clamp8(p[c] * (1 - cov) + col[k][c] * cov);
            }
        }
    }
}

/* A smooth colour field with grain; `edited` recolours a 600 x 400 patch (enough for odiff's
 * default threshold to see) and changes the grain in a strip, as a re-export would. */
static void make_photo(pdr_image* img, int edited)
{
    pdr_image_alloc(img, W, H);
    for (int y = 0; y < H; y++) {
        uint8_t* row = img->data + (size_t)y * (size_t)img->stride;
        for (int x = 0; x < W; x++) {
            uint8_t* p = row + 4 * x;
            double u = x / (double)W, v = y / (double)H;
            double base[3] = { 120 + 80 * sin(6 * u + 2 * v), 110 + 70 * cos(5 * v - 3 * u),
                               100 + 60 * sin(9 * u * v + 1) };
            uint32_t hsh = hash32((uint32_t)(y * W + x));
            int strip = edited && y >= 2000 && y < 2100;
            if (strip) hsh = hash32(hsh);
            for (int c = 0; c < 3; c++) {
                double g = (double)((hsh >> (8 * c)) & 15) - 7.5;   // ±8 grain
                double val = base[c] + g;
                if (edited && x >= 1000 && x < 1600 && y >= 800 && y < 1200) val = 255 - val;
                p[c] = clamp8(val);
            }
            p[3] = 255;
        }
    }
}

static void bench_row(const char* what, double wall, double cpu, const char* note)
{
    printf("| %-52s | %8.3f s | %8.3f s | %s\n", what, wall, cpu, note);
}

static double stage(int n, double (*fn)(void*), void* arg)
{
    double t[REPS];
    for (int i = 0; i < n && i < REPS; i++) t[i] = fn(arg);
    return median(t, n < REPS ? n : REPS);
}

typedef struct stage_arg {
    const char* a;
    const char* b;
    const char* diff;
    pdr_image*  ia;
    pdr_image*  ib;
} stage_arg;

static double st_decode1(void* v)
{
    stage_arg* s = v;
    pdr_image x;
    double t0 = bench_now();
    pdr_png_read(s->a, &x, NULL, 0);
    double t = bench_now() - t0;
    pdr_image_free(&x);
    return t;
}

static double st_metrics(void* v)
{
    stage_arg* s = v;
    pdc_metrics m;
    double t0 = bench_now();
    pdc_image_metrics(s->ia, s->ib, 0, &m);
    return bench_now() - t0;
}

static double st_diff(void* v)
{
    stage_arg* s = v;
    pdr_image d;
    double t0 = bench_now();
    pdc_diff_image(s->ia, s->ib, 0, &d);
    double t = bench_now() - t0;
    pdr_image_free(&d);
    return t;
}

static double st_encode(void* v)
{
    stage_arg* s = v;
    pdr_image d;
    pdc_diff_image(s->ia, s->ib, 0, &d);
    double t0 = bench_now();
    pdr_png_write(s->diff, d.data, d.width, d.height, d.stride, 1, NULL, 0);
    double t = bench_now() - t0;
    pdr_image_free(&d);
    return t;
}

static double st_compare(void* v)
{
    stage_arg* s = v;
    pdc_settings st;
    pdc_default_settings(&st);
    st.diff_path = s->diff;
    pdc_result res;
    double t0 = bench_now();
    pdc_compare(s->a, s->b, &st, &res, NULL, 0);
    double t = bench_now() - t0;
    pdc_result_free(&res);
    return t;
}

static void pair(const char* dir, int keep, const char* name, const char* pd, const char* odiff,
                 void (*make)(pdr_image*, int))
{
    char a[512], b[512], d1[512], d2[512];
    snprintf(a, sizeof a, "%s/%s-a.png", dir, name);
    snprintf(b, sizeof b, "%s/%s-b.png", dir, name);
    snprintf(d1, sizeof d1, "%s/%s-diff-pendulum.png", dir, name);
    snprintf(d2, sizeof d2, "%s/%s-diff-odiff.png", dir, name);
    pdr_image ia, ib;
    make(&ia, 0);
    make(&ib, 1);
    if (!keep || access(a, R_OK) != 0 || access(b, R_OK) != 0) {
        pdr_png_write(a, ia.data, W, H, ia.stride, 0, NULL, 0);
        pdr_png_write(b, ib.data, W, H, ib.stride, 0, NULL, 0);
    }
    printf("\n%s pair, %dx%d:\n", name, W, H);
    printf("| %-52s | %10s | %10s | %s\n", "what (process: median of 5)", "wall", "CPU", "note");
    double wp, cp, wo = NAN, co = NAN;
    char note[128];
    char* argp[] = { (char*)pd, "compare", a, b, "--diff", d1, NULL };
    int code = run_median(argp, &wp, &cp);
    snprintf(note, sizeof note, "exit %d", code);
    bench_row("pendulum compare A B --diff D", wp, cp, note);
    if (odiff && access(odiff, X_OK) == 0) {
        char* argo[] = { (char*)odiff, a, b, d2, NULL };
        code = run_median(argo, &wo, &co);
        snprintf(note, sizeof note, "exit %d (22: differ)", code);
        bench_row("odiff A B D (odiff-bin 4.5.0)", wo, co, note);
        char* argo2[] = { (char*)odiff, a, b, NULL };
        double wo2, co2;
        code = run_median(argo2, &wo2, &co2);
        snprintf(note, sizeof note, "exit %d", code);
        bench_row("odiff A B (no diff image)", wo2, co2, note);
        printf("  odiff / pendulum, wall: %.2fx, CPU: %.2fx (target >= 2x)\n", wo / wp, co / cp);
    } else {
        printf("  (odiff not found at %s: peer rows skipped)\n", odiff ? odiff : "(unset)");
    }
    stage_arg s = { a, b, d1, &ia, &ib };
    printf("| %-52s | %10s |\n", "stage (in this process, median)", "wall");
    printf("| %-52s | %8.3f s |\n", "decode one PNG (pdr_png_read)", stage(3, st_decode1, &s));
    printf("| %-52s | %8.3f s |\n", "metrics (pdc_image_metrics)", stage(3, st_metrics, &s));
    printf("| %-52s | %8.3f s |\n", "diff image in memory (pdc_diff_image)", stage(3, st_diff, &s));
    printf("| %-52s | %8.3f s |\n", "diff image encode (png_fast)", stage(3, st_encode, &s));
    printf("| %-52s | %8.3f s |\n", "pdc_compare with --diff, all of it", stage(3, st_compare, &s));
    pdr_image_free(&ia);
    pdr_image_free(&ib);
}

int main(int argc, char** argv)
{
    const char* pd = argc > 1 ? argv[1] : getenv("PD_PENDULUM");
    if (!pd) {
        fprintf(stderr, "usage: bench_compare_big PENDULUM [ODIFF]\n");
        return 2;
    }
    char odiff_buf[1024];
    const char* odiff = argc > 2 ? argv[2] : NULL;
    if (!odiff) {
        const char* peers = getenv("PD_NPM_PEERS");
        snprintf(odiff_buf, sizeof odiff_buf, "%s/.bin/odiff",
                 peers && *peers ? peers : "/opt/pendulum-npm/node_modules");
        odiff = odiff_buf;
    }
    // $PD_BENCH_DIR keeps the pairs between runs (made once, reused).
    char tmp[] = "/tmp/pd_bench_big.XXXXXX";
    const char* keepdir = getenv("PD_BENCH_DIR");
    const char* dir = keepdir && *keepdir ? keepdir : mkdtemp(tmp);
    if (!dir) return 2;
    printf("bench_compare_big: pendulum compare vs odiff, %dx%d PNG pairs, diff image written\n", W, H);
    pair(dir, dir != tmp, "plot", pd, odiff, make_plot);
    pair(dir, dir != tmp, "photo", pd, odiff, make_photo);
    if (dir != tmp) return 0;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : 1;
}
