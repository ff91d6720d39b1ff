/* video: encode synthetic frames, then read the file back with libavformat
 * and libavcodec: codec, size, frame count, rate, duration, decoded quality
 * (PSNR against the source), repeatability, odd sizes, the MPEG-4 fallback,
 * and that failures leave no file behind. */
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "files_util.h"
#include "tap.h"
#include "video/video.h"

/* frame k: a light background, a disc moving right and a dark bar */
static void synth(uint8_t* px, int w, int h, int k)
{
    double cx = w * (0.2 + 0.02 * k), cy = h * 0.5, rad = h * 0.12;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t* p = px + 4 * ((size_t)y * w + x);
            double d = hypot(x + 0.5 - cx, y + 0.5 - cy) - rad;
            double a = d < -0.5 ? 1 : d > 0.5 ? 0 : 0.5 - d;
            double bar = fabs(y + 0.5 - h * 0.25) < 3 && x > w / 8 && x < w * 7 / 8 ? 1 : 0;
            double r = 250 * (1 - a) + 228 * a, g = 250 * (1 - a) + 87 * a, b = 245 * (1 - a) + 46 * a;
            if (bar) r = 51, g = 74, b = 94;
            p[0] = (uint8_t)lround(r);
            p[1] = (uint8_t)lround(g);
            p[2] = (uint8_t)lround(b);
            p[3] = 255;
        }
}

static int encode(const char* path, pdv_settings* s, int n, char* note, size_t notelen,
                  char* codec, char* err, size_t errlen)
{
    pdv_encoder* e = NULL;
    int r = pdv_encoder_open(&e, path, s, err, errlen);
    if (r < 0) return r;
    if (note) snprintf(note, notelen, "%s", pdv_encoder_note(e));
    if (codec) snprintf(codec, 32, "%s", pdv_encoder_codec(e));
    uint8_t* px = malloc((size_t)s->width * s->height * 4);
    for (int k = 0; k < n && r == 0; k++) {
        synth(px, s->width, s->height, k);
        r = pdv_encoder_write(e, px, s->width * 4, err, errlen);
    }
    free(px);
    if (r < 0) {
        pdv_encoder_abort(e);
        return r;
    }
    return pdv_encoder_close(e, err, errlen);
}

typedef struct probe {
    int      codec_id, width, height, nb_frames, decoded;
    AVRational rate, avg_rate;
    double   duration;         // s, container
    uint8_t* first;            // RGBA of the first and last decoded frame (width*height*4)
    uint8_t* last;
} probe;

static int to_rgba(const AVFrame* f, uint8_t* out)
{
    struct SwsContext* sws = sws_getContext(f->width, f->height, f->format, f->width, f->height,
                                            AV_PIX_FMT_RGBA,
                                            SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT
                                                | SWS_FULL_CHR_H_INT,
                                            NULL, NULL, NULL);
    if (!sws) return -1;
    const int* k = sws_getCoefficients(f->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709
                                                                         : SWS_CS_DEFAULT);
    sws_setColorspaceDetails(sws, k, f->color_range == AVCOL_RANGE_JPEG, k, 1, 0, 1 << 16,
                             1 << 16);
    int stride = f->width * 4;
    sws_scale(sws, (const uint8_t* const*)f->data, f->linesize, 0, f->height, &out, &stride);
    sws_freeContext(sws);
    return 0;
}

