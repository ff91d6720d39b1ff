/* The plot layer's heatmaps, coloured lines, colorbars and colour maps:
 * cell colours where the cells are, NaN cells in their own colour named in
 * the legend, tight axes, the colorbar's range and ramp, a path coloured by
 * its values, bad arguments, and byte-identical files. */
#include <cairo-svg.h>
#include <errno.h>
#include <math.h>

#include "pd_config.h"
#include "plot/canvas.h"
#include "plot/colormap.h"
#include "figtest.h"
#include "plot/plot.h"
#include "plot/plot_image.h"
#include "tap.h"
#include "plot/text.h"

static uint32_t pixel(cairo_surface_t* s, double x, double y)
{
    cairo_surface_flush(s);
    const uint8_t* d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    int ix = (int)floor(x), iy = (int)floor(y);
    return *(const uint32_t*)(d + (size_t)iy * (size_t)stride + 4 * (size_t)ix) & 0xffffff;
}

static int cdist(uint32_t a, uint32_t b)
{
    int d = 0;
    for (int k = 0; k < 24; k += 8) d += abs((int)((a >> k) & 255) - (int)((b >> k) & 255));
    return d;
}

static cairo_surface_t* render(pdp_figure* f, int w, int h, int* status)
{
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t* cr = cairo_create(s);
    *status = pdp_figure_draw(f, cr);
    cairo_destroy(cr);
    return s;
}

static void to_px(pdp_figure* f, int i, double x, double y, double* px, double* py)
{
    double b[4];
    pdp_ticks xt, yt;
    pdp_figure_axes(f, i, b, &xt, &yt);
    *px = b[0] + (x - xt.lo) / (xt.hi - xt.lo) * b[2];
    *py = b[1] + b[3] * (1 - (y - yt.lo) / (yt.hi - yt.lo));
}

static void test_colormaps(void)
{
    ok(pdp_colormap_color(PDP_CMAP_VIRIDIS, 0) == 0x440154, "viridis(0) = #440154");
    ok(pdp_colormap_color(PDP_CMAP_VIRIDIS, 1) == 0xfde725, "viridis(1) = #fde725");
    ok(pdp_colormap_color(PDP_CMAP_VIRIDIS, -3) == 0x440154 &&
       pdp_colormap_color(PDP_CMAP_VIRIDIS, 7) == 0xfde725, "out-of-range t clamps to the ends");
    ok(pdp_colormap_index(0.5) == 128 && pdp_colormap_index(0.999) == 255 &&
       pdp_colormap_index(1.0 / 256 - 1e-12) == 0, "index = floor(256 t), clamped");
    ok(pdp_colormap_color(PDP_CMAP_MAGMA, 0) == 0x000004 && pdp_colormap_color(PDP_CMAP_INFERNO, 1) == 0xfcffa4,
       "magma(0) and inferno(1) from matplotlib's tables");
    ok(pdp_colormap_by_name("cividis") == PDP_CMAP_CIVIDIS && pdp_colormap_by_name("jet") == -1 &&
       strcmp(pdp_colormap_name(PDP_CMAP_PLASMA), "plasma") == 0, "names both ways; unknown = -1");
    // Perceptual: lightness (luma here) rises monotonically along viridis.
    int mono = 1;
    double prev = -1;
    for (int i = 0; i < PDP_CMAP_SIZE; i += 8) {
        uint32_t c = pdp_colormap_entry(PDP_CMAP_VIRIDIS, i);
        double l = 0.2126 * ((c >> 16) & 255) + 0.7152 * ((c >> 8) & 255) + 0.0722 * (c & 255);
        mono &= l > prev;
        prev = l;
    }
    ok(mono, "viridis luma increases monotonically");
}

enum { NX = 5, NY = 4 };

static pdp_figure* heatmap(pdr_text* text, int bar, double* z)
{
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) z[j * NX + i] = 10.0 * j + i;  // 0 .. 34
    z[2 * NX + 3] = NAN;
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = 640;
    fs.height = 480;
    fs.xlabel = "θ<sub>1</sub> [deg]";
    pdp_figure* f;
    pdp_figure_create(&f, text, &fs);
    pdp_panel* p = pdp_figure_add_panel(f);
    pdp_panel_set_ylabel(p, "θ<sub>2</sub> [deg]");
    double ext[4] = { -180, 180, -90, 90 };
    pdp_panel_image(p, z, NX, NY, ext, "no flip");
    if (bar) pdp_panel_colorbar(p, "flip time", "s");
    return f;
}

