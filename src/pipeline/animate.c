#include "pipeline/animate.h"
#include "pd_error.h"

#include <dirent.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "io/afile.h"
#include "frames/frames.h"
#include "pd_config.h"

/* The lightest disc keeps at least this share of the heaviest one's radius
 * (an area ratio of 1:8), so a 0.01 kg mass stays visible. */
#define MIN_DISC 0.35

int pd_frame_times(double t0, double tf, int fps, double** t, int* n)
{
    return pd_frame_times_speed(t0, tf, fps, 1.0, t, n);
}

int pd_frame_times_speed(double t0, double tf, int fps, double speed, double** t, int* n)
{
    *t = NULL;
    *n = 0;
    if (fps < 1 || !isfinite(t0) || !isfinite(tf) || tf < t0 || !(speed > 0) || !isfinite(speed))
        return PD_ERR_INPUT;
    // Grid times t0 + k*s/fps are computed, not accumulated (k*1.0 is k, so
    // speed 1 gives t0 + k/fps exactly); tf counts as on the grid when it is
    // within a tiny part of a frame period or a few ulps of the magnitudes
    // involved -- never more, so that no grid time lands after tf (the run
    // could never deliver it).
    double tol = fmax(1e-9 * speed / fps, 8 * DBL_EPSILON * fmax(fabs(t0), fabs(tf)));
    double span = (tf - t0) * fps / speed;
    if (span > PD_MAX_FRAMES) return PD_ERR_INPUT;
    long m = (long)floor(span);
    while (t0 + (double)(m + 1) * speed / (double)fps <= tf + tol) m++;
    while (m > 0 && t0 + (double)m * speed / (double)fps > tf + tol) m--;
    int on_grid = fabs(t0 + (double)m * speed / (double)fps - tf) <= tol;
    long count = m + 1 + !on_grid;
    if (count > PD_MAX_FRAMES) return PD_ERR_INPUT;
    double* v = malloc(sizeof(double) * (size_t)count);
    if (!v) return PD_ERR_NOMEM;
    for (long k = 0; k <= m; k++) v[k] = fmin(t0 + (double)k * speed / (double)fps, tf);
    v[count - 1] = tf;
    *t = v;
    *n = (int)count;
    return 0;
}

/* The frame source: chain points and the trail of the last mass from the
 * frame states given, computed frame by frame into fixed buffers. */
typedef struct anim_src {
    const pd_anim_input* in;
    double   trail;      // s of trail, 0 = off
    double*  pts;        // chain points P0..PN (2*(nlink+1))
    double*  trail_xy;   // trailed-mass positions (ntrails polylines of 2*trail_cap)
    int      ntrails;    // masses with a trail: 1 (the last) or nlink
    double*  trail_age;  // their ages, s (trail_cap)
    int      trail_cap;  // most frames inside one trail window
    int      first;      // oldest frame inside the current trail window
    double*  radius;     // disc radius factors (nlink)
    double   speed;      // for the title
    char     title[256];
    /* ensemble (nchain > 1) */
    int        nchain;
    pdr_chain* chains;   // (nchain)
    float*     colors;   // RGBA per chain (4 nchain)
    double*    cpts;     // chain points per chain (nchain x 2(nlink+1))
    double*    ctrail;   // last-mass trail per chain (nchain x 2 trail_cap)
} anim_src;

/* The colour of chain k of n: hues around the wheel, fully saturated but
 * darker than the white background in every channel (the trails' MIN
 * blending needs that). */
static void chain_color(int k, int n, float* rgba)
{
    double h = 6.0 * k / n, v = 0.85, s = 0.8;
    int i = (int)floor(h) % 6;
    double f = h - floor(h), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r = v, g = t, b = p;
    switch (i) {
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    case 5: r = v; g = p; b = q; break;
    default: break;
    }
    rgba[0] = (float)r;
    rgba[1] = (float)g;
    rgba[2] = (float)b;
    rgba[3] = 1.0f;
}

/* Position of mass `upto` (0-based) at frame k of chain c's link vectors q. */
static void mass_at_q(const pd_anim_input* in, const double* qc, int k, int upto, double* x, double* y)
{
    const double* q = qc + (size_t)k * 2 * (size_t)in->nlink;
    double sx = 0, sy = 0;
    for (int i = 0; i <= upto; i++) {
        sx += q[2 * i];
        sy += q[2 * i + 1];
    }
    *x = sx;
    *y = sy;
}

