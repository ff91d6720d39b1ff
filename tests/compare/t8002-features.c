/* t8002-features — issue #11's rules on known pixels: 16-bit depth,
 * masks (image and manifest rectangles), the anti-aliasing-tolerant diff,
 * SVG and PDF pages, the hash library, and the video size limit. */
#include "compare/compare.h"
#include "compare_util.h"
#include "tap.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <json-c/json.h>
#include <math.h>
#include <png.h>

static int run(const char* e, const char* a, const pdc_settings* s, pdc_result* res)
{
    char err[512];
    int r = pdc_compare(e, a, s, res, err, sizeof err);
    if (r < 0) printf("# pdc_compare: %s\n", err);
    return r < 0 ? 2 : pdc_result_exit_code(res);
}

/* A 16-bit PNG, grey (channels 1) or RGB (3), from big values v[y][x][c]. */
static int write16(const char* path, int w, int h, int channels, const uint16_t* v)
{
    FILE* f = fopen(path, "wb");
    if (!f) return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 16,
                 channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    uint8_t* row = malloc((size_t)w * (size_t)channels * 2);
    for (int y = 0; y < h; y++) {
        for (int i = 0; i < w * channels; i++) {
            uint16_t x = v[(size_t)y * (size_t)(w * channels) + (size_t)i];
            row[2 * i] = (uint8_t)(x >> 8);
            row[2 * i + 1] = (uint8_t)x;
        }
        png_write_row(png, row);
    }
    free(row);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return fclose(f);
}

static void test_16bit(const char* dir)
{
    enum { W = 12, H = 10 };
    uint16_t a[W * H * 3], b[W * H * 3];
    for (int i = 0; i < W * H * 3; i++) a[i] = (uint16_t)(i * 517 + 3000);
    memcpy(b, a, sizeof a);
    b[7] ^= 0x00ff;   // the low byte only
    char pa[600], pb[600];
    write16(cu_path(pa, sizeof pa, dir, "a16.png"), W, H, 3, a);
    write16(cu_path(pb, sizeof pb, dir, "b16.png"), W, H, 3, b);
    pdc_settings s;
    pdc_default_settings(&s);
    pdc_result res;
    int code = run(pa, pb, &s, &res);
    double d = fabs((double)a[7] - b[7]) / 257;
    double want = sqrt(d * d / (W * H * 3));
    ok(code == 1 && res.npair == 1 && res.pair[0].m.depth == 16
           && fabs(res.pair[0].m.rms - want) < 1e-12 && res.pair[0].m.max_diff == 1,
       "16-bit, low byte changed: exit %d, rms %.9f == %.9f at depth %d", code,
       res.pair[0].m.rms, want, res.pair[0].m.depth);
    pdc_result_free(&res);
    code = run(pa, pa, &s, &res);
    ok(code == 0 && res.pair[0].m.rms == 0, "16-bit identical: exit %d", code);
    pdc_result_free(&res);
    // Grey 16-bit: expanded to R = G = B at 16 bits, not clipped at 255.
    uint16_t g1[W * H], g2[W * H];
    for (int i = 0; i < W * H; i++) g1[i] = g2[i] = (uint16_t)(i * 400);
    g2[3] = (uint16_t)(g1[3] + 257 * 2);
    write16(cu_path(pa, sizeof pa, dir, "g1.png"), W, H, 1, g1);
    write16(cu_path(pb, sizeof pb, dir, "g2.png"), W, H, 1, g2);
    code = run(pa, pb, &s, &res);
    ok(code == 1 && fabs(res.pair[0].m.rms - sqrt(3 * 4.0 / (W * H * 3))) < 1e-12,
       "16-bit grey: rms %.9f == sqrt(3*2^2 / (W*H*3))", res.pair[0].m.rms);
    pdc_result_free(&res);
}

