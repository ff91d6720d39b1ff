/* t8003-video-pairs — render/video/video_read.h and video pairs in
 * render/compare/compare.h: videos made here with libavcodec (lossless), one frame
 * altered, frame count / size / rate mismatches, broken files, the report's
 * frames, and the CLI on videos. */
#include "cli/cmd_compare.h"
#include "compare/compare.h"
#include "compare_util.h"
#include "tap.h"
#include "video/video_read.h"

#include <json-c/json.h>

static char g_codec[32];

static int make(const char* dir, const char* name, int w, int h, int n, int fps, int alter,
                char* path, size_t len)
{
    cu_path(path, len, dir, name);
    cu_video v = { w, h, n, fps, alter, 0 };
    return cu_make_video(path, &v, g_codec, sizeof g_codec);
}

static void test_reader(const char* v1)
{
    pdv_reader* r = NULL;
    char err[512];
    int rc = pdv_reader_open(&r, v1, NULL, err, sizeof err);
    ok(rc == 0, "reader opens %s (%s)", v1, rc ? err : "ok");
    if (rc) return;
    const pdv_read_info* in = pdv_reader_info(r);
    ok(in->width == 64 && in->height == 48, "reader: size %dx%d", in->width, in->height);
    ok(in->fps_num == 15 && in->fps_den == 1, "reader: rate %d/%d", in->fps_num, in->fps_den);
    ok(in->nframe == 20, "reader: container says %d frames", in->nframe);
    ok(strcmp(in->pix_fmt, "yuv420p") == 0, "reader: %s, codec %s", in->pix_fmt, in->codec);
    ok(pdv_reader_index(r) == -1, "reader: no current frame before next()");
    int n = 0, rgba_ok = 1, planes_ok = 1;
    while (pdv_reader_next(r) == 1) {
        const uint8_t* px;
        int stride, w, h;
        if (pdv_reader_rgba(r, &px, &stride, &w, &h) < 0 || w != 64 || h != 48 || stride < 4 * w)
            rgba_ok = 0;
        else
            for (int i = 0; i < w * h; i++)
                if (px[(size_t)(i / w) * (size_t)stride + 4 * (size_t)(i % w) + 3] != 255) rgba_ok = 0;
        pdv_planes p;
        pdv_reader_planes(r, &p);
        if (p.nplane != 3 || p.rowbytes[0] != 64 || p.rows[1] != 24 || !pdv_planes_equal(&p, &p))
            planes_ok = 0;
        n++;
    }
    ok(n == 20 && pdv_reader_status(r) == 0, "reader: %d frames decoded, status %d", n, pdv_reader_status(r));
    ok(rgba_ok, "reader: every frame converts to opaque 64x48 RGBA");
    ok(planes_ok, "reader: 3 planes, 64 bytes of luma per row, 24 chroma rows");
    ok(pdv_reader_next(r) == 0 && pdv_reader_index(r) == 19, "reader: stays at the end");
    pdv_reader_close(r);
}

