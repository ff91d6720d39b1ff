/* The plot layer: layout, gaps, padding of degenerate data, legend
 * placement, log axes with bad values, files in three formats and their
 * byte-for-byte reproducibility. */
#include <cairo-svg.h>
#include <errno.h>
#include <math.h>

#include "pd_config.h"
#include "plot/canvas.h"
#include "figtest.h"
#include "plot/plot.h"
#include "tap.h"
#include "plot/text.h"

#define N 101

/* Pixel (x, y) of an RGB24 surface as 0xRRGGBB. */
static uint32_t pixel(cairo_surface_t* s, double x, double y)
{
    cairo_surface_flush(s);
    const uint8_t* d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    int ix = (int)floor(x), iy = (int)floor(y);
    return *(const uint32_t*)(d + (size_t)iy * (size_t)stride + 4 * (size_t)ix) & 0xffffff;
}

static int is_white(uint32_t c) { return ((c >> 16) & 255) > 240 && ((c >> 8) & 255) > 240 && (c & 255) > 240; }

/* How close c is to the first cycle colour, #1f77b4 (0 = equal). */
static int far_from_blue(uint32_t c)
{
    int dr = (int)((c >> 16) & 255) - 0x1f, dg = (int)((c >> 8) & 255) - 0x77, db = (int)(c & 255) - 0xb4;
    return abs(dr) + abs(dg) + abs(db);
}

static cairo_surface_t* render(pdp_figure* f, int w, int h, int* status)
{
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t* cr = cairo_create(s);
    *status = pdp_figure_draw(f, cr);
    cairo_destroy(cr);
    return s;
}

/* Data x, y of panel i to pixels, from the layout the figure reports. */
static void to_px(pdp_figure* f, int i, double x, double y, double* px, double* py)
{
    double b[4];
    pdp_ticks xt, yt;
    pdp_figure_axes(f, i, b, &xt, &yt);
    *px = b[0] + (x - xt.lo) / (xt.hi - xt.lo) * b[2];
    if (yt.scale == PDP_SCALE_LOG)
        *py = b[1] + b[3] * (1 - (log10(y) - log10(yt.lo)) / (log10(yt.hi) - log10(yt.lo)));
    else
        *py = b[1] + b[3] * (1 - (y - yt.lo) / (yt.hi - yt.lo));
}

