/* bench_compare — how long `pendulum compare` takes on the sizes the project
 * makes: 700x700 PNGs and 151-frame 700x700 videos.  Prints a table; asserts
 * nothing.  The videos are made with the ffmpeg program in a temporary
 * directory: testsrc2 (a busy picture, the decoder's worst case) and a plain
 * white one with a moving square (like the project's animation). */
#include "bench_util.h"
#include "compare/compare.h"
#include "io/pngio.h"
#include "video/video_read.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double median(double* v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return v[n / 2];
}

/* A smooth picture with some structure, like a plot or a frame. */
static void make_image(pdr_image* img, int w, int h, int shift)
{
    pdr_image_alloc(img, w, h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t* p = img->data + (size_t)y * img->stride + 4 * (size_t)x;
            p[0] = (uint8_t)(128 + 127 * sin((x + shift) * 0.031));
            p[1] = (uint8_t)(128 + 127 * cos(y * 0.017));
            p[2] = (uint8_t)((x ^ y) & 0xff);
            p[3] = 255;
        }
}

static void row(const char* what, double seconds, const char* note)
{
    printf("| %-44s | %9.2f ms | %s\n", what, seconds * 1e3, note);
}

static double time_compare(const char* e, const char* a, const pdc_settings* s, int reps,
                           int* code)
{
    double t[9];
    if (reps > 9) reps = 9;
    for (int i = 0; i < reps; i++) {
        pdc_result res;
        char err[256];
        double t0 = bench_now();
        int r = pdc_compare(e, a, s, &res, err, sizeof err);
        t[i] = bench_now() - t0;
        *code = r < 0 ? 2 : pdc_result_exit_code(&res);
        pdc_result_free(&res);
    }
    return median(t, reps);
}

/* Decode a video alone: planes only, or with the RGBA conversion too. */
static double time_decode(const char* path, int rgba, int threads, int* frames)
{
    pdv_reader_settings rs;
    pdv_reader_default_settings(&rs);
    rs.threads = threads;
    pdv_reader* r;
    char err[256];
    double t0 = bench_now();
    if (pdv_reader_open(&r, path, &rs, err, sizeof err) < 0) {
        fprintf(stderr, "%s\n", err);
        return NAN;
    }
    *frames = 0;
    while (pdv_reader_next(r) > 0) {
        (*frames)++;
        if (rgba) {
            const uint8_t* px;
            int stride;
            pdv_reader_rgba(r, &px, &stride, NULL, NULL);
        }
    }
    pdv_reader_close(r);
    return bench_now() - t0;
}