static int read_video(const char* path, probe* p)
{
    memset(p, 0, sizeof(*p));
    AVFormatContext* fc = NULL;
    if (avformat_open_input(&fc, path, NULL, NULL) < 0) return -1;
    int r = -1;
    AVCodecContext* dc = NULL;
    AVPacket* pkt = av_packet_alloc();
    AVFrame* fr = av_frame_alloc();
    if (avformat_find_stream_info(fc, NULL) < 0 || fc->nb_streams != 1) goto out;
    AVStream* st = fc->streams[0];
    p->codec_id = st->codecpar->codec_id;
    p->width = st->codecpar->width;
    p->height = st->codecpar->height;
    p->nb_frames = (int)st->nb_frames;
    p->rate = st->r_frame_rate;
    p->avg_rate = st->avg_frame_rate;
    p->duration = fc->duration / (double)AV_TIME_BASE;
    const AVCodec* dec = avcodec_find_decoder(st->codecpar->codec_id);
    dc = avcodec_alloc_context3(dec);
    avcodec_parameters_to_context(dc, st->codecpar);
    dc->thread_count = 1;
    if (avcodec_open2(dc, dec, NULL) < 0) goto out;
    size_t bytes = (size_t)p->width * p->height * 4;
    p->first = malloc(bytes);
    p->last = malloc(bytes);
    int eof = 0;
    while (!eof) {
        int rr = av_read_frame(fc, pkt);
        if (rr < 0) {
            eof = 1;
            avcodec_send_packet(dc, NULL);
        } else {
            avcodec_send_packet(dc, pkt);
            av_packet_unref(pkt);
        }
        while (avcodec_receive_frame(dc, fr) == 0) {
            if (fr->width != p->width || fr->height != p->height) goto out;
            to_rgba(fr, p->decoded == 0 ? p->first : p->last);
            p->decoded++;
        }
    }
    if (p->decoded == 1) memcpy(p->last, p->first, bytes);
    r = 0;
out:
    av_frame_free(&fr);
    av_packet_free(&pkt);
    avcodec_free_context(&dc);
    avformat_close_input(&fc);
    return r;
}

static void free_probe(probe* p)
{
    free(p->first);
    free(p->last);
}

/* PSNR over RGB of the w x h source inside a decoded frame of width dw */
static double psnr(const uint8_t* src, int w, int h, const uint8_t* dec, int dw)
{
    double se = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int c = 0; c < 3; c++) {
                double d = (double)src[4 * ((size_t)y * w + x) + c]
                         - dec[4 * ((size_t)y * dw + x) + c];
                se += d * d;
            }
    double mse = se / (3.0 * w * h);
    return mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : 99;
}

static int count_entries(const char* dir)
{
    DIR* d = opendir(dir);
    int n = 0;
    struct dirent* de;
    while (d && (de = readdir(d)))
        if (de->d_name[0] != '.' || strstr(de->d_name, ".tmp.")) n++;
    if (d) closedir(d);
    return n;
}

/* Outputs by afile.h's rules (issue 23): a device or FIFO written in place,
 * a symlink's target replaced and the link kept, only regular files renamed over. */