static void mass_at(const pd_anim_input* in, int k, int upto, double* x, double* y)
{
    mass_at_q(in, in->q, k, upto, x, y);
}

/* The window [t_k - trail, t_k], with a tolerance so that a trail of a whole
 * number of frame periods keeps its oldest frame. */
static int in_window(const pd_anim_input* in, int j, int k, double trail)
{
    double tol = 1e-9 * fmax(fabs(in->t[k]), trail);
    return in->t[j] >= in->t[k] - trail - tol;
}

/* Frame k of an ensemble: every chain, its trail of the last mass. */
static void ensemble_frame(anim_src* a, int k, pdr_frame* f)
{
    const pd_anim_input* in = a->in;
    const int N = in->nlink;
    int n = 0;
    if (a->trail > 0) {
        while (a->first < k && !in_window(in, a->first, k, a->trail)) a->first++;
        for (int j = a->first; j <= k && n < a->trail_cap; j++, n++) a->trail_age[n] = in->t[k] - in->t[j];
    }
    for (int c = 0; c < a->nchain; c++) {
        const double* q = in->chain_q[c] + (size_t)k * 2 * (size_t)N;
        double* pts = a->cpts + (size_t)c * 2 * (size_t)(N + 1);
        pts[0] = pts[1] = 0;
        for (int i = 0; i < N; i++) {
            pts[2 * i + 2] = pts[2 * i] + q[2 * i];
            pts[2 * i + 3] = pts[2 * i + 1] + q[2 * i + 1];
        }
        pdr_chain* ch = &a->chains[c];
        *ch = (pdr_chain){ .npoint = N + 1, .xy = pts, .radius = a->radius, .color = a->colors + 4 * c };
        if (n > 0) {
            double* xy = a->ctrail + (size_t)c * 2 * (size_t)a->trail_cap;
            for (int p = 0; p < n; p++) mass_at_q(in, in->chain_q[c], a->first + p, N - 1, &xy[2 * p], &xy[2 * p + 1]);
            ch->ntrail = n;
            ch->ntrails = 1;
            ch->trail_xy = xy;
            ch->trail_age = a->trail_age;
            ch->trail_fade = a->trail;
        }
    }
    f->nchain = a->nchain;
    f->chains = a->chains;
    char spread[96];
    if (!isnan(in->spread)) {
        snprintf(spread, sizeof spread, "\xce\x94\xce\xb8<sub>1</sub> = %g rad", in->spread);
    } else {
        // The key list as given, safe as markup.
        const char* src = in->spread_text ? in->spread_text : "";
        size_t o = (size_t)snprintf(spread, sizeof spread, "spread ");
        for (; *src && o + 6 < sizeof spread; src++) {
            if (*src == '<') o += (size_t)snprintf(spread + o, sizeof spread - o, "&lt;");
            else if (*src == '>') o += (size_t)snprintf(spread + o, sizeof spread - o, "&gt;");
            else if (*src == '&') o += (size_t)snprintf(spread + o, sizeof spread - o, "&amp;");
            else if ((unsigned char)*src >= 0x20) spread[o++] = *src;
        }
        spread[o] = 0;
    }
    if (a->speed == 1.0)
        snprintf(a->title, sizeof a->title, "Running time: %.2f sec  (%d chains, %s)", in->t[k], a->nchain, spread);
    else
        snprintf(a->title, sizeof a->title, "Simulated time: %.2f s  (%g\xc3\x97 speed; %d chains, %s)",
                 in->t[k], a->speed, a->nchain, spread);
    f->title = a->title;
}

