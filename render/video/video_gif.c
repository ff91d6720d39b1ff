#include "video/video_gif.h"

#include <dlfcn.h>
#include <errno.h>
#include <libavcodec/avcodec.h>
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* libavfilter is opened when a GIF is made: linked into the program it
 * brings some 80 more shared libraries (rubberband, zimg, vidstab, ...)
 * and ~0.1 s CPU to every start, GIF or not. */
typedef struct avf_fns {
    void* so;
    const AVFilter* (*get_by_name)(const char*);
    int (*create_filter)(AVFilterContext**, const AVFilter*, const char*, const char*, void*, AVFilterGraph*);
    int (*link)(AVFilterContext*, unsigned, AVFilterContext*, unsigned);
    int (*config)(AVFilterGraph*, void*);
    AVFilterGraph* (*graph_alloc)(void);
    void (*graph_free)(AVFilterGraph**);
    int (*src_add)(AVFilterContext*, AVFrame*, int);
    int (*sink_get)(AVFilterContext*, AVFrame*);
} avf_fns;

static int avf_open(avf_fns* f)
{
    memset(f, 0, sizeof *f);
    char name[64];
    snprintf(name, sizeof name, "libavfilter.so.%d", LIBAVFILTER_VERSION_MAJOR);
    f->so = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (!f->so) return AVERROR_FILTER_NOT_FOUND;
#define SYM(field, sym) *(void**)&f->field = dlsym(f->so, sym)
    SYM(get_by_name, "avfilter_get_by_name");
    SYM(create_filter, "avfilter_graph_create_filter");
    SYM(link, "avfilter_link");
    SYM(config, "avfilter_graph_config");
    SYM(graph_alloc, "avfilter_graph_alloc");
    SYM(graph_free, "avfilter_graph_free");
    SYM(src_add, "av_buffersrc_add_frame_flags");
    SYM(sink_get, "av_buffersink_get_frame");
#undef SYM
    if (!f->get_by_name || !f->create_filter || !f->link || !f->config || !f->graph_alloc || !f->graph_free
        || !f->src_add || !f->sink_get) {
        dlclose(f->so);
        f->so = NULL;
        return AVERROR_FILTER_NOT_FOUND;
    }
    return 0;
}

struct pdv_gif {
    avf_fns            avf;      // libavfilter, opened for this encoder
    struct SwsContext* sws;      // RGBA w x h -> RGB24 ow x oh
    AVFrame*           frame;    // RGB24 ow x oh, reused
    FILE*              spool;    // scaled frames (nframe * ow*oh*3 bytes)
    AVFilterGraph*     pg;       // buffer -> palettegen -> buffersink
    AVFilterContext*   pg_src;
    AVFilterContext*   pg_sink;
    int                h;        // input height, px
    int                ow, oh, fps;
    long               nframe;
    char*              path;     // for messages
    char*              tmp;      // file written by pdv_gif_finish
};

static void say(char* err, size_t errlen, const char* path, const char* what, int r)
{
    char msg[AV_ERROR_MAX_STRING_SIZE] = "";
    av_strerror(r, msg, sizeof msg);
    if (err) snprintf(err, errlen, "%s: %s: %s", path, what, msg);
}

static int add_filter(const avf_fns* a, AVFilterGraph* g, AVFilterContext** out, const char* name,
                      const char* inst, const char* args)
{
    const AVFilter* f = a->get_by_name(name);
    if (!f) return AVERROR_FILTER_NOT_FOUND;
    return a->create_filter(out, f, inst, args, NULL, g);
}

static AVFilterGraph* new_graph(const avf_fns* a)
{
    AVFilterGraph* g = a->graph_alloc();
    // One thread: the same frames give the same palette and indices.
    if (g) g->nb_threads = 1;
    return g;
}

