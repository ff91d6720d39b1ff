/* bench_frames — the animation stages one by one and the whole pipeline:
 * 151 frames of 700x700 (the example: 10 s at 15 fps, a two-link chain
 * with a 2 s trail).  Prints a table; asserts nothing.  The machine is
 * shared, so the load average is printed with it.
 *   bench_frames [frames] [width] [height]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <pango/pangocairo.h>

#include "pd_config.h"
#include "bench_util.h"
#include "frames/frames.h"
#include "frames/gl.h"
#include "frames/overlay.h"
#include "io/pngio.h"
#include "frames/scene.h"
#include "video/video.h"

typedef struct chain_src {
    int    fps;
    double xy[6];
    double txy[2 * 64];
    double tage[64];
    char   title[64];
} chain_src;

static void pos(double t, double* p)
{
    double a = 0.785 + 0.6 * sin(1.1 * t) + 0.3 * t, b = 0.785 + 2.2 * sin(0.9 * t) + 0.8 * t;
    p[0] = 0;
    p[1] = 0;
    p[2] = 2 * sin(a);
    p[3] = 2 * cos(a);
    p[4] = p[2] + 2 * sin(b);
    p[5] = p[3] + 2 * cos(b);
}

static int source(void* user, int k, pdr_frame* f, char* err, size_t errlen)
{
    (void)err;
    (void)errlen;
    chain_src* s = user;
    double t = (double)k / s->fps;
    pos(t, s->xy);
    int nt = 0;
    for (int j = k - 2 * s->fps; j <= k && nt < 64; j++) {
        if (j < 0) continue;
        double p[6];
        pos((double)j / s->fps, p);
        s->txy[2 * nt] = p[4];
        s->txy[2 * nt + 1] = p[5];
        s->tage[nt++] = (double)(k - j) / s->fps;
    }
    f->chain = (pdr_chain){ .npoint = 3, .xy = s->xy, .ntrail = nt, .trail_xy = s->txy,
                            .trail_age = s->tage, .trail_fade = 2.0 };
    snprintf(s->title, sizeof s->title, "Running time: %.2f sec", t);
    f->title = s->title;
    return 0;
}

static void row(const char* stage, int n, double sec, const char* remark)
{
    printf("| %-34s | %6d | %8.3f | %8.1f | %-28s |\n", stage, n, sec, n / sec, remark);
    fflush(stdout);
}

static void loadavg(char* buf, size_t len)
{
    FILE* fp = fopen("/proc/loadavg", "r");
    buf[0] = '\0';
    if (fp) {
        if (!fgets(buf, (int)len, fp)) buf[0] = '\0';
        fclose(fp);
    }
    buf[strcspn(buf, "\n")] = '\0';
}

int main(int argc, char** argv)
{
    int N = argc > 1 ? atoi(argv[1]) : 151;
    int W = argc > 2 ? atoi(argv[2]) : 700, H = argc > 3 ? atoi(argv[3]) : 700;
    char err[512] = "", load[128];
    char dir[] = "/tmp/pd_bench_frames.XXXXXX";
    if (!mkdtemp(dir)) return 1;
    loadavg(load, sizeof load);
    printf("bench_frames: %d frames of %dx%d, %ld cores, load average before: %s\n\n", N, W, H,
           sysconf(_SC_NPROCESSORS_ONLN), load);
    printf("| %-34s | %6s | %8s | %8s | %-28s |\n", "stage", "frames", "seconds", "fps", "remark");
    printf("|%s|%s|%s|%s|%s|\n", "------------------------------------", "--------", "----------",
           "----------", "------------------------------");
    size_t bytes = (size_t)W * H * 4;
    uint8_t* frames = malloc(bytes * 8);  // a few distinct frames to write and encode
    chain_src cs = { .fps = 15 };
    pdr_frame fr;

    // raster + readback, with and without MSAA
    for (int samples = 1; samples <= 4; samples += 3) {
        pdr_gl_settings gs = { .width = W, .height = H, .samples = samples };
        pdr_gl* gl = NULL;
        pdr_scene* sc = NULL;
        double t0 = bench_now();
        if (pdr_gl_create(&gl, &gs, err, sizeof err) || pdr_scene_create(&sc, gl, NULL, err, sizeof err)) {
            printf("GL: %s\n", err);
            return 1;
        }
        double setup = bench_now() - t0;
        pdr_scene_set_view(sc, -4.25, 4.25, -4.25, 4.25, W / 12, H / 24, W * 5 / 6, W * 5 / 6);
        t0 = bench_now();
        for (int k = 0; k < N; k++) {
            source(&cs, k, &fr, err, sizeof err);
            pdr_scene_draw(sc, &fr.chain, err, sizeof err);
            pdr_gl_read(gl, frames + bytes * (k % 8), 4 * W, err, sizeof err);
        }
        char remark[64];
        snprintf(remark, sizeof remark, "setup %.0f ms", 1e3 * setup);
        row(samples > 1 ? "GL draw + readback, 4x MSAA" : "GL draw + readback, no MSAA", N,
            bench_now() - t0, remark);
        pdr_scene_destroy(sc);
        pdr_gl_destroy(gl);
    }

    // overlay composite
    pdr_overlay_settings os = { .width = W, .height = H, .xmin = -4.25, .xmax = 4.25,
                                .ymin = -4.25, .ymax = 4.25, .xlabel = "<i>x</i> (m)",
                                .ylabel = "<i>y</i> (m)", .font_file = PD_FONT_FILE };
    pdr_overlay* ov = NULL;
    double t0 = bench_now();
    if (pdr_overlay_create(&ov, &os) == 0) {
        double setup = bench_now() - t0;
        t0 = bench_now();
        for (int k = 0; k < N; k++) {
            source(&cs, k, &fr, err, sizeof err);
            pdr_overlay_draw(ov, frames + bytes * (k % 8), 4 * W, fr.title);
        }
        char remark[64];
        snprintf(remark, sizeof remark, "setup %.0f ms", 1e3 * setup);
        row("overlay (axes + title)", N, bench_now() - t0, remark);
        pdr_overlay_destroy(ov);
    }

    // PNG
    char path[4200];
    for (int fast = 1; fast >= 0; fast--) {
        t0 = bench_now();
        for (int k = 0; k < N; k++) {
            snprintf(path, sizeof path, "%s/f_%04d.png", dir, k);
            pdr_png_write(path, frames + bytes * (k % 8), W, H, 4 * W, fast, err, sizeof err);
        }
        row(fast ? "PNG write, fast (zlib 1, Sub)" : "PNG write, default (zlib 6, all)", N,
            bench_now() - t0, "");
    }
    for (int k = 0; k < N; k++) {
        snprintf(path, sizeof path, "%s/f_%04d.png", dir, k);
        unlink(path);
    }

    // encode, single thread, per preset: every frame drawn anew (untimed),
    // only the encoder calls (colour conversion included) are timed
    const char* presets[] = { "ultrafast", "superfast", "veryfast", "faster", "medium" };
    pdr_gl_settings gs = { .width = W, .height = H, .samples = 1 };
    pdr_gl* gl = NULL;
    pdr_scene* sc = NULL;
    if (pdr_gl_create(&gl, &gs, err, sizeof err) || pdr_scene_create(&sc, gl, NULL, err, sizeof err)) {
        printf("GL: %s\n", err);
        return 1;
    }
    pdr_scene_set_view(sc, -4.25, 4.25, -4.25, 4.25, W / 12, H / 24, W * 5 / 6, W * 5 / 6);
    for (size_t i = 0; i < sizeof presets / sizeof *presets; i++) {
        pdv_settings vs;
        pdv_default_settings(&vs);
        vs.width = W;
        vs.height = H;
        vs.preset = presets[i];
        snprintf(path, sizeof path, "%s/v.mp4", dir);
        pdv_encoder* e = NULL;
        t0 = bench_now();
        if (pdv_encoder_open(&e, path, &vs, err, sizeof err)) {
            printf("encoder: %s\n", err);
            break;
        }
        double sec = bench_now() - t0;
        for (int k = 0; k < N; k++) {
            source(&cs, k, &fr, err, sizeof err);
            pdr_scene_draw(sc, &fr.chain, err, sizeof err);
            pdr_gl_read(gl, frames, 4 * W, err, sizeof err);
            t0 = bench_now();
            pdv_encoder_write(e, frames, 4 * W, err, sizeof err);
            sec += bench_now() - t0;
        }
        t0 = bench_now();
        pdv_encoder_close(e, err, sizeof err);
        sec += bench_now() - t0;
        FILE* fp = fopen(path, "rb");
        long size = 0;
        if (fp) {
            fseek(fp, 0, SEEK_END);
            size = ftell(fp);
            fclose(fp);
        }
        char remark[64], stage[64];
        snprintf(remark, sizeof remark, "%.0f KB", size / 1024.0);
        snprintf(stage, sizeof stage, "encode x264 %s crf 18", presets[i]);
        row(stage, N, sec, remark);
        unlink(path);
    }
    pdr_scene_destroy(sc);
    pdr_gl_destroy(gl);

    // the whole pipeline as pd_animate runs it
    for (int samples = 1; samples <= 4; samples += 3) {
        pdr_frames_settings fs;
        pdr_frames_default_settings(&fs);
        fs.width = W;
        fs.height = H;
        fs.nframe = N;
        fs.xmin = fs.ymin = -4.25;
        fs.xmax = fs.ymax = 4.25;
        fs.xlabel = "<i>x</i> (m)";
        fs.ylabel = "<i>y</i> (m)";
        fs.font_file = PD_FONT_FILE;
        char pattern[4200], video[4200];
        snprintf(pattern, sizeof pattern, "%s/frame_%%04d.png", dir);
        snprintf(video, sizeof video, "%s/animation.mp4", dir);
        fs.png_pattern = pattern;
        fs.video_path = video;
        fs.samples = samples;
        pdr_frames_stats st;
        loadavg(load, sizeof load);
        if (pdr_frames_run(&fs, source, &cs, &st, err, sizeof err)) {
            printf("pipeline: %s\n", err);
            return 1;
        }
        char remark[96], stage[64];
        snprintf(remark, sizeof remark, "%s, %s MSAA", fs.video.preset, samples > 1 ? "4x" : "no");
        snprintf(stage, sizeof stage, "pipeline: PNG + MP4 (end to end)");
        row(stage, N, st.wall, remark);
        printf("|   busy: draw %.2f s, overlay %.2f s, png %.2f s, encode %.2f s; load before %s\n",
               st.draw, st.overlay, st.png, st.encode, load);
        for (int k = 0; k < N; k++) {
            snprintf(path, sizeof path, "%s/frame_%04d.png", dir, k);
            unlink(path);
        }
        unlink(video);
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    loadavg(load, sizeof load);
    printf("\nmax RSS %.1f MB; load average after: %s\n", ru.ru_maxrss / 1024.0, load);
    free(frames);
    rmdir(dir);
    pango_cairo_font_map_set_default(NULL);
    cairo_debug_reset_static_data();
    FcFini();
    return 0;
}