static void test_heatmap(pdr_text* text)
{
    double z[NX * NY];
    pdp_figure* f = heatmap(text, 1, z);
    ok(pdp_figure_status(f) == 0, "heatmap built");
    int st;
    cairo_surface_t* s = render(f, 640, 480, &st);
    ok(st == 0, "heatmap drawn");
    double b[4], cb[4];
    pdp_ticks xt, yt, ct;
    pdp_figure_axes(f, 0, b, &xt, &yt);
    ok(xt.lo == -180 && xt.hi == 180 && yt.lo == -90 && yt.hi == 90,
       "image axes are tight: [-180, 180] x [-90, 90] (%g %g %g %g)", xt.lo, xt.hi, yt.lo, yt.hi);
    int good = 1, nan_ok = 1;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            double px, py;
            to_px(f, 0, -180 + 360.0 * (i + 0.5) / NX, -90 + 180.0 * (j + 0.5) / NY, &px, &py);
            uint32_t got = pixel(s, px, py);
            double v = z[j * NX + i];
            if (isnan(v)) nan_ok &= got == 0xc8c8c8;
            else good &= got == pdp_colormap_color(PDP_CMAP_VIRIDIS, v / 34.0);
        }
    ok(good, "every cell centre has its value's viridis colour (row 0 at the bottom)");
    ok(nan_ok, "the NaN cell is drawn in the NaN colour #c8c8c8");
    ok(pdp_panel_value_color(f, 0, 0) == 0x440154 && pdp_panel_value_color(f, 0, 34) == 0xfde725,
       "colour range is the data's finite range [0, 34]");
    ok(pdp_figure_colorbar(f, 0, cb, &ct) == 1, "panel has a colorbar");
    ok(cb[0] > b[0] + b[2] && cb[0] + cb[2] < 640 && cb[3] > 0.5 * b[3] && cb[1] == b[1],
       "colorbar right of the axes, inside the figure, most of its height");
    ok(ct.lo == 0 && ct.hi == 34 && ct.n >= 3, "colorbar ticks over [0, 34] (%d ticks)", ct.n);
    ok(cdist(pixel(s, cb[0] + cb[2] / 2, cb[1] + 2), 0xfde725) < 10 &&
       cdist(pixel(s, cb[0] + cb[2] / 2, cb[1] + cb[3] - 2), 0x440154) < 10, "ramp: high end on top, low at the bottom (#%06x, #%06x)", pixel(s, cb[0] + cb[2] / 2, cb[1] + 2),
       pixel(s, cb[0] + cb[2] / 2, cb[1] + cb[3] - 2));
    // The NaN swatch is under the bar, and nothing else is inside the axes.
    int swatch = 0;
    for (double y = cb[1] + cb[3]; y < b[1] + b[3]; y += 1)
        swatch |= pixel(s, cb[0] + 4, y) == 0xc8c8c8;
    ok(swatch, "a NaN swatch is drawn under the colorbar");
    double lg[4];
    ok(pdp_figure_legend(f, 0, lg) == 0, "with a colorbar the NaN entry is not in the axes legend");
    cairo_surface_destroy(s);

    char dir[256], a[512], c[512], err[512];
    ft_tmpdir(dir, sizeof dir, "plotimg");
    static const pdr_format fmt[3] = { PDR_FORMAT_PNG, PDR_FORMAT_SVG, PDR_FORMAT_PDF };
    for (int k = 0; k < 3; k++) {
        const char* ext = pdr_format_ext(fmt[k]);
        snprintf(a, sizeof a, "%s/a.%s", dir, ext);
        snprintf(c, sizeof c, "%s/b.%s", dir, ext);
        int r1 = pdp_figure_write(f, a, fmt[k], err, sizeof err);
        cairo_surface_t* junk = cairo_svg_surface_create(NULL, 10, 10);
        cairo_surface_destroy(junk);
        pdp_figure* g = heatmap(text, 1, z);
        int r2 = pdp_figure_write(g, c, fmt[k], err, sizeof err);
        pdp_figure_destroy(g);
        ok(r1 == 0 && r2 == 0 && ft_same(a, c), "heatmap %s: byte-identical from two figures", ext);
    }
    ft_rmtree(dir);
    pdp_figure_destroy(f);

    f = heatmap(text, 0, z);
    s = render(f, 640, 480, &st);
    ok(st == 0 && pdp_figure_legend(f, 0, lg) == 1, "without a colorbar the NaN cells get a legend entry");
    ok(pdp_figure_colorbar(f, 0, cb, &ct) == 0, "and no colorbar");
    cairo_surface_destroy(s);
    pdp_figure_destroy(f);

    // No NaN: no legend entry.
    for (int k = 0; k < NX * NY; k++) z[k] = k;
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    pdp_figure_create(&f, text, &fs);
    pdp_panel* p = pdp_figure_add_panel(f);
    double ext[4] = { 0, 1, 0, 1 };
    pdp_panel_image(p, z, NX, NY, ext, NULL);
    s = render(f, 800, 600, &st);
    ok(st == 0 && pdp_figure_legend(f, 0, lg) == 0, "an image without NaN has no legend entry");
    cairo_surface_destroy(s);
    pdp_figure_destroy(f);
}