static void test_layout_and_data(pdr_text* text)
{
    double x[N], diag[N], cst[N], lg[N];
    for (int i = 0; i < N; i++) {
        x[i] = 0.1 * i;
        diag[i] = x[i];
        cst[i] = 47.28697;
        lg[i] = pow(10, -2 - 0.08 * i);
    }
    diag[50] = NAN;   // a gap around x = 5
    diag[80] = INFINITY;
    lg[10] = 0;       // zeros and negatives leave a log axis
    lg[20] = 0;
    lg[30] = -1;
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = 640;
    fs.height = 720;
    fs.xlabel = "Time [s]";
    pdp_figure* f;
    ok(pdp_figure_create(&f, text, &fs) == 0, "figure created");
    pdp_panel* p0 = pdp_figure_add_panel(f);
    pdp_panel_set_title(p0, "diagonal with a NaN and an Inf");
    pdp_panel_line(p0, x, diag, N, "y = x", NULL);
    pdp_panel* p1 = pdp_figure_add_panel(f);
    pdp_panel_set_title(p1, "constant and one sample");
    pdp_panel_line(p1, x, cst, N, "47.28697", NULL);
    double one_x = 3, one_y = 47.28697;
    pdp_panel_line(p1, &one_x, &one_y, 1, "one sample", NULL);
    pdp_panel* p2 = pdp_figure_add_panel(f);
    pdp_panel_set_yscale(p2, PDP_SCALE_LOG);
    pdp_panel_set_ylabel(p2, "|d\xce\xbd/dt|");
    pdp_panel_line(p2, x, lg, N, NULL, NULL);
    double sw[2] = { 2.5, 7.5 };
    pdp_panel_vlines(p2, sw, 2, NULL, NULL);
    ok(pdp_figure_status(f) == 0, "building: status 0");
    ok(pdp_figure_nonfinite(f) == 2, "NaN and Inf counted as left out (%ld)", pdp_figure_nonfinite(f));

    int st;
    cairo_surface_t* s = render(f, 640, 720, &st);
    ok(st == 0, "drawn");
    double b[3][4];
    pdp_ticks xt, yt[3];
    for (int i = 0; i < 3; i++) pdp_figure_axes(f, i, b[i], &xt, &yt[i]);
    int inside = 1, stacked = 1, aligned = 1;
    for (int i = 0; i < 3; i++) {
        inside &= b[i][0] > 0 && b[i][1] > 0 && b[i][0] + b[i][2] < 640 && b[i][1] + b[i][3] < 720;
        if (i) {
            stacked &= b[i - 1][1] + b[i - 1][3] < b[i][1];
            aligned &= b[i][0] == b[0][0] && b[i][2] == b[0][2];
        }
    }
    ok(inside, "axes boxes lie inside the figure");
    ok(stacked, "panels are stacked top to bottom without overlap");
    ok(aligned, "panels share the x axis: same left edge and width");
    ok(b[0][0] > 2 * 13.9 && b[0][0] < 640 / 4.0, "left margin comes from the tick labels (%.1f px)", b[0][0]);
    ok(xt.lo == -0.5 && xt.hi == 10.5 && xt.n == 6, "x view [-0.5, 10.5] with 6 ticks");
    ok(yt[1].lo < 47.28697 && yt[1].hi > 47.28697 && yt[1].hi - yt[1].lo > 1,
       "constant series: y range padded around the value");
    ok(yt[2].scale == PDP_SCALE_LOG && yt[2].n >= 2 && yt[2].v[0] > 0, "log panel has decade ticks");

    double px, py;
    to_px(f, 0, 2.5, 2.5, &px, &py);
    ok(far_from_blue(pixel(s, px, py)) < 60, "line drawn at (2.5, 2.5)");
    to_px(f, 0, 5.0, 5.0, &px, &py);
    ok(is_white(pixel(s, px, py)), "NaN at x = 5 leaves a gap");
    to_px(f, 1, 3, 47.28697, &px, &py);
    ok(!is_white(pixel(s, px, py)), "a single sample is drawn as a dot");
    to_px(f, 2, 0.5, pow(10, -2.4), &px, &py);
    ok(far_from_blue(pixel(s, px, py)) < 60, "log line drawn where values are positive");
    cairo_surface_destroy(s);

    char dir[256], path[512], again[512];
    ft_tmpdir(dir, sizeof dir, "plot");
    char err[512];
    static const pdr_format fmt[3] = { PDR_FORMAT_PNG, PDR_FORMAT_SVG, PDR_FORMAT_PDF };
    for (int k = 0; k < 3; k++) {
        const char* ext = pdr_format_ext(fmt[k]);
        snprintf(path, sizeof path, "%s/a.%s", dir, ext);
        snprintf(again, sizeof again, "%s/b.%s", dir, ext);
        int r1 = pdp_figure_write(f, path, fmt[k], err, sizeof err);
        // Unrelated surfaces in between must not change the bytes (cairo
        // numbers SVG surfaces process-wide).
        cairo_surface_t* junk = cairo_svg_surface_create(NULL, 10, 10);
        cairo_surface_destroy(junk);
        int r2 = pdp_figure_write(f, again, fmt[k], err, sizeof err);
        ok(r1 == 0 && r2 == 0, "%s written twice", ext);
        ok(ft_same(path, again), "%s: byte-identical across two writes", ext);
    }
    int w = 0, h = 0;
    snprintf(path, sizeof path, "%s/a.png", dir);
    ok(ft_png_size(path, &w, &h) == 0 && w == 640 && h == 720, "PNG is 640x720 (%dx%d)", w, h);
    snprintf(path, sizeof path, "%s/a.svg", dir);
    int svg = ft_svg_ok(path);
    ok(svg != 0, "SVG parses as XML with an <svg> root%s", svg < 0 ? " # SKIP no libxml2" : "");
    char* text_svg = ft_read(path, NULL);
    ok(text_svg && strstr(text_svg, "width=\"460.8pt\"") && strstr(text_svg, "height=\"518.4pt\""),
       "SVG size in points = px * 72 / dpi (460.8 x 518.4)");
    free(text_svg);
    snprintf(path, sizeof path, "%s/a.pdf", dir);
    ok(ft_pdf_pages(path) == 1, "PDF has one page");
    char* pdf = ft_read(path, NULL);
    ok(pdf && !strstr(pdf, "/CreationDate"), "PDF carries no creation date");
    free(pdf);
    ft_rmtree(dir);
    pdp_figure_destroy(f);
}

