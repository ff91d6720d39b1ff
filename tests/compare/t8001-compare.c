/* t8001-compare — render/compare/compare.h on images and directories with known
 * differences: exact metrics, verdicts, messages, diff image, JSON, report. */
#include "compare/compare.h"
#include "compare_util.h"
#include "tap.h"

#include <json-c/json.h>
#include <math.h>

static int near(double a, double b, double tol)
{
    return fabs(a - b) <= tol;
}

/* The matplotlib definition spelled out slowly, as the reference. */
static double slow_rms(const pdr_image* e, const pdr_image* a, int channels)
{
    double s = 0;
    for (int y = 0; y < e->height; y++)
        for (int x = 0; x < e->width; x++)
            for (int c = 0; c < channels; c++) {
                double d = (double)cu_px((pdr_image*)e, x, y)[c] - cu_px((pdr_image*)a, x, y)[c];
                s += d * d;
            }
    return sqrt(s / ((double)e->width * e->height * channels));
}

static int run(const char* e, const char* a, const pdc_settings* s, pdc_result* res, int* code)
{
    char err[512];
    int r = pdc_compare(e, a, s, res, err, sizeof err);
    *code = r < 0 ? 2 : pdc_result_exit_code(res);
    if (r < 0) printf("# pdc_compare: %s\n", err);
    return r;
}

