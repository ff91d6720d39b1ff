#include "video/video_read.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>

struct pdv_reader {
    AVFormatContext*   fmt;       // demuxer
    AVCodecContext*    dec;       // decoder of the chosen stream
    AVPacket*          pkt;       // packet being fed
    AVFrame*           frame;     // current decoded frame
    struct SwsContext* sws;       // conversion to RGBA, rebuilt when the frame format changes
    int                stream;    // index of the video stream in fmt
    int                index;     // current frame, -1 before the first
    int                eof_in;    // the demuxer is drained and the decoder flushed
    int                eof_out;   // the decoder gave its last frame
    uint8_t*           rgba;      // converted current frame (rgba_size bytes)
    size_t             rgba_size; // bytes allocated
    int                rgba_w;    // size and validity of the conversion in rgba
    int                rgba_h;
    int                rgba_stride;
    int                rgba_ok;
    pdv_read_info      info;      // stream description
    int                status;    // sticky: 0 or the first negative code
    char               msg[512];  // why status is set
    char*              path;      // for messages (owned)
};

void pdv_log_quiet(int quiet)
{
    av_log_set_level(quiet ? AV_LOG_QUIET : AV_LOG_WARNING);
}

void pdv_reader_default_settings(pdv_reader_settings* s)
{
    s->threads = 0;
    s->max_pixels = 0;
}