int main(void)
{
    char dir[] = "/tmp/bench_compare.XXXXXX";
    if (!mkdtemp(dir)) return 1;
    const int w = 700, h = 700;
    char pa[300], pb[300];
    snprintf(pa, sizeof pa, "%s/a.png", dir);
    snprintf(pb, sizeof pb, "%s/b.png", dir);
    pdr_image ia, ib;
    make_image(&ia, w, h, 0);
    make_image(&ib, w, h, 0);
    for (int y = 300; y < 340; y++)
        for (int x = 300; x < 340; x++) ib.data[(size_t)y * ib.stride + 4 * (size_t)x] ^= 0x40;
    pdr_png_write(pa, ia.data, w, h, ia.stride, 0, NULL, 0);
    pdr_png_write(pb, ib.data, w, h, ib.stride, 0, NULL, 0);

    printf("bench_compare: %dx%d, median of runs, 2-core machine shared with others\n", w, h);
    printf("| %-44s | %12s | %s\n", "step", "time", "note");
    double t[9];
    pdc_metrics m;
    for (int i = 0; i < 9; i++) {
        double t0 = bench_now();
        pdc_image_metrics(&ia, &ib, 0, &m);
        t[i] = bench_now() - t0;
    }
    row("metrics only, 40x40 block differs", median(t, 9), "equal rows: memcmp");
    pdr_image ic;
    make_image(&ic, w, h, 3);
    for (int i = 0; i < 9; i++) {
        double t0 = bench_now();
        pdc_image_metrics(&ia, &ic, 0, &m);
        t[i] = bench_now() - t0;
    }
    row("metrics only, every row differs", median(t, 9), "");
    pdr_image_free(&ic);
    for (int i = 0; i < 9; i++) {
        pdr_image d;
        double t0 = bench_now();
        pdc_diff_image(&ia, &ib, 0, &d);
        t[i] = bench_now() - t0;
        pdr_image_free(&d);
    }
    row("diff image (in memory)", median(t, 9), "");
    for (int i = 0; i < 9; i++) {
        pdr_image x;
        double t0 = bench_now();
        pdr_png_read(pa, &x, NULL, 0);
        t[i] = bench_now() - t0;
        pdr_image_free(&x);
    }
    row("one PNG decode (pdr_png_read)", median(t, 9), "");
    pdc_settings s;
    pdc_default_settings(&s);
    int code;
    double tc = time_compare(pa, pa, &s, 9, &code);
    row("pdc_compare two PNGs, identical", tc, code == 0 ? "exit 0" : "UNEXPECTED exit");
    tc = time_compare(pa, pb, &s, 9, &code);
    row("pdc_compare two PNGs, 1600 px differ", tc, code == 1 ? "exit 1" : "UNEXPECTED exit");
    char diffp[300];
    snprintf(diffp, sizeof diffp, "%s/diff.png", dir);
    s.diff_path = diffp;
    tc = time_compare(pa, pb, &s, 5, &code);
    row("  + --diff (PNG written)", tc, "");
    s.diff_path = NULL;
    pdr_image_free(&ia);
    pdr_image_free(&ib);

    // Videos: a lossy pair (every frame differs after re-encoding) and a
    // lossless one (one frame differs).
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "cd %s && ffmpeg -v error -y -f lavfi -i testsrc2=size=%dx%d:rate=15 -frames:v 151 "
             "-c:v libx264 -preset veryfast -crf 18 -pix_fmt yuv420p v1.mp4 && "
             "ffmpeg -v error -y -i v1.mp4 -vf hue=h=1 -c:v libx264 -preset veryfast -crf 18 v2.mp4",
             dir, w, h);
    if (system(cmd) != 0) {
        printf("(ffmpeg program failed; video rows skipped)\n");
    } else {
        char v1[300], v2[300];
        snprintf(v1, sizeof v1, "%s/v1.mp4", dir);
        snprintf(v2, sizeof v2, "%s/v2.mp4", dir);
        int frames = 0;
        row("decode 151 frames, planes only, auto threads", time_decode(v1, 0, 0, &frames), "");
        row("decode 151 frames, planes only, 1 thread", time_decode(v1, 0, 1, &frames), "");
        row("decode 151 frames + RGBA (swscale), auto", time_decode(v1, 1, 0, &frames), "");
        tc = time_compare(v1, v1, &s, 3, &code);
        row("pdc_compare videos, identical (planes equal)", tc, code == 0 ? "exit 0" : "UNEXPECTED exit");
        tc = time_compare(v1, v2, &s, 3, &code);
        row("pdc_compare videos, all 151 frames differ", tc, code == 1 ? "exit 1" : "UNEXPECTED exit");
        char rep[300];
        snprintf(rep, sizeof rep, "%s/report", dir);
        s.report_dir = rep;
        tc = time_compare(v1, v2, &s, 3, &code);
        row("  + --report (3 frames x 3 PNGs)", tc, "");
        s.report_dir = NULL;
    }
    // A plain picture like the project's animation: white, one moving square.
    snprintf(cmd, sizeof cmd,
             "cd %s && ffmpeg -v error -y -f lavfi -i \"color=white:size=%dx%d:rate=30,"
             "drawbox=x='300+200*sin(t)':y='300+100*cos(t)':w=30:h=30:color=black:t=fill\" "
             "-frames:v 151 -c:v libx264 -preset veryfast -crf 18 -pix_fmt yuv420p s1.mp4 && "
             "ffmpeg -v error -y -i s1.mp4 -vf hue=h=1 -c:v libx264 -preset veryfast -crf 18 s2.mp4",
             dir, w, h);
    if (system(cmd) == 0) {
        char v1[300], v2[300];
        snprintf(v1, sizeof v1, "%s/s1.mp4", dir);
        snprintf(v2, sizeof v2, "%s/s2.mp4", dir);
        tc = time_compare(v1, v1, &s, 3, &code);
        row("plain videos (white + square), identical", tc, code == 0 ? "exit 0" : "UNEXPECTED exit");
        tc = time_compare(v1, v2, &s, 3, &code);
        row("plain videos, all 151 frames differ", tc, code == 1 ? "exit 1" : "UNEXPECTED exit");
    }
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) return 1;
    return 0;
}