static void test_pairs(const char* dir)
{
    char v1[600], v1b[600], v7[600], v19[600], vsz[600], vfps[600], bad[600], tr[600], rep[600];
    make(dir, "v1.mp4", 64, 48, 20, 15, -1, v1, sizeof v1);
    make(dir, "v1b.mp4", 64, 48, 20, 15, -1, v1b, sizeof v1b);
    make(dir, "v7.mp4", 64, 48, 20, 15, 7, v7, sizeof v7);
    make(dir, "v19.mp4", 64, 48, 19, 15, -1, v19, sizeof v19);
    make(dir, "vsz.mp4", 48, 48, 20, 15, -1, vsz, sizeof vsz);
    make(dir, "vfps.mp4", 64, 48, 20, 30, -1, vfps, sizeof vfps);
    printf("# test videos encoded with %s\n", g_codec);
    test_reader(v1);

    pdc_settings s;
    pdc_default_settings(&s);
    pdc_result res;
    char err[512];
    int r = pdc_compare(v1, v1b, &s, &res, err, sizeof err);
    ok(r == 0 && pdc_result_exit_code(&res) == 0 && res.pair[0].kind == PDC_VIDEO
           && res.pair[0].frames_compared == 20 && res.pair[0].m.rms == 0,
       "identical videos: exit %d, %d frames compared, rms %g", pdc_result_exit_code(&res),
       res.pair[0].frames_compared, res.pair[0].m.rms);
    pdc_result_free(&res);

    cu_path(rep, sizeof rep, dir, "rep");
    s.report_dir = rep;
    r = pdc_compare(v1, v7, &s, &res, err, sizeof err);
    const pdc_pair* p = &res.pair[0];
    ok(r == 0 && pdc_result_exit_code(&res) == 1 && p->status == PDC_DIFFER,
       "one frame altered: exit %d", pdc_result_exit_code(&res));
    ok(p->nfail_frame == 1 && p->fail_frame[0].index == 7 && p->frames_changed == 1,
       "the failing frame is reported by index: %d (%d failing)",
       p->nfail_frame ? p->fail_frame[0].index : -1, p->nfail_frame);
    ok(strstr(p->message, "frame 7") != NULL, "message names frame 7: '%s'", p->message);
    ok(p->worst_frame == 7 && p->m.diff_pixels > 0 && p->m.bbox[0] >= 15 && p->m.bbox[2] <= 32,
       "worst frame 7, changed pixels inside the drawn block: x %d..%d", p->m.bbox[0], p->m.bbox[2]);
    ok(p->nshot == 1 && p->shot[0].frame == 7 && p->shot[0].diff, "report holds frame 7");
    if (p->nshot == 1) {
        char f[900];
        pdr_image d;
        snprintf(f, sizeof f, "%s/%s", rep, p->shot[0].diff);
        int okd = pdr_png_read(f, &d, NULL, 0) == 0 && d.width == 64 && d.height == 48;
        // The centre of the block is magenta.
        okd = okd && cu_px(&d, 24, 18)[0] == 255 && cu_px(&d, 24, 18)[1] == 0;
        ok(okd, "frame 7 diff PNG: 64x48, the block magenta");
        pdr_image_free(&d);
        snprintf(f, sizeof f, "%s/%s", rep, p->shot[0].expected);
        ok(pdr_png_read(f, &d, NULL, 0) == 0 && d.width == 64, "frame 7 expected PNG readable");
        pdr_image_free(&d);
    }
    char f2[700];
    char* html = cu_slurp(cu_path(f2, sizeof f2, rep, "index.html"));
    ok(html && strstr(html, "frame 7") && strstr(html, "-f00007-diff.png"), "index.html shows frame 7");
    free(html);
    pdc_result_free(&res);
    s.report_dir = NULL;

    r = pdc_compare(v1, v19, &s, &res, err, sizeof err);
    p = &res.pair[0];
    ok(r == 0 && p->status == PDC_DIFFER && p->frames_e == 20 && p->frames_a == 19
           && strstr(p->message, "frame count differs: expected 20, actual 19"),
       "frame count mismatch: '%s'", p->message);
    ok(p->frames_compared == 19 && p->nfail_frame == 0, "the common 19 frames compared, all equal");
    pdc_result_free(&res);

    r = pdc_compare(v1, vsz, &s, &res, err, sizeof err);
    ok(r == 0 && res.pair[0].status == PDC_DIFFER && strstr(res.pair[0].message, "64x48")
           && strstr(res.pair[0].message, "48x48"),
       "frame size mismatch: '%s'", res.pair[0].message);
    pdc_result_free(&res);

    r = pdc_compare(v1, vfps, &s, &res, err, sizeof err);
    ok(r == 0 && res.pair[0].status == PDC_DIFFER && strstr(res.pair[0].message, "frame rate differs"),
       "frame rate mismatch: '%s'", res.pair[0].message);
    pdc_result_free(&res);

    cu_path(bad, sizeof bad, dir, "bad.mp4");
    cu_write_text(bad, "not a video at all\n");
    r = pdc_compare(v1, bad, &s, &res, err, sizeof err);
    ok(r == 0 && pdc_result_exit_code(&res) == 2 && res.pair[0].status == PDC_ERROR
           && strstr(res.pair[0].message, "bad.mp4"),
       "not a video: exit 2, '%s'", res.pair[0].message);
    pdc_result_free(&res);

    // The first 60 % of an MP4 (the index is at the end): unreadable.
    char* bytes = cu_slurp(v1);
    long n = cu_file_size(v1);
    cu_path(tr, sizeof tr, dir, "trunc.mp4");
    FILE* f = fopen(tr, "wb");
    fwrite(bytes, 1, (size_t)(n * 6 / 10), f);
    fclose(f);
    free(bytes);
    r = pdc_compare(v1, tr, &s, &res, err, sizeof err);
    ok(r == 0 && pdc_result_exit_code(&res) == 2, "truncated MP4: exit 2, '%s'", res.pair[0].message);
    pdc_result_free(&res);

    r = pdc_compare(v1, cu_path(f2, sizeof f2, dir, "none.png"), &s, &res, err, sizeof err);
    ok(r < 0, "video vs missing file: %d", r);
    pdc_result_free(&res);

    // Through the CLI: --json on stdout, --diff of the failing frame.
    char diff[700];
    cu_path(diff, sizeof diff, dir, "vdiff.png");
    const char* args[] = { "compare", v1, v7, "--json", "--diff", diff, NULL };
    char *out = NULL, *errs = NULL;
    int code = cu_run(pd_cmd_compare, args, &out, &errs);
    ok(code == 1, "CLI on videos: exit %d", code);
    json_object* jo = out ? json_tokener_parse(out) : NULL;
    json_object *pairs, *p0, *vid, *ff, *f0, *idx;
    int jok = jo && json_object_object_get_ex(jo, "pairs", &pairs)
              && (p0 = json_object_array_get_idx(pairs, 0))
              && json_object_object_get_ex(p0, "video", &vid)
              && json_object_object_get_ex(vid, "failed_frames", &ff)
              && json_object_array_length(ff) == 1 && (f0 = json_object_array_get_idx(ff, 0))
              && json_object_object_get_ex(f0, "index", &idx);
    ok(jok && json_object_get_int(idx) == 7, "CLI --json: failed_frames = [7]");
    ok(errs && strstr(errs, "frame 7"), "CLI text (stderr under --json) names frame 7");
    json_object_put(jo);
    free(out);
    free(errs);
    pdr_image d;
    ok(pdr_png_read(diff, &d, NULL, 0) == 0 && cu_px(&d, 24, 18)[1] == 0,
       "CLI --diff: the failing frame's diff, block magenta");
    pdr_image_free(&d);

    // Videos inside directories.
    char de[600], da[600], l[2600];
    cu_path(de, sizeof de, dir, "de");
    cu_path(da, sizeof da, dir, "da");
    mkdir(de, 0777);
    mkdir(da, 0777);
    snprintf(l, sizeof l, "cp '%s' '%s/anim.mp4' && cp '%s' '%s/anim.mp4'", v1, de, v7, da);
    ok(system(l) == 0, "copied videos into directories");
    r = pdc_compare(de, da, &s, &res, err, sizeof err);
    ok(r == 0 && res.npair == 1 && res.pair[0].kind == PDC_VIDEO && res.pair[0].nfail_frame == 1
           && pdc_result_exit_code(&res) == 1,
       "directory: anim.mp4 compared as a video, 1 failing frame");
    pdc_result_free(&res);
}

int main(void)
{
    char dir[512];
    pdv_log_quiet(1);  // x264's statistics and the demuxer's complaints about broken files
    if (cu_tmpdir(dir, sizeof dir, "cmpvid") < 0) {
        ok(0, "temporary directory");
        return tap_done();
    }
    test_pairs(dir);
    ok(!cu_has_tmp_files(dir), "no temporary files left behind");
    cu_rmtree(dir);
    return tap_done();
}
