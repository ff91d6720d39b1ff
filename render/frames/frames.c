#include "frames/frames.h"
#include "frames/gl.h"
#include "frames/overlay.h"
#include "io/pngio.h"

#include <errno.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The ring: frame k lives in slot k % nslot.  Counters only grow; a stage
 * handles frame `next` once produced > next, and the producer may overwrite
 * slot k % nslot once every consumer has passed frame k - nslot. */
typedef struct ring {
    pthread_mutex_t mu;
    pthread_cond_t  cv;
    uint8_t**       slot;        // RGBA frames (nslot), each height*stride
    int             nslot;
    int             stride;      // bytes per row
    int             nframe;
    int             produced;    // frames published
    int             png_done;    // frames written as PNG (nframe when PNG is off)
    int             video_done[PDR_MAX_VIDEO];  // frames encoded per file (nframe when unused)
    int             stop;        // a stage failed
    int             failed;      // enum pdr_stage of the first failure
    int             code;        // its code (-errno or AVERROR: ENOMEM stays ENOMEM, ENOSPC ENOSPC)
    char            err[512];    // its message
} ring;

typedef struct stage {
    ring*                      rg;
    const pdr_frames_settings* s;
    pdv_encoder*               enc;     // video stage: the encoder, NULL once closed
    int                        index;   // video stage: which file (video_done slot)
    double                     busy;    // s spent working
    pthread_t                  thread;
    int                        started;
} stage;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void fail_locked(ring* rg, int stage_id, int code, const char* msg)
{
    if (!rg->stop) {
        rg->stop = 1;
        rg->failed = stage_id;
        rg->code = code < 0 ? code : -EIO;
        snprintf(rg->err, sizeof rg->err, "%s", msg);
    }
    pthread_cond_broadcast(&rg->cv);
}

static void fail(ring* rg, int stage_id, int code, const char* msg)
{
    pthread_mutex_lock(&rg->mu);
    fail_locked(rg, stage_id, code, msg);
    pthread_mutex_unlock(&rg->mu);
}

static int min_done(const ring* rg)
{
    int m = rg->png_done;
    for (int i = 0; i < PDR_MAX_VIDEO; i++)
        if (rg->video_done[i] < m) m = rg->video_done[i];
    return m;
}

/* Waits for frame `next` to be published; -1 when the run stopped. */
static int wait_frame(ring* rg, int next)
{
    pthread_mutex_lock(&rg->mu);
    while (!rg->stop && rg->produced <= next) pthread_cond_wait(&rg->cv, &rg->mu);
    int r = rg->stop ? -1 : 0;
    pthread_mutex_unlock(&rg->mu);
    return r;
}

static void* png_main(void* arg)
{
    stage* sg = arg;
    ring* rg = sg->rg;
    char path[4096], msg[512];
    for (int k = 0; k < rg->nframe; k++) {
        if (wait_frame(rg, k) < 0) break;
        double t = now_s();
        int n = snprintf(path, sizeof path, sg->s->png_pattern, k);
        int r = n < 0 || (size_t)n >= sizeof path ? -ENAMETOOLONG : 0;
        if (r == 0)
            r = pdr_png_write(path, rg->slot[k % rg->nslot], sg->s->width, sg->s->height,
                              rg->stride, sg->s->png_fast, msg, sizeof msg);
        else
            snprintf(msg, sizeof msg, "frame %d: PNG path too long", k);
        sg->busy += now_s() - t;
        pthread_mutex_lock(&rg->mu);
        if (r < 0) {
            fail_locked(rg, PDR_STAGE_PNG, r, msg);
        } else {
            rg->png_done = k + 1;
            pthread_cond_broadcast(&rg->cv);
        }
        pthread_mutex_unlock(&rg->mu);
        if (r < 0) break;
    }
    return NULL;
}

static void* video_main(void* arg)
{
    stage* sg = arg;
    ring* rg = sg->rg;
    char msg[512];
    for (int k = 0; k < rg->nframe; k++) {
        if (wait_frame(rg, k) < 0) return NULL;
        double t = now_s();
        int r = pdv_encoder_write(sg->enc, rg->slot[k % rg->nslot], rg->stride, msg,
                                  sizeof msg);
        if (r == 0 && k == rg->nframe - 1) {
            // The encoder's look-ahead and the container trailer belong to
            // this stage too; closing frees the encoder either way.
            pdv_encoder* e = sg->enc;
            sg->enc = NULL;
            r = pdv_encoder_close(e, msg, sizeof msg);
        }
        sg->busy += now_s() - t;
        pthread_mutex_lock(&rg->mu);
        if (r < 0) {
            fail_locked(rg, PDR_STAGE_VIDEO, r, msg);
        } else {
            rg->video_done[sg->index] = k + 1;
            pthread_cond_broadcast(&rg->cv);
        }
        pthread_mutex_unlock(&rg->mu);
        if (r < 0) return NULL;
    }
    return NULL;
}