static void test_metrics(void)
{
    pdr_image e, a;
    cu_pattern(&e, 10, 10);
    cu_copy(&a, &e);
    pdc_metrics m;
    pdc_image_metrics(&e, &a, 0, &m);
    ok(m.rms == 0 && isinf(m.psnr) && m.max_diff == 0 && m.diff_pixels == 0 && m.bbox[0] == -1,
       "identical: rms 0, psnr inf, no differing pixel (rms %g)", m.rms);
    ok(m.channels == 3, "opaque images are measured over R, G, B (%d)", m.channels);

    // One pixel: +10 red, -20 green.
    uint8_t* p = cu_px(&a, 3, 4);
    p[0] = (uint8_t)(p[0] + 10);
    p[1] = (uint8_t)(p[1] - 20);
    pdc_image_metrics(&e, &a, 0, &m);
    double want = sqrt((100.0 + 400.0) / 300.0);
    ok(near(m.rms, want, 1e-12), "one pixel: rms %.12f == sqrt(500/300) = %.12f", m.rms, want);
    ok(m.max_diff == 20 && m.diff_pixels == 1, "one pixel: max diff %d == 20, %ld pixel differs",
       m.max_diff, m.diff_pixels);
    ok(m.bbox[0] == 3 && m.bbox[1] == 4 && m.bbox[2] == 3 && m.bbox[3] == 4,
       "one pixel: bbox (%d,%d)-(%d,%d) is the pixel", m.bbox[0], m.bbox[1], m.bbox[2], m.bbox[3]);
    ok(near(m.psnr, 10 * log10(65025.0 / (500.0 / 300.0)), 1e-9), "one pixel: psnr %.6f dB", m.psnr);
    ok(near(m.diff_fraction, 0.01, 1e-15), "one pixel: fraction %g == 1/100", m.diff_fraction);
    pdc_image_metrics(&e, &a, 19, &m);
    ok(m.diff_pixels == 1, "threshold 19 < 20: still %ld differing pixel", m.diff_pixels);
    pdc_image_metrics(&e, &a, 20, &m);
    ok(m.diff_pixels == 0 && near(m.rms, want, 1e-12),
       "threshold 20: %ld differing pixels, rms unchanged", m.diff_pixels);

    pdc_settings s;
    pdc_default_settings(&s);
    pdc_image_metrics(&e, &a, 0, &m);
    char why[256];
    ok(!pdc_metrics_pass(&m, &s, why, sizeof why) && strstr(why, "RMS"), "tolerance 0 fails: %s", why);
    s.tolerance = 1.291;
    ok(pdc_metrics_pass(&m, &s, why, sizeof why), "tolerance 1.291 >= %.4f passes", m.rms);
    s.tolerance = 1.29;
    ok(!pdc_metrics_pass(&m, &s, why, sizeof why), "tolerance 1.29 < %.4f fails", m.rms);
    s.tolerance = -1;
    s.max_pixels = 1;
    ok(pdc_metrics_pass(&m, &s, why, sizeof why), "no RMS rule, --max-pixels 1: passes");
    s.max_pixels = 0;
    ok(!pdc_metrics_pass(&m, &s, why, sizeof why) && strstr(why, "max-pixels"),
       "--max-pixels 0 fails: %s", why);
    s.max_pixels = -1;
    s.max_pixels_pct = 1;
    ok(pdc_metrics_pass(&m, &s, why, sizeof why), "--max-pixels 1%%: 1 of 100 passes");
    s.max_pixels_pct = 0.5;
    ok(!pdc_metrics_pass(&m, &s, why, sizeof why), "--max-pixels 0.5%%: 1 of 100 fails");
    s.max_pixels_pct = -1;
    s.tolerance = 100;
    s.max_pixels = 0;
    ok(!pdc_metrics_pass(&m, &s, why, sizeof why), "both rules: the pixel rule still fails");

    // Shifted one pixel right: against the slow reference.
    pdr_image sh;
    pdr_image_free(&e);
    cu_pattern(&e, 37, 23);
    cu_pattern(&sh, 37, 23);
    for (int y = 0; y < 23; y++)
        for (int x = 36; x > 0; x--) memcpy(cu_px(&sh, x, y), cu_px(&e, x - 1, y), 4);
    pdc_image_metrics(&e, &sh, 0, &m);
    double ref = slow_rms(&e, &sh, 3);
    ok(near(m.rms, ref, 1e-9) && m.rms > 1, "shifted: rms %.9f == reference %.9f", m.rms, ref);
    ok(m.diff_pixels == 36 * 23 && m.bbox[0] == 1 && m.bbox[2] == 36,
       "shifted: %ld pixels differ (all but column 0), bbox x %d..%d", m.diff_pixels, m.bbox[0],
       m.bbox[2]);
    pdr_image_free(&sh);

    // Alpha only, both with transparency: the RMS takes alpha in.
    pdr_image_free(&a);
    cu_copy(&a, &e);
    cu_px(&e, 5, 5)[3] = 128;
    cu_copy(&sh, &e);
    cu_px(&sh, 5, 5)[3] = 100;
    pdc_image_metrics(&e, &sh, 0, &m);
    want = sqrt(28.0 * 28.0 / (37.0 * 23.0 * 4.0));
    ok(m.channels == 4 && near(m.rms, want, 1e-12),
       "alpha only, both transparent: 4 channels, rms %.9f == %.9f", m.rms, want);
    ok(m.alpha_pixels == 1 && m.max_alpha_diff == 28 && m.diff_pixels == 1 && !m.opacity_mismatch,
       "alpha only: %ld alpha pixel, by %d; counted as differing", m.alpha_pixels, m.max_alpha_diff);
    pdc_default_settings(&s);
    ok(!pdc_metrics_pass(&m, &s, NULL, 0), "alpha only: fails at tolerance 0");
    // Alpha only, expected opaque: matplotlib's shape mismatch; fails at any tolerance.
    cu_px(&e, 5, 5)[3] = 255;
    cu_px(&sh, 5, 5)[3] = 254;
    pdc_image_metrics(&e, &sh, 0, &m);
    s.tolerance = 50;
    ok(m.opacity_mismatch && m.max_alpha_diff == 1 && !pdc_metrics_pass(&m, &s, why, sizeof why),
       "opaque vs one pixel at alpha 254: fails even at tolerance 50: %s", why);

    // Different sizes.
    pdr_image small;
    cu_pattern(&small, 36, 23);
    ok(pdc_image_metrics(&e, &small, 0, &m) == -EINVAL, "different sizes: -EINVAL, no crash");
    pdr_image d;
    ok(pdc_diff_image(&e, &small, 0, &d) == -EINVAL && d.data == NULL, "no diff image across sizes");
    pdr_image_free(&small);
    pdr_image_free(&sh);
    pdr_image_free(&e);
    pdr_image_free(&a);
}

