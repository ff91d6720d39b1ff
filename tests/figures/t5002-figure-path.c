/* figures/path: equal aspect (metres per px the same across and up, for
 * wide and tall data), the pivot inside the limits, a circle's path
 * coloured by time (start and end colours where the path starts and
 * ends), overlaid runs in the cycle colours, thinning of long paths. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <unistd.h>

#include "pd_config.h"
#include "plot/colormap.h"
#include "figures/figure_path.h"
#include "plot/plot_image.h"
#include "tap.h"
#include "plot/text.h"

static uint32_t pixel(cairo_surface_t* s, double x, double y)
{
    cairo_surface_flush(s);
    const uint8_t* d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    return *(const uint32_t*)(d + (size_t)(int)y * (size_t)stride + 4 * (size_t)(int)x) & 0xffffff;
}

static int cdist(uint32_t a, uint32_t b)
{
    int d = 0;
    for (int k = 0; k < 24; k += 8) d += abs((int)((a >> k) & 255) - (int)((b >> k) & 255));
    return d;
}

/* A path from (cx + a cos, cy + b sin), a quarter to a full turn. */
static void ellipse(double* t, double* x, double* y, int n, double cx, double cy, double a, double b, double turn)
{
    for (int k = 0; k < n; k++) {
        t[k] = 10.0 * k / (n - 1);
        double ph = turn * 2 * M_PI * k / (n - 1);
        x[k] = cx + a * cos(ph);
        y[k] = cy + b * sin(ph);
    }
}

static void check_aspect(pdr_text* text, const char* what, double a, double b, double cx, double cy)
{
    enum { N = 400 };
    double t[N], x[N], y[N];
    ellipse(t, x, y, N, cx, cy, a, b, 0.75);
    const double* X[1] = { x };
    const double* Y[1] = { y };
    pd_path_run run = { NULL, N, 1, t, X, Y };
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = 800;
    fs.height = 800;
    pdp_figure* f;
    int r = pd_path_figure(&f, text, &fs, &run, 1);
    if (!ok(r == 0, "%s: figure built (%d)", what, r)) return;
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 800, 800);
    cairo_t* cr = cairo_create(s);
    r = pdp_figure_draw(f, cr);
    cairo_destroy(cr);
    double box[4];
    pdp_ticks xt, yt;
    pdp_figure_axes(f, 0, box, &xt, &yt);
    double sx = (xt.hi - xt.lo) / box[2], sy = (yt.hi - yt.lo) / box[3];
    ok(r == 0 && fabs(sx / sy - 1) < 1e-3, "%s: equal aspect, %.6g and %.6g m/px", what, sx, sy);
    ok(xt.lo <= fmin(0, cx - a) && xt.hi >= fmax(0, cx + a) && yt.lo <= fmin(0, cy - b) && yt.hi >= fmax(0, cy + b),
       "%s: the path and the pivot inside [%.3g, %.3g] x [%.3g, %.3g]", what, xt.lo, xt.hi, yt.lo, yt.hi);
    double cb[4];
    ok(pdp_figure_colorbar(f, 0, cb, NULL) == 1, "%s: a colorbar (time)", what);
    // Three quarters of a turn over 10 s: at phase 0.15 rad t/T = 0.15/(1.5 pi),
    // a quarter turn on t/T = 1/3.
    double ph = 0.15, u0 = ph / (1.5 * M_PI);
    double px = box[0] + (cx + a * cos(ph) - xt.lo) / sx, py = box[1] + (yt.hi - (cy + b * sin(ph))) / sy;
    double px2 = box[0] + (cx - xt.lo) / sx, py2 = box[1] + (yt.hi - (cy + b)) / sy;
    uint32_t c0 = pixel(s, px, py), c1 = pixel(s, px2, py2);
    ok(cdist(c0, pdp_colormap_color(PDP_CMAP_VIRIDIS, u0)) < 60, "%s: near the start, t/T = %.3f: its colour (#%06x vs #%06x)",
       what, u0, c0, pdp_colormap_color(PDP_CMAP_VIRIDIS, u0));
    ok(cdist(c1, pdp_colormap_color(PDP_CMAP_VIRIDIS, 1.0 / 3)) < 60, "%s: a quarter turn on, t/T = 1/3: its colour (#%06x vs #%06x)",
       what, c1, pdp_colormap_color(PDP_CMAP_VIRIDIS, 1.0 / 3));
    cairo_surface_destroy(s);
    pdp_figure_destroy(f);
}

