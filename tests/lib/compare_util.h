/* compare_util — fixtures for the compare tests: synthetic images with known
 * pixels, small videos encoded with libavcodec (lossless x264, or intra-only
 * mpeg4 when x264 is missing, so only the frames altered on purpose differ),
 * a scratch directory, and running the CLI in-process with its output
 * captured.  Header-only, like tap.h. */
#ifndef PD_COMPARE_UTIL_H
#define PD_COMPARE_UTIL_H

#include "cli/cli.h"
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>

#include "files_util.h"
#include "io/pngio.h"

/* A fresh directory under TMPDIR (or /tmp); path in buf. */
static inline int cu_tmpdir(char* buf, size_t size, const char* tag)
{
    const char* t = getenv("TMPDIR");
    snprintf(buf, size, "%s/pd_%s.XXXXXX", t && *t ? t : "/tmp", tag);
    return mkdtemp(buf) ? 0 : -errno;
}

static inline void cu_rmtree(const char* dir)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

static inline char* cu_path(char* buf, size_t size, const char* dir, const char* name)
{
    snprintf(buf, size, "%s/%s", dir, name);
    return buf;
}

static inline void cu_mkdir(const char* dir, const char* sub)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, sub);
    mkdir(p, 0777);
}

static inline uint8_t* cu_px(pdr_image* img, int x, int y)
{
    return img->data + (size_t)y * (size_t)img->stride + 4 * (size_t)x;
}

/* An opaque picture with structure in every channel. */
static inline void cu_pattern(pdr_image* img, int w, int h)
{
    pdr_image_alloc(img, w, h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t* p = cu_px(img, x, y);
            p[0] = (uint8_t)(x * 255 / (w > 1 ? w - 1 : 1));
            p[1] = (uint8_t)(y * 255 / (h > 1 ? h - 1 : 1));
            p[2] = (uint8_t)((x * 7 + y * 13) & 0xff);
            p[3] = 255;
        }
}

static inline void cu_copy(pdr_image* dst, const pdr_image* src)
{
    pdr_image_alloc(dst, src->width, src->height);
    memcpy(dst->data, src->data, (size_t)src->stride * (size_t)src->height);
}

static inline int cu_write(const char* path, const pdr_image* img)
{
    char err[256];
    int r = pdr_png_write(path, img->data, img->width, img->height, img->stride, 0, err, sizeof err);
    if (r < 0) fprintf(stderr, "%s\n", err);
    return r;
}

static inline int cu_write_text(const char* path, const char* text)
{
    FILE* f = fopen(path, "wb");
    if (!f) return -errno;
    fputs(text, f);
    return fclose(f) == 0 ? 0 : -EIO;
}

static inline long cu_file_size(const char* path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Reads a whole file (malloc'd, NUL-terminated); NULL if unreadable. */
static inline char* cu_slurp(const char* path) { return read_whole_file(path, NULL); }

/* Whether any file under dir has ".tmp." in its name (an unfinished atomic write). */
static inline int cu_has_tmp_files(const char* dir)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "find '%s' -name '*.tmp.*' | grep -q .", dir);
    return system(cmd) == 0;
}

/* ---- videos -------------------------------------------------------------- */

typedef struct cu_video {
    int w, h;            // px (even)
    int nframe;          // frames
    int fps;             // frames per second
    int alter;           // index of a frame with a white block drawn in; -1 none
    int alter_small;     // 1 + index of a frame with a small white block; 0 none
} cu_video;

static inline int cu_encode(AVCodecContext* c, AVFrame* f, AVFormatContext* oc, AVStream* st, AVPacket* pkt)
{
    int r = avcodec_send_frame(c, f);
    if (r < 0) return r;
    while ((r = avcodec_receive_packet(c, pkt)) == 0) {
        av_packet_rescale_ts(pkt, c->time_base, st->time_base);
        pkt->stream_index = st->index;
        r = av_interleaved_write_frame(oc, pkt);
        if (r < 0) return r;
    }
    return r == AVERROR(EAGAIN) || r == AVERROR_EOF ? 0 : r;
}