static void test_diff_image(void)
{
    pdr_image e, a, d;
    pdr_image_alloc(&e, 4, 2);
    for (int x = 0; x < 4; x++) {
        memset(cu_px(&e, x, 0), 255, 4);            // white row
        uint8_t* p = cu_px(&e, x, 1);               // black row
        p[0] = p[1] = p[2] = 0;
        p[3] = 255;
    }
    cu_copy(&a, &e);
    cu_px(&a, 1, 0)[2] = 200;   // 55: beyond threshold 10
    cu_px(&a, 2, 1)[0] = 5;     // 5: within it
    pdc_diff_image(&e, &a, 10, &d);
    const uint8_t* m = cu_px(&d, 1, 0);
    const uint8_t* o = cu_px(&d, 2, 1);
    const uint8_t* w = cu_px(&d, 0, 0);
    const uint8_t* b = cu_px(&d, 0, 1);
    ok(m[0] == 255 && m[1] == 0 && m[2] == 255 && m[3] == 255, "beyond threshold: magenta");
    ok(o[0] == 255 && o[1] == 165 && o[2] == 0, "within threshold: orange");
    ok(w[0] == 255 && w[1] == 255 && w[2] == 255 && b[0] == 178 && b[1] == 178 && b[2] == 178,
       "unchanged: grey at 30%% contrast (white %d, black %d)", w[0], b[0]);
    pdr_image_free(&d);
    pdr_image_free(&e);
    pdr_image_free(&a);
}