/* The legend takes the preferred corner that hides no data. */
static void test_legend(pdr_text* text)
{
    double x[N], up[N], down[N];
    for (int i = 0; i < N; i++) {
        x[i] = 0.1 * i;
        up[i] = x[i];
        down[i] = 10 - x[i];
    }
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = 500;
    fs.height = 400;
    for (int k = 0; k < 2; k++) {
        pdp_figure* f;
        pdp_figure_create(&f, text, &fs);
        pdp_panel* p = pdp_figure_add_panel(f);
        pdp_panel_line(p, x, k ? down : up, N, k ? "falling" : "rising", NULL);
        int st;
        cairo_surface_t* s = render(f, 500, 400, &st);
        double ax[4], lg[4];
        pdp_figure_axes(f, 0, ax, NULL, NULL);
        int has = pdp_figure_legend(f, 0, lg);
        double cx = lg[0] + lg[2] / 2, cy = lg[1] + lg[3] / 2;
        int left = cx < ax[0] + ax[2] / 2, top = cy < ax[1] + ax[3] / 2;
        if (k == 0) ok(has == 1 && left && top, "rising line: legend upper left");
        else ok(has == 1 && !left && top, "falling line: legend upper right");
        cairo_surface_destroy(s);
        pdp_figure_destroy(f);
    }
}

/* Long lines are thinned without losing their extremes. */
static void test_thinning(pdr_text* text)
{
    enum { BIG = 400000 };
    double* x = malloc(sizeof(double) * BIG);
    double* y = malloc(sizeof(double) * BIG);
    for (int i = 0; i < BIG; i++) {
        x[i] = 10.0 * i / (BIG - 1);
        y[i] = sin(3 * x[i]);
    }
    int spike = 123457;
    y[spike] = 5;  // one sample far above the rest
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = 600;
    fs.height = 300;
    pdp_figure* f;
    pdp_figure_create(&f, text, &fs);
    pdp_panel* p = pdp_figure_add_panel(f);
    pdp_panel_line(p, x, y, BIG, NULL, NULL);
    int st;
    cairo_surface_t* s = render(f, 600, 300, &st);
    pdp_ticks yt;
    double b[4];
    pdp_figure_axes(f, 0, b, NULL, &yt);
    ok(st == 0 && yt.hi > 5, "400000 samples drawn; the range still reaches the spike");
    double px, py;
    to_px(f, 0, x[spike], 4.8, &px, &py);
    ok(far_from_blue(pixel(s, px, py)) < 80, "the one-sample spike survives thinning");
    cairo_surface_destroy(s);
    char dir[256], path[512], err[512];
    ft_tmpdir(dir, sizeof dir, "thin");
    snprintf(path, sizeof path, "%s/big.svg", dir);
    size_t n = 0;
    pdp_figure_write(f, path, PDR_FORMAT_SVG, err, sizeof err);
    char* svg = ft_read(path, &n);
    ok(svg && n < 1000000, "SVG of 400000 samples stays small (%zu bytes)", n);
    free(svg);
    ft_rmtree(dir);
    pdp_figure_destroy(f);
    free(x);
    free(y);
}