/* Writes v to path (container from the extension); the codec's name in codec_used. */
static inline int cu_make_video(const char* path, const cu_video* v, char* codec_used, size_t len)
{
    AVFormatContext* oc = NULL;
    AVCodecContext* c = NULL;
    AVFrame* f = NULL;
    AVPacket* pkt = NULL;
    int r = avformat_alloc_output_context2(&oc, NULL, NULL, path);
    if (r < 0) goto done;
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    int x264 = codec != NULL;
    if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
    if (!codec) { r = AVERROR_ENCODER_NOT_FOUND; goto done; }
    if (codec_used) snprintf(codec_used, len, "%s", codec->name);
    AVStream* st = avformat_new_stream(oc, NULL);
    c = avcodec_alloc_context3(codec);
    if (!st || !c) { r = AVERROR(ENOMEM); goto done; }
    c->width = v->w;
    c->height = v->h;
    c->time_base = (AVRational){ 1, v->fps };
    c->framerate = (AVRational){ v->fps, 1 };
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->thread_count = 1;  // one thread: deterministic bytes
    c->max_b_frames = 0;
    if (x264) {
        c->gop_size = 10;
        av_opt_set(c->priv_data, "preset", "ultrafast", 0);
        av_opt_set(c->priv_data, "qp", "0", 0);  // lossless
    } else {
        c->gop_size = 1;    // intra only: a change stays in its frame
        c->flags |= AV_CODEC_FLAG_QSCALE;
        c->global_quality = FF_QP2LAMBDA * 2;
    }
    if (oc->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if ((r = avcodec_open2(c, codec, NULL)) < 0) goto done;
    if ((r = avcodec_parameters_from_context(st->codecpar, c)) < 0) goto done;
    st->time_base = c->time_base;
    st->avg_frame_rate = c->framerate;
    if ((r = avio_open(&oc->pb, path, AVIO_FLAG_WRITE)) < 0) goto done;
    if ((r = avformat_write_header(oc, NULL)) < 0) goto done;
    f = av_frame_alloc();
    pkt = av_packet_alloc();
    if (!f || !pkt) { r = AVERROR(ENOMEM); goto done; }
    f->format = c->pix_fmt;
    f->width = v->w;
    f->height = v->h;
    if ((r = av_frame_get_buffer(f, 0)) < 0) goto done;
    for (int i = 0; i < v->nframe; i++) {
        if ((r = av_frame_make_writable(f)) < 0) goto done;
        for (int y = 0; y < v->h; y++)
            for (int x = 0; x < v->w; x++)
                f->data[0][y * f->linesize[0] + x] = (uint8_t)(32 + ((x + 2 * i) * 3 + y * 2) % 160);
        for (int y = 0; y < v->h / 2; y++)
            for (int x = 0; x < v->w / 2; x++) {
                f->data[1][y * f->linesize[1] + x] = (uint8_t)(96 + (x + i) % 64);
                f->data[2][y * f->linesize[2] + x] = (uint8_t)(160 - (y % 64));
            }
        if (i == v->alter)
            for (int y = v->h / 4; y < v->h / 2; y++)
                for (int x = v->w / 4; x < v->w / 2; x++) f->data[0][y * f->linesize[0] + x] = 235;
        if (v->alter_small && i == v->alter_small - 1)
            for (int y = 2; y < 6; y++)
                for (int x = 2; x < 6; x++) f->data[0][y * f->linesize[0] + x] = 235;
        f->pts = i;
        if ((r = cu_encode(c, f, oc, st, pkt)) < 0) goto done;
    }
    if ((r = cu_encode(c, NULL, oc, st, pkt)) < 0) goto done;
    r = av_write_trailer(oc);
done:
    if (r < 0) {
        char eb[128];
        av_strerror(r, eb, sizeof eb);
        fprintf(stderr, "%s: making the test video failed: %s\n", path, eb);
    }
    av_packet_free(&pkt);
    av_frame_free(&f);
    avcodec_free_context(&c);
    if (oc && oc->pb) avio_closep(&oc->pb);
    avformat_free_context(oc);
    return r;
}

/* ---- the CLI in-process -------------------------------------------------- */

/* Runs pd_cmd_compare-like `fn` with argv (NULL-terminated, argv[0] "compare"),
 * stdout and stderr captured into malloc'd strings. */
static inline int cu_run(int (*fn)(pd_cli*, int, char**), const char* const* args, char** out, char** err)
{
    char dir[512];
    if (cu_tmpdir(dir, sizeof dir, "cli") < 0) return -1;
    char po[600], pe[600];
    cu_path(po, sizeof po, dir, "out");
    cu_path(pe, sizeof pe, dir, "err");
    fflush(stdout);
    fflush(stderr);
    int save_out = dup(1), save_err = dup(2);
    int fo = open(po, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int fe = open(pe, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fo, 1);
    dup2(fe, 2);
    close(fo);
    close(fe);
    int argc = 0;
    char* argv[64];
    while (args[argc] && argc < 63) {
        argv[argc] = strdup(args[argc]);
        argc++;
    }
    argv[argc] = NULL;
    pd_cli cli = { .cmd = argv[0], .out = stdout, .err = stderr };
    int code = fn(&cli, argc, argv);
    fflush(stdout);
    fflush(stderr);
    dup2(save_out, 1);
    dup2(save_err, 2);
    close(save_out);
    close(save_err);
    for (int i = 0; i < argc; i++) free(argv[i]);
    char* so = cu_slurp(po);
    char* se = cu_slurp(pe);
    if (out) *out = so; else free(so);
    if (err) *err = se; else free(se);
    cu_rmtree(dir);
    return code;
}

#endif