static void test_files(const char* dir)
{
    char pe[600], pa[600], pt[600], pn[600], ps[600], pd[600], rep[600];
    pdr_image e, a, s2;
    cu_pattern(&e, 40, 30);
    cu_copy(&a, &e);
    cu_px(&a, 7, 9)[1] ^= 0x10;
    cu_write(cu_path(pe, sizeof pe, dir, "e.png"), &e);
    cu_write(cu_path(pa, sizeof pa, dir, "a.png"), &a);
    cu_pattern(&s2, 41, 30);
    cu_write(cu_path(ps, sizeof ps, dir, "wide.png"), &s2);

    pdc_settings s;
    pdc_default_settings(&s);
    pdc_result res;
    int code;
    run(pe, pe, &s, &res, &code);
    ok(code == 0 && res.npair == 1 && res.pair[0].status == PDC_PASS && res.pair[0].m.rms == 0,
       "same file: exit %d, pass, rms 0", code);
    pdc_result_free(&res);

    cu_path(pd, sizeof pd, dir, "diff.png");
    s.diff_path = pd;
    run(pe, pa, &s, &res, &code);
    ok(code == 1 && res.pair[0].status == PDC_DIFFER && res.pair[0].m.diff_pixels == 1,
       "one changed pixel: exit %d, differ, %ld pixel", code, res.pair[0].m.diff_pixels);
    ok(near(res.pair[0].m.rms, sqrt(256.0 / (40 * 30 * 3)), 1e-12), "one changed pixel: rms %.9f",
       res.pair[0].m.rms);
    pdr_image d;
    ok(pdr_png_read(pd, &d, NULL, 0) == 0 && d.width == 40 && cu_px(&d, 7, 9)[1] == 0
           && cu_px(&d, 7, 9)[0] == 255 && cu_px(&d, 8, 9)[1] != 0,
       "--diff written: the changed pixel is magenta, its neighbour is not");
    pdr_image_free(&d);
    pdc_result_free(&res);
    s.diff_path = NULL;

    run(pe, ps, &s, &res, &code);
    ok(code == 1 && res.pair[0].status == PDC_DIFFER && strstr(res.pair[0].message, "40x30")
           && strstr(res.pair[0].message, "41x30"),
       "different sizes: exit %d, message '%s'", code, res.pair[0].message);
    pdc_result_free(&res);

    // Truncated: the first half of a valid PNG.
    char* bytes = cu_slurp(pe);
    long n = cu_file_size(pe);
    cu_path(pt, sizeof pt, dir, "trunc.png");
    FILE* f = fopen(pt, "wb");
    fwrite(bytes, 1, (size_t)n / 2, f);
    fclose(f);
    free(bytes);
    run(pe, pt, &s, &res, &code);
    ok(code == 2 && res.pair[0].status == PDC_ERROR && strstr(res.pair[0].message, "trunc.png"),
       "truncated PNG: exit %d, error '%s'", code, res.pair[0].message);
    pdc_result_free(&res);

    cu_write_text(cu_path(pn, sizeof pn, dir, "text.png"), "this is not a PNG\n");
    run(pn, pe, &s, &res, &code);
    ok(code == 2 && res.pair[0].status == PDC_ERROR && strstr(res.pair[0].message, "not a PNG"),
       "not a PNG: exit %d, error '%s'", code, res.pair[0].message);
    pdc_result_free(&res);

    char missing[600];
    cu_path(missing, sizeof missing, dir, "nope.png");
    char err[512];
    int r = pdc_compare(pe, missing, &s, &res, err, sizeof err);
    ok(r < 0 && strstr(err, "nope.png") && strstr(err, "ACTUAL"), "missing ACTUAL: %d, '%s'", r, err);
    pdc_result_free(&res);
    r = pdc_compare(dir, pe, &s, &res, err, sizeof err);
    ok(r == -EINVAL && strstr(err, "directory"), "directory vs file: '%s'", err);
    pdc_result_free(&res);

    // A report for a failing pair.
    cu_path(rep, sizeof rep, dir, "rep/deeper");
    s.report_dir = rep;
    run(pe, pa, &s, &res, &code);
    char p[800];
    ok(res.pair[0].nshot == 1 && res.pair[0].shot[0].diff, "report: one shot with a diff");
    if (res.pair[0].nshot == 1) {
        const pdc_shot* sh = &res.pair[0].shot[0];
        snprintf(p, sizeof p, "%s/%s", rep, sh->expected);
        long se = cu_file_size(p);
        snprintf(p, sizeof p, "%s/%s", rep, sh->actual);
        long sa = cu_file_size(p);
        ok(se == cu_file_size(pe) && sa == cu_file_size(pa),
           "report: expected and actual are byte copies (%ld, %ld bytes)", se, sa);
        snprintf(p, sizeof p, "%s/%s", rep, sh->diff);
        ok(pdr_png_read(p, &d, NULL, 0) == 0 && cu_px(&d, 7, 9)[1] == 0, "report: diff readable, marked");
        pdr_image_free(&d);
    }
    char* html = cu_slurp(cu_path(p, sizeof p, rep, "index.html"));
    ok(html && strstr(html, "<img src=\"img/000-a.png-diff.png\"") && strstr(html, "a.png"),
       "report: index.html links the diff image relatively");
    free(html);
    char* js = cu_slurp(cu_path(p, sizeof p, rep, "report.json"));
    json_object* jo = js ? json_tokener_parse(js) : NULL;
    json_object *pairs, *p0, *st, *met, *rms;
    int jok = jo && json_object_object_get_ex(jo, "pairs", &pairs)
              && (p0 = json_object_array_get_idx(pairs, 0))
              && json_object_object_get_ex(p0, "status", &st)
              && json_object_object_get_ex(p0, "metrics", &met)
              && json_object_object_get_ex(met, "rms", &rms);
    ok(jok && strcmp(json_object_get_string(st), "differ") == 0
           && near(json_object_get_double(rms), res.pair[0].m.rms, 1e-8),
       "report.json parses: status differ, rms %.9f", jok ? json_object_get_double(rms) : -1);
    json_object_put(jo);
    free(js);
    ok(!cu_has_tmp_files(dir), "no temporary files left behind");
    pdc_result_free(&res);
    s.report_dir = NULL;

    pdr_image_free(&e);
    pdr_image_free(&a);
    pdr_image_free(&s2);
}