static void test_mask(const char* dir)
{
    pdr_image e, a, mask;
    cu_pattern(&e, 30, 20);
    cu_copy(&a, &e);
    for (int y = 2; y < 6; y++)
        for (int x = 20; x < 28; x++) cu_px(&a, x, y)[0] ^= 0x55;   // "the clock"
    pdr_image_alloc(&mask, 30, 20);
    for (int y = 0; y < 20; y++)
        for (int x = 0; x < 30; x++) cu_px(&mask, x, y)[3] = 255;   // opaque black
    for (int y = 1; y < 7; y++)
        for (int x = 19; x < 29; x++) memset(cu_px(&mask, x, y), 255, 4);   // white: excluded
    char pe[600], pa[600], pm[600];
    cu_write(cu_path(pe, sizeof pe, dir, "m_e.png"), &e);
    cu_write(cu_path(pa, sizeof pa, dir, "m_a.png"), &a);
    cu_write(cu_path(pm, sizeof pm, dir, "mask.png"), &mask);
    pdc_settings s;
    pdc_default_settings(&s);
    pdc_result res;
    int code = run(pe, pa, &s, &res);
    ok(code == 1 && res.pair[0].m.diff_pixels == 32, "unmasked: the clock's 32 pixels differ");
    pdc_result_free(&res);
    s.mask_path = pm;
    code = run(pe, pa, &s, &res);
    ok(code == 0 && res.pair[0].m.masked_pixels == 60 && res.pair[0].m.rms == 0,
       "--mask: exit %d, %ld masked, rms %g", code, res.pair[0].m.masked_pixels, res.pair[0].m.rms);
    pdc_result_free(&res);
    cu_px(&a, 0, 0)[1] ^= 1;   // outside the mask
    cu_write(pa, &a);
    code = run(pe, pa, &s, &res);
    ok(code == 1 && res.pair[0].m.diff_pixels == 1, "--mask: a change outside it still fails");
    pdc_result_free(&res);
    pdr_image small;
    cu_pattern(&small, 5, 5);
    cu_write(pm, &small);
    code = run(pe, pa, &s, &res);
    ok(code == 2 && strstr(res.pair[0].message, "--mask"), "mask of another size: exit 2, '%s'",
       res.pair[0].message);
    pdc_result_free(&res);
    // Manifest rectangles in a golden directory.
    char de[600], da[600], p[900];
    cu_path(de, sizeof de, dir, "mexp");
    cu_path(da, sizeof da, dir, "mact");
    mkdir(de, 0777);
    mkdir(da, 0777);
    cu_px(&a, 0, 0)[1] ^= 1;
    snprintf(p, sizeof p, "%s/clock.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/clock.png", da); cu_write(p, &a);
    snprintf(p, sizeof p, "%s/tolerances", de);
    cu_write_text(p, "clock.png 0 - mask=20,2,8,4 the clock changes every run\n");
    pdc_default_settings(&s);
    code = run(de, da, &s, &res);
    ok(code == 0 && res.pair[0].m.masked_pixels == 32, "manifest mask=20,2,8,4: exit %d, %ld masked",
       code, res.pair[0].m.masked_pixels);
    pdc_result_free(&res);
    pdr_image_free(&e);
    pdr_image_free(&a);
    pdr_image_free(&mask);
    pdr_image_free(&small);
}

/* Black left, white right, the edge column at x = ex in grey g: an
 * antialiased vertical edge; a line is a black column on white. */
static void edge(pdr_image* im, int w, int h, int ex, int g)
{
    pdr_image_alloc(im, w, h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t v = x < ex ? 0 : x == ex ? (uint8_t)g : 255;
            uint8_t* p = cu_px(im, x, y);
            p[0] = p[1] = p[2] = v;
            p[3] = 255;
        }
}

static void line_at(pdr_image* im, int w, int h, int lx)
{
    pdr_image_alloc(im, w, h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t* p = cu_px(im, x, y);
            p[0] = p[1] = p[2] = x == lx ? 0 : 255;
            p[3] = 255;
        }
}

