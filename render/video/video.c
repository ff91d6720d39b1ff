#include "video/video.h"
#include "io/afile.h"
#include "video/video_gif.h"

#include <errno.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <strings.h>
#include <unistd.h>

enum kind { K_MP4, K_WEBM, K_GIF, K_APNG };

struct pdv_encoder {
    int                kind;           // enum kind
    pdv_gif*           gif;            // K_GIF: the palette encoder (no oc/cc/sws here)
    AVFormatContext*   oc;             // muxer, writing tmp
    AVCodecContext*    cc;             // encoder
    AVStream*          st;             // the video stream
    AVFrame*           frame;          // yuv420p, pw x ph
    AVPacket*          pkt;            // reused output packet
    struct SwsContext* sws;            // RGBA -> yuv420p
    uint8_t*           pad;            // RGBA staging for odd sizes (4*pw*ph), else NULL
    int                width, height;  // frames passed in, px
    int                pw, ph;         // encoded (even) size, px
    long               nframe;         // frames sent
    int                created;        // af is open (a temporary, or the device written in place)
    pdr_afile          af;             // the output, by afile.h's rules
    AVIOContext*       pb;             // over af.fp (custom I/O: the muxer never opens a name)
    char*              path;           // final name
    char*              tmp;            // temporary name
    char               codec[32];      // encoder in use
    char               note[256];      // padding and fallback remarks
};

void pdv_default_settings(pdv_settings* s)
{
    s->width = 700;
    s->height = 700;
    s->fps = 15;
    s->crf = 18;
    s->preset = "veryfast";
    s->codec = NULL;
    s->quiet = 1;
    s->out_width = 0;
    s->comment = NULL;
}

static void set_err(char* err, size_t errlen, const char* what, const char* path, int r)
{
    char msg[AV_ERROR_MAX_STRING_SIZE] = "";
    av_strerror(r, msg, sizeof msg);
    if (err) snprintf(err, errlen, "%s: %s: %s", path, what, msg);
}

static void add_note(pdv_encoder* e, const char* text)
{
    size_t n = strlen(e->note);
    snprintf(e->note + n, sizeof e->note - n, "%s%s", n ? "; " : "", text);
}

/* Opens codec `name` on e->cc; 0 or a negative code (e->cc freed on failure). */
static int open_codec(pdv_encoder* e, const char* name, const pdv_settings* s)
{
    const AVCodec* codec = avcodec_find_encoder_by_name(name);
    if (!codec) return AVERROR_ENCODER_NOT_FOUND;
    AVCodecContext* cc = avcodec_alloc_context3(codec);
    if (!cc) return AVERROR(ENOMEM);
    cc->width = e->pw;
    cc->height = e->ph;
    cc->pix_fmt = e->kind == K_APNG ? AV_PIX_FMT_RGB24 : AV_PIX_FMT_YUV420P;
    cc->time_base = (AVRational){ 1, s->fps };
    cc->framerate = (AVRational){ s->fps, 1 };
    cc->sample_aspect_ratio = (AVRational){ 1, 1 };
    cc->color_range = AVCOL_RANGE_MPEG;
    cc->colorspace = AVCOL_SPC_BT709;
    cc->color_primaries = AVCOL_PRI_BT709;
    cc->color_trc = AVCOL_TRC_IEC61966_2_1;
    // One thread: x264's frame threads make the output vary run to run.
    cc->thread_count = 1;
    cc->flags |= AV_CODEC_FLAG_BITEXACT;
    if (e->oc->oformat->flags & AVFMT_GLOBALHEADER) cc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* opt = NULL;
    if (e->kind == K_APNG) {
        cc->color_range = AVCOL_RANGE_JPEG;
        cc->colorspace = AVCOL_SPC_RGB;
    } else if (strcmp(codec->name, "libvpx-vp9") == 0) {
        // Constant quality.  "realtime" at cpu-used 6 encodes 150 frames of
        // 700x700 in ~2 s against ~9 s for "good" at 4, for 15 % more bytes;
        // one thread and no row-mt keep the output exact.
        av_dict_set(&opt, "crf", "32", 0);
        av_dict_set(&opt, "b", "0", 0);
        av_dict_set(&opt, "deadline", "realtime", 0);
        av_dict_set(&opt, "cpu-used", "6", 0);
        av_dict_set(&opt, "row-mt", "0", 0);
        av_dict_set(&opt, "tile-columns", "0", 0);
    } else if (strcmp(codec->name, "libx264") == 0) {
        char crf[16];
        snprintf(crf, sizeof crf, "%d", s->crf);
        av_dict_set(&opt, "crf", crf, 0);
        if (s->preset && *s->preset) av_dict_set(&opt, "preset", s->preset, 0);
    } else {
        // A fixed quantiser standing in for the CRF (crf 18 -> q 3).
        int q = s->crf / 6;
        q = q < 2 ? 2 : q > 31 ? 31 : q;
        cc->flags |= AV_CODEC_FLAG_QSCALE;
        cc->global_quality = FF_QP2LAMBDA * q;
    }
    int r = avcodec_open2(cc, codec, &opt);
    av_dict_free(&opt);
    if (r < 0) {
        avcodec_free_context(&cc);
        return r;
    }
    e->cc = cc;
    snprintf(e->codec, sizeof e->codec, "%s", codec->name);
    return 0;
}

