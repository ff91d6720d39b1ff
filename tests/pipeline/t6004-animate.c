/* pd_animate end to end on a synthetic two-link motion: the files it writes,
 * their sizes, repeatability, stale frames, and the error codes for an
 * unwritable output and a failing renderer. */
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
#include "pipeline/animate.h"
#include "pd_error.h"
#include "io/pngio.h"
#include "files_util.h"
#include "tap.h"

/* Files whose name holds ".tmp." below dir (one level of subdirectories). */
static int count_tmp(const char* dir)
{
    DIR* d = opendir(dir);
    if (!d) return 0;
    int n = 0;
    struct dirent* de;
    char sub[4096];
    while ((de = readdir(d))) {
        if (strstr(de->d_name, ".tmp.")) n++;
        if (strcmp(de->d_name, "frames") == 0) {
            snprintf(sub, sizeof sub, "%s/%s", dir, de->d_name);
            n += count_tmp(sub);
        }
    }
    closedir(d);
    return n;
}

int main(void)
{
    char root[] = "/tmp/pd_test_animate.XXXXXX";
    if (!mkdtemp(root)) {
        ok(0, "mkdtemp");
        return tap_done();
    }
    double* t = NULL;
    int nframe = 0;
    pd_frame_times(0, 2, 15, &t, &nframe);
    const int nlink = 2;
    double length[2] = { 2, 2 };
    double* q = malloc(sizeof(double) * 2 * nlink * (size_t)nframe);
    for (int k = 0; k < nframe; k++) {
        double th1 = 0.785 + 1.2 * t[k], th2 = 0.785 + 2.9 * t[k];
        q[4 * k + 0] = length[0] * sin(th1);
        q[4 * k + 1] = length[0] * cos(th1);
        q[4 * k + 2] = length[1] * sin(th2);
        q[4 * k + 3] = length[1] * cos(th2);
    }
    pd_anim_input in = { .nlink = nlink, .length = length, .nframe = nframe, .t = t, .q = q,
                         .font_file = PD_FONT_FILE };
    pd_scenario s;
    memset(&s, 0, sizeof s);
    s.animation.fps = 15;
    s.animation.width = 320;
    s.animation.height = 300;
    s.animation.trail = 1.0;
    s.animation.crf = 18;
    s.animation.preset = "veryfast";
    s.output.frames = 1;
    s.output.video = 1;

    char out1[4200], out2[4200], path1[4300], path2[4300], err[512] = "";
    snprintf(out1, sizeof out1, "%s/a", root);
    snprintf(out2, sizeof out2, "%s/b/c", root);
    pd_anim_stats st;
    // a frame from a longer earlier run
    char stale[4300];
    snprintf(stale, sizeof stale, "%s/frames", out1);
    mkdir(out1, 0777);
    mkdir(stale, 0777);
    snprintf(stale, sizeof stale, "%s/frames/frame_%04d.png", out1, nframe + 5);
    FILE* fp = fopen(stale, "w");
    if (fp) fclose(fp);

    int r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out1, 1, &st, err, sizeof err);
    ok(r == 0, "pd_animate returns 0 (%d: %s)", r, err);
    ok(st.frames == nframe, "%d frames reported (got %d)", nframe, st.frames);
    snprintf(path1, sizeof path1, "%s/frames", out1);
    ok(count_matching(path1, "frame_") == nframe, "%d frame files (got %d)", nframe, count_matching(path1, "frame_"));
    ok(access(stale, F_OK) != 0, "stale frame_%04d.png removed", nframe + 5);
    snprintf(path1, sizeof path1, "%s/animation.mp4", out1);
    ok(file_size(path1) > 1000, "animation.mp4 written (%d bytes)", file_size(path1));
    ok(count_tmp(out1) == 0, "no temporary files left");
    snprintf(path1, sizeof path1, "%s/frames/frame_%04d.png", out1, nframe - 1);
    pdr_image img;
    r = pdr_png_read(path1, &img, err, sizeof err);
    ok(r == 0 && img.width == s.animation.width && img.height == s.animation.height, "last frame is %dx%d (%dx%d)",
       s.animation.width, s.animation.height, img.width, img.height);
    pdr_image_free(&img);

    // another directory (created with its parent), same content
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out2, 1, &st, err, sizeof err);
    ok(r == 0, "second run into a new nested directory (%d: %s)", r, err);
    int same = 1;
    for (int k = 0; k < nframe; k++) {
        snprintf(path1, sizeof path1, "%s/frames/frame_%04d.png", out1, k);
        snprintf(path2, sizeof path2, "%s/frames/frame_%04d.png", out2, k);
        if (!same_file(path1, path2)) same = 0;
    }
    ok(same, "all %d frames byte-identical across runs", nframe);
    snprintf(path1, sizeof path1, "%s/animation.mp4", out1);
    snprintf(path2, sizeof path2, "%s/animation.mp4", out2);
    ok(same_file(path1, path2), "animation.mp4 byte-identical across runs");

    // only the video
    s.output.frames = 0;
    snprintf(out2, sizeof out2, "%s/v", root);
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out2, 1, &st, err, sizeof err);
    snprintf(path2, sizeof path2, "%s/frames", out2);
    ok(r == 0 && access(path2, F_OK) != 0, "frames=0: no frames directory (%d)", r);
    s.output.frames = 1;

    // an output below a regular file cannot be created (root ignores modes)
    snprintf(out2, sizeof out2, "%s/a/animation.mp4/sub", root);
    err[0] = '\0';
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out2, 1, &st, err, sizeof err);
    ok(r == PD_ERR_INPUT, "unwritable output: PD_ERR_INPUT (got %d)", r);
    ok(strstr(err, "animation.mp4/sub") != NULL, "message names the path: %s", err);
    s.output.frames = 0;
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out2, 1, &st, err, sizeof err);
    ok(r == PD_ERR_INPUT, "unwritable video only: PD_ERR_INPUT (got %d): %s", r, err);
    s.output.frames = 1;

    // settings x264 cannot take are input errors, found before any drawing
    s.animation.preset = "warp-speed";
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out2, 1, &st, err, sizeof err);
    ok(r == PD_ERR_INPUT && strstr(err, "warp-speed"), "unknown preset: %s", err);
    s.animation.preset = "veryfast";
    s.animation.crf = 99;
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out2, 1, &st, err, sizeof err);
    ok(r == PD_ERR_INPUT && strstr(err, "99"), "crf 99: %s", err);
    s.animation.crf = 18;
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, "", 1, &st, err, sizeof err);
    ok(r == PD_ERR_INPUT, "empty output directory: %s", err);

    // larger than any GL framebuffer: a rendering failure, nothing half-written
    s.animation.width = 40000;
    s.animation.height = 8;
    snprintf(out2, sizeof out2, "%s/big", root);
    err[0] = '\0';
    r = pd_animate(&in, &s.animation, s.output.frames, s.output.video, out2, 1, &st, err, sizeof err);
    ok(r == PD_ERR_RENDER, "GL failure: PD_ERR_RENDER (got %d): %s", r, err);
    ok(strlen(err) > 0, "with a message");
    snprintf(path2, sizeof path2, "%s/animation.mp4", out2);
    ok(access(path2, F_OK) != 0 && count_tmp(out2) == 0, "no video and no temporary left");

    free(q);
    free(t);
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    if (system(cmd) != 0) ok(0, "cleanup");
    // fontconfig keeps its caches otherwise, and LSan reports them
    pango_cairo_font_map_set_default(NULL);
    cairo_debug_reset_static_data();
    FcFini();
    return tap_done();
}