static int src_frame(void* user, int k, pdr_frame* f, char* err, size_t errlen)
{
    anim_src* a = user;
    const pd_anim_input* in = a->in;
    if (k < 0 || k >= in->nframe) {
        if (err) snprintf(err, errlen, "animate: frame %d of %d requested", k, in->nframe);
        return -EINVAL;
    }
    if (in->cancel && *in->cancel) {
        if (err) snprintf(err, errlen, "interrupted before frame %d of %d", k, in->nframe);
        return -EINTR;
    }
    if (a->nchain > 1) {
        ensemble_frame(a, k, f);
        return 0;
    }
    const double* q = in->q + (size_t)k * 2 * (size_t)in->nlink;
    a->pts[0] = 0;
    a->pts[1] = 0;
    for (int i = 0; i < in->nlink; i++) {
        a->pts[2 * i + 2] = a->pts[2 * i] + q[2 * i];
        a->pts[2 * i + 3] = a->pts[2 * i + 1] + q[2 * i + 1];
    }
    f->chain = (pdr_chain){ .npoint = in->nlink + 1, .xy = a->pts };
    if (a->trail > 0) {
        while (a->first < k && !in_window(in, a->first, k, a->trail)) a->first++;
        int n = 0;
        for (int j = a->first; j <= k && n < a->trail_cap; j++, n++) a->trail_age[n] = in->t[k] - in->t[j];
        // One polyline per trailed mass, each n points, packed one after another.
        for (int m = 0; m < a->ntrails; m++) {
            int who = a->ntrails == 1 ? in->nlink - 1 : m;
            double* xy = a->trail_xy + 2 * (size_t)m * (size_t)n;
            for (int p = 0; p < n; p++) mass_at(in, a->first + p, who, &xy[2 * p], &xy[2 * p + 1]);
        }
        f->chain.ntrail = n;
        f->chain.ntrails = a->ntrails;
        f->chain.trail_xy = a->trail_xy;
        f->chain.trail_age = a->trail_age;
        f->chain.trail_fade = a->trail;
    }
    f->chain.radius = a->radius;
    // The example's title at normal speed; simulated time said outright otherwise.
    if (a->speed == 1.0)
        snprintf(a->title, sizeof a->title, "Running time: %.2f sec", in->t[k]);
    else
        snprintf(a->title, sizeof a->title, "Simulated time: %.2f s  (%g\xc3\x97 speed)", in->t[k], a->speed);
    f->title = a->title;
    return 0;
}

typedef struct progress {
    const pd_anim_input* in;
    double start;     // s, monotonic, when the first frame was asked for
    int    shown;     // frames in the line last handed on, -1 = none
} progress;

static double mono_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void on_progress(void* user, int done, int total)
{
    progress* p = user;
    double now = mono_s();
    // The rate counts from the first frame, not from the GL set-up.
    if (p->shown < 0) p->start = now;
    if (done == p->shown) return;
    p->shown = done;
    double el = now - p->start;
    double fps = el > 0 ? done / el : 0;
    char line[128];
    if (fps > 0)
        snprintf(line, sizeof line, "frames %d/%d  %.0f fps  ETA %.1f s", done, total, fps, (total - done) / fps);
    else
        snprintf(line, sizeof line, "frames %d/%d", done, total);
    p->in->progress(p->in->progress_user, line, done == total);
}

/* Can a file be created next to `path`?  Tried with the temporary name, so
 * nothing is left behind either way. */
static int probe_writable(const char* path)
{
    pdr_afile f;
    int r = pdr_afile_open(&f, path);
    if (r == 0) pdr_afile_abort(&f);
    return r;
}

/* frame_NNNN.png left from a longer earlier run would mix with this run's frames. */
static void remove_stale_frames(const char* dir, int nframe)
{
    DIR* d = opendir(dir);
    if (!d) return;
    struct dirent* de;
    char path[4096];
    while ((de = readdir(d))) {
        int k = -1, len = 0;
        if (sscanf(de->d_name, "frame_%d.png%n", &k, &len) == 1 && len > 0
            && de->d_name[len] == '\0' && k >= nframe) {
            int n = snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
            if (n > 0 && (size_t)n < sizeof path) unlink(path);
        }
    }
    closedir(d);
}

/* Copies s into out doubling every '%', so a directory name is no pattern. */
static int escape_percent(const char* s, char* out, size_t size)
{
    size_t n = 0;
    for (; *s; s++) {
        if (n + 2 >= size) return -ENAMETOOLONG;
        if (*s == '%') out[n++] = '%';
        out[n++] = *s;
    }
    out[n] = '\0';
    return 0;
}