static void test_targets(const char* dir, const pdv_settings* s0)
{
    char err[512] = "", ref[4200], fifo[4200], got[4200], link[4200], target[4200];
    pdv_settings s = *s0;
    snprintf(ref, sizeof ref, "%s/ref.gif", dir);
    int r = encode(ref, &s, 6, NULL, 0, NULL, err, sizeof err);
    ok(r == 0, "GIF into a regular file (%s)", err);
    // a FIFO with a reader: stays a FIFO, the reader gets the same bytes
    snprintf(fifo, sizeof fifo, "%s/pipe.gif", dir);
    snprintf(got, sizeof got, "%s/from_pipe.gif", dir);
    r = mkfifo(fifo, 0600);
    pid_t pid = r == 0 ? fork() : -1;
    if (pid == 0) {
        int in = open(fifo, O_RDONLY), out = open(got, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        char buf[4096];
        ssize_t k;
        while (in >= 0 && out >= 0 && (k = read(in, buf, sizeof buf)) > 0)
            if (write(out, buf, (size_t)k) != k) _exit(1);
        _exit(0);
    }
    r = pid > 0 ? encode(fifo, &s, 6, NULL, 0, NULL, err, sizeof err) : -1;
    int status = 0;
    if (pid > 0) waitpid(pid, &status, 0);
    struct stat sb;
    ok(r == 0 && lstat(fifo, &sb) == 0 && S_ISFIFO(sb.st_mode) && same_file(ref, got),
       "GIF into a FIFO: written in place, still a FIFO, its reader got the same bytes (%d: %s)", r, err);
    // MP4 through a symlink to /dev/null: in place (no faststart pass), /dev/null untouched
    snprintf(link, sizeof link, "%s/null.mp4", dir);
    r = symlink("/dev/null", link);
    r = r == 0 ? encode(link, &s, 6, NULL, 0, NULL, err, sizeof err) : -1;
    ok(r == 0 && stat("/dev/null", &sb) == 0 && S_ISCHR(sb.st_mode) && lstat(link, &sb) == 0 && S_ISLNK(sb.st_mode),
       "MP4 into a link to /dev/null: /dev/null stays a device, the link a link (%d: %s)", r, err);
    // a link to a regular file in another directory: the file replaced there, the link kept
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    mkdir(sub, 0700);
    snprintf(target, sizeof target, "%s/sub/real.mp4", dir);
    snprintf(link, sizeof link, "%s/link.mp4", dir);
    FILE* fp = fopen(target, "w");
    if (fp) fclose(fp);
    r = symlink(target, link);
    r = r == 0 ? encode(link, &s, 6, NULL, 0, NULL, err, sizeof err) : -1;
    probe p;
    memset(&p, 0, sizeof p);
    int rr = r == 0 ? read_video(target, &p) : -1;
    ok(r == 0 && lstat(link, &sb) == 0 && S_ISLNK(sb.st_mode) && rr == 0 && p.decoded == 6,
       "MP4 through a link to a file elsewhere: the link kept, its target a 6-frame video (%d: %s)", r, err);
    free_probe(&p);
    unlink(ref);
    unlink(fifo);
    unlink(got);
    unlink(link);
    unlink(target);
    snprintf(link, sizeof link, "%s/null.mp4", dir);
    unlink(link);
    rmdir(sub);
}

int main(void)
{
    char dir[] = "/tmp/pd_test_video.XXXXXX";
    if (!mkdtemp(dir)) {
        ok(0, "mkdtemp");
        return tap_done();
    }
    char a[4200], b[4200], err[512] = "", note[256] = "", codec[32] = "";
    snprintf(a, sizeof a, "%s/a.mp4", dir);
    snprintf(b, sizeof b, "%s/b.mp4", dir);
    const int N = 24, W = 320, H = 240;
    pdv_settings s;
    pdv_default_settings(&s);
    s.width = W;
    s.height = H;
    s.fps = 15;

    test_targets(dir, &s);
    int r = encode(a, &s, N, note, sizeof note, codec, err, sizeof err);
    ok(r == 0, "encode %d frames of %dx%d (%d: %s)", N, W, H, r, err);
    ok(strcmp(codec, "libx264") == 0 && note[0] == '\0', "libx264, no note ('%s', '%s')", codec,
       note);
    probe p;
    r = read_video(a, &p);
    ok(r == 0, "the file opens and decodes");
    ok(p.codec_id == AV_CODEC_ID_H264, "codec h264");
    ok(p.width == W && p.height == H, "size %dx%d (%dx%d)", W, H, p.width, p.height);
    ok(p.nb_frames == N && p.decoded == N, "%d frames in the index, %d decoded (want %d)",
       p.nb_frames, p.decoded, N);
    ok(p.rate.num == 15 && p.rate.den == 1 && p.avg_rate.num == 15 && p.avg_rate.den == 1,
       "frame rate 15/1 (r %d/%d, avg %d/%d)", p.rate.num, p.rate.den, p.avg_rate.num,
       p.avg_rate.den);
    ok(fabs(p.duration - (double)N / 15) < 1e-3, "duration %.4f s (want %.4f)", p.duration,
       (double)N / 15);
    uint8_t* src = malloc((size_t)W * H * 4);
    synth(src, W, H, 0);
    double q0 = psnr(src, W, H, p.first, p.width);
    synth(src, W, H, N - 1);
    double q1 = psnr(src, W, H, p.last, p.width);
    ok(q0 >= 40 && q1 >= 40, "PSNR first %.1f dB, last %.1f dB (>= 40)", q0, q1);
    free(src);

    r = encode(b, &s, N, NULL, 0, NULL, err, sizeof err);
    ok(r == 0 && same_file(a, b), "a second encode gives identical bytes");
    probe p2;
    r = read_video(b, &p2);
    size_t bytes = (size_t)W * H * 4;
    ok(r == 0 && p2.decoded == N && memcmp(p.first, p2.first, bytes) == 0
           && memcmp(p.last, p2.last, bytes) == 0,
       "and identical decoded frames");
    free_probe(&p2);
    free_probe(&p);
    FILE* fp = fopen(a, "rb");
    char box[8] = "";
    if (fp) {
        if (fread(box, 1, 8, fp) != 8) box[0] = 0;
        fclose(fp);
    }
    // faststart puts the index in front: ftyp first, then moov
    int moov_first = 0;
    fp = fopen(a, "rb");
    if (fp) {
        uint8_t hdr[8];
        if (fread(hdr, 1, 8, fp) == 8) {
            long sz = (long)hdr[0] << 24 | hdr[1] << 16 | hdr[2] << 8 | hdr[3];
            if (fseek(fp, sz, SEEK_SET) == 0 && fread(hdr, 1, 8, fp) == 8)
                moov_first = memcmp(hdr + 4, "moov", 4) == 0;
        }
        fclose(fp);
    }
    ok(memcmp(box + 4, "ftyp", 4) == 0 && moov_first, "faststart: ftyp then moov");

    // odd sizes are padded to even
    pdv_settings so = s;
    so.width = 701;
    so.height = 699;
    char c[4200];
    snprintf(c, sizeof c, "%s/odd.mp4", dir);
    r = encode(c, &so, 4, note, sizeof note, NULL, err, sizeof err);
    ok(r == 0, "701x699 encodes (%d: %s)", r, err);
    ok(strstr(note, "padded to 702x700") != NULL, "with a note: '%s'", note);
    r = read_video(c, &p);
    ok(r == 0 && p.width == 702 && p.height == 700 && p.decoded == 4,
       "decodes as 702x700, 4 frames (%dx%d, %d)", p.width, p.height, p.decoded);
    src = malloc((size_t)so.width * so.height * 4);
    synth(src, so.width, so.height, 3);
    double qo = r == 0 ? psnr(src, so.width, so.height, p.last, p.width) : 0;
    ok(qo >= 40, "odd-size content intact: PSNR %.1f dB", qo);
    free(src);
    free_probe(&p);

    // an encoder that does not exist falls back to MPEG-4 Part 2
    pdv_settings sf = s;
    sf.codec = "no-such-encoder";
    snprintf(c, sizeof c, "%s/fallback.mp4", dir);
    r = encode(c, &sf, 6, note, sizeof note, codec, err, sizeof err);
    ok(r == 0 && strcmp(codec, "mpeg4") == 0, "fallback encoder: %s (%d)", codec, r);
    ok(strstr(note, "MPEG-4") != NULL, "the note says so: '%s'", note);
    r = read_video(c, &p);
    ok(r == 0 && p.codec_id == AV_CODEC_ID_MPEG4 && p.decoded == 6, "mpeg4 stream, 6 frames");
    free_probe(&p);

    // abort: nothing left behind
    int before = count_entries(dir);
    pdv_encoder* e = NULL;
    snprintf(c, sizeof c, "%s/aborted.mp4", dir);
    r = pdv_encoder_open(&e, c, &s, err, sizeof err);
    src = calloc((size_t)W * H, 4);
    for (int k = 0; k < 3 && r == 0; k++) r = pdv_encoder_write(e, src, W * 4, err, sizeof err);
    free(src);
    ok(r == 0 && pdv_encoder_frames(e) == 3, "3 frames written before the abort");
    pdv_encoder_abort(e);
    ok(access(c, F_OK) != 0 && count_entries(dir) == before, "abort leaves no file (%d -> %d)",
       before, count_entries(dir));

    // an unwritable place fails at open with the path in the message
    err[0] = '\0';
    e = NULL;
    r = pdv_encoder_open(&e, "/nonexistent-dir-pd/x.mp4", &s, err, sizeof err);
    ok(r < 0 && !e && strstr(err, "/nonexistent-dir-pd/x.mp4"), "unwritable: %s", err);
    pdv_settings sb = s;
    sb.fps = 0;
    r = pdv_encoder_open(&e, c, &sb, err, sizeof err);
    ok(r < 0 && !e, "fps 0 refused: %s", err);
    sb = s;
    sb.preset = "ludicrous";
    r = pdv_encoder_open(&e, c, &sb, err, sizeof err);
    ok(r < 0 && !e && strstr(err, "ludicrous"), "unknown preset refused, no fallback: %s", err);

    unlink(a);
    unlink(b);
    snprintf(c, sizeof c, "%s/odd.mp4", dir);
    unlink(c);
    snprintf(c, sizeof c, "%s/fallback.mp4", dir);
    unlink(c);
    ok(rmdir(dir) == 0, "the directory holds nothing else");
    return tap_done();
}