static void test_aa(void)
{
    pdr_image e, a;
    edge(&e, 20, 12, 9, 96);
    edge(&a, 20, 12, 9, 170);   // the same edge, shaded by another rasterizer
    pdc_settings s;
    pdc_default_settings(&s);
    pdc_metrics m;
    pdc_measure(&e, &a, &s, NULL, &m);
    ok(m.diff_pixels == 12 && m.rms > 0, "edge shaded differently: %ld pixels differ", m.diff_pixels);
    s.ignore_aa = 1;
    pdc_measure(&e, &a, &s, NULL, &m);
    ok(m.diff_pixels == 0 && m.aa_pixels == 12 && m.rms == 0 && pdc_metrics_pass(&m, &s, NULL, 0),
       "--ignore-aa: the 12 edge pixels are antialiasing, pass (rms %g)", m.rms);
    pdr_image_free(&e);
    pdr_image_free(&a);
    line_at(&e, 20, 12, 5);
    line_at(&a, 20, 12, 8);   // the line moved by 3 pixels
    pdc_measure(&e, &a, &s, NULL, &m);
    ok(m.diff_pixels == 24 && m.aa_pixels == 0 && !pdc_metrics_pass(&m, &s, NULL, 0),
       "--ignore-aa: a moved line still fails (%ld pixels, %ld taken as antialiasing)",
       m.diff_pixels, m.aa_pixels);
    pdr_image_free(&e);
    pdr_image_free(&a);
    // An edge moved by one whole pixel with its antialiasing: the edge pixels pass.
    edge(&e, 20, 12, 9, 128);
    edge(&a, 20, 12, 10, 128);
    pdc_measure(&e, &a, &s, NULL, &m);
    ok(m.diff_pixels == 0 && m.aa_pixels == 24, "--ignore-aa: an antialiased edge one pixel over "
       "passes (%ld differ, %ld antialiasing)", m.diff_pixels, m.aa_pixels);
    pdr_image_free(&e);
    pdr_image_free(&a);
}

/* A figure in SVG or PDF (pages: PDF only) with a square at dx. */
static void vector_file(const char* path, int pdf, int pages, double dx)
{
    cairo_surface_t* sf = pdf ? cairo_pdf_surface_create(path, 72, 48)
                              : cairo_svg_surface_create(path, 72, 48);
    cairo_t* cr = cairo_create(sf);
    for (int k = 0; k < pages; k++) {
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        cairo_set_source_rgb(cr, 0.1, 0.2, 0.8);
        cairo_rectangle(cr, 10 + dx + 5 * k, 10, 20, 20);
        cairo_fill(cr);
        if (pdf) cairo_show_page(cr);
    }
    cairo_destroy(cr);
    cairo_surface_finish(sf);
    cairo_surface_destroy(sf);
}

static void test_vector(const char* dir)
{
    char e[600], a[600], b[600], se[600], sa[600];
    vector_file(cu_path(e, sizeof e, dir, "e.pdf"), 1, 2, 0);
    vector_file(cu_path(a, sizeof a, dir, "a.pdf"), 1, 2, 0);
    vector_file(cu_path(b, sizeof b, dir, "b.pdf"), 1, 3, 4);
    vector_file(cu_path(se, sizeof se, dir, "e.svg"), 0, 1, 0);
    vector_file(cu_path(sa, sizeof sa, dir, "a.svg"), 0, 1, 4);
    pdc_settings s;
    pdc_default_settings(&s);
    pdc_result res;
    int code = run(e, a, &s, &res);
    ok(code == 0 && res.npair == 2 && strstr(res.pair[1].name, "#page=2") && res.pair[0].m.width == 96
           && res.pair[0].m.height == 64,
       "PDF: two pages, two passing pairs at 96 dpi (96x64): exit %d, %d pairs", code, res.npair);
    pdc_result_free(&res);
    code = run(e, b, &s, &res);
    ok(code == 1 && res.npair == 3 && res.pair[0].status == PDC_DIFFER && res.pair[2].status == PDC_NEW,
       "PDF: moved square differs, the third page is new: exit %d", code);
    pdc_result_free(&res);
    s.dpi = 144;
    code = run(se, sa, &s, &res);
    ok(code == 1 && res.npair == 1 && res.pair[0].m.width == 144 && res.pair[0].m.height == 96 && res.pair[0].m.diff_pixels > 0,
       "SVG (72x48 pt) at --dpi 144: %dx%d, %ld pixels differ", res.pair[0].m.width, res.pair[0].m.height,
       res.pair[0].m.diff_pixels);
    pdc_result_free(&res);
    code = run(se, se, &s, &res);
    ok(code == 0, "SVG against itself passes");
    pdc_result_free(&res);
    cu_write_text(a, "%PDF-1.4 garbage");
    code = run(e, a, &s, &res);
    ok(code == 2 && strstr(res.pair[0].message, "a.pdf"), "broken PDF: exit 2, '%s'", res.pair[0].message);
    pdc_result_free(&res);
}