/* Fixed log colour scale, many small cells (box-filtered), values outside
 * the range clamp, non-positive values take the NaN colour. */
static void test_log_scale(pdr_text* text)
{
    enum { M = 400 };
    double* z = malloc(sizeof(double) * M * M);
    for (int j = 0; j < M; j++)
        for (int i = 0; i < M; i++) z[j * M + i] = i < M / 2 ? 1e-6 : (j < M / 2 ? 1e3 : -1);
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = 400;
    fs.height = 300;
    pdp_figure* f;
    pdp_figure_create(&f, text, &fs);
    pdp_panel* p = pdp_figure_add_panel(f);
    pdp_colorscale cs;
    pdp_colorscale_default(&cs);
    cs.scale = PDP_SCALE_LOG;
    cs.lo = 1e-3;
    cs.hi = 1e2;
    cs.nan_color = 0xff0000;
    pdp_panel_set_colorscale(p, &cs);
    double ext[4] = { 0, 1, 0, 1 };
    pdp_panel_image(p, z, M, M, ext, "failed run");
    pdp_panel_colorbar(p, "energy error", NULL);
    free(z);
    int st;
    cairo_surface_t* s = render(f, 400, 300, &st);
    ok(st == 0, "400 x 400 cells on a smaller axes drawn");
    double px, py;
    to_px(f, 0, 0.25, 0.5, &px, &py);
    ok(pixel(s, px, py) == 0x440154, "below the fixed range: the low end colour");
    to_px(f, 0, 0.75, 0.25, &px, &py);
    ok(pixel(s, px, py) == 0xfde725, "above the fixed range: the high end colour");
    to_px(f, 0, 0.75, 0.75, &px, &py);
    ok(pixel(s, px, py) == 0xff0000, "negative values on a log scale: NaN colour");
    pdp_ticks ct;
    ok(pdp_figure_colorbar(f, 0, NULL, &ct) == 1 && ct.scale == PDP_SCALE_LOG && ct.lo == 1e-3 &&
       ct.hi == 1e2, "log colorbar over the fixed range");
    cairo_surface_destroy(s);
    pdp_figure_destroy(f);
}