void pdr_frames_default_settings(pdr_frames_settings* s)
{
    memset(s, 0, sizeof(*s));
    s->width = 700;
    s->height = 700;
    s->nframe = 1;
    s->xmin = -1;
    s->xmax = 1;
    s->ymin = -1;
    s->ymax = 1;
    s->png_fast = 1;
    pdv_default_settings(&s->video);
    s->samples = 1;
    s->slots = 4;
    pdr_scene_default_style(&s->style);
}

/* One %d-style conversion (flags, width allowed) and otherwise only "%%". */
static int pattern_ok(const char* p)
{
    int conv = 0;
    for (; *p; p++) {
        if (*p != '%') continue;
        if (p[1] == '%') {
            p++;
            continue;
        }
        p++;
        while (*p == '0' || *p == '-' || *p == '+' || *p == ' ') p++;
        while (*p >= '0' && *p <= '9') p++;
        if (*p != 'd' && *p != 'i' && *p != 'u') return 0;
        conv++;
    }
    return conv == 1;
}

int pdr_frames_run(const pdr_frames_settings* s, pdr_frame_fn source, void* user,
                   pdr_frames_stats* st, char* err, size_t errlen)
{
    double t_start = now_s();
    memset(st, 0, sizeof(*st));
    if (s->width < 1 || s->height < 1 || s->nframe < 1 || !(s->xmax > s->xmin)
        || !(s->ymax > s->ymin)) {
        if (err) snprintf(err, errlen, "frames: bad settings (%dx%d px, %d frames)",
                          s->width, s->height, s->nframe);
        st->failed = PDR_STAGE_DRAW;
        return -EINVAL;
    }
    if (s->png_pattern && !pattern_ok(s->png_pattern)) {
        if (err) snprintf(err, errlen, "frames: PNG name pattern '%s' needs exactly one %%d",
                          s->png_pattern);
        st->failed = PDR_STAGE_PNG;
        return -EINVAL;
    }
    ring rg = { .nframe = s->nframe, .stride = s->width * 4 };
    rg.nslot = s->slots < 2 ? 2 : s->slots;
    rg.png_done = s->png_pattern ? 0 : s->nframe;
    const char* vpath[PDR_MAX_VIDEO] = { s->video_path };
    for (int i = 1; i < PDR_MAX_VIDEO; i++) vpath[i] = s->more_video[i - 1];
    for (int i = 0; i < PDR_MAX_VIDEO; i++) rg.video_done[i] = vpath[i] ? 0 : s->nframe;
    pthread_mutex_init(&rg.mu, NULL);
    pthread_cond_init(&rg.cv, NULL);
    stage png = { .rg = &rg, .s = s }, vids[PDR_MAX_VIDEO];
    for (int i = 0; i < PDR_MAX_VIDEO; i++) vids[i] = (stage){ .rg = &rg, .s = s, .index = i };
    pdr_gl* gl = NULL;
    pdr_scene* sc = NULL;
    pdr_overlay* ov = NULL;
    char msg[512] = "";
    int r = 0;

    pdr_gl_settings gs = { .width = s->width, .height = s->height, .samples = s->samples };
    r = pdr_gl_create(&gl, &gs, msg, sizeof msg);
    if (r == 0) r = pdr_scene_create(&sc, gl, &s->style, msg, sizeof msg);
    if (r < 0) goto fail_draw;
    rg.slot = calloc((size_t)rg.nslot, sizeof(*rg.slot));
    if (!rg.slot) goto fail_nomem;
    for (int i = 0; i < rg.nslot; i++) {
        rg.slot[i] = malloc((size_t)rg.stride * (size_t)s->height);
        if (!rg.slot[i]) goto fail_nomem;
    }
    snprintf(st->renderer, sizeof st->renderer, "%s", pdr_gl_renderer(gl));
    {
        const char *be, *rn, *vs;
        pdr_gl_info(gl, &be, &rn, &vs);
        snprintf(st->gl_backend, sizeof st->gl_backend, "%s", be);
        snprintf(st->gl_renderer, sizeof st->gl_renderer, "%s", rn);
        snprintf(st->gl_version, sizeof st->gl_version, "%s", vs);
    }
    pdr_overlay_settings os = {
        .width = s->width, .height = s->height,
        .xmin = s->xmin, .xmax = s->xmax, .ymin = s->ymin, .ymax = s->ymax,
        .xlabel = s->xlabel, .ylabel = s->ylabel, .font_px = 0, .font_file = s->font_file,
    };
    r = pdr_overlay_create(&ov, &os);
    if (r < 0) {
        snprintf(msg, sizeof msg, "overlay: cannot lay out the axes (%d)", r);
        goto fail_draw;
    }
    int bx, by, bw, bh;
    pdr_overlay_box(ov, &bx, &by, &bw, &bh);
    pdr_scene_set_view(sc, s->xmin, s->xmax, s->ymin, s->ymax, bx, by, bw, bh);

    for (int i = 0; i < PDR_MAX_VIDEO; i++) {
        if (!vpath[i]) continue;
        stage* vid = &vids[i];
        pdv_settings vs = s->video;
        vs.width = s->width;
        vs.height = s->height;
        r = pdv_encoder_open(&vid->enc, vpath[i], &vs, msg, sizeof msg);
        if (r < 0) {
            fail(&rg, PDR_STAGE_VIDEO, r, msg);
            goto done;
        }
        if (!st->codec[0]) {
            snprintf(st->codec, sizeof st->codec, "%s", pdv_encoder_codec(vid->enc));
            snprintf(st->note, sizeof st->note, "%s", pdv_encoder_note(vid->enc));
        }
        if (pthread_create(&vid->thread, NULL, video_main, vid) != 0) {
            fail(&rg, PDR_STAGE_VIDEO, -EAGAIN, "frames: cannot start the encoder thread");
            goto done;
        }
        vid->started = 1;
    }
    if (s->png_pattern) {
        if (pthread_create(&png.thread, NULL, png_main, &png) != 0) {
            fail(&rg, PDR_STAGE_PNG, -EAGAIN, "frames: cannot start the PNG thread");
            goto done;
        }
        png.started = 1;
    }

    for (int k = 0; k < s->nframe; k++) {
        pthread_mutex_lock(&rg.mu);
        while (!rg.stop && k - min_done(&rg) >= rg.nslot) pthread_cond_wait(&rg.cv, &rg.mu);
        int stop = rg.stop, done_now = min_done(&rg);
        pthread_mutex_unlock(&rg.mu);
        if (stop) break;
        if (s->progress) s->progress(s->progress_user, done_now, s->nframe);

        pdr_frame fr = { .title = NULL };
        r = source(user, k, &fr, msg, sizeof msg);
        if (r < 0) {
            fail(&rg, PDR_STAGE_SOURCE, -EINVAL, msg);
            break;
        }
        uint8_t* px = rg.slot[k % rg.nslot];
        double t = now_s();
        r = fr.nchain > 0 ? pdr_scene_draw_chains(sc, fr.chains, fr.nchain, msg, sizeof msg)
                          : pdr_scene_draw(sc, &fr.chain, msg, sizeof msg);
        if (r == 0) r = pdr_gl_read(gl, px, rg.stride, msg, sizeof msg);
        double t2 = now_s();
        st->draw += t2 - t;
        if (r == 0) {
            r = pdr_overlay_draw(ov, px, rg.stride, fr.title ? fr.title : "");
            if (r < 0) snprintf(msg, sizeof msg, "overlay: drawing frame %d failed (%d)", k, r);
        }
        st->overlay += now_s() - t2;
        if (r < 0) {
            fail(&rg, PDR_STAGE_DRAW, r, msg);
            break;
        }
        pthread_mutex_lock(&rg.mu);
        rg.produced = k + 1;
        pthread_cond_broadcast(&rg.cv);
        pthread_mutex_unlock(&rg.mu);
    }

done:
    if (png.started) pthread_join(png.thread, NULL);
    for (int i = 0; i < PDR_MAX_VIDEO; i++) {
        if (vids[i].started) pthread_join(vids[i].thread, NULL);
        pdv_encoder_abort(vids[i].enc);   // only still open when the run stopped early
    }
    st->frames = min_done(&rg) < rg.produced ? min_done(&rg) : rg.produced;
    st->png = png.busy;
    st->encode = 0;
    for (int i = 0; i < PDR_MAX_VIDEO; i++) st->encode += vids[i].busy;
    if (rg.stop) {
        st->failed = rg.failed;
        if (err) snprintf(err, errlen, "%s", rg.err);
        r = rg.failed == PDR_STAGE_SOURCE ? -EINVAL : rg.code;
    } else {
        r = 0;
        if (s->progress) s->progress(s->progress_user, s->nframe, s->nframe);
    }
    goto out;
fail_nomem:
    snprintf(msg, sizeof msg, "frames: out of memory for %d frames of %dx%d", rg.nslot,
             s->width, s->height);
    r = -ENOMEM;
fail_draw:
    st->failed = PDR_STAGE_DRAW;
    if (err) snprintf(err, errlen, "%s", msg);
    if (r >= 0) r = -ENOTSUP;  // a drawing failure, not an output error
out:
    if (ov) pdr_overlay_destroy(ov);
    pdr_scene_destroy(sc);
    pdr_gl_destroy(gl);
    if (rg.slot)
        for (int i = 0; i < rg.nslot; i++) free(rg.slot[i]);
    free(rg.slot);
    pthread_cond_destroy(&rg.cv);
    pthread_mutex_destroy(&rg.mu);
    st->wall = now_s() - t_start;
    return r;
}

void pdr_frames_env(pdr_env* e, const char* backend, const char* renderer, const char* version)
{
    if (!backend || !backend[0]) return;
    pdr_env_add(e, "GL backend", "%s", backend);
    pdr_env_add(e, "GL_RENDERER", "%s", renderer);
    pdr_env_add(e, "GL_VERSION", "%s", version);
    // "4.5 (Core Profile) Mesa 22.3.6": the driver release, the number that
    // decides llvmpipe's rasterization.
    const char* m = strstr(version, "Mesa ");
    if (m) {
        char v[64];
        snprintf(v, sizeof v, "%s", m + 5);
        v[strcspn(v, " ")] = 0;
        pdr_env_add(e, "Mesa", "%s", v);
    }
}
