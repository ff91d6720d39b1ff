/* [animation] formats, speed and range through `pendulum run`: MP4, WebM,
 * GIF and APNG checked with libavformat (codec, size, frame count, frame
 * rate), decoded and compared with the run's PNG frames, decoded frames
 * identical between two runs, and ffprobe's view of each file; frames of
 * speed 0.5 at 15 fps are those of speed 1 at 30 fps (the same simulated
 * times) below the title; the version in the MP4/WebM metadata. */
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/pngio.h"
#include "tap.h"
#include "video/video_read.h"

enum { NF = 61 };  // (3 - 1) s * 15 fps / 0.5 + 1

/* PSNR of an RGBA frame (w x h) against a PNG frame sampled down to w x h (area average). */
static double psnr_scaled(const uint8_t* a, int sa, int w, int h, const pdr_image* img)
{
    double se = 0;
    double fx = (double)img->width / w, fy = (double)img->height / h;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int x0 = (int)(x * fx), x1 = (int)((x + 1) * fx), y0 = (int)(y * fy), y1 = (int)((y + 1) * fy);
            if (x1 <= x0) x1 = x0 + 1;
            if (y1 <= y0) y1 = y0 + 1;
            for (int c = 0; c < 3; c++) {
                double s = 0;
                for (int yy = y0; yy < y1; yy++)
                    for (int xx = x0; xx < x1; xx++) s += img->data[(size_t)yy * img->stride + 4 * xx + c];
                s /= (double)(x1 - x0) * (y1 - y0);
                double d = a[(size_t)y * sa + 4 * x + c] - s;
                se += d * d;
            }
        }
    double mse = se / (3.0 * w * h);
    return mse == 0 ? INFINITY : 10 * log10(255.0 * 255.0 / mse);
}

static int run(const char* pd, const char* out, const char* extra)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "'%s' run -q -o '%s' --no-figures --set animation.formats=mp4,webm,gif,apng "
             "--set animation.t_start=1 --set animation.t_end=3 %s",
             pd, out, extra);
    return system(cmd);
}

typedef struct expect {
    const char*    ext;
    enum AVCodecID id;
    int            w, h;
    double         min_psnr;  // against the (scaled) PNG frame
} expect;