static void test_errors(pdr_text* text)
{
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    pdp_figure* f;
    fs.width = 0;
    ok(pdp_figure_create(&f, text, &fs) == -EINVAL, "zero width: -EINVAL");
    fs.width = 300;
    pdp_figure_create(&f, text, &fs);
    pdp_panel* p = pdp_figure_add_panel(f);
    pdp_panel_set_yscale(p, PDP_SCALE_LOG);
    pdp_panel_set_ylimits(p, 0, 1);
    ok(pdp_figure_status(f) == -EINVAL, "log limits from 0: sticky -EINVAL");
    char err[512];
    int r = pdp_figure_write(f, "/nonexistent-dir/x.png", PDR_FORMAT_PNG, err, sizeof err);
    ok(r == -EINVAL, "drawing a figure with an error status fails with it");
    pdp_figure_destroy(f);

    pdp_figure_create(&f, text, &fs);
    pdp_figure_add_panel(f);
    r = pdp_figure_write(f, "/nonexistent-dir/x.png", PDR_FORMAT_PNG, err, sizeof err);
    ok(r == -ENOENT && strstr(err, "/nonexistent-dir/x.png"), "unwritable path: -ENOENT, named: %s", err);
    char dir[256], path[512];
    ft_tmpdir(dir, sizeof dir, "plot");
    snprintf(path, sizeof path, "%s/empty.png", dir);
    ok(pdp_figure_write(f, path, PDR_FORMAT_PNG, err, sizeof err) == 0 && ft_exists(path),
       "a panel without data still draws");
    pdp_figure_destroy(f);

    pdr_canvas* c;
    snprintf(path, sizeof path, "%s/pages.pdf", dir);
    pdr_canvas_open(&c, path, PDR_FORMAT_PDF, 200, 100, 100, err, sizeof err);
    int a = pdr_canvas_new_page(c, 300, 300), b = pdr_canvas_new_page(c, 100, 400);
    ok(a == 0 && b == 0 && pdr_canvas_close(c, err, sizeof err) == 0 && ft_pdf_pages(path) == 3,
       "a PDF canvas holds pages of different sizes (3)");
    snprintf(path, sizeof path, "%s/one.png", dir);
    pdr_canvas_open(&c, path, PDR_FORMAT_PNG, 20, 10, 100, err, sizeof err);
    ok(pdr_canvas_new_page(c, 20, 10) == -ENOTSUP, "PNG canvas: no second page");
    pdr_canvas_abort(c);
    ok(!ft_exists(path), "aborted canvas leaves no file");
    ok(pdr_canvas_open(&c, path, PDR_FORMAT_PNG, 0, 10, 100, err, sizeof err) == -EINVAL,
       "canvas of zero width: -EINVAL");
    ft_rmtree(dir);

    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 50, 20);
    cairo_t* cr = cairo_create(s);
    int before = pdr_text_bad_markup(text);
    pdr_text_draw(text, cr, "<b>unclosed", 10, 0, 0, 0, 0, 0);
    ok(pdr_text_bad_markup(text) == before + 1, "bad markup is drawn as text and counted");
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

int main(void)
{
    pdr_text* text;
    char err[256];
    int r = pdr_text_create(&text, PD_FONT_FILE, err, sizeof err);
    ok(r == 0, "font loaded by file: %s", r == 0 ? pdr_text_family(text) : err);
    if (r < 0) return tap_done();
    ok(strcmp(pdr_text_family(text), "DejaVu Sans") == 0, "family read from the file is DejaVu Sans");
    pdr_text* bad;
    ok(pdr_text_create(&bad, "/nonexistent.ttf", err, sizeof err) == -ENOENT &&
       strstr(err, "/nonexistent.ttf"), "missing font file: -ENOENT, named");
    test_layout_and_data(text);
    test_legend(text);
    test_thinning(text);
    test_errors(text);
    pdr_text_destroy(text);
    ft_xml_cleanup();
    ft_font_teardown();
    return tap_done();
}