static void test_dirs(const char* dir)
{
    char de[600], da[600], p[800];
    cu_path(de, sizeof de, dir, "exp");
    cu_path(da, sizeof da, dir, "act");
    mkdir(de, 0777);
    mkdir(da, 0777);
    cu_mkdir(de, "sub");
    cu_mkdir(da, "sub");
    pdr_image e, a;
    cu_pattern(&e, 20, 20);
    cu_copy(&a, &e);
    cu_px(&a, 1, 1)[0] ^= 0x80;
    snprintf(p, sizeof p, "%s/a.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/a.png", da); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/b.png", de); cu_write(p, &e);        // missing in ACTUAL
    snprintf(p, sizeof p, "%s/sub/c.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/sub/c.png", da); cu_write(p, &a);    // differs
    snprintf(p, sizeof p, "%s/extra.png", da); cu_write(p, &e);    // not in EXPECTED
    snprintf(p, sizeof p, "%s/notes.txt", de); cu_write_text(p, "ignored\n");
    snprintf(p, sizeof p, "%s/.hidden.png", da); cu_write_text(p, "skipped\n");

    pdc_settings s;
    pdc_default_settings(&s);
    pdc_result res;
    int code;
    run(de, da, &s, &res, &code);
    ok(res.directories && res.npair == 4, "directories: %d pairs (hidden skipped, txt not paired)",
       res.npair);
    if (res.npair == 4) {
        ok(strcmp(res.pair[0].name, "a.png") == 0 && res.pair[0].status == PDC_PASS, "a.png passes");
        ok(strcmp(res.pair[1].name, "b.png") == 0 && res.pair[1].status == PDC_MISSING
               && strstr(res.pair[1].message, "missing"),
           "b.png missing: '%s'", res.pair[1].message);
        ok(strcmp(res.pair[2].name, "extra.png") == 0 && res.pair[2].status == PDC_NEW,
           "extra.png only in ACTUAL: %s", pdc_status_name(res.pair[2].status));
        ok(strcmp(res.pair[3].name, "sub/c.png") == 0 && res.pair[3].status == PDC_DIFFER
               && res.pair[3].m.diff_pixels == 1,
           "sub/c.png differs by one pixel, paired by relative path");
    }
    ok(res.nignored == 1 && strcmp(res.ignored[0], "notes.txt") == 0, "notes.txt listed as ignored");
    ok(code == 1 && res.npass == 1 && res.ndiffer == 1 && res.nmissing == 1 && res.nnew == 1
           && res.nerror == 0,
       "exit %d: 1 pass, 1 differ, 1 missing, 1 new (counted apart)", code);
    pdc_result_free(&res);

    // Only a missing file.
    snprintf(p, sizeof p, "%s/sub/c.png", da); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/extra.png", da); unlink(p);
    run(de, da, &s, &res, &code);
    ok(code == 1 && res.nmissing == 1 && res.ndiffer == 0 && res.pair[1].status == PDC_MISSING,
       "directory with one missing file: exit %d", code);
    pdc_result_free(&res);
    snprintf(p, sizeof p, "%s/b.png", da); cu_write(p, &e);
    run(de, da, &s, &res, &code);
    ok(code == 0 && res.npass == 3, "complete directory: exit %d, %d pass", code, res.npass);
    pdc_result_free(&res);
    // An unreadable file wins over differences: exit 2.
    snprintf(p, sizeof p, "%s/b.png", da); cu_write_text(p, "garbage");
    snprintf(p, sizeof p, "%s/sub/c.png", da); cu_write(p, &a);
    run(de, da, &s, &res, &code);
    ok(code == 2 && res.nerror == 1 && res.ndiffer == 1, "unreadable file in a directory: exit %d", code);
    char* js = pdc_result_json(&res, &s);
    json_object* jo = js ? json_tokener_parse(js) : NULL;
    json_object *cnt, *ec;
    ok(jo && json_object_object_get_ex(jo, "exit_code", &ec) && json_object_get_int(ec) == 2
           && json_object_object_get_ex(jo, "counts", &cnt),
       "JSON carries exit_code 2");
    json_object_put(jo);
    free(js);
    pdc_result_free(&res);
    pdr_image_free(&e);
    pdr_image_free(&a);
}

int main(void)
{
    char dir[512];
    if (cu_tmpdir(dir, sizeof dir, "compare") < 0) {
        ok(0, "temporary directory");
        return tap_done();
    }
    test_metrics();
    test_diff_image();
    test_files(dir);
    test_dirs(dir);
    // pngio: a libpng write error names the file.
    char bad[700], err[512] = "";
    uint8_t px[4] = { 0 };
    int r = pdr_png_write(cu_path(bad, sizeof bad, dir, "zero.png"), px, 0, 1, 4, 0, err, sizeof err);
    ok(r < 0 && strstr(err, "zero.png") && access(bad, F_OK) != 0,
       "pdr_png_write of a 0-wide image fails naming the file, leaves nothing: '%s'", err);
    ok(pdc_is_video_name("x/A.MP4") && pdc_is_video_name("b.webm") && !pdc_is_video_name("c.png"),
       "video names by extension, any case");
    cu_rmtree(dir);
    return tap_done();
}