/* libav writes through af's FILE*: a temporary renamed over a regular file,
 * a device or FIFO written in place (afile.h), never a name of its own. */
#if LIBAVFORMAT_VERSION_MAJOR >= 61
#define PDV_AVIO_BUF const uint8_t*  // FFmpeg 7 made the buffer const
#else
#define PDV_AVIO_BUF uint8_t*
#endif
static int avio_write_cb(void* user, PDV_AVIO_BUF buf, int n)
{
    FILE* fp = user;
    errno = 0;
    if (fwrite(buf, 1, (size_t)n, fp) != (size_t)n) return AVERROR(errno ? errno : EIO);
    return n;
}

static int64_t avio_seek_cb(void* user, int64_t off, int whence)
{
    FILE* fp = user;
    if (whence & AVSEEK_SIZE) {
        struct stat sb;
        if (fflush(fp) != 0 || fstat(fileno(fp), &sb) != 0) return AVERROR(errno);
        return S_ISREG(sb.st_mode) ? (int64_t)sb.st_size : AVERROR(ENOSYS);
    }
    if (fseeko(fp, (off_t)off, whence & ~AVSEEK_FORCE) != 0) return AVERROR(errno);
    return (int64_t)ftello(fp);
}

int pdv_avio_open(AVIOContext** pb, FILE* fp)
{
    enum { BUF = 1 << 16 };
    unsigned char* buf = av_malloc(BUF);
    if (!buf) return AVERROR(ENOMEM);
    // A pipe or a character device cannot seek: muxers that must (MP4's
    // index) then say so instead of writing garbage.
    int seekable = ftello(fp) >= 0 && fseeko(fp, 0, SEEK_CUR) == 0;
    *pb = avio_alloc_context(buf, BUF, 1, fp, NULL, avio_write_cb, seekable ? avio_seek_cb : NULL);
    if (!*pb) {
        av_free(buf);
        return AVERROR(ENOMEM);
    }
    if (!seekable) (*pb)->seekable = 0;
    return 0;
}

/* Flushes and frees pb; its write error, if any. */
int pdv_avio_close(AVIOContext** pb)
{
    if (!*pb) return 0;
    avio_flush(*pb);
    int r = (*pb)->error;
    av_freep(&(*pb)->buffer);
    avio_context_free(pb);
    return r < 0 ? r : 0;
}

static void release(pdv_encoder* e)
{
    pdv_gif_free(e->gif);
    if (e->oc) e->oc->pb = NULL;
    pdv_avio_close(&e->pb);
    if (e->created) pdr_afile_abort(&e->af);
    avformat_free_context(e->oc);
    avcodec_free_context(&e->cc);
    av_frame_free(&e->frame);
    av_packet_free(&e->pkt);
    sws_freeContext(e->sws);
    free(e->pad);
    free(e->path);
    free(e->tmp);
    free(e);
}

void pdv_encoder_abort(pdv_encoder* e)
{
    if (!e) return;
    release(e);  // the temporary removed, a device left as it is
}