void pdv_gif_free(pdv_gif* g)
{
    if (!g) return;
    sws_freeContext(g->sws);
    av_frame_free(&g->frame);
    if (g->spool) fclose(g->spool);
    if (g->avf.so) {
        g->avf.graph_free(&g->pg);
        dlclose(g->avf.so);
    }
    free(g->path);
    free(g->tmp);
    free(g);
}

int pdv_gif_open(pdv_gif** out, const char* path, const char* tmp, int w, int h, int ow, int oh,
                 int fps, const char* comment, char* err, size_t errlen)
{
    (void)comment;  // FFmpeg's GIF muxer writes no comment extension
    *out = NULL;
    pdv_gif* g = calloc(1, sizeof *g);
    if (!g) return AVERROR(ENOMEM);
    int r = AVERROR(ENOMEM);
    g->h = h;
    g->ow = ow;
    g->oh = oh;
    g->fps = fps;
    g->path = strdup(path);
    g->tmp = strdup(tmp);
    if ((r = avf_open(&g->avf)) < 0) {
        say(err, errlen, path, "cannot load libavfilter (GIF palette)", r);
        goto fail_said;
    }
    r = AVERROR(ENOMEM);
    g->frame = av_frame_alloc();
    g->sws = sws_getContext(w, h, AV_PIX_FMT_RGBA, ow, oh, AV_PIX_FMT_RGB24,
                            SWS_LANCZOS | SWS_ACCURATE_RND | SWS_BITEXACT, NULL, NULL, NULL);
    if (!g->path || !g->tmp || !g->frame || !g->sws) goto fail;
    g->frame->format = AV_PIX_FMT_RGB24;
    g->frame->width = ow;
    g->frame->height = oh;
    if ((r = av_frame_get_buffer(g->frame, 0)) < 0) goto fail;
    g->spool = tmpfile();
    if (!g->spool) {
        r = AVERROR(errno ? errno : EIO);
        say(err, errlen, path, "cannot create the frame spool file", r);
        goto fail_said;
    }
    r = AVERROR(ENOMEM);
    if (!(g->pg = new_graph(&g->avf))) goto fail;
    char args[160];
    snprintf(args, sizeof args, "video_size=%dx%d:pix_fmt=%d:time_base=1/%d:pixel_aspect=1/1", ow, oh,
             AV_PIX_FMT_RGB24, fps);
    AVFilterContext* pgen = NULL;
    const avf_fns* a = &g->avf;
    if ((r = add_filter(a, g->pg, &g->pg_src, "buffer", "in", args)) < 0
        || (r = add_filter(a, g->pg, &pgen, "palettegen", "palettegen", "stats_mode=full")) < 0
        || (r = add_filter(a, g->pg, &g->pg_sink, "buffersink", "out", NULL)) < 0
        || (r = a->link(g->pg_src, 0, pgen, 0)) < 0
        || (r = a->link(pgen, 0, g->pg_sink, 0)) < 0
        || (r = a->config(g->pg, NULL)) < 0) {
        say(err, errlen, path, "cannot set up palettegen (libavfilter)", r);
        goto fail_said;
    }
    *out = g;
    return 0;
fail:
    say(err, errlen, path, "cannot set up the GIF encoder", r);
fail_said:
    pdv_gif_free(g);
    return r;
}

int pdv_gif_write(pdv_gif* g, const uint8_t* rgba, int stride, char* err, size_t errlen)
{
    int r = av_frame_make_writable(g->frame);
    if (r < 0) {
        say(err, errlen, g->path, "out of frame buffers", r);
        return r;
    }
    sws_scale(g->sws, &rgba, &stride, 0, g->h, g->frame->data, g->frame->linesize);
    for (int y = 0; y < g->oh; y++)
        if (fwrite(g->frame->data[0] + (size_t)y * (size_t)g->frame->linesize[0], 3, (size_t)g->ow, g->spool)
            != (size_t)g->ow) {
            r = AVERROR(errno ? errno : EIO);
            say(err, errlen, g->path, "cannot spool the frame", r);
            return r;
        }
    g->frame->pts = g->nframe++;
    // PUSH: palettegen only counts colours, so no frame waits in the graph.
    r = g->avf.src_add(g->pg_src, g->frame, AV_BUFFERSRC_FLAG_KEEP_REF | AV_BUFFERSRC_FLAG_PUSH);
    if (r < 0) say(err, errlen, g->path, "palettegen failed", r);
    return r;
}