static int reader_fail(pdv_reader* r, int code, const char* fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int reader_fail(pdv_reader* r, int code, const char* fmt, ...)
{
    if (r->status) return r->status;
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    r->status = code < 0 ? code : -EIO;
    snprintf(r->msg, sizeof r->msg, "%s: %s", r->path ? r->path : "video", what);
    return r->status;
}

static const char* av_err(int code, char* buf, size_t size)
{
    av_strerror(code, buf, size);
    return buf;
}

void pdv_reader_close(pdv_reader* r)
{
    if (!r) return;
    sws_freeContext(r->sws);
    av_frame_free(&r->frame);
    av_packet_free(&r->pkt);
    avcodec_free_context(&r->dec);
    avformat_close_input(&r->fmt);
    free(r->rgba);
    free(r->path);
    free(r);
}

static void fill_info(pdv_reader* r)
{
    AVStream* st = r->fmt->streams[r->stream];
    pdv_read_info* in = &r->info;
    in->width = r->dec->width;
    in->height = r->dec->height;
    in->nframe = st->nb_frames > 0 && st->nb_frames <= INT32_MAX ? (int)st->nb_frames : -1;
    AVRational q = st->avg_frame_rate;
    if (q.num <= 0 || q.den <= 0) q = st->r_frame_rate;
    if (q.num <= 0 || q.den <= 0) q = (AVRational){ 0, 1 };
    av_reduce(&in->fps_num, &in->fps_den, q.num, q.den, INT32_MAX);
    in->fps = in->fps_den ? (double)in->fps_num / in->fps_den : 0;
    if (st->duration != AV_NOPTS_VALUE && st->duration > 0)
        in->duration = (double)st->duration * av_q2d(st->time_base);
    else if (r->fmt->duration != AV_NOPTS_VALUE && r->fmt->duration > 0)
        in->duration = (double)r->fmt->duration / AV_TIME_BASE;
    else
        in->duration = -1;
    snprintf(in->codec, sizeof in->codec, "%s", r->dec->codec->name);
    const char* pf = av_get_pix_fmt_name(r->dec->pix_fmt);
    snprintf(in->pix_fmt, sizeof in->pix_fmt, "%s", pf ? pf : "unknown");
}

int pdv_reader_open(pdv_reader** out, const char* path, const pdv_reader_settings* s,
                    char* err, size_t errlen)
{
    pdv_reader_settings def;
    if (!s) {
        pdv_reader_default_settings(&def);
        s = &def;
    }
    *out = NULL;
    char eb[128];
    int r;
    pdv_reader* rd = calloc(1, sizeof *rd);
    if (!rd) {
        if (err) snprintf(err, errlen, "%s: out of memory", path);
        return -ENOMEM;
    }
    rd->index = -1;
    rd->path = strdup(path);
    if (!rd->path) { r = reader_fail(rd, -ENOMEM, "out of memory"); goto fail; }
    long max_px = s->max_pixels > 0 ? s->max_pixels : 1L << 26;
    // A demuxer sizes tables from fields of the file (a 1.7 KB MP4 found by
    // fuzz_video asked for 1.1 GB): no single libav allocation may exceed
    // a few frames' worth.  Process-wide in libavutil; the same value for
    // the same settings, so readers do not fight over it.
    av_max_alloc((size_t)max_px * 8 + (64u << 20));
    r = avformat_open_input(&rd->fmt, path, NULL, NULL);
    if (r < 0) { reader_fail(rd, r, "cannot open as video: %s", av_err(r, eb, sizeof eb)); goto fail; }
    // Stream probing decodes frames: sizes the header states are checked
    // first, and the probing decoders get the same pixel limit.
    unsigned ns = rd->fmt->nb_streams;
    for (unsigned i = 0; i < ns; i++) {
        const AVCodecParameters* cp = rd->fmt->streams[i]->codecpar;
        if (cp->codec_type == AVMEDIA_TYPE_VIDEO && (double)cp->width * (double)cp->height > (double)max_px) {
            r = reader_fail(rd, -EFBIG, "frame size %dx%d is more than the limit of %ld pixels",
                            cp->width, cp->height, max_px);
            goto fail;
        }
    }
    AVDictionary** opts = ns ? calloc(ns, sizeof *opts) : NULL;
    for (unsigned i = 0; opts && i < ns; i++) av_dict_set_int(&opts[i], "max_pixels", max_px, 0);
    r = avformat_find_stream_info(rd->fmt, opts);
    for (unsigned i = 0; opts && i < ns; i++) av_dict_free(&opts[i]);
    free(opts);
    if (r < 0) { reader_fail(rd, r, "cannot read stream info: %s", av_err(r, eb, sizeof eb)); goto fail; }
    const AVCodec* codec = NULL;
    r = av_find_best_stream(rd->fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (r < 0) { reader_fail(rd, r, "no decodable video stream"); goto fail; }
    rd->stream = r;
    rd->dec = avcodec_alloc_context3(codec);
    if (!rd->dec) { r = reader_fail(rd, -ENOMEM, "out of memory"); goto fail; }
    r = avcodec_parameters_to_context(rd->dec, rd->fmt->streams[rd->stream]->codecpar);
    if (r < 0) { reader_fail(rd, r, "bad codec parameters: %s", av_err(r, eb, sizeof eb)); goto fail; }
    const AVCodecParameters* cp = rd->fmt->streams[rd->stream]->codecpar;
    if ((double)cp->width * (double)cp->height > (double)max_px) {
        r = reader_fail(rd, -EFBIG, "frame size %dx%d is more than the limit of %ld pixels",
                        cp->width, cp->height, max_px);
        goto fail;
    }
    // libavcodec checks every frame it allocates against this.
    rd->dec->max_pixels = max_px;
    rd->dec->thread_count = s->threads > 0 ? s->threads : 0;
    rd->dec->thread_type = FF_THREAD_FRAME | FF_THREAD_SLICE;
    r = avcodec_open2(rd->dec, codec, NULL);
    if (r < 0) { reader_fail(rd, r, "cannot open decoder %s: %s", codec->name, av_err(r, eb, sizeof eb)); goto fail; }
    if (rd->dec->width <= 0 || rd->dec->height <= 0) {
        r = reader_fail(rd, AVERROR_INVALIDDATA, "video stream has no frame size");
        goto fail;
    }
    rd->pkt = av_packet_alloc();
    rd->frame = av_frame_alloc();
    if (!rd->pkt || !rd->frame) { r = reader_fail(rd, -ENOMEM, "out of memory"); goto fail; }
    fill_info(rd);
    *out = rd;
    return 0;
fail:
    if (err) snprintf(err, errlen, "%s", rd->msg);
    r = rd->status;
    pdv_reader_close(rd);
    return r;
}

const pdv_read_info* pdv_reader_info(const pdv_reader* r)
{
    return &r->info;
}

int pdv_reader_index(const pdv_reader* r)
{
    return r->index;
}

int pdv_reader_status(const pdv_reader* r)
{
    return r->status;
}

const char* pdv_reader_error(const pdv_reader* r)
{
    return r->msg;
}

int pdv_reader_next(pdv_reader* r)
{
    char eb[128];
    if (r->status) return r->status;
    if (r->eof_out) return 0;
    for (;;) {
        int ret = avcodec_receive_frame(r->dec, r->frame);
        if (ret == 0) {
            r->index++;
            r->rgba_ok = 0;
            return 1;
        }
        if (ret == AVERROR_EOF) {
            r->eof_out = 1;
            return 0;
        }
        if (ret != AVERROR(EAGAIN))
            return reader_fail(r, ret, "decoding frame %d: %s", r->index + 1, av_err(ret, eb, sizeof eb));
        if (r->eof_in)  // a flushed decoder that still wants input: treat as the end
            return reader_fail(r, AVERROR_BUG, "decoder stalled after the last packet");
        ret = av_read_frame(r->fmt, r->pkt);
        if (ret == AVERROR_EOF) {
            r->eof_in = 1;
            ret = avcodec_send_packet(r->dec, NULL);
            if (ret < 0 && ret != AVERROR_EOF)
                return reader_fail(r, ret, "flushing decoder: %s", av_err(ret, eb, sizeof eb));
            continue;
        }
        if (ret < 0)
            return reader_fail(r, ret, "reading packet after frame %d: %s", r->index,
                               av_err(ret, eb, sizeof eb));
        if (r->pkt->stream_index != r->stream) {
            av_packet_unref(r->pkt);
            continue;
        }
        ret = avcodec_send_packet(r->dec, r->pkt);
        av_packet_unref(r->pkt);
        if (ret < 0)
            return reader_fail(r, ret, "decoding after frame %d: %s", r->index,
                               av_err(ret, eb, sizeof eb));
    }
}

static int is_full_range(const AVFrame* f)
{
    switch (f->format) {
    case AV_PIX_FMT_YUVJ420P: case AV_PIX_FMT_YUVJ422P:
    case AV_PIX_FMT_YUVJ444P: case AV_PIX_FMT_YUVJ440P: case AV_PIX_FMT_YUVJ411P:
        return 1;
    default:
        return f->color_range == AVCOL_RANGE_JPEG;
    }
}

int pdv_reader_rgba(pdv_reader* r, const uint8_t** rgba, int* stride, int* width, int* height)
{
    if (r->status) return r->status;
    if (r->index < 0 || r->eof_out) return reader_fail(r, -EINVAL, "no current frame");
    const AVFrame* f = r->frame;
    int w = f->width, h = f->height;
    if (!r->rgba_ok) {
        // swscale's SIMD paths write whole blocks of pixels past the row end
        // (and so past the last row): pad each row and add one spare row.
        int rs = FFALIGN(w + 16, 16) * 4;
        size_t need = (size_t)rs * ((size_t)h + 1);
        if (need > r->rgba_size) {
            uint8_t* p = realloc(r->rgba, need);
            if (!p) return reader_fail(r, -ENOMEM, "out of memory");
            r->rgba = p;
            r->rgba_size = need;
        }
        // Plain flags keep swscale's SIMD yuv->rgb path: 0.11 ms for a 700x700
        // yuv420p frame here, against 1.7 ms with SWS_ACCURATE_RND |
        // SWS_FULL_CHR_H_INT (interpolated chroma).  Both sides of a
        // comparison go through the same conversion, so the metrics stay fair.
        r->sws = sws_getCachedContext(r->sws, w, h, f->format, w, h, AV_PIX_FMT_RGBA,
                                      SWS_BILINEAR, NULL, NULL, NULL);
        if (!r->sws)
            return reader_fail(r, AVERROR(EINVAL), "cannot convert %s to RGBA",
                               av_get_pix_fmt_name(f->format));
        int cs = f->colorspace == AVCOL_SPC_UNSPECIFIED ? SWS_CS_DEFAULT : (int)f->colorspace;
        // Fails harmlessly for RGB sources, which have no matrix.
        sws_setColorspaceDetails(r->sws, sws_getCoefficients(cs), is_full_range(f),
                                 sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
        uint8_t* dst[4] = { r->rgba, NULL, NULL, NULL };
        int dst_stride[4] = { rs, 0, 0, 0 };
        int n = sws_scale(r->sws, (const uint8_t* const*)f->data, f->linesize, 0, h, dst, dst_stride);
        if (n != h) return reader_fail(r, AVERROR(EINVAL), "RGBA conversion of frame %d failed", r->index);
        r->rgba_w = w;
        r->rgba_h = h;
        r->rgba_stride = rs;
        r->rgba_ok = 1;
    }
    *rgba = r->rgba;
    *stride = r->rgba_stride;
    if (width) *width = r->rgba_w;
    if (height) *height = r->rgba_h;
    return 0;
}

int pdv_reader_planes(const pdv_reader* r, pdv_planes* p)
{
    memset(p, 0, sizeof *p);
    if (r->status) return r->status;
    if (r->index < 0 || r->eof_out) return -EINVAL;
    const AVFrame* f = r->frame;
    p->format = f->format;
    p->width = f->width;
    p->height = f->height;
    p->colorspace = f->colorspace;
    p->color_range = f->color_range;
    const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(f->format);
    // Palettes and bitstream formats hide data outside the planes.
    if (!d || (d->flags & (AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_HWACCEL | AV_PIX_FMT_FLAG_BITSTREAM)))
        return 0;
    int rowbytes[4];
    if (av_image_fill_linesizes(rowbytes, f->format, f->width) < 0) return 0;
    int n = av_pix_fmt_count_planes(f->format);
    if (n <= 0 || n > 4) return 0;
    for (int i = 0; i < n; i++) {
        p->data[i] = f->data[i];
        p->linesize[i] = f->linesize[i];
        p->rowbytes[i] = rowbytes[i];
        p->rows[i] = (i == 1 || i == 2) ? AV_CEIL_RSHIFT(f->height, d->log2_chroma_h) : f->height;
        if (!p->data[i] || p->rowbytes[i] <= 0) return 0;
    }
    p->nplane = n;
    return 0;
}

int pdv_planes_equal(const pdv_planes* a, const pdv_planes* b)
{
    if (a->nplane == 0 || a->nplane != b->nplane || a->format != b->format
        || a->width != b->width || a->height != b->height
        || a->colorspace != b->colorspace || a->color_range != b->color_range)
        return 0;
    for (int i = 0; i < a->nplane; i++) {
        if (a->rowbytes[i] != b->rowbytes[i] || a->rows[i] != b->rows[i]) return 0;
        for (int y = 0; y < a->rows[i]; y++)
            if (memcmp(a->data[i] + (ptrdiff_t)y * a->linesize[i],
                       b->data[i] + (ptrdiff_t)y * b->linesize[i], (size_t)a->rowbytes[i]))
                return 0;
    }
    return 1;
}