static void test_cline(pdr_text* text)
{
    enum { K = 201 };
    double x[K], y[K], t[K];
    for (int i = 0; i < K; i++) {
        t[i] = 0.05 * i;  // 0 .. 10
        x[i] = cos(0.3 * t[i]);
        y[i] = sin(0.3 * t[i]);
    }
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    pdp_figure* f;
    pdp_figure_create(&f, text, &fs);
    pdp_panel* p = pdp_figure_add_panel(f);
    pdp_style st;
    pdp_style_default(&st);
    st.width_pt = 4;
    pdp_panel_cline(p, x, y, t, K, "path", &st);
    pdp_panel_colorbar(p, "t", "s");
    int status;
    cairo_surface_t* s = render(f, 800, 600, &status);
    ok(status == 0, "coloured line drawn");
    double px, py;
    to_px(f, 0, x[2], y[2], &px, &py);
    ok(cdist(pixel(s, px, py), pdp_colormap_color(PDP_CMAP_VIRIDIS, 0.01)) < 12,
       "start of the path in the low colour (#%06x)", pixel(s, px, py));
    to_px(f, 0, x[K - 3], y[K - 3], &px, &py);
    ok(cdist(pixel(s, px, py), pdp_colormap_color(PDP_CMAP_VIRIDIS, 0.99)) < 12,
       "end of the path in the high colour (#%06x)", pixel(s, px, py));
    to_px(f, 0, x[K / 2], y[K / 2], &px, &py);
    ok(cdist(pixel(s, px, py), pdp_colormap_color(PDP_CMAP_VIRIDIS, 0.5)) < 12,
       "middle of the path in the middle colour");
    pdp_ticks ct;
    ok(pdp_figure_colorbar(f, 0, NULL, &ct) == 1 && ct.lo == 0 && ct.hi == 10,
       "colorbar spans the values [0, 10]");
    double lg[4];
    ok(pdp_figure_legend(f, 0, lg) == 1, "the coloured line has a legend entry");
    cairo_surface_destroy(s);
    pdp_figure_destroy(f);
}

static void test_errors(pdr_text* text)
{
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    double z[4] = { 1, 2, 3, 4 };
    double bad_ext[4][4] = { { 0, 0, 0, 1 }, { 0, 1, 1, 1 }, { NAN, 1, 0, 1 }, { 0, INFINITY, 0, 1 } };
    for (int k = 0; k < 4; k++) {
        pdp_figure* f;
        pdp_figure_create(&f, text, &fs);
        pdp_panel_image(pdp_figure_add_panel(f), z, 2, 2, bad_ext[k], NULL);
        ok(pdp_figure_status(f) == -EINVAL, "degenerate or non-finite extents %d: -EINVAL", k);
        pdp_figure_destroy(f);
    }
    pdp_figure* f;
    pdp_figure_create(&f, text, &fs);
    double ext[4] = { 0, 1, 0, 1 };
    pdp_panel_image(pdp_figure_add_panel(f), z, 0, 2, ext, NULL);
    ok(pdp_figure_status(f) == -EINVAL, "zero columns: -EINVAL");
    pdp_figure_destroy(f);
    pdp_colorscale cs;
    pdp_colorscale_default(&cs);
    cs.scale = PDP_SCALE_LOG;
    cs.lo = 0;
    pdp_figure_create(&f, text, &fs);
    pdp_panel_set_colorscale(pdp_figure_add_panel(f), &cs);
    ok(pdp_figure_status(f) == -EINVAL, "log colour scale from 0: -EINVAL");
    pdp_figure_destroy(f);
    pdp_colorscale_default(&cs);
    cs.lo = 2;
    cs.hi = 1;
    pdp_figure_create(&f, text, &fs);
    pdp_panel_set_colorscale(pdp_figure_add_panel(f), &cs);
    ok(pdp_figure_status(f) == -EINVAL, "colour range lo > hi: -EINVAL");
    pdp_figure_destroy(f);
    pdp_figure_create(&f, text, &fs);
    pdp_panel_cline(pdp_figure_add_panel(f), z, z, NULL, 4, NULL, NULL);
    ok(pdp_figure_status(f) == -EINVAL, "coloured line without values: -EINVAL");
    pdp_figure_destroy(f);
}

int main(void)
{
    pdr_text* text;
    char err[256];
    int r = pdr_text_create(&text, PD_FONT_FILE, err, sizeof err);
    ok(r == 0, "font loaded: %s", r == 0 ? "yes" : err);
    if (r < 0) return tap_done();
    test_colormaps();
    test_heatmap(text);
    test_log_scale(text);
    test_cline(text);
    test_errors(text);
    pdr_text_destroy(text);
    ft_xml_cleanup();
    ft_font_teardown();
    return tap_done();
}