int pdv_encoder_open(pdv_encoder** out, const char* path, const pdv_settings* s,
                     char* err, size_t errlen)
{
    *out = NULL;
    if (s->width < 1 || s->height < 1 || s->fps < 1) {
        if (err) snprintf(err, errlen, "%s: video size %dx%d at %d fps out of range", path,
                          s->width, s->height, s->fps);
        return AVERROR(EINVAL);
    }
    if (s->crf < 0 || s->crf > 51) {
        if (err) snprintf(err, errlen, "%s: crf %d out of range 0..51", path, s->crf);
        return AVERROR(EINVAL);
    }
    // libx264 reports its settings and statistics at the info level.
    if (s->quiet && av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
    pdv_encoder* e = calloc(1, sizeof(*e));
    if (!e) return AVERROR(ENOMEM);
    int r = AVERROR(ENOMEM);
    const char* dot = strrchr(path, '.');
    const char* slash = strrchr(path, '/');
    if (dot && (!slash || dot > slash)) {
        if (strcasecmp(dot, ".webm") == 0) e->kind = K_WEBM;
        else if (strcasecmp(dot, ".gif") == 0) e->kind = K_GIF;
        else if (strcasecmp(dot, ".apng") == 0) e->kind = K_APNG;
    }
    e->width = s->width;
    e->height = s->height;
    if (e->kind == K_GIF || e->kind == K_APNG) {
        // README sizes: scaled to out_width, the aspect kept; no padding.
        int ow = s->out_width > 0 ? s->out_width : s->width;
        e->pw = ow;
        e->ph = (int)(((long)s->height * ow + s->width / 2) / s->width);
        if (e->ph < 1) e->ph = 1;
    } else {
        e->pw = s->width + (s->width & 1);
        e->ph = s->height + (s->height & 1);
    }
    size_t tmplen = strlen(path) + 64;
    e->path = strdup(path);
    e->tmp = malloc(tmplen);
    if (!e->path || !e->tmp) goto fail_nomem;
    r = pdr_afile_tmpname(path, e->tmp, tmplen);
    if (r < 0) {
        set_err(err, errlen, "cannot name the temporary file", path, r);
        goto fail;
    }
    if (e->kind == K_GIF) {
        r = pdv_gif_open(&e->gif, path, e->tmp, e->width, e->height, e->pw, e->ph, s->fps, s->comment,
                         err, errlen);
        if (r < 0) goto fail;
        if ((r = pdr_afile_open(&e->af, path)) < 0) {
            set_err(err, errlen, "cannot create", path, AVERROR(-r));
            r = AVERROR(-r);
            goto fail;
        }
        e->created = 1;
        snprintf(e->codec, sizeof e->codec, "gif");
        *out = e;
        return 0;
    }
    // The temporary name has no extension, so the container comes from path.
    static const char* const muxer[] = { "mp4", "webm", "gif", "apng" };
    const AVOutputFormat* fmt = av_guess_format(muxer[e->kind], NULL, NULL);
    r = avformat_alloc_output_context2(&e->oc, fmt, NULL, e->tmp);
    if (r < 0) {
        set_err(err, errlen, "cannot set up the container", path, r);
        goto fail;
    }
    e->oc->flags |= AVFMT_FLAG_BITEXACT;

    if (e->kind != K_APNG && (e->pw != e->width || e->ph != e->height)) {
        char msg[96];
        snprintf(msg, sizeof msg, "%dx%d padded to %dx%d for yuv420p", e->width, e->height,
                 e->pw, e->ph);
        add_note(e, msg);
    }
    static const char* const default_codec[] = { "libx264", "libvpx-vp9", "gif", "apng" };
    const char* want = s->codec && *s->codec ? s->codec : default_codec[e->kind];
    r = open_codec(e, want, s);
    if (r == AVERROR(EINVAL) && strcmp(want, "libx264") == 0 && s->preset && *s->preset) {
        // A preset libx264 does not know is the caller's error, not a reason
        // to fall back; libx264 opening without it says that was the cause.
        pdv_settings plain = *s;
        plain.preset = NULL;
        if (open_codec(e, want, &plain) == 0) {
            char what[96];
            snprintf(what, sizeof what, "libx264 refused the preset '%.40s'", s->preset);
            set_err(err, errlen, what, path, r);
            goto fail;
        }
    }
    if (r < 0 && e->kind != K_MP4) {
        set_err(err, errlen, e->kind == K_WEBM ? "VP9 encoder (libvpx-vp9) unusable" : "APNG encoder unusable",
                path, r);
        goto fail;
    }
    if (r < 0) {
        char why[AV_ERROR_MAX_STRING_SIZE] = "", msg[160];
        av_strerror(r, why, sizeof why);
        r = open_codec(e, "mpeg4", s);
        if (r < 0) {
            set_err(err, errlen, "no usable video encoder (libx264, mpeg4)", path, r);
            goto fail;
        }
        snprintf(msg, sizeof msg, "warning: %s unusable (%s), fell back to MPEG-4 Part 2", want,
                 why);
        add_note(e, msg);
    }
    e->st = avformat_new_stream(e->oc, NULL);
    if (!e->st) goto fail_nomem;
    e->st->time_base = e->cc->time_base;
    e->st->avg_frame_rate = e->cc->framerate;
    e->st->r_frame_rate = e->cc->framerate;
    r = avcodec_parameters_from_context(e->st->codecpar, e->cc);
    if (r < 0) {
        set_err(err, errlen, "cannot set the stream parameters", path, r);
        goto fail;
    }

    e->frame = av_frame_alloc();
    e->pkt = av_packet_alloc();
    if (!e->frame || !e->pkt) goto fail_nomem;
    e->frame->format = e->cc->pix_fmt;
    e->frame->width = e->pw;
    e->frame->height = e->ph;
    e->frame->color_range = e->cc->color_range;
    e->frame->colorspace = e->cc->colorspace;
    e->frame->color_primaries = e->cc->color_primaries;
    e->frame->color_trc = e->cc->color_trc;
    r = av_frame_get_buffer(e->frame, 0);
    if (r < 0) goto fail_nomem;
    if (e->kind == K_APNG) {
        e->sws = sws_getContext(e->width, e->height, AV_PIX_FMT_RGBA, e->pw, e->ph, AV_PIX_FMT_RGB24,
                                SWS_LANCZOS | SWS_ACCURATE_RND | SWS_BITEXACT, NULL, NULL, NULL);
        if (!e->sws) goto fail_nomem;
    } else {
        e->sws = sws_getContext(e->pw, e->ph, AV_PIX_FMT_RGBA, e->pw, e->ph, AV_PIX_FMT_YUV420P,
                                SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT, NULL, NULL, NULL);
        if (!e->sws) goto fail_nomem;
        // BT.709 matrix into limited range, matching the stream's colour tags.
        const int* k709 = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(e->sws, k709, 1, k709, 0, 0, 1 << 16, 1 << 16);
    }
    if (e->kind != K_APNG && (e->pw != e->width || e->ph != e->height)) {
        e->pad = malloc((size_t)e->pw * (size_t)e->ph * 4);
        if (!e->pad) goto fail_nomem;
    }

    if ((r = pdr_afile_open(&e->af, path)) < 0) {
        set_err(err, errlen, "cannot create", path, AVERROR(-r));
        goto fail;
    }
    e->created = 1;
    if ((r = pdv_avio_open(&e->pb, e->af.fp)) < 0) {
        set_err(err, errlen, "cannot create", path, r);
        goto fail;
    }
    e->oc->pb = e->pb;
    e->oc->flags |= AVFMT_FLAG_CUSTOM_IO;
    // MP4's faststart reads the file back by this name: the temporary
    // afile chose (beside a symlink's target, not beside the link).
    av_freep(&e->oc->url);
    if (!(e->oc->url = av_strdup(e->af.tmp ? e->af.tmp : path))) goto fail_nomem;
    if (s->comment && *s->comment) av_dict_set(&e->oc->metadata, "comment", s->comment, 0);
    AVDictionary* mopt = NULL;
    // A device or FIFO written in place cannot be read back: no faststart there.
    if (e->kind == K_MP4 && e->af.tmp) av_dict_set(&mopt, "movflags", "+faststart", 0);
    if (e->kind == K_APNG) av_dict_set(&mopt, "plays", "0", 0);  // loop forever
    av_dict_set(&mopt, "fflags", "+bitexact", 0);
    r = avformat_write_header(e->oc, &mopt);
    av_dict_free(&mopt);
    if (r < 0) {
        set_err(err, errlen, "cannot write the container header", path, r);
        goto fail;
    }
    *out = e;
    return 0;
fail_nomem:
    r = AVERROR(ENOMEM);
    if (err) snprintf(err, errlen, "%s: out of memory", path);
fail:
    pdv_encoder_abort(e);
    return r;
}

/* RGBA -> yuv420p, BT.709 limited range (the stream's tags), rounded fixed
 * point; chroma from the mean of each 2x2 block.  Frames are mostly flat
 * colour, so a block of four equal pixels repeating the last such block
 * reuses its values: swscale (accurate rounding, bit-exact) took 12 % of
 * the default run, this a fraction of it.  w, h even. */
#define K16(x) ((int32_t)((x) * 65536.0 + 0.5))
static const int32_t YR = K16(0.2126 * 219 / 255), YG = K16(0.7152 * 219 / 255), YB = K16(0.0722 * 219 / 255);
static const int32_t UR = K16(0.2126 / 1.8556 * 224 / 255), UG = K16(0.7152 / 1.8556 * 224 / 255),
                     UB = K16(0.5 * 224 / 255);
static const int32_t VR = K16(0.5 * 224 / 255), VG = K16(0.7152 / 1.5748 * 224 / 255),
                     VB = K16(0.0722 / 1.5748 * 224 / 255);
#undef K16

static inline uint8_t luma(const uint8_t* p)
{
    return (uint8_t)((YR * p[0] + YG * p[1] + YB * p[2] + (16 << 16) + (1 << 15)) >> 16);
}

static void rgba_to_yuv420(const uint8_t* src, int stride, int w, int h, uint8_t* const dst[3],
                           const int ls[3])
{
    uint32_t last = 0;  // RGBA of the last flat block
    int have = 0;
    uint8_t ly = 0, lu = 0, lv = 0;
    for (int y = 0; y < h; y += 2) {
        const uint8_t* r0 = src + (size_t)y * (size_t)stride;
        const uint8_t* r1 = r0 + stride;
        uint8_t* y0 = dst[0] + (size_t)y * (size_t)ls[0];
        uint8_t* y1 = y0 + ls[0];
        uint8_t* u = dst[1] + (size_t)(y / 2) * (size_t)ls[1];
        uint8_t* v = dst[2] + (size_t)(y / 2) * (size_t)ls[2];
        for (int x = 0; x < w; x += 2) {
            const uint8_t *a = r0 + 4 * x, *b = a + 4, *c = r1 + 4 * x, *d = c + 4;
            uint32_t pa, pb, pc, pd;
            memcpy(&pa, a, 4);
            memcpy(&pb, b, 4);
            memcpy(&pc, c, 4);
            memcpy(&pd, d, 4);
            if (pa == pb && pa == pc && pa == pd) {
                if (!have || pa != last) {
                    last = pa;
                    have = 1;
                    ly = luma(a);
                    lu = (uint8_t)((-UR * a[0] - UG * a[1] + UB * a[2] + (128 << 16) + (1 << 15)) >> 16);
                    lv = (uint8_t)((VR * a[0] - VG * a[1] - VB * a[2] + (128 << 16) + (1 << 15)) >> 16);
                }
                y0[x] = y0[x + 1] = y1[x] = y1[x + 1] = ly;
                u[x / 2] = lu;
                v[x / 2] = lv;
                continue;
            }
            y0[x] = luma(a);
            y0[x + 1] = luma(b);
            y1[x] = luma(c);
            y1[x + 1] = luma(d);
            int R = a[0] + b[0] + c[0] + d[0], G = a[1] + b[1] + c[1] + d[1], B = a[2] + b[2] + c[2] + d[2];
            // Sums of four: the >> 18 divides by 4 as well.
            u[x / 2] = (uint8_t)((-UR * R - UG * G + UB * B + (128 << 18) + (1 << 17)) >> 18);
            v[x / 2] = (uint8_t)((VR * R - VG * G - VB * B + (128 << 18) + (1 << 17)) >> 18);
        }
    }
}

/* Moves every finished packet into the file. */
static int drain(pdv_encoder* e, char* err, size_t errlen)
{
    for (;;) {
        int r = avcodec_receive_packet(e->cc, e->pkt);
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return 0;
        if (r < 0) {
            set_err(err, errlen, "encoding failed", e->path, r);
            return r;
        }
        // Constant frame rate: each frame lasts one tick of the codec clock.
        e->pkt->duration = 1;
        av_packet_rescale_ts(e->pkt, e->cc->time_base, e->st->time_base);
        e->pkt->stream_index = e->st->index;
        r = av_interleaved_write_frame(e->oc, e->pkt);
        if (r < 0) {
            set_err(err, errlen, "write failed", e->path, r);
            return r;
        }
    }
}

int pdv_encoder_write(pdv_encoder* e, const uint8_t* rgba, int stride, char* err,
                      size_t errlen)
{
    if (e->gif) {
        int r = pdv_gif_write(e->gif, rgba, stride, err, errlen);
        if (r == 0) e->nframe++;
        return r;
    }
    const uint8_t* src = rgba;
    int src_stride = stride;
    if (e->pad) {
        // Repeat the last column and row: invisible once cropped, and cheaper
        // to code than a constant border.
        size_t row = (size_t)e->pw * 4;
        for (int y = 0; y < e->ph; y++) {
            int sy = y < e->height ? y : e->height - 1;
            uint8_t* d = e->pad + (size_t)y * row;
            memcpy(d, rgba + (size_t)sy * (size_t)stride, (size_t)e->width * 4);
            for (int x = e->width; x < e->pw; x++) memcpy(d + 4 * x, d + 4 * (e->width - 1), 4);
        }
        src = e->pad;
        src_stride = (int)row;
    }
    int r = av_frame_make_writable(e->frame);
    if (r < 0) {
        set_err(err, errlen, "out of frame buffers", e->path, r);
        return r;
    }
    if (e->kind == K_APNG)
        sws_scale(e->sws, &src, &src_stride, 0, e->height, e->frame->data, e->frame->linesize);
    else
        rgba_to_yuv420(src, src_stride, e->pw, e->ph, e->frame->data, e->frame->linesize);
    e->frame->pts = e->nframe;
    r = avcodec_send_frame(e->cc, e->frame);
    if (r < 0) {
        set_err(err, errlen, "encoding failed", e->path, r);
        return r;
    }
    e->nframe++;
    return drain(e, err, errlen);
}

/* Flushes af and renames it into place (or leaves the device written). */
static int commit(pdv_encoder* e, int r, char* err, size_t errlen)
{
    int c = pdv_avio_close(&e->pb);
    if (e->oc) e->oc->pb = NULL;
    if (r >= 0 && c < 0) {
        set_err(err, errlen, "write failed", e->path, c);
        r = c;
    }
    if (r < 0) {
        pdv_encoder_abort(e);
        return r;
    }
    e->created = 0;
    int a = pdr_afile_commit(&e->af);
    if (a < 0) {
        r = AVERROR(-a);
        set_err(err, errlen, "write failed", e->path, r);
    }
    release(e);
    return r;
}

int pdv_encoder_close(pdv_encoder* e, char* err, size_t errlen)
{
    if (e->gif) {
        int r = pdv_avio_open(&e->pb, e->af.fp);
        if (r < 0) set_err(err, errlen, "cannot create", e->path, r);
        if (r >= 0) r = pdv_gif_finish(e->gif, e->pb, err, errlen);
        return commit(e, r, err, errlen);
    }
    int r = avcodec_send_frame(e->cc, NULL);
    if (r < 0) set_err(err, errlen, "flushing the encoder failed", e->path, r);
    if (r >= 0) r = drain(e, err, errlen);
    if (r >= 0) {
        r = av_write_trailer(e->oc);
        if (r < 0) set_err(err, errlen, "cannot finish the file", e->path, r);
    }
    return commit(e, r, err, errlen);
}

const char* pdv_encoder_note(const pdv_encoder* e) { return e->note; }
const char* pdv_encoder_codec(const pdv_encoder* e) { return e->codec; }
long pdv_encoder_frames(const pdv_encoder* e) { return e->nframe; }