int pd_animate(const pd_anim_input* in, const pd_scenario_animation* an, int frames, int video,
               const char* outdir, int quiet, pd_anim_stats* st, char* err, size_t errlen)
{
    double t_start = mono_s();
    memset(st, 0, sizeof(*st));
    if (!frames && !video) return 0;
    if (in->nlink < 1 || in->nframe < 1 || !in->t || !in->q || !in->length) {
        if (err) snprintf(err, errlen, "animate: nothing to draw (%d links, %d frames)",
                          in->nlink, in->nframe);
        return PD_ERR_INPUT;
    }
    if (!outdir || !*outdir) {
        if (err) snprintf(err, errlen, "animate: empty output directory name");
        return PD_ERR_INPUT;
    }
    if (an->fps < 1 || an->width < 1 || an->height < 1) {
        if (err) snprintf(err, errlen, "animation.fps = %d, size %dx%d: out of range", an->fps,
                          an->width, an->height);
        return PD_ERR_INPUT;
    }
    if (video && an->preset && *an->preset && !pd_scenario_preset_known(an->preset)) {
        if (err) snprintf(err, errlen, "animation.preset = '%s': not an x264 preset ("
                          PD_X264_PRESET_NAMES ")", an->preset);
        return PD_ERR_INPUT;
    }
    if (video && (an->crf < 0 || an->crf > 51)) {
        if (err) snprintf(err, errlen, "animation.crf = %d: out of range 0..51", an->crf);
        return PD_ERR_INPUT;
    }
    int r = 0, code = PD_ERR_INPUT;
    char frames_dir[4096], video_path[4096], probe[4096 + 32], esc[4096], pattern[4096];
    char more_path[PDR_MAX_VIDEO - 1][4096];
    anim_src a = { .in = in, .trail = an->trail > 0 ? an->trail : 0, .speed = an->speed > 0 ? an->speed : 1.0,
                   .ntrails = an->trail_all ? in->nlink : 1,
                   .nchain = in->nchain > 1 && in->chain_q ? in->nchain : 1 };
    static const struct { unsigned bit; const char* ext; } vfmt[4] = {
        { PD_ANIM_MP4, "mp4" }, { PD_ANIM_WEBM, "webm" }, { PD_ANIM_GIF, "gif" }, { PD_ANIM_APNG, "apng" },
    };
    unsigned afmt = an->formats ? an->formats : PD_ANIM_MP4;
    int nvideo = 0, toolong = 0;
    for (int i = 0; i < 4; i++) {
        if (!(afmt & vfmt[i].bit)) continue;
        char* dst = nvideo == 0 ? video_path : more_path[nvideo - 1];
        toolong |= snprintf(dst, 4096, "%s/animation.%s", outdir, vfmt[i].ext) >= 4096;
        nvideo++;
    }
    if (snprintf(frames_dir, sizeof frames_dir, "%s/frames", outdir) >= (int)sizeof frames_dir
        || toolong
        || escape_percent(outdir, esc, sizeof esc) < 0
        || snprintf(pattern, sizeof pattern, "%s/frames/frame_%%04d.png", esc)
               >= (int)sizeof pattern) {
        if (err) snprintf(err, errlen, "%s: output directory name too long", outdir);
        return PD_ERR_INPUT;
    }

    // Unwritable places are the user's to fix (exit 2), so find them before
    // any drawing; later failures are rendering failures.
    if (frames) {
        r = pdr_mkdirs(frames_dir);
        if (r == 0) {
            snprintf(probe, sizeof probe, "%s/frame_0000.png", frames_dir);
            r = probe_writable(probe);
        }
        if (r < 0) {
            if (err) snprintf(err, errlen, "%s: cannot write frames: %s", frames_dir,
                              strerror(-r));
            return PD_ERR_INPUT;
        }
    }
    if (video) {
        snprintf(probe, sizeof probe, "%s", outdir);
        r = pdr_mkdirs(probe);
        for (int i = 0; i < nvideo && r == 0; i++) {
            const char* vp = i == 0 ? video_path : more_path[i - 1];
            r = probe_writable(vp);
            if (r < 0) {
                if (err) snprintf(err, errlen, "%s: cannot write the video: %s", vp, strerror(-r));
                return PD_ERR_INPUT;
            }
        }
        if (r < 0) {
            if (err) snprintf(err, errlen, "%s: cannot write the video: %s", video_path,
                              strerror(-r));
            return PD_ERR_INPUT;
        }
    }

    double ltot = 0;
    for (int i = 0; i < in->nlink; i++) ltot += fabs(in->length[i]);
    double half = ltot + 0.25;

    // The largest trail window over all frames sizes the trail buffers.
    if (a.trail > 0) {
        for (int k = 0, j = 0; k < in->nframe; k++) {
            while (j < k && !in_window(in, j, k, a.trail)) j++;
            if (k - j + 1 > a.trail_cap) a.trail_cap = k - j + 1;
        }
    }
    a.pts = malloc(sizeof(double) * 2 * (size_t)(in->nlink + 1));
    a.radius = malloc(sizeof(double) * (size_t)in->nlink);
    if (a.trail_cap > 0) {
        a.trail_xy = malloc(sizeof(double) * 2 * (size_t)a.trail_cap * (size_t)a.ntrails);
        a.trail_age = malloc(sizeof(double) * (size_t)a.trail_cap);
    }
    if (a.radius) {
        // Disc area proportional to mass, the heaviest at the style's radius.
        double mmax = 0;
        for (int i = 0; in->mass && i < in->nlink; i++) mmax = fmax(mmax, in->mass[i]);
        for (int i = 0; i < in->nlink; i++)
            a.radius[i] = in->mass && mmax > 0 ? fmax(MIN_DISC, sqrt(in->mass[i] / mmax)) : 1.0;
    }
    if (a.nchain > 1) {
        a.chains = calloc((size_t)a.nchain, sizeof(pdr_chain));
        a.colors = malloc(sizeof(float) * 4 * (size_t)a.nchain);
        a.cpts = malloc(sizeof(double) * 2 * (size_t)(in->nlink + 1) * (size_t)a.nchain);
        a.ctrail = malloc(sizeof(double) * 2 * (size_t)(a.trail_cap > 0 ? a.trail_cap : 1) * (size_t)a.nchain);
        if (a.colors)
            for (int c = 0; c < a.nchain; c++) chain_color(c, a.nchain, a.colors + 4 * c);
    }
    if (!a.pts || !a.radius || (a.trail_cap > 0 && (!a.trail_xy || !a.trail_age))
        || (a.nchain > 1 && (!a.chains || !a.colors || !a.cpts || !a.ctrail))) {
        if (err) snprintf(err, errlen, "animate: out of memory");
        code = PD_ERR_NOMEM;
        goto fail;
    }

    pdr_frames_settings fs;
    pdr_frames_default_settings(&fs);
    fs.width = an->width;
    fs.height = an->height;
    fs.nframe = in->nframe;
    fs.xmin = -half;
    fs.xmax = half;
    fs.ymin = -half;
    fs.ymax = half;
    fs.xlabel = "<i>x</i> (m)";
    fs.ylabel = "<i>y</i> (m)";
    fs.png_pattern = frames ? pattern : NULL;
    fs.video_path = video ? video_path : NULL;
    for (int i = 1; i < nvideo; i++) fs.more_video[i - 1] = video ? more_path[i - 1] : NULL;
    fs.video.out_width = an->gif_width;
    fs.video.comment = "pendulum " PD_VERSION;
    fs.video.fps = an->fps;
    fs.video.crf = an->crf;
    fs.samples = an->msaa > 1 ? an->msaa : 1;
    fs.font_file = in->font_file;
    if (an->preset && *an->preset) fs.video.preset = an->preset;
    if (a.nchain > 1) {
        // Many chains on top of each other: thinner bars, smaller discs.
        fs.style.bar_width *= 0.5;
        fs.style.mass_radius *= 0.6;
        fs.style.edge_width *= 0.5;
        fs.style.trail_width *= 0.6;
        fs.style.trail_smooth = 1;
    }
    progress pr = { .in = in, .shown = -1 };
    int show = !quiet && in->progress;
    if (show) {
        fs.progress = on_progress;
        fs.progress_user = &pr;
    }

    pdr_frames_stats fst;
    char msg[512] = "";
    r = pdr_frames_run(&fs, src_frame, &a, &fst, msg, sizeof msg);
    if (show) in->progress(in->progress_user, NULL, 1);
    st->frames = fst.frames;
    snprintf(st->note, sizeof st->note, "%s", fst.note);
    snprintf(st->gl_backend, sizeof st->gl_backend, "%s", fst.gl_backend);
    snprintf(st->gl_renderer, sizeof st->gl_renderer, "%s", fst.gl_renderer);
    snprintf(st->gl_version, sizeof st->gl_version, "%s", fst.gl_version);
    if (r < 0) {
        if (err) snprintf(err, errlen, "%s", msg);
        code = in->cancel && *in->cancel ? PD_ERR_INTERRUPTED : pd_err_from_render(r);
        goto fail;
    }
    if (frames) remove_stale_frames(frames_dir, in->nframe);
    free(a.pts);
    free(a.radius);
    free(a.trail_xy);
    free(a.trail_age);
    free(a.chains);
    free(a.colors);
    free(a.cpts);
    free(a.ctrail);
    st->seconds = mono_s() - t_start;
    return 0;
fail:
    free(a.pts);
    free(a.radius);
    free(a.trail_xy);
    free(a.trail_age);
    free(a.chains);
    free(a.colors);
    free(a.cpts);
    free(a.ctrail);
    st->seconds = mono_s() - t_start;
    return code;
}