static void check_file(const char* dir, const char* dir2, const expect* e)
{
    char path[4200], path2[4200], png[4300], err[512] = "";
    snprintf(path, sizeof path, "%s/animation.%s", dir, e->ext);
    snprintf(path2, sizeof path2, "%s/animation.%s", dir2, e->ext);
    AVFormatContext* fc = NULL;
    if (!ok(avformat_open_input(&fc, path, NULL, NULL) == 0 && avformat_find_stream_info(fc, NULL) >= 0,
            "%s: libavformat opens it", e->ext))
        return;
    int si = av_find_best_stream(fc, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0);
    const AVCodecParameters* cp = fc->streams[si]->codecpar;
    ok(cp->codec_id == e->id, "%s: codec %s", e->ext, avcodec_get_name(cp->codec_id));
    ok(cp->width == e->w && cp->height == e->h, "%s: %dx%d (%dx%d)", e->ext, e->w, e->h, cp->width, cp->height);
    AVDictionaryEntry* tag = av_dict_get(fc->metadata, "comment", NULL, 0);
    if (e->id == AV_CODEC_ID_H264 || e->id == AV_CODEC_ID_VP9)
        ok(tag && strncmp(tag->value, "pendulum ", 9) == 0, "%s: comment metadata '%s'", e->ext, tag ? tag->value : "");
    avformat_close_input(&fc);

    pdv_reader *r = NULL, *r2 = NULL;
    pdv_reader_settings rs;
    pdv_reader_default_settings(&rs);
    rs.threads = 1;
    pdv_log_quiet(1);
    if (!ok(pdv_reader_open(&r, path, &rs, err, sizeof err) == 0 && pdv_reader_open(&r2, path2, &rs, err, sizeof err) == 0,
            "%s: decoders open (%s)", e->ext, err))
        return;
    const pdv_read_info* in = pdv_reader_info(r);
    ok(in->fps > 14.9 && in->fps < 15.1, "%s: 15 fps (%g)", e->ext, in->fps);
    int n = 0, same = 1, at_time = 1;
    double worst = INFINITY;
    while (pdv_reader_next(r) == 1) {
        int k = pdv_reader_index(r);
        if (pdv_reader_next(r2) != 1) same = 0;
        pdv_planes a, b;
        if (same && (pdv_reader_planes(r, &a) < 0 || pdv_reader_planes(r2, &b) < 0 || !pdv_planes_equal(&a, &b))) same = 0;
        if (k % 15 == 0 || k == NF - 1) {
            const uint8_t* px;
            int stride, w, h;
            pdv_reader_rgba(r, &px, &stride, &w, &h);
            pdr_image img, other;
            snprintf(png, sizeof png, "%s/frames/frame_%04d.png", dir, k);
            if (pdr_png_read(png, &img, err, sizeof err) == 0) {
                double p = psnr_scaled(px, stride, w, h, &img);
                worst = fmin(worst, p);
                // The frame is this frame's time, not a neighbour's.
                snprintf(png, sizeof png, "%s/frames/frame_%04d.png", dir, k >= 8 ? k - 8 : k + 8);
                if (pdr_png_read(png, &other, err, sizeof err) == 0) {
                    if (!(psnr_scaled(px, stride, w, h, &other) < p - 3)) at_time = 0;
                    pdr_image_free(&other);
                }
                pdr_image_free(&img);
            }
        }
        n++;
    }
    if (pdv_reader_next(r2) == 1) same = 0;
    pdv_reader_close(r);
    pdv_reader_close(r2);
    ok(n == NF, "%s: %d frames decode (%d)", e->ext, NF, n);
    ok(worst >= e->min_psnr, "%s: decoded frames match the PNG frames, PSNR >= %.0f dB (worst %.1f)", e->ext,
       e->min_psnr, worst);
    ok(at_time, "%s: each checked frame matches its own PNG frame better than one 8 frames away", e->ext);
    ok(same, "%s: decoded frames identical run to run", e->ext);

    // ffprobe's view.
    char cmd[4400], line[256] = "";
    snprintf(cmd, sizeof cmd, "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
             "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '%s'", path);
    FILE* p = popen(cmd, "r");
    if (p) {
        if (!fgets(line, sizeof line, p)) line[0] = 0;
        pclose(p);
    }
    line[strcspn(line, "\n")] = 0;
    char want[128];
    snprintf(want, sizeof want, "%s,%d,%d,%d", avcodec_get_name(e->id), e->w, e->h, NF);
    ok(strcmp(line, want) == 0, "%s: ffprobe says '%s' (want '%s')", e->ext, line, want);
}

/* Worst PSNR of the GIF's frames against the APNG's (same size and scaling,
 * lossless RGB): what the 256-colour palette costs. */
static double gif_vs_apng(const char* dir)
{
    char a[4200], b[4200], err[256];
    snprintf(a, sizeof a, "%s/animation.gif", dir);
    snprintf(b, sizeof b, "%s/animation.apng", dir);
    pdv_reader *ra = NULL, *rb = NULL;
    pdv_reader_settings rs;
    pdv_reader_default_settings(&rs);
    if (pdv_reader_open(&ra, a, &rs, err, sizeof err) < 0 || pdv_reader_open(&rb, b, &rs, err, sizeof err) < 0) {
        pdv_reader_close(ra);
        return -1;
    }
    double worst = INFINITY;
    int n = 0;
    while (pdv_reader_next(ra) == 1 && pdv_reader_next(rb) == 1) {
        const uint8_t *pa, *pb;
        int sa, sb, w, h, w2, h2;
        pdv_reader_rgba(ra, &pa, &sa, &w, &h);
        pdv_reader_rgba(rb, &pb, &sb, &w2, &h2);
        if (w != w2 || h != h2) return -1;
        double se = 0;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                for (int c = 0; c < 3; c++) {
                    double d = (double)pa[(size_t)y * sa + 4 * x + c] - pb[(size_t)y * sb + 4 * x + c];
                    se += d * d;
                }
        double mse = se / (3.0 * w * h);
        worst = fmin(worst, mse == 0 ? INFINITY : 10 * log10(255.0 * 255.0 / mse));
        n++;
    }
    pdv_reader_close(ra);
    pdv_reader_close(rb);
    return n == NF ? worst : -1;
}

