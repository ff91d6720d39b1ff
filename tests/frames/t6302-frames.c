/* frames: the draw -> PNG -> encode pipeline with a synthetic source:
 * outputs, byte-identical results for different ring sizes (so thread
 * timing cannot matter), progress reports, and each stage's failure. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <pango/pangocairo.h>

#include "pd_config.h"
#include "frames/frames.h"
#include "io/pngio.h"
#include "files_util.h"
#include "tap.h"

typedef struct src {
    double xy[8];
    double txy[2 * 16];
    double tage[16];
    char   title[64];
    int    fail_at;      // frame whose request fails, -1 = none
} src;

static int source(void* user, int k, pdr_frame* f, char* err, size_t errlen)
{
    src* s = user;
    if (k == s->fail_at) {
        snprintf(err, errlen, "source: frame %d refused", k);
        return -5;
    }
    double a = 0.3 * k, b = 0.7 * k;
    s->xy[0] = 0;
    s->xy[1] = 0;
    s->xy[2] = sin(a);
    s->xy[3] = -cos(a);
    s->xy[4] = s->xy[2] + sin(b);
    s->xy[5] = s->xy[3] - cos(b);
    s->xy[6] = s->xy[4] + 0.5 * sin(2 * b);
    s->xy[7] = s->xy[5] - 0.5 * cos(2 * b);
    int nt = k + 1 < 16 ? k + 1 : 16;
    for (int i = 0; i < nt; i++) {
        int j = k - (nt - 1) + i;
        double aj = 0.3 * j, bj = 0.7 * j;
        s->txy[2 * i] = sin(aj) + sin(bj) + 0.5 * sin(2 * bj);
        s->txy[2 * i + 1] = -cos(aj) - cos(bj) - 0.5 * cos(2 * bj);
        s->tage[i] = (k - j) / 10.0;
    }
    f->chain = (pdr_chain){ .npoint = 4, .xy = s->xy, .ntrail = nt, .trail_xy = s->txy,
                            .trail_age = s->tage, .trail_fade = 1.5 };
    snprintf(s->title, sizeof s->title, "frame %d", k);
    f->title = s->title;
    return 0;
}

typedef struct prog {
    int calls, last, total, monotonic;
} prog;

static void on_progress(void* user, int done, int total)
{
    prog* p = user;
    if (done < p->last) p->monotonic = 0;
    p->calls++;
    p->last = done;
    p->total = total;
}

static void settings(pdr_frames_settings* fs, const char* dir, const char* sub, int n,
                     char* pattern, char* video)
{
    pdr_frames_default_settings(fs);
    fs->width = 240;
    fs->height = 200;
    fs->nframe = n;
    fs->xmin = -2.6;
    fs->xmax = 2.6;
    fs->ymin = -2.6;
    fs->ymax = 2.6;
    fs->xlabel = "x";
    fs->ylabel = "y";
    fs->font_file = PD_FONT_FILE;
    snprintf(pattern, 4200, "%s/%s_%%03d.png", dir, sub);
    snprintf(video, 4200, "%s/%s.mp4", dir, sub);
    fs->png_pattern = pattern;
    fs->video_path = video;
    fs->video.fps = 10;
}

int main(void)
{
    char dir[] = "/tmp/pd_test_frames.XXXXXX";
    if (!mkdtemp(dir)) {
        ok(0, "mkdtemp");
        return tap_done();
    }
    const int N = 20;
    char pat_a[4200], vid_a[4200], pat_b[4200], vid_b[4200], pa[4300], pb[4300];
    char err[512] = "";
    pdr_frames_settings fs;
    pdr_frames_stats st;
    src s = { .fail_at = -1 };
    prog pr = { .monotonic = 1 };

    settings(&fs, dir, "a", N, pat_a, vid_a);
    fs.slots = 2;
    fs.progress = on_progress;
    fs.progress_user = &pr;
    int r = pdr_frames_run(&fs, source, &s, &st, err, sizeof err);
    ok(r == 0, "pipeline with 2 slots (%d: %s)", r, err);
    ok(st.frames == N && st.failed == PDR_STAGE_NONE, "%d frames finished (%d)", N, st.frames);
    ok(st.draw > 0 && st.png > 0 && st.encode > 0 && st.wall > 0,
       "stage times: draw %.3f overlay %.3f png %.3f encode %.3f wall %.3f s", st.draw,
       st.overlay, st.png, st.encode, st.wall);
    ok(strcmp(st.codec, "libx264") == 0, "encoder %s; renderer %s", st.codec, st.renderer);
    ok(pr.calls >= 1 && pr.last == N && pr.total == N && pr.monotonic,
       "progress: %d calls, ends at %d/%d, never goes back", pr.calls, pr.last, pr.total);
    ok(count_matching(dir, "a_0") == N, "%d PNG files", N);
    snprintf(pa, sizeof pa, "%s/a_%03d.png", dir, N - 1);
    pdr_image img;
    r = pdr_png_read(pa, &img, err, sizeof err);
    ok(r == 0 && img.width == 240 && img.height == 200, "PNG size 240x200");
    if (r == 0) pdr_image_free(&img);

    settings(&fs, dir, "b", N, pat_b, vid_b);
    fs.slots = 7;
    fs.png_fast = 1;
    r = pdr_frames_run(&fs, source, &s, &st, err, sizeof err);
    ok(r == 0, "pipeline with 7 slots (%d: %s)", r, err);
    int same = 1;
    for (int k = 0; k < N; k++) {
        snprintf(pa, sizeof pa, "%s/a_%03d.png", dir, k);
        snprintf(pb, sizeof pb, "%s/b_%03d.png", dir, k);
        if (!same_file(pa, pb)) same = 0;
    }
    ok(same, "PNG frames byte-identical for 2 and 7 slots");
    ok(same_file(vid_a, vid_b), "videos byte-identical for 2 and 7 slots");

    // MSAA changes the pixels but not the plumbing
    settings(&fs, dir, "m", 3, pat_b, vid_b);
    fs.samples = 4;
    fs.video_path = NULL;
    r = pdr_frames_run(&fs, source, &s, &st, err, sizeof err);
    ok(r == 0 && st.frames == 3 && count_matching(dir, "m_0") == 3, "4x MSAA, PNG only (%d)", r);

    // the source fails halfway: stop, no video, no temporary files
    settings(&fs, dir, "c", N, pat_b, vid_b);
    s.fail_at = 9;
    err[0] = '\0';
    r = pdr_frames_run(&fs, source, &s, &st, err, sizeof err);
    ok(r < 0 && st.failed == PDR_STAGE_SOURCE, "source failure reported (stage %d)", st.failed);
    ok(strstr(err, "frame 9 refused") != NULL, "with its message: %s", err);
    ok(access(vid_b, F_OK) != 0, "no video after the failure");
    int on_disk = count_matching(dir, "c_0");
    ok(st.frames <= 9 && on_disk >= st.frames && on_disk <= 9,
       "%d frames finished, %d PNG files of the 9 drawn before the failure", st.frames, on_disk);
    ok(count_matching(dir, ".tmp.") == 0, "no temporary files left");
    s.fail_at = -1;

    // an unwritable PNG place stops everything, the video included
    settings(&fs, dir, "d", N, pat_b, vid_b);
    snprintf(pat_b, sizeof pat_b, "%s/missing/d_%%03d.png", dir);
    r = pdr_frames_run(&fs, source, &s, &st, err, sizeof err);
    ok(r < 0 && st.failed == PDR_STAGE_PNG && strstr(err, "missing"), "PNG failure: %s", err);
    ok(access(vid_b, F_OK) != 0 && count_matching(dir, ".tmp.") == 0,
       "no video and no temporary left");

    // an unwritable video
    settings(&fs, dir, "e", N, pat_b, vid_b);
    snprintf(vid_b, sizeof vid_b, "%s/missing/e.mp4", dir);
    r = pdr_frames_run(&fs, source, &s, &st, err, sizeof err);
    ok(r < 0 && st.failed == PDR_STAGE_VIDEO && strstr(err, "missing"), "video failure: %s", err);

    // a pattern must take exactly one integer
    settings(&fs, dir, "f", N, pat_b, vid_b);
    snprintf(pat_b, sizeof pat_b, "%s/f_%%s.png", dir);
    r = pdr_frames_run(&fs, source, &s, &st, err, sizeof err);
    ok(r < 0 && st.failed == PDR_STAGE_PNG, "pattern with %%s refused: %s", err);

    char cmd[4300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) ok(0, "cleanup");
    // fontconfig keeps its caches otherwise, and LSan reports them
    pango_cairo_font_map_set_default(NULL);
    cairo_debug_reset_static_data();
    FcFini();
    return tap_done();
}