typedef struct gif_out {
    AVFormatContext* oc;
    AVCodecContext*  cc;
    AVStream*        st;
    AVPacket*        pkt;
} gif_out;

static int drain_packets(gif_out* o)
{
    for (;;) {
        int r = avcodec_receive_packet(o->cc, o->pkt);
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return 0;
        if (r < 0) return r;
        o->pkt->duration = 1;
        av_packet_rescale_ts(o->pkt, o->cc->time_base, o->st->time_base);
        o->pkt->stream_index = o->st->index;
        if ((r = av_interleaved_write_frame(o->oc, o->pkt)) < 0) return r;
    }
}

/* Every frame paletteuse has ready goes to the encoder. */
static int drain_frames(const avf_fns* a, AVFilterContext* sink, AVFrame* f, gif_out* o)
{
    for (;;) {
        int r = a->sink_get(sink, f);
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return 0;
        if (r < 0) return r;
        f->pict_type = AV_PICTURE_TYPE_NONE;
        r = avcodec_send_frame(o->cc, f);
        av_frame_unref(f);
        if (r < 0 || (r = drain_packets(o)) < 0) return r;
    }
}

int pdv_gif_finish(pdv_gif* g, AVIOContext* pb, char* err, size_t errlen)
{
    AVFrame* pal = av_frame_alloc();
    AVFrame* f = av_frame_alloc();
    AVFilterGraph* ug = NULL;
    gif_out o = { 0 };
    const char* what = "out of memory";
    int r = AVERROR(ENOMEM);
    const avf_fns* a = &g->avf;
    if (!pal || !f) goto fail;
    what = "palettegen failed";
    if ((r = a->src_add(g->pg_src, NULL, 0)) < 0) goto fail;
    if ((r = a->sink_get(g->pg_sink, pal)) < 0) goto fail;

    // paletteuse: the spooled frames on input 0, the palette on input 1.
    what = "cannot set up paletteuse (libavfilter)";
    r = AVERROR(ENOMEM);
    if (!(ug = new_graph(a))) goto fail;
    AVFilterContext *in = NULL, *pin = NULL, *use = NULL, *sink = NULL;
    char args[160], pargs[160];
    snprintf(args, sizeof args, "video_size=%dx%d:pix_fmt=%d:time_base=1/%d:pixel_aspect=1/1", g->ow,
             g->oh, AV_PIX_FMT_RGB24, g->fps);
    snprintf(pargs, sizeof pargs, "video_size=%dx%d:pix_fmt=%d:time_base=1/%d:pixel_aspect=1/1",
             pal->width, pal->height, pal->format, g->fps);
    if ((r = add_filter(a, ug, &in, "buffer", "in", args)) < 0
        || (r = add_filter(a, ug, &pin, "buffer", "pal", pargs)) < 0
        || (r = add_filter(a, ug, &use, "paletteuse", "paletteuse", NULL)) < 0
        || (r = add_filter(a, ug, &sink, "buffersink", "out", NULL)) < 0
        || (r = a->link(in, 0, use, 0)) < 0 || (r = a->link(pin, 0, use, 1)) < 0
        || (r = a->link(use, 0, sink, 0)) < 0 || (r = a->config(ug, NULL)) < 0)
        goto fail;
    pal->pts = 0;
    if ((r = a->src_add(pin, pal, 0)) < 0) goto fail;
    // One palette for the whole animation: it stays in use after its input ends.
    if ((r = a->src_add(pin, NULL, 0)) < 0) goto fail;

    what = "cannot set up the GIF encoder";
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_GIF);
    r = AVERROR_ENCODER_NOT_FOUND;
    if (!codec) goto fail;
    if ((r = avformat_alloc_output_context2(&o.oc, NULL, "gif", g->tmp)) < 0) goto fail;
    o.oc->flags |= AVFMT_FLAG_BITEXACT;
    r = AVERROR(ENOMEM);
    if (!(o.cc = avcodec_alloc_context3(codec)) || !(o.pkt = av_packet_alloc())) goto fail;
    o.cc->width = g->ow;
    o.cc->height = g->oh;
    o.cc->pix_fmt = AV_PIX_FMT_PAL8;
    o.cc->time_base = (AVRational){ 1, g->fps };
    o.cc->framerate = (AVRational){ g->fps, 1 };
    o.cc->sample_aspect_ratio = (AVRational){ 1, 1 };
    o.cc->thread_count = 1;
    o.cc->flags |= AV_CODEC_FLAG_BITEXACT;
    if ((r = avcodec_open2(o.cc, codec, NULL)) < 0) goto fail;
    r = AVERROR(ENOMEM);
    if (!(o.st = avformat_new_stream(o.oc, NULL))) goto fail;
    o.st->time_base = o.cc->time_base;
    o.st->avg_frame_rate = o.st->r_frame_rate = o.cc->framerate;
    if ((r = avcodec_parameters_from_context(o.st->codecpar, o.cc)) < 0) goto fail;
    what = "cannot create";
    o.oc->pb = pb;  // the caller's (afile.h's rules), flushed and freed by the caller
    o.oc->flags |= AVFMT_FLAG_CUSTOM_IO;
    AVDictionary* mopt = NULL;
    av_dict_set(&mopt, "loop", "0", 0);  // forever, as a README animation should
    r = avformat_write_header(o.oc, &mopt);
    av_dict_free(&mopt);
    what = "cannot write the GIF header";
    if (r < 0) goto fail;

    what = "encoding failed";
    r = AVERROR(EIO);
    if (fflush(g->spool) != 0 || fseek(g->spool, 0, SEEK_SET) != 0) goto fail;
    for (long k = 0; k < g->nframe; k++) {
        if ((r = av_frame_make_writable(g->frame)) < 0) goto fail;
        for (int y = 0; y < g->oh; y++)
            if (fread(g->frame->data[0] + (size_t)y * (size_t)g->frame->linesize[0], 3, (size_t)g->ow,
                      g->spool) != (size_t)g->ow) {
                r = AVERROR(EIO);
                what = "cannot read the frame spool back";
                goto fail;
            }
        g->frame->pts = k;
        if ((r = a->src_add(in, g->frame, AV_BUFFERSRC_FLAG_KEEP_REF)) < 0) goto fail;
        if ((r = drain_frames(a, sink, f, &o)) < 0) goto fail;
    }
    if ((r = a->src_add(in, NULL, 0)) < 0 || (r = drain_frames(a, sink, f, &o)) < 0) goto fail;
    if ((r = avcodec_send_frame(o.cc, NULL)) < 0 || (r = drain_packets(&o)) < 0) goto fail;
    what = "cannot finish the file";
    if ((r = av_write_trailer(o.oc)) < 0) goto fail;
    what = "write failed";
    avio_flush(pb);
    r = pb->error < 0 ? pb->error : 0;
fail:
    if (r < 0) say(err, errlen, g->path, what, r);
    if (o.oc) o.oc->pb = NULL;
    avformat_free_context(o.oc);
    avcodec_free_context(&o.cc);
    av_packet_free(&o.pkt);
    if (ug) a->graph_free(&ug);
    av_frame_free(&pal);
    av_frame_free(&f);
    return r < 0 ? r : 0;
}