/* Frames of the two runs equal below the title (first `skip` rows). */
static int frames_equal_below(const char* d1, const char* d2, int n, int skip)
{
    char a[4200], b[4200], err[256];
    for (int k = 0; k < n; k++) {
        pdr_image x, y;
        snprintf(a, sizeof a, "%s/frames/frame_%04d.png", d1, k);
        snprintf(b, sizeof b, "%s/frames/frame_%04d.png", d2, k);
        if (pdr_png_read(a, &x, err, sizeof err) < 0) return 0;
        if (pdr_png_read(b, &y, err, sizeof err) < 0) {
            pdr_image_free(&x);
            return 0;
        }
        int eq = x.width == y.width && x.height == y.height;
        for (int r = skip; eq && r < x.height; r++)
            eq = memcmp(x.data + (size_t)r * x.stride, y.data + (size_t)r * y.stride, (size_t)x.width * 4) == 0;
        pdr_image_free(&x);
        pdr_image_free(&y);
        if (!eq) return 0;
    }
    return 1;
}

int main(void)
{
    const char* pd = getenv("PD_PENDULUM");
    char dir[] = "/tmp/pd_aformats_XXXXXX", d1[600], d2[600], d3[600], cmd[2000];
    if (!ok(pd && mkdtemp(dir), "PD_PENDULUM set, temporary directory")) return tap_done();
    snprintf(d1, sizeof d1, "%s/a", dir);
    snprintf(d2, sizeof d2, "%s/b", dir);
    snprintf(d3, sizeof d3, "%s/c", dir);
    ok(run(pd, d1, "--set animation.speed=0.5") == 0, "run 1: four formats, t 1..3 s at speed 0.5");
    ok(run(pd, d2, "--set animation.speed=0.5") == 0, "run 2: the same");
    static const expect ex[] = {
        { "mp4", AV_CODEC_ID_H264, 700, 700, 38 },
        { "webm", AV_CODEC_ID_VP9, 700, 700, 30 },
        // against an area-averaged reference; Lanczos scaling is sharper
        { "gif", AV_CODEC_ID_GIF, 400, 400, 24 },
        { "apng", AV_CODEC_ID_APNG, 400, 400, 24 },
    };
    for (size_t i = 0; i < sizeof ex / sizeof ex[0]; i++) check_file(d1, d2, &ex[i]);
    double pal = gif_vs_apng(d1);
    ok(pal >= 34, "the GIF's palette: every frame within PSNR %.1f dB >= 34 of the lossless APNG", pal);

    // Speed 0.5 at 15 fps shows the simulated times of speed 1 at 30 fps.
    snprintf(cmd, sizeof cmd, "'%s' run -q -o '%s' --no-figures --no-video --set animation.fps=30 "
             "--set animation.t_start=1 --set animation.t_end=3", pd, d3);
    ok(system(cmd) == 0, "run 3: speed 1 at 30 fps over the same range");
    ok(frames_equal_below(d1, d3, NF, 60), "speed 0.5 / 15 fps frames = speed 1 / 30 fps frames below the title");
    char f[700];
    snprintf(f, sizeof f, "%s/frames/frame_%04d.png", d1, NF);
    FILE* fp = fopen(f, "rb");
    ok(!fp, "no frame beyond t_end (frame_%04d.png absent)", NF);
    if (fp) fclose(fp);

    // Bad values: exit 2, nothing written.
    snprintf(cmd, sizeof cmd, "'%s' run -q -o '%s/bad' --set animation.formats=mp4,avi 2>/dev/null", pd, dir);
    int rc = system(cmd);
    ok(WIFEXITED(rc) && WEXITSTATUS(rc) == 2, "formats = mp4,avi: exit 2");
    snprintf(cmd, sizeof cmd, "'%s' run -q -o '%s/bad' --set animation.t_start=4 --set animation.t_end=3 2>/dev/null", pd, dir);
    rc = system(cmd);
    ok(WIFEXITED(rc) && WEXITSTATUS(rc) == 2, "t_start after t_end: exit 2");
    snprintf(cmd, sizeof cmd, "'%s' run -q -o '%s/bad' --set animation.speed=0 2>/dev/null", pd, dir);
    rc = system(cmd);
    ok(WIFEXITED(rc) && WEXITSTATUS(rc) == 2, "speed 0: exit 2");
    snprintf(f, sizeof f, "%s/bad", dir);
    fp = fopen(f, "r");
    ok(!fp, "nothing written for bad values");
    if (fp) fclose(fp);

    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) ok(0, "cleanup");
    return tap_done();
}