static void test_hashes(const char* dir)
{
    char de[600], da[600], lib[600], p[900];
    cu_path(de, sizeof de, dir, "hexp");
    cu_path(da, sizeof da, dir, "hact");
    cu_path(lib, sizeof lib, dir, "hashes.json");
    mkdir(de, 0777);
    mkdir(da, 0777);
    pdr_image e, a;
    cu_pattern(&e, 16, 16);
    cu_copy(&a, &e);
    snprintf(p, sizeof p, "%s/x.png", da); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/y.png", da); cu_write(p, &e);
    pdc_settings s;
    pdc_default_settings(&s);
    s.write_hashes = lib;
    pdc_result res;
    int code = run(NULL, da, &s, &res);   // hash library from ACTUAL alone
    char* txt = cu_slurp(lib);
    ok(txt && strstr(txt, "\"x.png\"") && strstr(txt, "\"y.png\""), "--write-hashes: both files in the library");
    free(txt);
    pdc_result_free(&res);
    // Same pixels, other bytes (fast compression): the hash still matches.
    snprintf(p, sizeof p, "%s/x.png", da);
    pdr_png_write(p, e.data, e.width, e.height, e.stride, 1, NULL, 0);
    pdc_default_settings(&s);
    s.hashes = lib;
    code = run(NULL, da, &s, &res);
    ok(code == 0 && res.npair == 2 && res.pair[0].hash_state == 1, "--hashes: re-encoded file matches (exit %d)", code);
    pdc_result_free(&res);
    // A changed pixel: mismatch; no baseline -> differ; a baseline within tolerance -> pass.
    cu_px(&a, 3, 3)[0] ^= 2;
    snprintf(p, sizeof p, "%s/y.png", da); cu_write(p, &a);
    code = run(NULL, da, &s, &res);
    ok(code == 1 && res.pair[1].hash_state == 2 && res.pair[1].status == PDC_DIFFER,
       "--hashes: changed pixel, no baseline: differ ('%s')", res.pair[1].message);
    pdc_result_free(&res);
    snprintf(p, sizeof p, "%s/y.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/x.png", de); cu_write(p, &e);
    s.tolerance = 1;
    code = run(de, da, &s, &res);
    ok(code == 0 && res.pair[1].hash_state == 2 && res.pair[1].has_metrics && res.pair[1].status == PDC_PASS,
       "--hashes with EXPECTED: falls back to the image comparison (rms %.4f <= 1)", res.pair[1].m.rms);
    pdc_result_free(&res);
    cu_write_text(lib, "{ \"x.png\": \"nothex\" }");
    char err[512];
    int r = pdc_compare(de, da, &s, &res, err, sizeof err);
    ok(r < 0 && strstr(err, "hashes.json") && strstr(err, "x.png"), "bad library: '%s'", err);
    pdc_result_free(&res);
    pdr_image_free(&e);
    pdr_image_free(&a);
}