int main(void)
{
    pdr_text* text = NULL;
    char err[256];
    if (!ok(pdr_text_create(&text, PD_FONT_FILE, err, sizeof err) == 0, "text (%s)", err)) return tap_done();
    check_aspect(text, "wide data", 4.0, 1.0, 1.0, -3.0);
    check_aspect(text, "tall data", 0.5, 3.0, -2.0, 0.5);

    // Two runs overlaid: one colour each, labels in the legend, no colorbar.
    enum { N = 300, BIG = 100000 };
    double t[N], x1[N], y1[N], x2[N], y2[N];
    ellipse(t, x1, y1, N, 0, -2, 1, 1, 0.5);
    ellipse(t, x2, y2, N, 0, -2, 2, 2, 0.5);
    const double* X1[1] = { x1 };
    const double* Y1[1] = { y1 };
    const double* X2[1] = { x2 };
    const double* Y2[1] = { y2 };
    pd_path_run runs[2] = { { "friction 0", N, 1, t, X1, Y1 }, { "friction 0.5 <&>", N, 1, t, X2, Y2 } };
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = 700;
    fs.height = 700;
    pdp_figure* f;
    int r = pd_path_figure(&f, text, &fs, runs, 2);
    ok(r == 0, "two runs overlaid (%d)", r);
    if (r == 0) {
        cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 700, 700);
        cairo_t* cr = cairo_create(s);
        r = pdp_figure_draw(f, cr);
        cairo_destroy(cr);
        double cb[4], lb[4];
        ok(r == 0 && pdp_figure_colorbar(f, 0, cb, NULL) == 0, "overlay: no colorbar");
        ok(pdp_figure_legend(f, 0, lb) == 1, "overlay: a legend (labels escaped as markup)");
        double box[4];
        pdp_ticks xt, yt;
        pdp_figure_axes(f, 0, box, &xt, &yt);
        double sx = (xt.hi - xt.lo) / box[2];
        // circle 1 through (0, -1): blue; circle 2 through (-sqrt2, -2 + sqrt2): orange.
        uint32_t a = pixel(s, box[0] + (0 - xt.lo) / sx, box[1] + (yt.hi - (-1)) / sx);
        uint32_t b = pixel(s, box[0] + (-M_SQRT2 - xt.lo) / sx, box[1] + (yt.hi - (-2 + M_SQRT2)) / sx);
        ok(cdist(a, pdp_cycle_color(0)) < 60, "run 1 in the first cycle colour (#%06x)", a);
        ok(cdist(b, pdp_cycle_color(1)) < 60, "run 2 in the second cycle colour (#%06x)", b);
        cairo_surface_destroy(s);
        pdp_figure_destroy(f);
    }
    // A long path is thinned and still drawn.
    double* bt = malloc(sizeof(double) * BIG);
    double* bx = malloc(sizeof(double) * BIG);
    double* by = malloc(sizeof(double) * BIG);
    ellipse(bt, bx, by, BIG, 0, 0, 1, 1, 3);
    const double* BX[1] = { bx };
    const double* BY[1] = { by };
    pd_path_run big = { NULL, BIG, 1, bt, BX, BY };
    r = pd_path_figure(&f, text, &fs, &big, 1);
    ok(r == 0, "10^5 samples: built (%d)", r);
    if (r == 0) {
        char path[] = "/tmp/pd_path_XXXXXX";
        int fd = mkstemp(path);
        if (fd >= 0) close(fd);
        r = pdp_figure_write(f, path, PDR_FORMAT_SVG, err, sizeof err);
        FILE* fp = fopen(path, "rb");
        long size = 0;
        if (fp) {
            fseek(fp, 0, SEEK_END);
            size = ftell(fp);
            fclose(fp);
        }
        unlink(path);
        ok(r == 0 && size > 0 && size < 4000000, "10^5 samples: SVG written, %ld bytes (thinned)", size);
        pdp_figure_destroy(f);
    }
    free(bt);
    free(bx);
    free(by);
    pdr_text_destroy(text);
    return tap_done();
}
