/* The default run's animation.mp4, checked with libavformat: codec h264,
 * yuv420p, frame count, frame rate, duration, size, faststart; its first and
 * last decoded frames against the PNG frames of the same run (PSNR >= 40 dB). */
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/pngio.h"
#include "tap.h"
#include "video/video_read.h"

static double psnr(const uint8_t* a, int sa, const uint8_t* b, int sb, int w, int h)
{
    double se = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < 3 * w; x++) {
            int c = x / 3 * 4 + x % 3;  // RGB of RGBA
            double d = (double)a[(size_t)y * sa + c] - b[(size_t)y * sb + c];
            se += d * d;
        }
    double mse = se / (3.0 * w * h);
    return mse == 0 ? INFINITY : 10 * log10(255.0 * 255.0 / mse);
}

static long box_offset(const char* path, const char* type)
{
    FILE* fp = fopen(path, "rb");
    if (!fp) return -1;
    long off = 0, found = -1;
    unsigned char hdr[8];
    while (fread(hdr, 1, 8, fp) == 8) {  // top-level boxes: size, type
        unsigned long size = (unsigned long)hdr[0] << 24 | hdr[1] << 16 | hdr[2] << 8 | hdr[3];
        if (!memcmp(hdr + 4, type, 4)) { found = off; break; }
        if (size < 8) break;
        off += (long)size;
        if (fseek(fp, off, SEEK_SET) != 0) break;
    }
    fclose(fp);
    return found;
}

int main(void)
{
    const char* pd = getenv("PD_PENDULUM");
    char dir[] = "/tmp/pd_video_XXXXXX", cmd[4096], mp4[4200], png[4200], err[512] = "";
    if (!ok(pd && mkdtemp(dir), "PD_PENDULUM set, temporary directory")) return tap_done();
    snprintf(cmd, sizeof cmd, "'%s' run -o '%s/out' -q --no-figures", pd, dir);
    if (!ok(system(cmd) == 0, "default run with frames and video")) return tap_done();
    snprintf(mp4, sizeof mp4, "%s/out/animation.mp4", dir);

    AVFormatContext* fc = NULL;
    if (!ok(avformat_open_input(&fc, mp4, NULL, NULL) == 0 && avformat_find_stream_info(fc, NULL) >= 0,
            "libavformat opens %s", mp4)) return tap_done();
    int si = av_find_best_stream(fc, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0);
    const AVStream* st = fc->streams[si];
    const AVCodecParameters* cp = st->codecpar;
    ok(cp->codec_id == AV_CODEC_ID_H264, "codec h264 (%s)", avcodec_get_name(cp->codec_id));
    ok(cp->format == AV_PIX_FMT_YUV420P, "yuv420p");
    ok(cp->width == 700 && cp->height == 700, "700x700 (%dx%d)", cp->width, cp->height);
    ok(st->avg_frame_rate.num == 15 && st->avg_frame_rate.den == 1, "15 fps (%d/%d)", st->avg_frame_rate.num,
       st->avg_frame_rate.den);
    ok(st->nb_frames == 151, "151 frames in the container (%lld)", (long long)st->nb_frames);
    double dur = (double)st->duration * av_q2d(st->time_base);
    ok(fabs(dur - 151.0 / 15.0) < 1e-6, "duration 151/15 s (%.6f)", dur);
    avformat_close_input(&fc);
    long moov = box_offset(mp4, "moov"), mdat = box_offset(mp4, "mdat");
    ok(moov > 0 && mdat > moov, "faststart: moov (%ld) before mdat (%ld)", moov, mdat);

    // Decode everything: the count is the truth, first and last against PNG.
    pdv_reader* r;
    pdv_reader_settings rs;
    pdv_reader_default_settings(&rs);
    pdv_log_quiet(1);
    if (!ok(pdv_reader_open(&r, mp4, &rs, err, sizeof err) == 0, "decoder opens: %s", err)) return tap_done();
    int n = 0;
    double p_first = 0, p_last = 0;
    while (pdv_reader_next(r) == 1) {
        int k = pdv_reader_index(r);
        if (k != 0 && k != 150) { n++; continue; }
        const uint8_t* px;
        int stride, w, h;
        pdv_reader_rgba(r, &px, &stride, &w, &h);
        snprintf(png, sizeof png, "%s/out/frames/frame_%04d.png", dir, k);
        pdr_image img;
        if (pdr_png_read(png, &img, err, sizeof err) == 0 && img.width == w && img.height == h) {
            double p = psnr(px, stride, img.data, img.stride, w, h);
            if (k == 0) p_first = p; else p_last = p;
        }
        pdr_image_free(&img);
        n++;
    }
    pdv_reader_close(r);
    ok(n == 151, "151 frames decode (%d)", n);
    ok(p_first >= 40, "first frame vs frame_0000.png: PSNR %.1f dB >= 40", p_first);
    ok(p_last >= 40, "last frame vs frame_0150.png: PSNR %.1f dB >= 40", p_last);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) ok(0, "cleanup");
    return tap_done();
}