static void test_video_limit(const char* dir)
{
    char v[600];
    cu_video spec = { 64, 48, 5, 10, -1, 0 };
    if (cu_make_video(cu_path(v, sizeof v, dir, "v.mkv"), &spec, NULL, 0) < 0) {
        ok(0, "making a test video");
        return;
    }
    pdc_settings s;
    pdc_default_settings(&s);
    s.max_image_pixels = 1000;
    pdc_result res;
    int code = run(v, v, &s, &res);
    ok(code == 2 && strstr(res.pair[0].message, "more than the limit"),
       "video over --max-image-pixels: exit 2 before decoding, '%s'", res.pair[0].message);
    pdc_result_free(&res);
    pdc_default_settings(&s);
    s.max_video_pixels = 64 * 48 * 2 * 3;   // three frames of the pair
    code = run(v, v, &s, &res);
    ok(code == 2 && strstr(res.pair[0].message, "limits"), "video over the total pixel budget: exit 2, '%s'",
       res.pair[0].message);
    pdc_result_free(&res);
    // The report keeps the worst failing frames, not the first ones.
    char v2[600], rep[600];
    cu_video spec2 = { 64, 48, 6, 10, 4, 2 };   // small change in frame 1, big one in frame 4
    cu_make_video(cu_path(v2, sizeof v2, dir, "v2.mkv"), &spec2, NULL, 0);
    pdc_default_settings(&s);
    s.report_dir = cu_path(rep, sizeof rep, dir, "vrep");
    s.report_frames = 1;
    code = run(v, v2, &s, &res);
    ok(code == 1 && res.pair[0].nfail_frame == 2 && res.pair[0].nshot == 1 && res.pair[0].shot[0].frame == 4
           && res.pair[0].worst_frame == 4,
       "video report with --report-frames 1: the worst failing frame (4), not the first (1): shot of frame %d",
       res.pair[0].nshot ? res.pair[0].shot[0].frame : -1);
    pdc_result_free(&res);
    // fuzz_video's finding: a 1.7 KB MP4 whose tables ask libavformat for 1.1 GB.
    const char* src = getenv("PD_SOURCE_ROOT");
    char mp4[1200];
    snprintf(mp4, sizeof mp4, "%s/tests/fuzz/corpus_video/mov_huge_table.mp4", src ? src : ".");
    pdc_default_settings(&s);
    code = run(mp4, mp4, &s, &res);
    ok(code == 2 && res.npair == 1 && strstr(res.pair[0].message, "mov_huge_table.mp4"),
       "MP4 asking for a 1.1 GB table: refused, exit 2, '%s'", res.npair ? res.pair[0].message : "");
    pdc_result_free(&res);
}

static void test_html_order(const char* dir)
{
    char de[600], da[600], rep[600], p[900];
    cu_path(de, sizeof de, dir, "rexp");
    cu_path(da, sizeof da, dir, "ract");
    cu_path(rep, sizeof rep, dir, "rrep");
    mkdir(de, 0777);
    mkdir(da, 0777);
    pdr_image e, a, b;
    cu_pattern(&e, 12, 12);
    cu_copy(&a, &e);
    cu_copy(&b, &e);
    cu_px(&a, 1, 1)[0] ^= 0x10;
    for (int x = 0; x < 12; x++) cu_px(&b, x, 2)[1] ^= 0x80;
    const char* names[] = { "a_pass.png", "b_small.png", "c_big.png" };
    const pdr_image* act[] = { &e, &a, &b };
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s", de, names[i]); cu_write(p, &e);
        snprintf(p, sizeof p, "%s/%s", da, names[i]); cu_write(p, act[i]);
    }
    pdc_settings s;
    pdc_default_settings(&s);
    s.report_dir = rep;
    pdc_result res;
    run(de, da, &s, &res);
    pdc_result_free(&res);
    char* html = cu_slurp(cu_path(p, sizeof p, rep, "index.html"));
    const char* big = html ? strstr(html, "<tr><td class=\"n\">2</td>") : NULL;
    const char* small = html ? strstr(html, "<tr><td class=\"n\">1</td>") : NULL;
    const char* pass = html ? strstr(html, "<tr><td class=\"n\">0</td>") : NULL;
    ok(big && small && pass && big < small && small < pass,
       "HTML: every pair in the table, failing first by RMS (c_big, b_small), then the passing one");
    ok(html && strstr(html, "<details id=\"p0\">") && strstr(html, "<details id=\"p2\" open>")
           && strstr(html, "th class=\"sort\"")
           && strstr(html, "2 differ, 0 missing, 0 new, 0 unreadable"),
       "HTML: the passing pair's section collapsed, failing ones open; RMS column sortable");
    free(html);
    pdr_image_free(&e);
    pdr_image_free(&a);
    pdr_image_free(&b);
}

int main(void)
{
    char dir[512];
    if (cu_tmpdir(dir, sizeof dir, "cmpfeat") < 0) {
        ok(0, "temporary directory");
        return tap_done();
    }
    av_log_set_level(AV_LOG_QUIET);
    test_16bit(dir);
    test_mask(dir);
    test_aa();
    test_vector(dir);
    test_hashes(dir);
    test_video_limit(dir);
    test_html_order(dir);
    cu_rmtree(dir);
    return tap_done();
}
